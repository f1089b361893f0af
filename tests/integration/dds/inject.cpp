// Test publisher: hostile AgentState samples on swarm_state (NaN and huge positions, an id
// outside the scenario), to check that agents reject and count them and keep flying.
//   swarm_test_inject --dds V --domain D --id I --seconds T [--rate HZ]
#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <thread>

#include "swarm/mw/participant.hpp"

int main(int argc, char** argv) {
    std::string vendor = "cyclonedds";
    std::uint32_t domain = 0, id = 1, unknown_id = 999;
    double seconds = 2.0, rate = 100.0;
    CLI::App app{"Publishes hostile agent states (integration tests only)"};
    app.add_option("--dds", vendor);
    app.add_option("--domain", domain);
    app.add_option("--id", id, "id claimed by the NaN samples");
    app.add_option("--unknown-id", unknown_id, "id outside the scenario");
    app.add_option("--seconds", seconds);
    app.add_option("--rate", rate);
    CLI11_PARSE(app, argc, argv);
    try {
        swarm::mw::ParticipantConfig pc;
        pc.vendor = swarm::mw::parse_vendor(vendor);
        pc.domain = domain;
        pc.name = "test_injector";
        auto p = swarm::mw::make_participant(pc);
        auto w = p->writer<swarm::msg::AgentState>();
        const double nan = std::numeric_limits<double>::quiet_NaN();
        const auto period = std::chrono::duration<double>(1.0 / rate);
        const auto t_end =
            std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
        std::uint64_t n = 0, written = 0;
        while (std::chrono::steady_clock::now() < t_end) {
            // One sample per round on the claimed id's instance (a KEEP_LAST 1 reader keeps
            // only the last sample of an instance between two takes), alternating NaN and huge
            // positions, and one on an id outside the scenario.
            swarm::msg::AgentState s;
            s.id = id;
            s.seq = (1ULL << 62) + n;  // "newer" than anything real: only validation stops it
            s.step = n;
            s.t = 1.0;
            s.position =
                n % 2 == 0 ? swarm::msg::Vec3{nan, 0.0, 0.0} : swarm::msg::Vec3{0.0, 1e12, 0.0};
            written += w->write(s);
            s.id = unknown_id;
            s.position = {0.0, 0.0, 0.0};
            written += w->write(s);
            ++n;
            std::this_thread::sleep_for(period);
        }
        std::printf("injected %llu samples (%llu rounds), matched readers %d\n",
                    static_cast<unsigned long long>(written), static_cast<unsigned long long>(n),
                    w->matched());
        return 0;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "inject: %s\n", e.what());
        return 1;
    }
}
