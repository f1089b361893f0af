// Fuzz target: the recording reader (the SQLite storage backend behind open_reader), what
// `swarm info` summarises, every message decoded as `swarm export` does, and the analysis of
// the states (`swarm analyze`: validation, the time grid, the metrics) with a fixed scenario.
// The input is written to a file on tmpfs first (the reader opens a path, as the commands do).
// Contract: every input either reads or throws ConfigError (RecordingFormatError is one).
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>

#include "swarm/common/error.hpp"
#include "swarm/mw/codec.hpp"
#include "swarm/mw/messages.hpp"
#include "swarm/recorder/analysis.hpp"
#include "swarm/recorder/info.hpp"
#include "swarm/recorder/storage.hpp"
#include "swarm/sim/scenario.hpp"

namespace {

namespace fs = std::filesystem;

fs::path work_dir() {
    static const fs::path dir = [] {
        const char* base = std::getenv("SWARM_FUZZ_TMP");
        fs::path d = fs::path(base ? base : (fs::exists("/dev/shm") ? "/dev/shm" : "/tmp")) /
                     ("swarm_fuzz_recording_" + std::to_string(getpid()));
        fs::create_directories(d);
        return d;
    }();
    return dir;
}

const swarm::sim::Scenario& scenario() {
    static const swarm::sim::Scenario s = swarm::sim::parse_scenario(R"(
name: fuzz
seed: 1
agents: {count: 3}
time: {dt: 0.1, duration: 2, output_interval: 0.1}
phases:
  - {t_start: 0, mu: 2, r: 4, c_r: 10, l_r: 1, c_h: 1, c_e: 1.5, l_e: 1.5, k: [1, 0, 0], u_x: 1}
)",
                                                                     "fuzz-scenario.yaml", {}, ".");
    return s;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace swarm;
    const fs::path file = work_dir() / "input.swrec";
    for (const char* suffix : {"", "-wal", "-shm", "-journal"}) {
        std::error_code ec;
        fs::remove(file.string() + suffix, ec);
    }
    {
        std::FILE* f = std::fopen(file.c_str(), "wb");
        if (!f) std::abort();
        if (size && std::fwrite(data, 1, size, f) != size) std::abort();
        std::fclose(f);
    }
    try {
        auto reader = recorder::open_reader(file.string());
        (void)recorder::summarize(*reader, file.string());
        (void)reader->metadata();
        auto cursor = reader->read({});
        recorder::SerializedMessage m;
        while (cursor->next(m)) {
            for (std::size_t k = 0; k < mw::Messages::size; ++k) {
                mw::Messages::visit(k, [&](auto tag) {
                    using T = typename decltype(tag)::type;
                    if (mw::codec::type_name<T>() != m.type) return;
                    T sample{};
                    (void)mw::codec::decode(m.payload, sample);
                });
            }
        }
        reader.reset();
        recorder::AnalysisOptions ao;
        ao.scenario = scenario();
        ao.partial = (size % 2) == 1;
        (void)recorder::analyze_recording(file.string(), work_dir() / "out", ao);
    } catch (const ConfigError&) {
    }
    return 0;
}
