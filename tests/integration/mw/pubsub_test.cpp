// Pub/sub of every message type between two participants in one process, for each pair of
// vendors (Fast->Fast, Cyclone->Cyclone, Fast->Cyclone, Cyclone->Fast) over the loopback-only
// network configs: all fields arrive intact, more than 10 keyed instances arrive (Fast DDS's
// default max_instances is 10), and TRANSIENT_LOCAL commands reach a late-joining reader.
// mw_probe_*.sh repeat the cross-vendor cases with two separate processes.
#include <gtest/gtest.h>

#include <chrono>
#include <functional>
#include <map>
#include <set>
#include <thread>

#include "swarm/mw/participant.hpp"

namespace swarm::mw {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

struct Pair {
    Vendor writer;
    Vendor reader;
    std::uint32_t domain;  // one domain per vendor pair (mw range 10-29)
};

std::string pair_name(const Pair& p) {
    return std::string(vendor_name(p.writer)) + "_to_" + std::string(vendor_name(p.reader));
}

/// Polls `done` until it holds or the deadline passes.
bool eventually(const std::function<bool()>& done, std::chrono::milliseconds limit = 10s) {
    const auto end = Clock::now() + limit;
    while (Clock::now() < end) {
        if (done()) return true;
        std::this_thread::sleep_for(10ms);
    }
    return done();
}

template <class W, class R>
bool matched(const W& w, const R& r) {
    return eventually([&] { return w.matched() > 0 && r.matched() > 0; });
}

class PubSub : public ::testing::TestWithParam<Pair> {
  protected:
    void SetUp() override {
        const Pair& p = GetParam();
        pub_ = make_participant({p.writer, p.domain, "it_pub", {}, {}});
        sub_ = make_participant({p.reader, p.domain, "it_sub", {}, {}});
        prefix_ = ::testing::UnitTest::GetInstance()->current_test_info()->name();
        prefix_ = prefix_.substr(0, prefix_.find('/'));
    }
    std::string topic(const char* what) const { return "it_" + prefix_ + "_" + what; }

    std::unique_ptr<Participant> pub_;
    std::unique_ptr<Participant> sub_;
    std::string prefix_;
};

template <class T>
std::vector<Received<T>> take_until(Reader<T>& r, std::size_t n,
                                    std::chrono::milliseconds limit = 10s) {
    std::vector<Received<T>> got;
    eventually(
        [&] {
            r.wait(50ms);
            r.take(got);
            return got.size() >= n;
        },
        limit);
    return got;
}

TEST_P(PubSub, EveryMessageTypeArrivesIntact) {
    auto sw = pub_->writer<msg::AgentState>(topic("state"), "state_lockstep");
    auto sr = sub_->reader<msg::AgentState>(topic("state"), "state_lockstep");
    auto cw = pub_->writer<msg::FormationCommand>(topic("command"), "command");
    auto cr = sub_->reader<msg::FormationCommand>(topic("command"), "command");
    auto rw = pub_->writer<msg::RunControl>(topic("run"), "run");
    auto rr = sub_->reader<msg::RunControl>(topic("run"), "run");
    auto kw = pub_->writer<msg::ClockGrant>(topic("clock"), "clock");
    auto kr = sub_->reader<msg::ClockGrant>(topic("clock"), "clock");
    auto lw = pub_->writer<msg::LinkStats>(topic("stats"), "stats");
    auto lr = sub_->reader<msg::LinkStats>(topic("stats"), "stats");
    auto bw = pub_->writer<msg::Beacon>(topic("beacon"), "beacon");
    auto br = sub_->reader<msg::Beacon>(topic("beacon"), "beacon");
    ASSERT_TRUE(matched(*bw, *br));
    ASSERT_TRUE(matched(*sw, *sr));
    ASSERT_TRUE(matched(*cw, *cr));
    ASSERT_TRUE(matched(*rw, *rr));
    ASSERT_TRUE(matched(*kw, *kr));
    ASSERT_TRUE(matched(*lw, *lr));

    const msg::AgentState s{7,
                            42,
                            1000,
                            20.0,
                            {1.5, -2.5, 30.0},
                            {3.0, 0.1, -0.2},
                            {0.01, -0.02, 1.57},
                            {0.1, 0.2, 0.3},
                            2,
                            8};
    const msg::FormationCommand c{3, 1, 12.5, 0.5, 20.0, 1.0, 2.0, 3.0, 4.0, 5.0, {1, 2, 3}, 6.0};
    const msg::RunControl run{99, 1'700'000'000'123'456'789, 300.0, 1, 1};
    const msg::ClockGrant g{17, 0.34, 99, 4, {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12}};
    const msg::LinkStats l{4, 5, 12.0, 100, 10, 3, 87, 2};
    const auto before = std::chrono::system_clock::now().time_since_epoch();
    ASSERT_TRUE(sw->write(s));
    ASSERT_TRUE(cw->write(c));
    ASSERT_TRUE(rw->write(run));
    ASSERT_TRUE(kw->write(g));
    ASSERT_TRUE(lw->write(l));
    const msg::Beacon b{6, 75, 1.5, {1.0, -2.0, 3.5}, {11.3, 0.5, -0.25}};
    ASSERT_TRUE(bw->write(b));
    const auto gb = take_until(*br, 1);
    ASSERT_EQ(gb.size(), 1u);
    EXPECT_EQ(gb[0].data.id, b.id);
    EXPECT_EQ(gb[0].data.step, b.step);
    EXPECT_EQ(gb[0].data.t, b.t);
    EXPECT_EQ(gb[0].data.position, b.position);
    EXPECT_EQ(gb[0].data.velocity, b.velocity);

    const auto gs = take_until(*sr, 1);
    ASSERT_EQ(gs.size(), 1u);
    const auto& a = gs[0].data;
    EXPECT_EQ(a.id, s.id);
    EXPECT_EQ(a.seq, s.seq);
    EXPECT_EQ(a.step, s.step);
    EXPECT_EQ(a.t, s.t);
    EXPECT_EQ(a.position, s.position);
    EXPECT_EQ(a.velocity, s.velocity);
    EXPECT_EQ(a.euler, s.euler);
    EXPECT_EQ(a.body_rates, s.body_rates);
    EXPECT_EQ(a.phase, s.phase);
    EXPECT_EQ(a.neighbours, s.neighbours);
    const auto& info = gs[0].info;
    EXPECT_NE(info.writer_guid, (std::array<std::uint8_t, 16>{}));
    const std::int64_t before_ns =
        std::chrono::duration_cast<std::chrono::nanoseconds>(before).count();
    EXPECT_GE(info.source_timestamp_ns, before_ns - 1'000'000'000);
    EXPECT_GE(info.reception_timestamp_ns, info.source_timestamp_ns - 1'000'000'000);

    const auto gc = take_until(*cr, 1);
    ASSERT_EQ(gc.size(), 1u);
    EXPECT_EQ(gc[0].data.seq, c.seq);
    EXPECT_EQ(gc[0].data.phase, c.phase);
    EXPECT_EQ(gc[0].data.t_effective, c.t_effective);
    EXPECT_EQ(gc[0].data.mu, c.mu);
    EXPECT_EQ(gc[0].data.r, c.r);
    EXPECT_EQ(gc[0].data.c_r, c.c_r);
    EXPECT_EQ(gc[0].data.l_r, c.l_r);
    EXPECT_EQ(gc[0].data.c_h, c.c_h);
    EXPECT_EQ(gc[0].data.c_e, c.c_e);
    EXPECT_EQ(gc[0].data.l_e, c.l_e);
    EXPECT_EQ(gc[0].data.k, c.k);
    EXPECT_EQ(gc[0].data.u_x, c.u_x);

    const auto gr = take_until(*rr, 1);
    ASSERT_EQ(gr.size(), 1u);
    EXPECT_EQ(gr[0].data.run_id, run.run_id);
    EXPECT_EQ(gr[0].data.epoch_ns, run.epoch_ns);
    EXPECT_EQ(gr[0].data.duration, run.duration);
    EXPECT_EQ(gr[0].data.state, run.state);
    EXPECT_EQ(gr[0].data.time_mode, run.time_mode);

    const auto gg = take_until(*kr, 1);
    ASSERT_EQ(gg.size(), 1u);
    EXPECT_EQ(gg[0].data.step, g.step);
    EXPECT_EQ(gg[0].data.t, g.t);
    EXPECT_EQ(gg[0].data.members, g.members);
    EXPECT_EQ(gg[0].data.run_id, g.run_id);
    EXPECT_EQ(gg[0].data.command_seq, g.command_seq);

    const auto gl = take_until(*lr, 1);
    ASSERT_EQ(gl.size(), 1u);
    EXPECT_EQ(gl[0].data.receiver, l.receiver);
    EXPECT_EQ(gl[0].data.sender, l.sender);
    EXPECT_EQ(gl[0].data.t, l.t);
    EXPECT_EQ(gl[0].data.offered, l.offered);
    EXPECT_EQ(gl[0].data.dropped, l.dropped);
    EXPECT_EQ(gl[0].data.delayed, l.delayed);
    EXPECT_EQ(gl[0].data.used, l.used);
    EXPECT_EQ(gl[0].data.rejected, l.rejected);
}

TEST_P(PubSub, MoreThanTenKeyedInstancesArrive) {
    constexpr std::uint32_t kAgents = 40;
    constexpr std::uint32_t kLinks = 6;  // 6 x 6 directed links keyed (receiver, sender)
    auto sw = pub_->writer<msg::AgentState>(topic("state"), "state");
    auto sr = sub_->reader<msg::AgentState>(topic("state"), "state");
    auto lw = pub_->writer<msg::LinkStats>(topic("stats"), "stats");
    auto lr = sub_->reader<msg::LinkStats>(topic("stats"), "stats");
    ASSERT_TRUE(matched(*sw, *sr));
    ASSERT_TRUE(matched(*lw, *lr));
    std::set<std::uint32_t> ids;
    std::set<std::pair<std::uint32_t, std::uint32_t>> links;
    std::vector<Received<msg::AgentState>> states;
    std::vector<Received<msg::LinkStats>> stats;
    // BEST_EFFORT state: repeat rounds until every instance has been seen (or time runs out).
    const bool all = eventually(
        [&] {
            for (std::uint32_t id = 0; id < kAgents; ++id) {
                msg::AgentState s;
                s.id = id;
                s.position = {double(id), 0, 0};
                (void)sw->write(s);
            }
            for (std::uint32_t rx = 0; rx < kLinks; ++rx) {
                for (std::uint32_t tx = 0; tx < kLinks; ++tx) (void)lw->write({rx, tx, 0.0, tx});
            }
            std::this_thread::sleep_for(50ms);
            sr->take(states);
            lr->take(stats);
            for (const auto& s : states) {
                EXPECT_EQ(s.data.position[0], double(s.data.id));
                ids.insert(s.data.id);
            }
            for (const auto& l : stats) {
                EXPECT_EQ(l.data.offered, l.data.sender);
                links.insert({l.data.receiver, l.data.sender});
            }
            states.clear();
            stats.clear();
            return ids.size() == kAgents && links.size() == kLinks * kLinks;
        },
        10s);
    EXPECT_TRUE(all) << ids.size() << " of " << kAgents << " state instances, " << links.size()
                     << " of " << kLinks * kLinks << " link instances";
}

TEST_P(PubSub, TransientLocalCommandsReachALateJoiner) {
    auto cw = pub_->writer<msg::FormationCommand>(topic("command"), "command");
    auto rw = pub_->writer<msg::RunControl>(topic("run"), "run");
    for (std::uint64_t seq = 1; seq <= 3; ++seq) {
        msg::FormationCommand c;
        c.seq = seq;
        c.phase = static_cast<std::uint32_t>(seq);
        ASSERT_TRUE(cw->write(c));
    }
    ASSERT_TRUE(rw->write({5, 123, 10.0, 0}));
    std::this_thread::sleep_for(300ms);  // the reader does not exist yet
    const auto t0 = Clock::now();
    auto cr = sub_->reader<msg::FormationCommand>(topic("command"), "command");
    auto rr = sub_->reader<msg::RunControl>(topic("run"), "run");
    const auto got = take_until(*cr, 3, 5s);
    const auto runs = take_until(*rr, 1, 5s);
    const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now() - t0);
    ASSERT_EQ(got.size(), 3u);
    for (std::size_t i = 0; i < got.size(); ++i) EXPECT_EQ(got[i].data.seq, i + 1);
    ASSERT_EQ(runs.size(), 1u);
    EXPECT_EQ(runs[0].data.run_id, 5u);
    RecordProperty("late_joiner_ms", static_cast<int>(ms.count()));
    std::printf("late joiner %s got the history after %lld ms\n", pair_name(GetParam()).c_str(),
                static_cast<long long>(ms.count()));
}

INSTANTIATE_TEST_SUITE_P(VendorPairs, PubSub,
                         ::testing::Values(Pair{Vendor::kFastDds, Vendor::kFastDds, 12},
                                           Pair{Vendor::kCycloneDds, Vendor::kCycloneDds, 13},
                                           Pair{Vendor::kFastDds, Vendor::kCycloneDds, 14},
                                           Pair{Vendor::kCycloneDds, Vendor::kFastDds, 15}),
                         [](const auto& tp) { return pair_name(tp.param); });

}  // namespace
}  // namespace swarm::mw
