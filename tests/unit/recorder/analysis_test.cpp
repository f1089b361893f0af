// The analysis `swarm launch` runs on its record (recorder::apply_flights, issue 19): states the
// recorder lost at the end of a run (real packet loss) must not change the phase-end pattern or
// energy; killed agents and late joiners keep a defined presence.
#include "swarm/recorder/analysis.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <set>
#include <sstream>

#include "swarm/mw/codec.hpp"
#include "swarm/recorder/storage.hpp"
#include "swarm/sim/output.hpp"
#include "test_util.hpp"

namespace swarm::recorder {
namespace {

constexpr double kDt = 0.1;  // state spacing = the scenario's output_interval [s]

sim::Scenario table1() {
    return sim::load_scenario(std::string(SWARM_SOURCE_DIR) + "/scenarios/paper_table1.yaml");
}

Eigen::Vector3d origin_at(const sim::Scenario& sc, double t) {
    std::vector<guidance::Frame> f(1);
    f[0].t = t;
    sim::assign_origins(f, sc);
    return f[0].origin;
}

/// The agents on a ring of radius 5 m about the moving formation origin (y-z plane), every kDt
/// from `from[id]` (default 0) to `to[id]` (default the duration), without the (id, step) pairs
/// in `lost`. Velocity = the origin's (central difference), so a held state advanced by it is
/// where the agent would have been.
void write_run(const std::string& path, const sim::Scenario& sc,
               const std::set<std::pair<std::uint32_t, long>>& lost,
               const std::map<std::uint32_t, double>& from = {},
               const std::map<std::uint32_t, double>& to = {}) {
    auto w = open_writer(path);
    const auto n = static_cast<std::uint32_t>(sc.agents.count);
    const long steps = std::lround(sc.time.duration / kDt);
    std::vector<SerializedMessage> batch;
    for (long k = 0; k <= steps; ++k) {
        const double t = static_cast<double>(k) * kDt;
        const Eigen::Vector3d o = origin_at(sc, t);
        const Eigen::Vector3d v = (origin_at(sc, t + 0.01) - origin_at(sc, t - 0.01)) / 0.02;
        for (std::uint32_t id = 0; id < n; ++id) {
            if (from.count(id) && t < from.at(id) - 1e-9) continue;
            if (to.count(id) && t > to.at(id) + 1e-9) continue;
            if (lost.count({id, k})) continue;
            const double a = 2.0 * std::numbers::pi * id / n;
            msg::AgentState s;
            s.id = id;
            s.step = static_cast<std::uint64_t>(k);
            s.seq = s.step + 1;
            s.t = t;
            s.position = {o.x(), o.y() + 5.0 * std::cos(a), o.z() + 5.0 * std::sin(a)};
            s.velocity = {v.x(), v.y(), v.z()};
            SerializedMessage m;
            m.topic = "swarm_state";
            m.type = std::string(mw::codec::kStateType);
            m.payload = mw::codec::encode(s);
            m.writer_guid = test::make_guid(static_cast<std::uint8_t>(id));
            m.writer_seq = s.seq;
            m.reception_timestamp_ns = 1'800'000'000'000'000'000 + std::llround(t * 1e9);
            m.source_timestamp_ns = m.reception_timestamp_ns - 1000;
            batch.push_back(std::move(m));
        }
    }
    w->write(batch);
    w->close();
}

nlohmann::json analyse(const std::string& file, const std::string& out, const sim::Scenario& sc,
                       const Flights* flights) {
    AnalysisOptions ao;
    ao.scenario = sc;
    if (flights) apply_flights(ao, *flights);  // else: the launcher before issue 19's fix
    return analyze_recording(file, out, ao).summary;
}

/// Agent ids per frame time of DIR/trajectory.csv.
std::map<double, std::set<std::uint32_t>> frames_of(const std::string& dir) {
    std::ifstream in(dir + "/trajectory.csv");
    std::string line;
    std::getline(in, line);  // header
    std::map<double, std::set<std::uint32_t>> out;
    while (std::getline(in, line)) {
        std::istringstream ls(line);
        std::string t, id;
        std::getline(ls, t, ',');
        std::getline(ls, id, ',');
        out[std::round(std::stod(t) / kDt) * kDt].insert(
            static_cast<std::uint32_t>(std::stoul(id)));
    }
    return out;
}

int ring_agents(const nlohmann::json& phase) {
    int n = 0;
    for (const auto& r : phase["rings"]) n += r["count"].get<int>();
    return n;
}

void expect_same_phases(const nlohmann::json& want, const nlohmann::json& got) {
    ASSERT_EQ(want["phases"].size(), got["phases"].size());
    for (std::size_t p = 0; p < want["phases"].size(); ++p) {
        const auto& a = want["phases"][p];
        const auto& b = got["phases"][p];
        SCOPED_TRACE(a["name"].get<std::string>());
        EXPECT_EQ(ring_agents(a), ring_agents(b));
        ASSERT_EQ(a["rings"].size(), b["rings"].size());
        for (std::size_t r = 0; r < a["rings"].size(); ++r) {
            EXPECT_NEAR(a["rings"][r]["radius"].get<double>(),
                        b["rings"][r]["radius"].get<double>(), 1e-6);
        }
        for (const char* key : {"energy_start", "energy_end", "min_separation"}) {
            EXPECT_NEAR(a[key].get<double>(), b[key].get<double>(),
                        1e-6 * (1.0 + std::abs(a[key].get<double>())))
                << key;
        }
        EXPECT_EQ(a["converged"], b["converged"]);
    }
}

TEST(LaunchAnalysis, LostFinalStatesChangeNeitherPatternNorEnergy) {
    test::ScratchDir dir("launch_analysis");
    const auto sc = table1();
    const long last = std::lround(sc.time.duration / kDt);
    write_run(dir.file("ideal.swrec"), sc, {});
    // The recorder lost agent 3's last state and agent 7's last two (as under 30 % UDP loss).
    write_run(dir.file("lossy.swrec"), sc, {{3, last}, {7, last}, {7, last - 1}});
    const Flights whole_run;  // every agent flew the whole run
    const auto ideal = analyse(dir.file("ideal.swrec"), dir.file("ideal"), sc, &whole_run);
    const auto lossy = analyse(dir.file("lossy.swrec"), dir.file("lossy"), sc, &whole_run);
    EXPECT_FALSE(lossy["recording"]["partial_frames"].get<bool>());
    EXPECT_EQ(lossy["recording"]["held_values"].get<int>(), 3);  // 3 at 150 s, 7 at 149.9, 150 s
    EXPECT_EQ(ring_agents(lossy["phases"].back()), sc.agents.count);
    expect_same_phases(ideal, lossy);
    const auto frames = frames_of(dir.file("lossy"));
    EXPECT_NEAR(frames.rbegin()->first, sc.time.duration, 1e-9);
    for (const auto& [t, ids] : frames) ASSERT_EQ(ids.size(), 10U) << "t = " << t;

    // The launcher's analysis before the fix (partial frames, no hold): the last frame lacks
    // agents 3 and 7, so the phase-end pattern and energy are those of 8 agents.
    const auto before = analyse(dir.file("lossy.swrec"), dir.file("before"), sc, nullptr);
    EXPECT_EQ(ring_agents(before["phases"].back()), sc.agents.count - 2);
    EXPECT_GT(std::abs(before["phases"].back()["energy_end"].get<double>() -
                       ideal["phases"].back()["energy_end"].get<double>()),
              1e-3);
}

TEST(LaunchAnalysis, KilledAgentsLeaveAtTheirKillTimeLateJoinersEnterAtTheirFirstState) {
    test::ScratchDir dir("launch_flights");
    const auto sc = table1();
    const long last = std::lround(sc.time.duration / kDt);
    // Agent 5 is killed at 120 s, agent 8 starts at 30 s; agent 2 flies the whole run.
    const std::map<std::uint32_t, double> from{{8, 30.0}}, to{{5, 120.0}};
    write_run(dir.file("ideal.swrec"), sc, {}, from, to);
    // Lost: agent 5's last two states before its kill, agent 8's first, agent 2's last.
    write_run(dir.file("lossy.swrec"), sc, {{5, 1200}, {5, 1199}, {8, 300}, {2, last}}, from, to);
    Flights f;
    f.killed_at = {{5, 120.0}};
    f.started_late = {8};
    const auto ideal = analyse(dir.file("ideal.swrec"), dir.file("ideal"), sc, &f);
    const auto lossy = analyse(dir.file("lossy.swrec"), dir.file("lossy"), sc, &f);
    EXPECT_TRUE(lossy["recording"]["partial_frames"].get<bool>());
    expect_same_phases(ideal, lossy);
    EXPECT_EQ(ring_agents(lossy["phases"].back()), sc.agents.count - 1);  // 5 is gone
    const auto frames = frames_of(dir.file("lossy"));
    for (const auto& [t, ids] : frames) {
        const bool has5 = ids.count(5) > 0, has8 = ids.count(8) > 0;
        EXPECT_EQ(has5, t <= 120.0 + 1e-9) << "agent 5 at t = " << t;  // held to its kill
        EXPECT_EQ(has8, t >= 30.1 - 1e-9) << "agent 8 at t = " << t;   // first state 30.1 s
        EXPECT_TRUE(ids.count(2)) << "agent 2 at t = " << t;           // held at the end
    }
}

}  // namespace
}  // namespace swarm::recorder
