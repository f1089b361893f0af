// Test and benchmark helper for the middleware (built only with the tests, not part of `swarm`).
//
//   mw_probe pub  --dds V --domain D [--agents N] [--seconds S]
//       writes two formation commands and a run control (TRANSIENT_LOCAL), then publishes the
//       states of N agents at 50 Hz until S seconds pass or its reader goes away again.
//   mw_probe sub  --dds V --domain D [--agents N] [--seconds S]
//       (start it after `pub`: a late joiner) exits 0 once it has both commands with the values
//       `pub` wrote, the run control and a state of every one of the N agents; 1 on timeout.
//   mw_probe pong --dds V --domain D [--seconds S]     echoes probe_ping states to probe_pong
//   mw_probe ping --dds V --domain D [--count N]       round trips; prints latency statistics
//   (ping/pong: --qos PROFILE, default state_lockstep)
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <set>
#include <thread>

#include "swarm/common/error.hpp"
#include "swarm/mw/participant.hpp"

namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
using namespace swarm;

struct Options {
    std::string mode;
    std::string dds = "cyclonedds";
    std::uint32_t domain = 0;
    std::uint32_t agents = 20;
    double seconds = 20.0;
    int count = 2000;
    std::string config;  ///< vendor network XML (empty: the loopback default of qos/)
    std::string qos = "state_lockstep";  ///< profile of the ping/pong topics
};

msg::FormationCommand command(std::uint64_t seq) {
    msg::FormationCommand c;
    c.seq = seq;
    c.phase = static_cast<std::uint32_t>(seq);
    c.t_effective = 10.0 * static_cast<double>(seq);
    c.mu = 0.25 * static_cast<double>(seq);
    c.k = {1.0, 2.0, static_cast<double>(seq)};
    c.u_x = 5.0;
    return c;
}

bool expired(Clock::time_point t0, double seconds) {
    return std::chrono::duration<double>(Clock::now() - t0).count() > seconds;
}

int run_pub(mw::Participant& p, const Options& o) {
    auto cw = p.writer<msg::FormationCommand>();
    auto rw = p.writer<msg::RunControl>();
    auto sw = p.writer<msg::AgentState>();
    if (!cw->write(command(1)) || !cw->write(command(2)) || !rw->write({77, 1234, 60.0, 0})) {
        std::fprintf(stderr, "pub: write failed\n");
        return 1;
    }
    const auto t0 = Clock::now();
    bool seen = false;
    std::uint64_t seq = 0;
    while (!expired(t0, o.seconds)) {
        ++seq;
        for (std::uint32_t id = 0; id < o.agents; ++id) {
            msg::AgentState s;
            s.id = id;
            s.seq = seq;
            s.position = {static_cast<double>(id), 1.0, 2.0};
            (void)sw->write(s);
        }
        const int m = sw->matched();
        if (m > 0) seen = true;
        if (seen && m == 0) break;  // the subscriber has finished
        std::this_thread::sleep_for(20ms);
    }
    std::printf("pub: %llu rounds of %u states\n", static_cast<unsigned long long>(seq), o.agents);
    return 0;
}

int run_sub(mw::Participant& p, const Options& o) {
    auto cr = p.reader<msg::FormationCommand>();
    auto rr = p.reader<msg::RunControl>();
    auto sr = p.reader<msg::AgentState>();
    std::set<std::uint64_t> commands;
    std::set<std::uint32_t> ids;
    bool run = false;
    int bad = 0;
    const auto t0 = Clock::now();
    std::vector<mw::Received<msg::FormationCommand>> cs;
    std::vector<mw::Received<msg::RunControl>> rs;
    std::vector<mw::Received<msg::AgentState>> ss;
    while (!expired(t0, o.seconds)) {
        sr->wait(20ms);
        cs.clear();
        rs.clear();
        ss.clear();
        cr->take(cs);
        rr->take(rs);
        sr->take(ss);
        for (const auto& c : cs) {
            const auto want = command(c.data.seq);
            if (c.data.mu != want.mu || c.data.k != want.k ||
                c.data.t_effective != want.t_effective)
                ++bad;
            commands.insert(c.data.seq);
        }
        for (const auto& r : rs) run = run || (r.data.run_id == 77 && r.data.epoch_ns == 1234);
        for (const auto& s : ss) {
            if (s.data.position[0] != static_cast<double>(s.data.id)) ++bad;
            ids.insert(s.data.id);
        }
        if (commands == std::set<std::uint64_t>{1, 2} && run && ids.size() == o.agents) {
            const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
            std::printf("sub: ok commands=2 run=1 states=%zu after %.0f ms\n", ids.size(), ms);
            return bad == 0 ? 0 : 1;
        }
    }
    std::printf("sub: TIMEOUT commands=%zu run=%d states=%zu/%u bad=%d\n", commands.size(),
                run ? 1 : 0, ids.size(), o.agents, bad);
    return 1;
}

int run_pong(mw::Participant& p, const Options& o) {
    auto r = p.reader<msg::AgentState>("probe_ping", o.qos);
    auto w = p.writer<msg::AgentState>("probe_pong", o.qos);
    const auto t0 = Clock::now();
    std::vector<mw::Received<msg::AgentState>> got;
    bool seen = false;
    while (!expired(t0, o.seconds)) {
        if (r->wait(100ms)) {
            got.clear();
            r->take(got);
            for (const auto& s : got) (void)w->write(s.data);
        }
        if (r->matched() > 0) seen = true;
        if (seen && r->matched() == 0) break;
    }
    return 0;
}

int run_ping(mw::Participant& p, const Options& o) {
    auto w = p.writer<msg::AgentState>("probe_ping", o.qos);
    auto r = p.reader<msg::AgentState>("probe_pong", o.qos);
    const auto t0 = Clock::now();
    while (w->matched() == 0 || r->matched() == 0) {
        if (expired(t0, 15.0)) {
            std::fprintf(stderr, "ping: no pong matched\n");
            return 1;
        }
        std::this_thread::sleep_for(10ms);
    }
    std::this_thread::sleep_for(500ms);  // let discovery settle in both directions
    std::vector<double> rtt_us;
    std::vector<mw::Received<msg::AgentState>> got;
    int lost = 0;
    for (int i = 0; i < o.count; ++i) {
        msg::AgentState s;
        s.id = 1;
        s.seq = static_cast<std::uint64_t>(i);
        const auto sent = Clock::now();
        (void)w->write(s);
        bool back = false;
        while (!back && Clock::now() - sent < 1s) {
            if (!r->wait(100ms)) continue;
            got.clear();
            r->take(got);
            for (const auto& g : got) back = back || g.data.seq == s.seq;
        }
        if (!back) {
            ++lost;
            continue;
        }
        rtt_us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - sent).count());
        std::this_thread::sleep_for(2ms);
    }
    if (rtt_us.empty()) return 1;
    std::sort(rtt_us.begin(), rtt_us.end());
    auto q = [&](double f) {
        return rtt_us[static_cast<std::size_t>(f * double(rtt_us.size() - 1))];
    };
    double mean = 0;
    for (double x : rtt_us) mean += x;
    mean /= static_cast<double>(rtt_us.size());
    std::printf(
        "ping: n=%zu lost=%d rtt_us min=%.0f p50=%.0f p90=%.0f p99=%.0f mean=%.0f"
        " (one-way ~ p50/2 = %.0f us)\n",
        rtt_us.size(), lost, rtt_us.front(), q(0.5), q(0.9), q(0.99), mean, q(0.5) / 2);
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    Options o;
    CLI::App app{"middleware test probe"};
    app.add_option("mode", o.mode, "pub | sub | pong | ping")->required();
    app.add_option("--dds", o.dds, "fastdds | cyclonedds");
    app.add_option("--domain", o.domain, "DDS domain id")->required();
    app.add_option("--agents", o.agents, "keyed state instances (pub/sub)");
    app.add_option("--seconds", o.seconds, "run time limit [s]");
    app.add_option("--count", o.count, "round trips (ping)");
    app.add_option("--qos", o.qos, "QoS profile of the ping/pong topics");
    app.add_option("--config", o.config, "vendor network XML (default: qos/ loopback)");
    CLI11_PARSE(app, argc, argv);
    try {
        mw::ParticipantConfig cfg;
        cfg.vendor = mw::parse_vendor(o.dds);
        cfg.domain = o.domain;
        cfg.name = "mw_probe_" + o.mode;
        cfg.network_config = o.config;
        auto p = mw::make_participant(cfg);
        if (o.mode == "pub") return run_pub(*p, o);
        if (o.mode == "sub") return run_sub(*p, o);
        if (o.mode == "pong") return run_pong(*p, o);
        if (o.mode == "ping") return run_ping(*p, o);
        std::fprintf(stderr, "mw_probe: unknown mode '%s'\n", o.mode.c_str());
        return swarm::kExitUsage;
    } catch (const swarm::ConfigError& e) {
        std::fprintf(stderr, "mw_probe: %s\n", e.what());
        return swarm::kExitUsage;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "mw_probe: %s\n", e.what());
        return swarm::kExitFailure;
    }
}
