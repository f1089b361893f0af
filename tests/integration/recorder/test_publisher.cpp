// Test publisher for the recorder integration tests: stands in for a swarm run. One state writer
// per agent (as real agents have), a supervisor-like command/run/clock writer and link
// statistics. Writes its own counters (samples written per topic and per agent) as JSON so the
// test can compare them with `swarm info`.
//
//   recorder_test_publisher --dds cyclonedds --domain 60 --agents 9 --rate 50 --duration 3
//                           --counts counts.json [--wait-readers 1] [--no-stop]
#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <thread>
#include <vector>

#include "swarm/common/clock.hpp"
#include "swarm/mw/participant.hpp"

namespace {

volatile std::sig_atomic_t g_stop = 0;
extern "C" void on_signal(int) { g_stop = 1; }

using swarm::realtime_ns;

}  // namespace

int main(int argc, char** argv) {
    using namespace swarm;
    std::string dds = "cyclonedds";
    std::uint32_t domain = 60;
    std::uint32_t agents = 9;
    double rate = 50.0;
    double duration = 3.0;
    std::string counts_path;
    int wait_readers = 1;
    double wait_timeout = 10.0;
    bool no_stop = false;
    CLI::App cli{"recorder test publisher"};
    cli.add_option("--dds", dds);
    cli.add_option("--domain", domain);
    cli.add_option("--agents", agents);
    cli.add_option("--rate", rate, "state rate per agent [Hz]");
    cli.add_option("--duration", duration, "[s]");
    cli.add_option("--counts", counts_path)->required();
    cli.add_option("--wait-readers", wait_readers, "readers each writer must match first");
    cli.add_option("--wait-timeout", wait_timeout, "[s]");
    cli.add_flag("--no-stop", no_stop, "do not publish the RunControl stop at the end");
    CLI11_PARSE(cli, argc, argv);
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);

    try {
        mw::ParticipantConfig pc;
        pc.vendor = mw::parse_vendor(dds);
        pc.domain = domain;
        pc.name = "recorder_test_publisher";
        auto p = mw::make_participant(pc);
        const std::string state_topic(mw::kStateTopic);
        std::vector<std::unique_ptr<mw::Writer<msg::AgentState>>> states;
        for (std::uint32_t i = 0; i < agents; ++i)
            states.push_back(p->writer<msg::AgentState>(state_topic, "state"));
        auto command = p->writer<msg::FormationCommand>();
        auto run = p->writer<msg::RunControl>();
        auto clock = p->writer<msg::ClockGrant>();
        auto stats = p->writer<msg::LinkStats>();

        // Wait until the recorder (and anything else) matched every writer.
        const auto deadline = std::chrono::steady_clock::now() +
                              std::chrono::milliseconds(static_cast<int>(wait_timeout * 1000));
        for (;;) {
            bool all = command->matched() >= wait_readers && run->matched() >= wait_readers &&
                       clock->matched() >= wait_readers && stats->matched() >= wait_readers;
            for (const auto& w : states) all = all && w->matched() >= wait_readers;
            if (all) break;
            if (std::chrono::steady_clock::now() > deadline || g_stop) {
                std::fprintf(stderr, "publisher: readers did not match within %.1f s\n",
                             wait_timeout);
                return 1;
            }
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
        }
        // Reliable discovery is not instantaneous on the reader side either.
        std::this_thread::sleep_for(std::chrono::milliseconds(300));

        nlohmann::json counts;
        std::uint64_t n_state = 0, n_cmd = 0, n_run = 0, n_clock = 0, n_stats = 0;
        std::vector<std::uint64_t> per_agent(agents, 0);

        msg::RunControl rc;
        rc.run_id = 4242;
        rc.epoch_ns = realtime_ns();
        rc.duration = duration;
        rc.state = 0;
        n_run += run->write(rc);
        msg::FormationCommand fc;
        fc.seq = 1;
        fc.phase = 0;
        fc.mu = 0.5;
        fc.r = 8.0;
        fc.c_r = 10.0;
        fc.l_r = 1.8;
        fc.c_h = 1.0;
        fc.c_e = 5.0;
        fc.l_e = 9.0;
        fc.k = {0.0, 0.0, 1.0};
        fc.u_x = 1.0;
        n_cmd += command->write(fc);

        const double dt = 1.0 / rate;
        const auto steps = static_cast<std::uint64_t>(std::llround(duration * rate));
        const auto t0 = std::chrono::steady_clock::now();
        for (std::uint64_t k = 0; k < steps && !g_stop; ++k) {
            std::this_thread::sleep_until(
                t0 + std::chrono::nanoseconds(static_cast<std::int64_t>(k * dt * 1e9)));
            const double t = static_cast<double>(k) * dt;
            msg::ClockGrant g;
            g.step = k;
            g.t = t;
            for (std::uint32_t i = 0; i < agents; ++i) g.members.push_back(i);
            n_clock += clock->write(g);
            for (std::uint32_t i = 0; i < agents; ++i) {
                msg::AgentState s;
                s.id = i;
                s.seq = k + 1;
                s.step = k;
                s.t = t;
                const double a = 2.0 * M_PI * i / agents + 0.1 * t;
                s.position = {1.0 * t + 8.0 * std::cos(a), 8.0 * std::sin(a), 10.0 + 0.01 * i};
                s.velocity = {1.0 - 0.8 * std::sin(a), 0.8 * std::cos(a), 0.0};
                s.euler = {0.01 * i, -0.02, a};
                s.body_rates = {0.0, 0.001 * k, 0.1};
                s.phase = 0;
                s.neighbours = agents - 1;
                if (states[i]->write(s)) {
                    ++n_state;
                    ++per_agent[i];
                }
            }
            if (k % 10 == 0) {
                for (std::uint32_t i = 0; i < agents; ++i) {
                    msg::LinkStats ls;
                    ls.receiver = i;
                    ls.sender = (i + 1) % agents;
                    ls.t = t;
                    ls.offered = k;
                    ls.used = k;
                    n_stats += stats->write(ls);
                }
            }
        }
        if (!no_stop) {
            rc.state = 1;
            n_run += run->write(rc);
        }
        counts["swarm_state"] = n_state;
        counts["swarm_command"] = n_cmd;
        counts["swarm_run"] = n_run;
        counts["swarm_clock"] = n_clock;
        counts["swarm_link_stats"] = n_stats;
        counts["per_agent"] = per_agent;
        counts["steps"] = steps;
        std::ofstream(counts_path) << counts.dump(2) << '\n';
        // Keep the writers alive so reliable samples are delivered and acknowledged.
        std::this_thread::sleep_for(std::chrono::milliseconds(1500));
        return 0;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "publisher: %s\n", e.what());
        return 1;
    }
}
