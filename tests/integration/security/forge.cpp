// Test participant for the DDS Security tests (docs/security.md): writes forged samples on one
// topic, with or without a keystore identity, and says whether the middleware let it.
//   swarm_test_forge --dds V --domain D --write state|command [--security DIR --identity NAME]
//                    [--id K] [--partition P] [--seconds T] [--rate HZ]
// Exit 0: the writer exists and wrote (prints written and matched readers); 3: the writer or the
// participant was refused (local access control or authentication setup), with the reason.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <thread>

#include "swarm/mw/participant.hpp"

int main(int argc, char** argv) {
    std::string vendor = "cyclonedds", write = "state", security, identity, partition;
    std::uint32_t domain = 0, id = 5;
    double seconds = 3.0, rate = 100.0;
    CLI::App app{"Writes forged swarm samples (integration tests only)"};
    app.add_option("--dds", vendor);
    app.add_option("--domain", domain);
    app.add_option("--write", write)->check(CLI::IsMember({"state", "command"}));
    app.add_option("--security", security);
    app.add_option("--identity", identity);
    app.add_option("--id", id, "id claimed by the forged states");
    app.add_option("--partition", partition, "partition of the writer (default: none)");
    app.add_option("--seconds", seconds);
    app.add_option("--rate", rate);
    CLI11_PARSE(app, argc, argv);
    std::unique_ptr<swarm::mw::Participant> p;
    std::unique_ptr<swarm::mw::Writer<swarm::msg::AgentState>> states;
    std::unique_ptr<swarm::mw::Writer<swarm::msg::FormationCommand>> commands;
    try {
        swarm::mw::ParticipantConfig pc;
        pc.vendor = swarm::mw::parse_vendor(vendor);
        pc.domain = domain;
        pc.name = "test_forger";
        pc.security = swarm::mw::maybe_security(security, identity);
        p = swarm::mw::make_participant(pc);
        const std::vector<std::string> parts =
            partition.empty() ? std::vector<std::string>{} : std::vector<std::string>{partition};
        if (write == "state") {
            states = p->writer<swarm::msg::AgentState>(std::string(swarm::mw::kStateTopic),
                                                       "state_lockstep", parts);
        } else {
            commands = p->writer<swarm::msg::FormationCommand>(
                std::string(swarm::mw::kCommandTopic), "command", parts);
        }
    } catch (const std::exception& e) {
        std::printf("refused: %s\n", e.what());
        return 3;
    }
    const auto period = std::chrono::duration<double>(1.0 / rate);
    const auto t_end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    std::uint64_t n = 0, written = 0;
    int matched = 0;
    while (std::chrono::steady_clock::now() < t_end) {
        if (states) {
            // Plausible states of agent `id` far from the formation, "newer" than any real one.
            swarm::msg::AgentState s;
            s.id = id;
            s.seq = (1ULL << 40) + n;
            s.step = n;
            s.t = 0.02 * static_cast<double>(n);
            s.position = {50.0, 50.0, 50.0};
            written += states->write(s);
            matched = std::max(matched, states->matched());
        } else {
            // A formation command of phase 1 that applies at once with another radius.
            swarm::msg::FormationCommand c;
            c.seq = (1ULL << 40) + n;
            c.phase = 1;
            c.t_effective = 0.0;
            c.mu = 0.5;
            c.r = 40.0;
            c.c_r = 1.0;
            c.l_r = 1.0;
            c.c_h = 1.0;
            c.c_e = 1.0;
            c.l_e = 1.0;
            c.u_x = 1.0;
            written += commands->write(c);
            matched = std::max(matched, commands->matched());
        }
        ++n;
        std::this_thread::sleep_for(period);
    }
    std::printf("written %llu matched %d\n", static_cast<unsigned long long>(written), matched);
    return 0;
}
