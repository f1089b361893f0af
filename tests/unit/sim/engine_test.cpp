// In-process engine: neighbour search variants agree bit for bit, the schedule and the origin,
// the seeded initial conditions and switch perturbations, and the CSV round trip.
#include "swarm/sim/engine.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "swarm/common/error.hpp"
#include "swarm/guidance/potential.hpp"
#include "swarm/sim/output.hpp"
#include "swarm/sim/random.hpp"
#include "swarm/sim/scenario.hpp"

using namespace swarm;

namespace {

sim::Scenario make(const std::vector<std::string>& overrides = {}) {
    const char* text = R"(
agents:
  count: 40
  init: {box_min: [-6, -6, -6], box_max: [6, 6, 6], min_separation: 1.0}
time: {dt: 0.01, duration: 2, output_interval: 0.5}
phases:
  - {mu: 2, r: 4, c_r: 10, l_r: 1, c_h: 1, c_e: 1.5, l_e: 1.5, k: [1, 0, 0], u_x: 1}
  - {t_start: 1, mu: -1, r: 6, u_x: 2}
)";
    return sim::parse_scenario(text, "engine_test.yaml", overrides);
}

std::vector<Eigen::Vector3d> positions(const sim::Engine& e) {
    guidance::Frame f;
    e.snapshot(f);
    return f.position;
}

}  // namespace

TEST(Engine, KdTreeEqualsBruteForceBitForBit) {
    const auto s = make({"network.sensing_radius=2.5"});
    sim::Engine a(s, sim::NeighbourSearch::kKdTree);
    sim::Engine b(s, sim::NeighbourSearch::kBruteForce);
    std::size_t neighbours = 0;
    while (!a.done()) {
        a.step();
        b.step();
        neighbours += a.last_neighbour_count();
        ASSERT_EQ(a.last_neighbour_count(), b.last_neighbour_count());
    }
    EXPECT_EQ(positions(a), positions(b));
    // The radius must actually cut: fewer neighbours than everyone.
    EXPECT_GT(neighbours, 0u);
    EXPECT_LT(neighbours, static_cast<std::size_t>(a.schedule().total_steps()) * 40 * 39);
}

TEST(Engine, CellListEqualsKdTreeBitForBit) {
    const auto s = make({"network.sensing_radius=2.5"});
    sim::Engine a(s, sim::NeighbourSearch::kCellList);
    sim::Engine b(s, sim::NeighbourSearch::kKdTree);
    while (!a.done()) {
        a.step();
        b.step();
        ASSERT_EQ(a.last_neighbour_count(), b.last_neighbour_count());
    }
    EXPECT_EQ(positions(a), positions(b));
}

TEST(Engine, OneAndTwoThreadsGiveIdenticalTrajectories) {
    // Every step, every agent, bit for bit: finite radius (cell list), all-to-all, and the
    // switch step with its perturbation (phase 1 starts at t = 1 s).
    for (const char* radius : {"2.5", "inf"}) {
        const auto s = make({std::string("network.sensing_radius=") + radius,
                             "perturbation.enabled=true", "perturbation.amplitude=0.05"});
        for (int threads : {2, 3}) {
            sim::Engine a(s);
            sim::Engine b(s);
            b.set_threads(threads);
            EXPECT_EQ(b.threads(), threads);
            while (!a.done()) {
                a.step();
                b.step();
                ASSERT_EQ(positions(a), positions(b))
                    << "radius " << radius << " threads " << threads << " step " << a.step_index();
                ASSERT_EQ(a.last_neighbour_count(), b.last_neighbour_count());
            }
        }
    }
    sim::Engine e(make());
    EXPECT_THROW(e.set_threads(0), ConfigError);
}

TEST(Engine, RepulsionKernelFormsGiveIdenticalTrajectories) {
    // The AVX-512, AVX2 and scalar repulsion kernels (as many as this CPU has) give the same
    // trajectory bits, every step: finite radius (cell list; agents cross the 2.5 m radius and
    // the cell borders all the time) and all-to-all (39 neighbours: tails of both widths).
    using guidance::RepulsionSimd;
    const RepulsionSimd best = guidance::repulsion_simd_supported();
    for (const char* radius : {"2.5", "inf"}) {
        const auto s = make({std::string("network.sensing_radius=") + radius});
        guidance::limit_repulsion_simd(RepulsionSimd::kScalar);
        sim::Engine ref(s);
        std::vector<std::vector<Eigen::Vector3d>> want;
        while (!ref.done()) {
            ref.step();
            want.push_back(positions(ref));
        }
        for (const RepulsionSimd simd : {RepulsionSimd::kAvx2, RepulsionSimd::kAvx512}) {
            if (static_cast<int>(simd) > static_cast<int>(best)) continue;
            guidance::limit_repulsion_simd(simd);
            sim::Engine e(s);
            for (std::size_t k = 0; !e.done(); ++k) {
                e.step();
                ASSERT_EQ(positions(e), want[k])
                    << guidance::to_string(simd) << " radius " << radius << " step " << k;
            }
        }
    }
    guidance::limit_repulsion_simd(RepulsionSimd::kAvx512);
}

TEST(Engine, InfiniteRadiusEqualsHugeFiniteRadius) {
    sim::Engine a(make());
    sim::Engine b(make({"network.sensing_radius=1e6"}));
    while (!a.done()) {
        a.step();
        b.step();
    }
    EXPECT_EQ(positions(a), positions(b));
}

TEST(Engine, ScheduleAndOrigin) {
    const auto s = make();
    const sim::Schedule sch(s);
    EXPECT_EQ(sch.total_steps(), 200);
    EXPECT_EQ(sch.phase_at(99), 0u);
    EXPECT_EQ(sch.phase_at(100), 1u);
    EXPECT_TRUE(sch.is_switch(100));
    EXPECT_FALSE(sch.is_switch(0));
    // u_x = 1 for 1 s then 2: origin x = t for t <= 1, 1 + 2 (t - 1) after.
    EXPECT_NEAR(sch.formation_origin(50).x(), 0.5, 1e-12);
    EXPECT_NEAR(sch.formation_origin(150).x(), 2.0, 1e-12);
    EXPECT_NEAR(sch.formation_origin(200).x(), 3.0, 1e-12);
}

TEST(Engine, InitialStatesAreSeededInsideTheBoxAndSeparated) {
    const auto s = make();
    const auto a = sim::initial_states(s);
    const auto b = sim::initial_states(s);
    const auto c = sim::initial_states(make({"seed=2"}));
    ASSERT_EQ(a.size(), 40u);
    double min_sep = 1e9;
    for (std::size_t i = 0; i < a.size(); ++i) {
        EXPECT_EQ(a[i].position, b[i].position);
        EXPECT_TRUE((a[i].position.array() >= -6.0).all() && (a[i].position.array() <= 6.0).all());
        for (std::size_t j = 0; j < i; ++j) {
            min_sep = std::min(min_sep, (a[i].position - a[j].position).norm());
        }
    }
    EXPECT_GE(min_sep, 1.0);
    EXPECT_NE(a[0].position, c[0].position);
    // agents.init.seed decouples the initial conditions from the run seed.
    const auto d = sim::initial_states(make({"seed=2", "agents.init.seed=1"}));
    EXPECT_EQ(a[0].position, d[0].position);
}

TEST(Engine, ImpossiblePlacementIsAConfigError) {
    EXPECT_THROW((void)sim::initial_states(make({"agents.init.min_separation=5"})), ConfigError);
}

TEST(Engine, SwitchPerturbationDisplacesByTheAmplitude) {
    // A field that is zero everywhere: the only motion is the perturbation at the switch.
    const std::vector<std::string> zero = {"phases[0].c_h=0", "phases[0].c_e=0",
                                           "phases[0].c_r=0", "phases[0].u_x=0",
                                           "phases[1].u_x=0", "perturbation.amplitude=0.01"};
    auto s = make(zero);
    sim::Engine e(s);
    const auto p0 = positions(e);
    while (e.step_index() < 100) e.step();
    EXPECT_EQ(positions(e), p0);  // nothing moves before the switch
    e.step();
    const auto p1 = positions(e);
    for (std::size_t i = 0; i < p0.size(); ++i) {
        const Eigen::Vector3d expected =
            sim::switch_perturbation(s.seed, static_cast<std::uint32_t>(i), 1, 0.01);
        EXPECT_NEAR((p1[i] - p0[i] - expected).norm(), 0.0, 1e-12);
        EXPECT_NEAR(expected.norm(), 0.01, 1e-15);
    }
    // Disabled: nothing moves at all.
    auto off = zero;
    off.push_back("perturbation.enabled=false");
    sim::Engine f(make(off));
    while (!f.done()) f.step();
    EXPECT_EQ(positions(f), p0);
}

TEST(Engine, PerturbationDependsOnSeedAgentAndPhase) {
    const auto a = sim::switch_perturbation(1, 3, 1, 1.0);
    EXPECT_EQ(a, sim::switch_perturbation(1, 3, 1, 1.0));
    EXPECT_NE(a, sim::switch_perturbation(2, 3, 1, 1.0));
    EXPECT_NE(a, sim::switch_perturbation(1, 4, 1, 1.0));
    EXPECT_NE(a, sim::switch_perturbation(1, 3, 2, 1.0));
    // Directions are uniform on the sphere: the mean of many is near 0.
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    const int n = 20000;
    for (int i = 0; i < n; ++i)
        mean += sim::switch_perturbation(7, static_cast<std::uint32_t>(i), 1, 1.0);
    mean /= n;
    EXPECT_LT(mean.norm(), 4.0 / std::sqrt(static_cast<double>(n)));
}

TEST(Engine, RunRecordsFramesAtTheOutputInterval) {
    const auto s = make();
    sim::Engine e(s);
    const auto out = sim::run(e, s);
    ASSERT_EQ(out.frames.size(), 5u);  // 0, 0.5, 1, 1.5, 2
    EXPECT_DOUBLE_EQ(out.frames.back().t, 2.0);
    EXPECT_FALSE(out.interrupted);
    // The stop hook ends the run early and keeps what was recorded.
    sim::Engine e2(s);
    sim::RunHooks hooks;
    hooks.stop = [&e2] { return e2.step_index() >= 60; };
    const auto cut = sim::run(e2, s, hooks);
    EXPECT_TRUE(cut.interrupted);
    EXPECT_EQ(cut.frames.size(), 2u);
}

TEST(Output, TrajectoryCsvRoundTripsExactly) {
    const auto s = make();
    sim::Engine e(s);
    const auto out = sim::run(e, s);
    const auto file = std::filesystem::temp_directory_path() / "swarm_sim_engine_test.csv";
    sim::write_trajectory_csv(file, out.frames);
    const auto back = sim::read_trajectory_csv(file);
    std::filesystem::remove(file);
    ASSERT_EQ(back.size(), out.frames.size());
    for (std::size_t k = 0; k < back.size(); ++k) {
        EXPECT_NEAR(back[k].t, out.frames[k].t, 1e-12);
        EXPECT_EQ(back[k].ids, out.frames[k].ids);
        EXPECT_EQ(back[k].position, out.frames[k].position);
        EXPECT_EQ(back[k].velocity, out.frames[k].velocity);
    }
}

TEST(Output, SummaryFromRecordedFramesEqualsSummaryFromTheEngine) {
    // Frames in, summary out: a run read back from trajectory.csv (origins recomputed from the
    // schedule) gives the same phase metrics as the in-memory frames.
    const auto s = make();
    sim::Engine e(s);
    const auto out = sim::run(e, s);
    const auto file = std::filesystem::temp_directory_path() / "swarm_sim_summary_test.csv";
    sim::write_trajectory_csv(file, out.frames);
    auto back = sim::read_trajectory_csv(file);
    std::filesystem::remove(file);
    sim::assign_origins(back, s);
    for (std::size_t k = 0; k < back.size(); ++k) {
        EXPECT_NEAR((back[k].origin - out.frames[k].origin).norm(), 0.0, 1e-12);
    }
    sim::RunInfo info;
    const auto a = sim::make_summary(s, out.frames, info);
    const auto b = sim::make_summary(s, back, info);
    ASSERT_EQ(a["phases"].size(), 2u);
    EXPECT_EQ(a["engine"], "sim");
    EXPECT_EQ(a["seed"], s.seed);
    for (std::size_t p = 0; p < 2; ++p) {
        EXPECT_EQ(a["phases"][p]["name"], b["phases"][p]["name"]);
        EXPECT_EQ(a["phases"][p]["rings"].size(), b["phases"][p]["rings"].size());
        EXPECT_NEAR(a["phases"][p]["min_separation"].get<double>(),
                    b["phases"][p]["min_separation"].get<double>(), 1e-9);
        EXPECT_NEAR(a["phases"][p]["energy_end"].get<double>(),
                    b["phases"][p]["energy_end"].get<double>(), 1e-9);
    }
    EXPECT_NEAR(a["global"]["max_speed_dev"].get<double>(),
                b["global"]["max_speed_dev"].get<double>(), 1e-12);
    // The summary's separation is the real minimum over the frames (brute force here).
    double min_sep = 1e9;
    for (const auto& f : out.frames) {
        for (std::size_t i = 0; i < f.position.size(); ++i) {
            for (std::size_t j = 0; j < i; ++j) {
                min_sep = std::min(min_sep, (f.position[i] - f.position[j]).norm());
            }
        }
    }
    EXPECT_NEAR(a["global"]["min_separation"].get<double>(), min_sep, 1e-12);
}
