#pragma once
// Storage of recorded DDS samples (rosbag2-style): the storage sees only serialized messages and
// their metadata; the recorder and the player never see the file format. One implementation per
// format behind this interface (SQLite today, see sqlite_storage.hpp; another format such as MCAP
// plugs in through open_writer()/open_reader()).
//
// Pure: no DDS headers, no printing. Errors are exceptions (see the classes below).

#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "swarm/common/error.hpp"

namespace swarm::recorder {

/// RTPS GUID of a DataWriter (12-byte participant prefix + 4-byte entity id).
using WriterGuid = std::array<std::uint8_t, 16>;

/// One recorded sample exactly as it was on the wire.
struct SerializedMessage {
    std::string topic;                        ///< DDS topic name, e.g. "swarm_state"
    std::string type;                         ///< DDS type name, e.g. "swarm::State"
    std::vector<std::uint8_t> payload;        ///< serialized sample (XCDR1, with encapsulation)
    WriterGuid writer_guid{};                 ///< identity of the writer that sent it
    std::uint64_t writer_seq = 0;             ///< RTPS sequence number in that writer
    std::int64_t source_timestamp_ns = 0;     ///< writer's clock (CLOCK_REALTIME) [ns]
    std::int64_t reception_timestamp_ns = 0;  ///< recorder's clock (CLOCK_REALTIME) [ns]
};

/// A recording file that cannot be read: missing, not a database, not a swarm recording, an
/// unsupported schema version, truncated or corrupt. The message names the file and the reason.
/// Derives from ConfigError: it is bad input, so commands exit with code 2.
class RecordingFormatError : public ConfigError {
  public:
    explicit RecordingFormatError(const std::string& what) : ConfigError(what) {}
};

/// A failure while writing (disk full, permission, I/O). Exit code 1.
class StorageWriteError : public RuntimeError {
  public:
    explicit StorageWriteError(const std::string& what) : RuntimeError(what) {}
};

struct StorageWriterOptions {
    /// Longest time rows written by write() may stay uncommitted; write() commits the open
    /// transaction once this much time has passed since the last commit [ms]. 0 commits on every
    /// write(). A process killed with SIGKILL loses at most the rows of this window (plus what the
    /// caller has not handed to write() yet).
    std::int64_t commit_interval_ms = 250;
    /// Replace an existing file (otherwise an existing file is an error).
    bool overwrite = false;
    /// Continue an existing recording (a restarted recorder): open it, check that it is a
    /// swarm recording of this schema version, keep its topics, types and writers and add the
    /// new messages after the old ones (ids continue). A missing file is created. SQLite only.
    bool append = false;
    /// Serialization format of every payload, stored with each type.
    std::string payload_encoding = "xcdr1";
};

/// Appends messages to a new recording. Not thread-safe: one thread writes.
class StorageWriter {
  public:
    virtual ~StorageWriter() = default;
    /// Insert or replace a metadata entry. Committed with the next commit.
    virtual void set_metadata(const std::string& key, const std::string& value) = 0;
    /// Append a batch; topics, types and writers are registered on first sight. A topic keeps
    /// the type of its first message (a different type on the same topic is an error).
    virtual void write(std::span<const SerializedMessage> batch) = 0;
    /// Commit everything written so far (durable against a process crash once it returns).
    virtual void flush() = 0;
    /// Flush, mark the recording as cleanly closed and release the file. Idempotent; the
    /// destructor calls it (and swallows errors).
    virtual void close() = 0;
    /// Messages written so far (committed or not).
    [[nodiscard]] virtual std::uint64_t message_count() const noexcept = 0;
};

/// Per topic summary.
struct TopicInfo {
    std::string name;
    std::string type;
    std::string encoding;  ///< serialization format of the payloads, e.g. "xcdr1"
    std::uint64_t message_count = 0;
    std::int64_t first_reception_ns = 0;  ///< reception time of the first message [ns]
    std::int64_t last_reception_ns = 0;   ///< reception time of the last message [ns]
    std::uint64_t payload_bytes = 0;      ///< sum of payload sizes [B]
};

/// Which messages to read. Empty topics = all topics. Times are reception times, inclusive [ns].
struct MessageFilter {
    std::vector<std::string> topics;
    std::optional<std::int64_t> begin_ns;
    std::optional<std::int64_t> end_ns;
    /// false: payload left empty (cheaper when only the metadata of messages is needed).
    bool with_payload = true;
};

/// Streams messages in reception-time order (ties in insertion order).
class MessageCursor {
  public:
    virtual ~MessageCursor() = default;
    /// Fill `out` with the next message. Returns false at the end. Throws RecordingFormatError if
    /// the file turns out corrupt while reading.
    virtual bool next(SerializedMessage& out) = 0;
};

/// Reads a recording. Opening validates the file (a swarm recording of a supported schema
/// version, structurally intact) and throws RecordingFormatError otherwise.
class StorageReader {
  public:
    virtual ~StorageReader() = default;
    [[nodiscard]] virtual std::vector<TopicInfo> topics() const = 0;
    [[nodiscard]] virtual std::map<std::string, std::string> metadata() const = 0;
    [[nodiscard]] virtual std::unique_ptr<MessageCursor> read(
        const MessageFilter& filter) const = 0;
    [[nodiscard]] virtual std::uint64_t message_count() const = 0;
};

/// Storage format names accepted by open_writer() ("sqlite").
inline constexpr std::string_view kDefaultStorageFormat = "sqlite";

/// Create a new recording at `path` in the given format. Throws StorageWriteError if the file
/// cannot be created, ConfigError for an unknown format.
std::unique_ptr<StorageWriter> open_writer(const std::string& path,
                                           const StorageWriterOptions& options = {},
                                           std::string_view format = kDefaultStorageFormat);

/// Open an existing recording. SQLite is the only format read back: a file that is not a swarm
/// SQLite recording (or not of a known schema version) throws RecordingFormatError.
std::unique_ptr<StorageReader> open_reader(const std::string& path);

/// Well-known metadata keys written by the recorder.
namespace meta {
inline constexpr const char* kSchemaVersion = "swarm.schema_version";
inline constexpr const char* kFormat = "swarm.format";
inline constexpr const char* kClosed = "swarm.closed";         ///< "1" after a clean close
inline constexpr const char* kCreatedNs = "swarm.created_ns";  ///< CLOCK_REALTIME [ns]
inline constexpr const char* kClosedNs = "swarm.closed_ns";    ///< CLOCK_REALTIME [ns]
/// Times a restarted recorder appended to the file, and when it last did (CLOCK_REALTIME [ns]).
inline constexpr const char* kAppends = "swarm.appends";
inline constexpr const char* kAppendedNs = "swarm.appended_ns";
inline constexpr const char* kScenario = "run.scenario";  ///< scenario file contents
inline constexpr const char* kScenarioPath = "run.scenario_path";
/// FIELD=VALUE overrides applied to the scenario by the run, one per line (`swarm record --set`).
inline constexpr const char* kScenarioOverrides = "run.scenario_overrides";
inline constexpr const char* kSeed = "run.seed";
inline constexpr const char* kVendor = "run.vendor";
inline constexpr const char* kDomain = "run.domain";
inline constexpr const char* kVersion = "run.swarm_version";
inline constexpr const char* kMwVersions = "run.middleware_versions";
inline constexpr const char* kCommandLine = "run.command_line";
inline constexpr const char* kHost = "run.host";
}  // namespace meta

}  // namespace swarm::recorder
