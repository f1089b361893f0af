// Storage throughput of the SQLite backend: samples/s and MB/s of payload stored in batches the
// size the recorder hands over (one commit window), and bytes per stored state sample (file
// size / samples). Prints numbers; never passes or fails on time.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

#include "swarm/recorder/storage.hpp"

namespace {

using swarm::recorder::SerializedMessage;

// An AgentState serialized as XCDR1 is 140 bytes (4 encapsulation + 136 body).
constexpr std::size_t kStatePayload = 140;

std::string scratch_file(const std::string& tag) {
    return (std::filesystem::temp_directory_path() /
            ("swarm_rec_bench_" + tag + "_" + std::to_string(::getpid()) + ".swrec"))
        .string();
}

void remove_recording(const std::string& path) {
    std::error_code ec;
    for (const char* s : {"", "-wal", "-shm"}) std::filesystem::remove(path + s, ec);
}

std::vector<SerializedMessage> state_batch(std::size_t n, std::size_t agents, std::uint64_t& seq,
                                           std::int64_t& t_ns) {
    std::vector<SerializedMessage> v(n);
    for (std::size_t i = 0; i < n; ++i) {
        auto& m = v[i];
        m.topic = "swarm_state";
        m.type = "swarm::State";
        m.writer_guid[15] = static_cast<std::uint8_t>(i % agents);
        m.writer_seq = seq / agents;
        ++seq;
        t_ns += 20'000;
        m.source_timestamp_ns = t_ns - 150'000;
        m.reception_timestamp_ns = t_ns;
        m.payload.assign(kStatePayload, static_cast<std::uint8_t>(i));
        for (std::size_t b = 8; b < kStatePayload; b += 8)
            m.payload[b] ^= static_cast<std::uint8_t>(seq >> (b % 24));
    }
    return v;
}

// Arg: batch size (samples per write() call).
void BM_StoreStateSamples(benchmark::State& state) {
    const auto batch = static_cast<std::size_t>(state.range(0));
    const std::string path = scratch_file("store" + std::to_string(batch));
    remove_recording(path);
    std::uint64_t seq = 0;
    std::int64_t t = 1'700'000'000'000'000'000;
    const auto msgs = state_batch(batch, 100, seq, t);
    std::uint64_t stored = 0;
    {
        swarm::recorder::StorageWriterOptions o;
        o.commit_interval_ms = 250;
        auto w = swarm::recorder::open_writer(path, o);
        for (auto _ : state) {
            w->write(msgs);
            stored += msgs.size();
        }
        w->close();
    }
    const auto bytes = std::filesystem::file_size(path);
    state.SetItemsProcessed(static_cast<std::int64_t>(stored));
    state.SetBytesProcessed(static_cast<std::int64_t>(stored * kStatePayload));
    state.counters["file_B_per_sample"] =
        static_cast<double>(bytes) / static_cast<double>(std::max<std::uint64_t>(stored, 1));
    remove_recording(path);
}
BENCHMARK(BM_StoreStateSamples)
    ->Arg(1)
    ->Arg(100)
    ->Arg(5000)
    ->Unit(benchmark::kMicrosecond)
    ->UseRealTime();

// Reading back in reception order with payloads (what replay/export/analyze do).
void BM_ReadStateSamples(benchmark::State& state) {
    const std::string path = scratch_file("read");
    remove_recording(path);
    constexpr std::size_t kN = 200'000;
    {
        std::uint64_t seq = 0;
        std::int64_t t = 1'700'000'000'000'000'000;
        auto w = swarm::recorder::open_writer(path);
        for (std::size_t i = 0; i < kN / 5000; ++i) w->write(state_batch(5000, 100, seq, t));
        w->close();
    }
    auto r = swarm::recorder::open_reader(path);
    std::uint64_t n = 0;
    for (auto _ : state) {
        auto c = r->read({});
        SerializedMessage m;
        while (c->next(m)) ++n;
    }
    state.SetItemsProcessed(static_cast<std::int64_t>(n));
    state.SetBytesProcessed(static_cast<std::int64_t>(n * kStatePayload));
    remove_recording(path);
}
BENCHMARK(BM_ReadStateSamples)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
