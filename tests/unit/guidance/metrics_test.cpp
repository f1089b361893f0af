#include "swarm/guidance/metrics.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <random>

#include "paper_params.hpp"
#include "swarm/guidance/analysis.hpp"
#include "swarm/guidance/potential.hpp"

namespace {

using Eigen::Vector3d;
using namespace swarm::guidance;
using swarm::guidance::testing::table1;
using swarm::guidance::testing::table2;
constexpr double kPi = std::numbers::pi;

// n agents evenly on a circle of the given radius around `origin` in the plane normal to `k`.
std::vector<Vector3d> circle(std::size_t n, double radius, const Vector3d& k,
                             const Vector3d& origin, double phase = 0.0) {
    const Vector3d kk = k.normalized();
    const Vector3d e1 = std::abs(kk.x()) < 0.9 ? kk.cross(Vector3d::UnitX()).normalized()
                                               : kk.cross(Vector3d::UnitY()).normalized();
    const Vector3d e2 = kk.cross(e1);
    std::vector<Vector3d> x(n);
    for (std::size_t i = 0; i < n; ++i) {
        const double a = phase + 2.0 * kPi * static_cast<double>(i) / static_cast<double>(n);
        x[i] = origin + radius * (std::cos(a) * e1 + std::sin(a) * e2);
    }
    return x;
}

Frame make_frame(double t, const Vector3d& origin, std::vector<Vector3d> x, const Vector3d& v) {
    Frame f;
    f.t = t;
    f.origin = origin;
    f.position = std::move(x);
    f.velocity.assign(f.position.size(), v);
    for (std::size_t i = 0; i < f.position.size(); ++i) f.ids.push_back(static_cast<uint32_t>(i));
    return f;
}

TEST(Metrics, PerfectRingIsOneRingAndConverges) {
    const PhaseParams p = table1(-1, 6, Vector3d::UnitX());
    const double radius = uniform_ring_radius(p, 10);
    std::vector<Frame> frames;
    for (int s = 0; s <= 20; ++s) {
        const double t = 0.5 * s;
        const Vector3d o(p.u_x * t, 0, 0);
        auto x = circle(10, radius, p.k, o);
        if (s < 2) x[3] += 1.0 * p.k + 1.0 * (x[3] - o).normalized();  // off the ring
        frames.push_back(make_frame(t, o, x, Vector3d(p.u_x, 0, 0)));
    }
    const std::vector<PhaseWindow> phases = {{"B", 0.0, 10.0, p}};
    const RunMetrics m = compute_metrics(frames, phases, MetricsOptions{});
    ASSERT_EQ(m.phases.size(), 1u);
    const auto& pm = m.phases[0];
    EXPECT_EQ(pm.frames, 21);  // the last window takes the frame at t_end
    ASSERT_EQ(pm.rings.size(), 1u);
    EXPECT_NEAR(pm.rings[0].radius, radius, 1e-12);
    EXPECT_EQ(pm.rings[0].count, 10);
    EXPECT_NEAR(pm.rings[0].normal.dot(Vector3d::UnitX()), 1.0, 1e-12);
    EXPECT_LT(pm.max_abs_sigma, 1e-12);
    ASSERT_EQ(pm.expected_radii.size(), 1u);
    EXPECT_NEAR(pm.expected_radii[0], radius, 1e-12);
    EXPECT_TRUE(pm.converged);
    EXPECT_DOUBLE_EQ(pm.t_converge, 1.0);  // first frame with agent 3 back on the ring
    EXPECT_NEAR(pm.max_speed_dev, 0.0, 1e-15);
    EXPECT_NEAR(pm.energy_end, swarm_energy(frames.back().position, frames.back().origin, p),
                1e-12);
    EXPECT_NEAR(pm.energy_start, swarm_energy(frames[0].position, frames[0].origin, p), 1e-12);
    EXPECT_GT(pm.energy_start, pm.energy_end);
    const double chord = 2.0 * radius * std::sin(kPi / 10.0);
    EXPECT_NEAR(m.global.min_separation_after_1s, chord, 1e-9);
}

TEST(Metrics, VelocityAloneDoesNotConverge) {
    // Agents at rest in the moving frame but on the unstable plane-switch saddle (errata item 8):
    // the old ring in the x-y plane while k now asks for the y-z plane.
    PhaseParams p = table1(-1, 6, Vector3d::UnitZ());
    std::vector<Frame> frames;
    for (int s = 0; s < 5; ++s)
        frames.push_back(make_frame(s, Vector3d(s, 0, 0),
                                    circle(10, 6.05, Vector3d::UnitX(), Vector3d(s, 0, 0)),
                                    Vector3d(1, 0, 0)));
    const std::vector<PhaseWindow> phases = {{"C", 0.0, 4.0, p}};
    const auto pm = compute_metrics(frames, phases, MetricsOptions{}).phases[0];
    EXPECT_LT(pm.max_speed_dev, 1e-12);
    EXPECT_GT(pm.max_abs_sigma, 5.0);
    EXPECT_FALSE(pm.converged);
    EXPECT_TRUE(std::isnan(pm.t_converge));
}

TEST(Metrics, DoubleRingGivesTwoClustersAtTheBalancedRadii) {
    const PhaseParams p = table1(2, 4, Vector3d::UnitX());
    const std::vector<std::size_t> counts = {4, 6};
    const auto eq = radial_equilibria(p);  // inner stable, r unstable, outer stable
    ASSERT_EQ(eq.size(), 3u);
    const std::vector<double> d0 = {eq.front().d, eq.back().d};
    const auto radii = concentric_ring_radii(p, counts, d0);
    const Vector3d o(3, 0, 0);
    auto x = circle(4, radii[0], p.k, o);
    for (const auto& y : circle(6, radii[1], p.k, o, 0.3)) x.push_back(y);
    const std::vector<Frame> frames = {make_frame(3.0, o, x, Vector3d(1, 0, 0))};
    const std::vector<PhaseWindow> phases = {{"A", 0.0, 50.0, p}};
    const auto pm = compute_metrics(frames, phases, MetricsOptions{}).phases[0];
    ASSERT_EQ(pm.rings.size(), 2u);
    EXPECT_EQ(pm.rings[0].count, 4);
    EXPECT_EQ(pm.rings[1].count, 6);
    EXPECT_NEAR(pm.rings[0].radius, radii[0], 1e-12);
    EXPECT_NEAR(pm.rings[1].radius, radii[1], 1e-12);
    ASSERT_EQ(pm.expected_radii.size(), 2u);
    EXPECT_NEAR(pm.expected_radii[0], radii[0], 1e-12);
    EXPECT_NEAR(pm.expected_radii[1], radii[1], 1e-12);
    // The rings sit outside the single-agent radii (errata item 7) and the outer one is pushed
    // further out by the inner ring.
    EXPECT_GT(radii[0], eq.front().radius);
    EXPECT_GT(radii[1], uniform_ring_radius(p, 6, eq.back().d));
    EXPECT_EQ(pm.equilibrium_radii.size(), 2u);
    for (const auto& ring : pm.rings) EXPECT_NEAR(std::abs(ring.normal.x()), 1.0, 1e-9);
    EXPECT_TRUE(pm.converged);
}

TEST(Metrics, SwarmLabOnAPathOfThree) {
    // Three agents 1 m apart on the y axis; velocities +x, +x, -x.
    PhaseParams p = table1(-1, 6, Vector3d::UnitX());
    p.u_x = 0.0;
    Frame f;
    f.t = 0;
    f.position = {Vector3d(0, 0, 0), Vector3d(0, 1, 0), Vector3d(0, 2, 0)};
    f.velocity = {Vector3d(1, 0, 0), Vector3d(2, 0, 0), Vector3d(-1, 0, 0)};
    const std::vector<Frame> frames = {f};
    const std::vector<PhaseWindow> phases = {{"P", 0.0, 1.0, p}};
    MetricsOptions o;
    o.sensing_radius = 1.5;
    o.safety_distance = 1.5;
    auto pm = compute_metrics(frames, phases, o).phases[0];
    EXPECT_NEAR(pm.order, (2.0 * (1.0 - 1.0 - 1.0)) / 6.0, 1e-15);  // ordered pairs
    EXPECT_NEAR(pm.safety, 1.0 - 4.0 / 6.0, 1e-15);                 // 2 close pairs, ordered
    EXPECT_EQ(pm.separation_violations, 2);
    EXPECT_DOUBLE_EQ(pm.union_, 1.0);
    EXPECT_NEAR(pm.connectivity, 2.0 - 2.0 * std::cos(kPi / 3.0), 1e-12);  // P3: lambda_2 = 1
    EXPECT_NEAR(pm.mean_neighbours, 4.0 / 3.0, 1e-15);
    EXPECT_DOUBLE_EQ(pm.min_separation, 1.0);
    o.sensing_radius = 0.5;   // three isolated agents
    o.safety_distance = 1.0;  // open: pairs exactly 1 m apart are safe
    pm = compute_metrics(frames, phases, o).phases[0];
    EXPECT_DOUBLE_EQ(pm.union_, 0.0);
    EXPECT_DOUBLE_EQ(pm.connectivity, 0.0);
    EXPECT_DOUBLE_EQ(pm.safety, 1.0);
    EXPECT_EQ(pm.separation_violations, 0);
    o.sensing_radius = std::numeric_limits<double>::infinity();
    pm = compute_metrics(frames, phases, o).phases[0];
    EXPECT_NEAR(pm.connectivity, 3.0, 1e-12);  // complete graph K3
    EXPECT_DOUBLE_EQ(pm.mean_neighbours, 2.0);
}

TEST(Metrics, AlgebraicConnectivityOfPathsAndComponents) {
    for (int n = 2; n <= 40; ++n) {
        std::vector<Vector3d> line;
        for (int i = 0; i < n; ++i) line.emplace_back(0.0, 1.0 * i, 0.0);
        EXPECT_NEAR(algebraic_connectivity(line, 1.0), 2.0 - 2.0 * std::cos(kPi / n), 1e-10) << n;
        EXPECT_NEAR(algebraic_connectivity(line, 1e9), n, 1e-9);  // complete graph K_n
    }
    std::vector<Vector3d> two = {Vector3d(0, 0, 0), Vector3d(1, 0, 0), Vector3d(10, 0, 0),
                                 Vector3d(11, 0, 0)};
    EXPECT_NEAR(algebraic_connectivity(two, 1.0), 0.0, 1e-12);
}

TEST(Metrics, PhaseWindowsSeparationAndGlobals) {
    const PhaseParams a = table1(2, 4, Vector3d::UnitX());
    PhaseParams b = table1(-1, 6, Vector3d::UnitX());
    b.u_x = 2.0;
    std::vector<Frame> frames;
    // t = 0: two agents 0.3 m apart (start-up), later 3 m apart.
    for (int s = 0; s <= 4; ++s) {
        const double gap = s == 0 ? 0.3 : 3.0;
        Frame f = make_frame(s, Vector3d::Zero(), {Vector3d(0, 0, 0), Vector3d(0, gap, 0)},
                             Vector3d(s < 2 ? 1.0 : 2.5, 0, 0));
        frames.push_back(f);
    }
    const std::vector<PhaseWindow> phases = {{"A", 0.0, 2.0, a}, {"B", 2.0, 4.0, b}};
    MetricsOptions o;
    o.safety_distance = 1.0;
    const RunMetrics m = compute_metrics(frames, phases, o);
    ASSERT_EQ(m.phases.size(), 2u);
    EXPECT_EQ(m.phases[0].frames, 2);  // t = 0, 1 (t = 2 belongs to B)
    EXPECT_EQ(m.phases[1].frames, 3);  // t = 2, 3, 4
    EXPECT_DOUBLE_EQ(m.phases[0].min_separation, 0.3);
    EXPECT_EQ(m.phases[0].separation_violations, 1);
    EXPECT_DOUBLE_EQ(m.phases[1].min_separation, 3.0);
    EXPECT_DOUBLE_EQ(m.global.min_separation, 0.3);
    EXPECT_DOUBLE_EQ(m.global.min_separation_after_1s, 3.0);
    EXPECT_DOUBLE_EQ(m.global.max_speed, 2.5);
    EXPECT_DOUBLE_EQ(m.phases[0].max_speed_dev, 0.0);  // u_x = 1 in A
    EXPECT_DOUBLE_EQ(m.phases[1].max_speed_dev, 0.5);  // u_x = 2 in B
    EXPECT_DOUBLE_EQ(m.global.max_speed_dev, 0.5);
    Frame bad = frames[0];
    bad.velocity.pop_back();
    const std::vector<Frame> bad_frames = {bad};
    EXPECT_THROW((void)compute_metrics(bad_frames, phases, o), std::invalid_argument);
    const std::vector<PhaseWindow> backwards = {{"X", 5.0, 1.0, a}};
    EXPECT_THROW((void)compute_metrics(frames, backwards, o), std::invalid_argument);
}

TEST(Metrics, SphereUsesSingleAgentRadii) {
    PhaseParams p = table1(-1, 6, Vector3d::Zero());
    const std::vector<double> rho = {6.1, 6.2};
    const auto e = expected_radii(p, rho);
    ASSERT_EQ(e.size(), 1u);
    EXPECT_DOUBLE_EQ(e[0], 6.0);
}

}  // namespace
