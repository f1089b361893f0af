// The per-process floor of a DDS participant (issue 14, docs/benchmarks.md): one participant of
// the project's middleware (loopback configuration), optionally with the agent's state and beacon
// writer + reader, that writes nothing and sleeps. scripts/agent-cost.sh --idle runs N of them
// and reads their CPU and wake-ups from /proc. A plain program, not Google Benchmark.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>

#include "swarm/mw/participant.hpp"

namespace {
int usage() {
    std::fprintf(stderr,
                 "usage: idle_participant --dds cyclonedds|fastdds --domain D --seconds S "
                 "[--endpoints]\n");
    return 2;
}
}  // namespace

int main(int argc, char** argv) {
    swarm::mw::ParticipantConfig pc;
    pc.name = "idle";
    double seconds = 10.0;
    bool endpoints = false;
    try {
        for (int i = 1; i < argc; ++i) {
            const std::string a = argv[i];
            const bool has_value = i + 1 < argc;
            if (a == "--dds" && has_value) {
                pc.vendor = swarm::mw::parse_vendor(argv[++i]);
            } else if (a == "--domain" && has_value) {
                pc.domain = static_cast<std::uint32_t>(std::stoul(argv[++i]));
            } else if (a == "--seconds" && has_value) {
                seconds = std::stod(argv[++i]);
            } else if (a == "--endpoints") {
                endpoints = true;
            } else {
                return usage();
            }
        }
        auto p = swarm::mw::make_participant(pc);
        std::unique_ptr<swarm::mw::Writer<swarm::msg::AgentState>> sw;
        std::unique_ptr<swarm::mw::Reader<swarm::msg::AgentState>> sr;
        std::unique_ptr<swarm::mw::Writer<swarm::msg::Beacon>> bw;
        std::unique_ptr<swarm::mw::Reader<swarm::msg::Beacon>> br;
        if (endpoints) {
            sw = p->writer<swarm::msg::AgentState>();
            sr = p->reader<swarm::msg::AgentState>();
            bw = p->writer<swarm::msg::Beacon>();
            br = p->reader<swarm::msg::Beacon>();
        }
        std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
        std::printf("matched state readers %d\n", sw ? sw->matched() : -1);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "idle_participant: %s\n", e.what());
        return 1;
    }
    return 0;
}
