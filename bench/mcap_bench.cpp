// MCAP export throughput: writes a recording of N real serialized AgentStates (100 writers at
// 50 Hz of simulated time, plus the FormationCommands of one phase) through the SQLite storage,
// then times `export_mcap` over it (the same function `swarm export --mcap` runs: read from
// SQLite, decode, JSON, MCAP chunks + indexes). Prints one JSON line; never passes or fails on
// time. usage: mcap_bench [--messages N] [--out FILE.mcap] [--keep-recording FILE] [--no-scene]
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "swarm/mw/messages.hpp"
#include "swarm/recorder/json_channels.hpp"
#include "swarm/recorder/mcap_export.hpp"
#include "swarm/recorder/storage.hpp"
#include "typed.hpp"

namespace {

using namespace swarm;

double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
    std::uint64_t n = 1'000'000;
    std::string out = (std::filesystem::temp_directory_path() /
                       ("swarm_mcap_bench_" + std::to_string(::getpid()) + ".mcap"))
                          .string();
    std::string rec;
    std::string storage = "sqlite", compression;
    bool keep_mcap = false, scene = true;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--messages" && i + 1 < argc) {
            n = std::strtoull(argv[++i], nullptr, 10);
        } else if (a == "--out" && i + 1 < argc) {
            out = argv[++i];
            keep_mcap = true;
        } else if (a == "--keep-recording" && i + 1 < argc) {
            rec = argv[++i];
        } else if (a == "--storage" && i + 1 < argc) {
            storage = argv[++i];
        } else if (a == "--compression" && i + 1 < argc) {
            compression = argv[++i];
        } else if (a == "--no-scene") {
            scene = false;
        } else {
            std::fprintf(stderr,
                         "usage: %s [--messages N] [--out FILE.mcap] "
                         "[--keep-recording FILE] [--no-scene] [--storage sqlite|mcap] "
                         "[--compression none|zstd|lz4]\n",
                         argv[0]);
            return 2;
        }
    }
    if (compression == "none") compression.clear();
    const bool keep_rec = !rec.empty();
    if (rec.empty()) {
        rec = (std::filesystem::temp_directory_path() /
               ("swarm_mcap_bench_" + std::to_string(::getpid()) + ".swrec"))
                  .string();
    }
    constexpr std::uint32_t kAgents = 100;
    const auto t_write = std::chrono::steady_clock::now();
    {
        recorder::StorageWriterOptions wo;
        wo.overwrite = true;
        // --storage mcap: the storage side of `swarm record --format mcap` (JSON channels, MCAP
        // chunks, optionally compressed), timed on the same messages.
        std::unique_ptr<recorder::StorageWriter> w;
        if (storage == "mcap") {
            recorder::McapRecordOptions mo;
            mo.compression = compression;
            w = std::make_unique<recorder::McapStorageWriter>(rec, wo, mo);
        } else {
            w = recorder::open_writer(rec, wo);
        }
        std::vector<recorder::SerializedMessage> batch;
        const std::int64_t t0 = 1'700'000'000'000'000'000;
        {
            msg::FormationCommand c;
            c.seq = 1;
            c.u_x = 1.0;
            c.k = {1, 0, 0};
            recorder::SerializedMessage m;
            m.topic = "swarm_command";
            m.type = "swarm::FormationCommand";
            m.payload = recorder::detail::encode(c);
            m.writer_seq = 1;
            m.source_timestamp_ns = m.reception_timestamp_ns = t0;
            m.writer_guid[0] = 0xC0;
            batch.push_back(m);
        }
        for (std::uint64_t i = 0; i < n - 1; ++i) {
            const auto id = static_cast<std::uint32_t>(i % kAgents);
            const std::uint64_t step = i / kAgents;
            msg::AgentState s;
            s.id = id;
            s.seq = step + 1;
            s.step = step;
            s.t = 0.02 * static_cast<double>(step);
            const double a = 0.1 * s.t + 2.0 * M_PI * id / kAgents;
            s.position = {s.t + 3.0 * std::cos(a), 5.0 * std::cos(a), 5.0 * std::sin(a)};
            s.velocity = {1.0, -0.5 * std::sin(a), 0.5 * std::cos(a)};
            s.euler = {0.01 * id, 0.02, a};
            s.body_rates = {0.001, 0.002, 0.003};
            s.neighbours = kAgents - 1;
            recorder::SerializedMessage m;
            m.topic = "swarm_state";
            m.type = "swarm::State";
            m.payload = recorder::detail::encode(s);
            m.writer_guid[15] = static_cast<std::uint8_t>(id);
            m.writer_seq = s.seq;
            m.reception_timestamp_ns = t0 + static_cast<std::int64_t>(step) * 20'000'000 +
                                       static_cast<std::int64_t>(id) * 1000;
            m.source_timestamp_ns = m.reception_timestamp_ns - 200'000;
            batch.push_back(std::move(m));
            if (batch.size() == 10000) {
                w->write(batch);
                batch.clear();
            }
        }
        w->write(batch);
        w->close();
    }
    const double write_s = seconds_since(t_write);
    if (storage == "mcap") {
        std::printf(
            "{\"storage\": \"mcap\", \"compression\": \"%s\", \"messages\": %llu, "
            "\"bytes\": %llu, \"write_s\": %.3f, \"write_msg_per_s\": %.0f, \"out\": "
            "\"%s\"}\n",
            compression.empty() ? "none" : compression.c_str(), static_cast<unsigned long long>(n),
            static_cast<unsigned long long>(std::filesystem::file_size(rec)), write_s,
            static_cast<double>(n) / write_s, keep_rec ? rec.c_str() : "");
        std::error_code ec;
        if (!keep_rec) std::filesystem::remove(rec, ec);
        return 0;
    }

    auto reader = recorder::open_reader(rec);
    recorder::McapExportOptions o;
    o.scene = scene;
    const auto t_export = std::chrono::steady_clock::now();
    const auto r = recorder::export_mcap(*reader, rec, out, o);
    const double export_s = seconds_since(t_export);
    const auto recorded = reader->message_count();
    std::printf(
        "{\"recorded_messages\": %llu, \"mcap_messages\": %llu, \"scene_updates\": %llu, "
        "\"chunks\": %u, \"mcap_bytes\": %llu, \"write_swrec_s\": %.3f, \"export_s\": %.3f, "
        "\"export_recorded_msg_per_s\": %.0f, \"export_mcap_msg_per_s\": %.0f, \"out\": \"%s\"}\n",
        static_cast<unsigned long long>(recorded),
        static_cast<unsigned long long>(r.stats.messages),
        static_cast<unsigned long long>(r.scene_updates), r.stats.chunks,
        static_cast<unsigned long long>(r.stats.bytes), write_s, export_s,
        static_cast<double>(recorded) / export_s, static_cast<double>(r.stats.messages) / export_s,
        keep_mcap ? out.c_str() : "");
    reader.reset();
    std::error_code ec;
    if (!keep_rec) {
        for (const char* s : {"", "-wal", "-shm"}) std::filesystem::remove(rec + s, ec);
    }
    if (!keep_mcap) std::filesystem::remove(out, ec);
    return 0;
}
