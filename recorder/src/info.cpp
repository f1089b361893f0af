#include "swarm/recorder/info.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <sstream>

#include "swarm/common/error.hpp"

namespace swarm::recorder {

std::string guid_to_hex(const WriterGuid& guid) {
    static constexpr char kHex[] = "0123456789abcdef";
    std::string s;
    s.reserve(guid.size() * 2);
    for (const auto b : guid) {
        s += kHex[b >> 4];
        s += kHex[b & 0xf];
    }
    return s;
}

WriterSummary analyze_sequences(std::vector<std::uint64_t> seqs) {
    WriterSummary w;
    w.count = seqs.size();
    if (seqs.empty()) return w;
    std::sort(seqs.begin(), seqs.end());
    w.first_seq = seqs.front();
    w.last_seq = seqs.back();
    for (std::size_t i = 1; i < seqs.size(); ++i) {
        const std::uint64_t prev = seqs[i - 1];
        const std::uint64_t cur = seqs[i];
        if (cur == prev) {
            ++w.duplicates;
        } else if (cur > prev + 1) {
            w.missing += cur - prev - 1;
            ++w.gap_count;
            if (w.gaps.size() < kMaxListedGaps) w.gaps.emplace_back(prev + 1, cur - 1);
        }
    }
    return w;
}

RecordingSummary summarize(const StorageReader& reader, const std::string& path) {
    RecordingSummary s;
    s.path = path;
    std::error_code ec;
    for (const char* suffix : {"", "-wal"}) {
        const auto n = std::filesystem::file_size(path + suffix, ec);
        if (!ec) s.file_bytes += n;
    }
    s.metadata = reader.metadata();
    if (auto it = s.metadata.find(meta::kClosed); it != s.metadata.end()) {
        s.closed_cleanly = it->second == "1";
    }

    struct Acc {
        std::vector<std::uint64_t> seqs;
        std::int64_t first = std::numeric_limits<std::int64_t>::max();
        std::int64_t last = std::numeric_limits<std::int64_t>::min();
    };
    std::map<std::pair<std::string, WriterGuid>, Acc> per_writer;
    MessageFilter filter;
    filter.with_payload = false;
    auto cursor = reader.read(filter);
    SerializedMessage m;
    while (cursor->next(m)) {
        Acc& a = per_writer[{m.topic, m.writer_guid}];
        a.seqs.push_back(m.writer_seq);
        a.first = std::min(a.first, m.reception_timestamp_ns);
        a.last = std::max(a.last, m.reception_timestamp_ns);
        ++s.message_count;
    }

    std::map<std::string, std::size_t> writers_per_topic;
    for (auto& [key, acc] : per_writer) {
        WriterSummary w = analyze_sequences(std::move(acc.seqs));
        w.topic = key.first;
        w.guid = key.second;
        w.first_reception_ns = acc.first;
        w.last_reception_ns = acc.last;
        ++writers_per_topic[w.topic];
        s.writers.push_back(std::move(w));
    }

    bool any = false;
    for (auto& t : reader.topics()) {
        TopicSummary ts;
        ts.info = t;
        ts.writers = writers_per_topic[t.name];
        if (t.message_count > 1 && t.last_reception_ns > t.first_reception_ns) {
            ts.rate_hz = static_cast<double>(t.message_count - 1) * 1e9 /
                         static_cast<double>(t.last_reception_ns - t.first_reception_ns);
        }
        if (t.message_count > 0) {
            s.start_ns = any ? std::min(s.start_ns, t.first_reception_ns) : t.first_reception_ns;
            s.end_ns = any ? std::max(s.end_ns, t.last_reception_ns) : t.last_reception_ns;
            any = true;
        }
        s.topics.push_back(std::move(ts));
    }
    s.duration_s = static_cast<double>(s.end_ns - s.start_ns) * 1e-9;
    return s;
}

nlohmann::json to_json(const RecordingSummary& s) {
    nlohmann::json j;
    j["path"] = s.path;
    j["file_bytes"] = s.file_bytes;
    j["message_count"] = s.message_count;
    j["start_ns"] = s.start_ns;
    j["end_ns"] = s.end_ns;
    j["duration_s"] = s.duration_s;
    j["closed_cleanly"] = s.closed_cleanly;
    j["metadata"] = s.metadata;
    auto& topics = j["topics"] = nlohmann::json::array();
    for (const auto& t : s.topics) {
        topics.push_back({{"name", t.info.name},
                          {"type", t.info.type},
                          {"encoding", t.info.encoding},
                          {"message_count", t.info.message_count},
                          {"payload_bytes", t.info.payload_bytes},
                          {"first_reception_ns", t.info.first_reception_ns},
                          {"last_reception_ns", t.info.last_reception_ns},
                          {"rate_hz", t.rate_hz},
                          {"writers", t.writers}});
    }
    auto& writers = j["writers"] = nlohmann::json::array();
    for (const auto& w : s.writers) {
        auto gaps = nlohmann::json::array();
        for (const auto& [a, b] : w.gaps) gaps.push_back({a, b});
        writers.push_back({{"topic", w.topic},
                           {"guid", guid_to_hex(w.guid)},
                           {"count", w.count},
                           {"first_seq", w.first_seq},
                           {"last_seq", w.last_seq},
                           {"missing", w.missing},
                           {"duplicates", w.duplicates},
                           {"gap_count", w.gap_count},
                           {"gaps", gaps},
                           {"first_reception_ns", w.first_reception_ns},
                           {"last_reception_ns", w.last_reception_ns}});
    }
    return j;
}

std::string to_text(const RecordingSummary& s) {
    std::ostringstream o;
    char buf[256];
    o << "File:      " << s.path << " (" << s.file_bytes << " bytes"
      << (s.closed_cleanly ? "" : ", not closed cleanly: the recorder was killed or is running")
      << ")\n";
    auto get = [&s](const char* k) {
        auto it = s.metadata.find(k);
        return it == s.metadata.end() ? std::string("-") : it->second;
    };
    o << "Vendor:    " << get(meta::kVendor) << "   domain: " << get(meta::kDomain)
      << "   seed: " << get(meta::kSeed) << "   swarm " << get(meta::kVersion) << '\n';
    if (s.metadata.count(meta::kScenarioPath))
        o << "Scenario:  " << get(meta::kScenarioPath) << '\n';
    std::snprintf(buf, sizeof buf, "Duration:  %.3f s   messages: %llu\n", s.duration_s,
                  static_cast<unsigned long long>(s.message_count));
    o << buf;
    o << "Topics:\n";
    for (const auto& t : s.topics) {
        std::snprintf(buf, sizeof buf, "  %-18s %-24s %9llu msgs %9.2f Hz %12llu B  %zu writer%s\n",
                      t.info.name.c_str(), t.info.type.c_str(),
                      static_cast<unsigned long long>(t.info.message_count), t.rate_hz,
                      static_cast<unsigned long long>(t.info.payload_bytes), t.writers,
                      t.writers == 1 ? "" : "s");
        o << buf;
    }
    o << "Writers (sequence gaps = samples the recorder missed):\n";
    std::uint64_t total_missing = 0;
    for (const auto& w : s.writers) {
        total_missing += w.missing;
        std::snprintf(
            buf, sizeof buf, "  %-18s %s  %8llu msgs  seq %llu..%llu  missing %llu in %llu gaps",
            w.topic.c_str(), guid_to_hex(w.guid).c_str(), static_cast<unsigned long long>(w.count),
            static_cast<unsigned long long>(w.first_seq),
            static_cast<unsigned long long>(w.last_seq), static_cast<unsigned long long>(w.missing),
            static_cast<unsigned long long>(w.gap_count));
        o << buf;
        if (w.duplicates) o << "  duplicates " << w.duplicates;
        if (!w.gaps.empty()) {
            o << "  [";
            for (std::size_t i = 0; i < w.gaps.size(); ++i) {
                if (i) o << ' ';
                o << w.gaps[i].first;
                if (w.gaps[i].second != w.gaps[i].first) o << '-' << w.gaps[i].second;
            }
            if (w.gap_count > w.gaps.size()) o << " ...";
            o << ']';
        }
        o << '\n';
    }
    o << "Total missing: " << total_missing;
    return o.str();
}

void require_topics(const StorageReader& reader, const std::vector<std::string>& wanted,
                    const std::string& path) {
    const auto topics = reader.topics();
    for (const auto& want : wanted) {
        const bool found = std::any_of(topics.begin(), topics.end(),
                                       [&](const TopicInfo& t) { return t.name == want; });
        if (!found) throw ConfigError("--topics: '" + want + "' is not in " + path);
    }
}

}  // namespace swarm::recorder
