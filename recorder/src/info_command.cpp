// `swarm info FILE [--json]`: topics, types, counts, duration, rates and per-writer sequence
// gaps of a recording.
#include <cstdio>
#include <memory>
#include <string>

#include "swarm/app/command.hpp"
#include "swarm/recorder/info.hpp"
#include "swarm/recorder/storage.hpp"

namespace {

struct InfoOptions {
    std::string file;
    bool json = false;
};

int run_info(const InfoOptions& o) {
    auto reader = swarm::recorder::open_reader(o.file);
    const auto summary = swarm::recorder::summarize(*reader, o.file);
    if (o.json) {
        std::printf("%s\n", swarm::recorder::to_json(summary).dump(2).c_str());
    } else {
        std::printf("%s\n", swarm::recorder::to_text(summary).c_str());
    }
    return swarm::kExitOk;
}

const swarm::app::CommandRegistrar kInfo{
    "info", "Summarise a recording: topics, types, counts, duration, rates, sequence gaps",
    [](CLI::App& cmd) {
        auto o = std::make_shared<InfoOptions>();
        cmd.add_option("file", o->file, "Recording file (swarm record --out)")->required();
        cmd.add_flag("--json", o->json, "Print the summary as JSON");
        return [o] { return run_info(*o); };
    }};

}  // namespace
