// Test publisher on swarm_state, to check that agents reject and count what they must and keep
// flying:
//   swarm_test_inject --dds V --domain D --id I --seconds T [--rate HZ]
//     hostile samples: NaN and huge positions claiming id I, and one id outside the scenario;
//   swarm_test_inject --dds V --domain D --flood-ids K [--first-id F] [--id-space S] ...
//     a flood: K well-formed samples per round (finite, in the box, t = seconds since the
//     injector started), each with a new id from F, F + 1, ... F + S - 1 (then from F again):
//     many distinct ids, none of the scenario's.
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
    std::uint32_t flood_ids = 0, first_id = 1000, id_space = 100000;
    CLI::App app{"Publishes hostile agent states (integration tests only)"};
    app.add_option("--dds", vendor);
    app.add_option("--domain", domain);
    app.add_option("--id", id, "id claimed by the NaN samples");
    app.add_option("--unknown-id", unknown_id, "id outside the scenario");
    app.add_option("--seconds", seconds);
    app.add_option("--rate", rate, "rounds per second");
    app.add_option("--flood-ids", flood_ids, "flood mode: samples (distinct ids) per round");
    app.add_option("--first-id", first_id, "flood mode: the first id");
    app.add_option("--id-space", id_space, "flood mode: distinct ids before they repeat")
        ->check(CLI::PositiveNumber);
    CLI11_PARSE(app, argc, argv);
    try {
        swarm::mw::ParticipantConfig pc;
        pc.vendor = swarm::mw::parse_vendor(vendor);
        pc.domain = domain;
        pc.name = "test_injector";
        auto p = swarm::mw::make_participant(pc);
        // A flood writer's own instance limit must not be what bounds the flood: the
        // `stats` profile allows 16384 instances (the state profile, like the readers, 1024).
        auto w = flood_ids > 0 ? p->writer<swarm::msg::AgentState>(
                                     std::string(swarm::mw::kStateTopic), "stats")
                               : p->writer<swarm::msg::AgentState>();
        const double nan = std::numeric_limits<double>::quiet_NaN();
        const auto period = std::chrono::duration<double>(1.0 / rate);
        const auto t_end =
            std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
        std::uint64_t n = 0, written = 0;
        const auto t0 = std::chrono::steady_clock::now();
        auto next = t0;
        while (flood_ids > 0 && std::chrono::steady_clock::now() < t_end) {
            swarm::msg::AgentState s;
            s.t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            for (std::uint32_t j = 0; j < flood_ids; ++j, ++written) {
                const std::uint64_t k = n * flood_ids + j;
                s.id = first_id + static_cast<std::uint32_t>(k % id_space);
                s.seq = k + 1;
                s.step = n;
                s.position = {static_cast<double>(j), 1.0, 0.0};
                if (!w->write(s)) --written;
            }
            ++n;
            next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(period);
            std::this_thread::sleep_until(next);  // the rate held on average, not per round
        }
        if (flood_ids > 0) {
            const double el =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            std::printf(
                "flooded %llu samples in %.2f s (%.0f /s, %llu rounds), matched readers %d\n",
                static_cast<unsigned long long>(written), el, static_cast<double>(written) / el,
                static_cast<unsigned long long>(n), w->matched());
            return 0;
        }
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
