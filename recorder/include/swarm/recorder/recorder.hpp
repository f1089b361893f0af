#pragma once
// The recorder as a library: subscribes to the swarm topics through the middleware seam, encodes
// every sample to its XCDR1 bytes (mw/codec.hpp) and hands batches to a StorageWriter. It never
// sees the file format. `swarm record` and `swarm launch` both use it.
//
// Threads: one reader thread per topic (blocks in Reader::wait, takes, encodes, stamps) and one
// storage thread that writes the pending batch and commits every flush_interval_ms, so a
// SIGKILL loses at most about one flush interval plus one commit. stop() drains the readers,
// writes and commits everything.

#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "swarm/mw/participant.hpp"
#include "swarm/recorder/storage.hpp"

namespace swarm::recorder {

/// The swarm topics recorded by default, with their QoS profile names.
struct TopicSpec {
    std::string name;
    std::string qos;
};
std::vector<TopicSpec> default_topics();

/// Validates topic names against the known swarm topics; throws ConfigError naming the allowed
/// ones. Empty = all.
std::vector<TopicSpec> select_topics(const std::vector<std::string>& names);

struct RecorderOptions {
    std::vector<std::string> topics;  ///< empty = default_topics()
    /// QoS profile of the state reader; empty = "state_record" (BEST_EFFORT, matches every
    /// state writer). A lockstep run's record uses "state_lockstep" (RELIABLE): nothing lost.
    std::string state_qos;
    std::int64_t flush_interval_ms = 250;  ///< storage write + commit period [ms]
    /// Called from the storage thread when writing fails (the recorder then stops storing).
    std::function<void(const std::string&)> on_error;
};

struct TopicCounters {
    std::uint64_t received = 0;  ///< samples taken from the middleware
    std::uint64_t stored = 0;    ///< samples handed to the storage
};

class Recorder {
  public:
    /// The participant and the storage writer must outlive the recorder.
    Recorder(mw::Participant& participant, StorageWriter& storage, RecorderOptions options);
    ~Recorder();
    Recorder(const Recorder&) = delete;
    Recorder& operator=(const Recorder&) = delete;

    /// Create the readers and start the threads. Throws (ConfigError, RuntimeError) if a reader
    /// cannot be created.
    void start();
    /// Stop reading, store and commit everything received. Idempotent. Rethrows a storage error
    /// that happened while recording.
    void stop();

    /// True once a RunControl sample with state == 1 (stop) was received.
    [[nodiscard]] bool run_stop_seen() const noexcept { return run_stop_.load(); }
    /// The storage error that stopped the recording (disk full, ...), empty while all is well.
    [[nodiscard]] std::string storage_error() const;
    /// Samples received per topic so far.
    [[nodiscard]] std::map<std::string, TopicCounters> counters() const;
    /// Sum of matched writers over the topics' readers.
    [[nodiscard]] int matched() const;
    /// Matched writers of one recorded topic (0 if it is not recorded).
    [[nodiscard]] int matched(std::string_view topic) const;
    /// Distinct writers of one recorded topic from which a sample was taken so far (0 if it is
    /// not recorded). Unlike matched(), which is the reader's side of a match, a sample taken
    /// proves that the writer has matched this reader too, so it sends what it writes next.
    [[nodiscard]] int heard(std::string_view topic) const;

    struct TopicReader;  ///< implementation detail (one per recorded topic)

  private:
    void storage_loop();
    void push(std::vector<SerializedMessage>&& batch, const std::string& topic);
    void write_pending();

    mw::Participant& participant_;
    StorageWriter& storage_;
    RecorderOptions options_;
    std::vector<std::unique_ptr<TopicReader>> readers_;
    std::vector<std::thread> threads_;
    std::thread storage_thread_;
    std::atomic<bool> stopping_{false};
    std::atomic<bool> run_stop_{false};
    std::atomic<bool> started_{false};
    mutable std::mutex mutex_;
    std::vector<SerializedMessage> pending_;
    std::map<std::string, TopicCounters> counters_;
    std::string storage_error_;
};

}  // namespace swarm::recorder
