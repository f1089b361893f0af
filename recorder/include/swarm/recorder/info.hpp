#pragma once
// Summary of a recording for `swarm info`: topics, types, counts, duration, rates, and per
// writer the gaps in its RTPS sequence numbers (samples the writer sent that the recorder did not
// store). Pure: works on any StorageReader.

#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "swarm/recorder/storage.hpp"

namespace swarm::recorder {

/// Lower-case hex of a GUID, "0102...0f10" (32 characters).
std::string guid_to_hex(const WriterGuid& guid);

struct WriterSummary {
    std::string topic;
    WriterGuid guid{};
    std::uint64_t count = 0;       ///< stored samples (duplicates included)
    std::uint64_t first_seq = 0;   ///< lowest sequence number seen
    std::uint64_t last_seq = 0;    ///< highest sequence number seen
    std::uint64_t missing = 0;     ///< sequence numbers in [first_seq, last_seq] never stored
    std::uint64_t duplicates = 0;  ///< samples whose sequence number was stored before
    /// Missing ranges [from, to] (inclusive), the first kMaxListedGaps of them.
    std::vector<std::pair<std::uint64_t, std::uint64_t>> gaps;
    std::uint64_t gap_count = 0;  ///< number of missing ranges (may exceed gaps.size())
    std::int64_t first_reception_ns = 0;
    std::int64_t last_reception_ns = 0;
};

inline constexpr std::size_t kMaxListedGaps = 20;

struct TopicSummary {
    TopicInfo info;
    double rate_hz = 0.0;  ///< (count - 1) / (last - first) reception time [1/s]
    std::size_t writers = 0;
};

struct RecordingSummary {
    std::string path;
    std::uint64_t file_bytes = 0;  ///< main file plus any -wal file [B]
    std::map<std::string, std::string> metadata;
    std::vector<TopicSummary> topics;
    std::vector<WriterSummary> writers;  ///< ordered by topic, then GUID
    std::uint64_t message_count = 0;
    std::int64_t start_ns = 0;    ///< first reception time [ns]
    std::int64_t end_ns = 0;      ///< last reception time [ns]
    double duration_s = 0.0;      ///< end - start [s]
    bool closed_cleanly = false;  ///< the recorder closed the file (not killed)
};

/// Reads the whole recording once (without payloads). Throws RecordingFormatError.
RecordingSummary summarize(const StorageReader& reader, const std::string& path);

/// Throws ConfigError "--topics: 'NAME' is not in PATH" for the first of `wanted` that the
/// recording at `path` has no topic of (the --topics check of replay and export).
void require_topics(const StorageReader& reader, const std::vector<std::string>& wanted,
                    const std::string& path);

/// Gap analysis of one writer's sequence numbers (any order, duplicates allowed).
WriterSummary analyze_sequences(std::vector<std::uint64_t> seqs);

nlohmann::json to_json(const RecordingSummary& s);
/// Human-readable report (several lines, no trailing newline).
std::string to_text(const RecordingSummary& s);

}  // namespace swarm::recorder
