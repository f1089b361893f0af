// `swarm check`: the analysis of every phase of a scenario, without running it.
#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "swarm/app/command.hpp"
#include "swarm/common/error.hpp"
#include "swarm/guidance/analysis.hpp"
#include "swarm/plant/airframe.hpp"
#include "swarm/sim/scenario.hpp"

namespace {

struct CheckOptions {
    std::string scenario;
    std::vector<std::string> overrides;
    bool schema = false;
};

std::string num(double v, const char* f = "{:.4g}") {
    if (std::isnan(v)) return "n/a";
    if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
    return fmt::format(fmt::runtime(f), v);
}

const char* regime_name(swarm::guidance::Regime r) {
    switch (r) {
        case swarm::guidance::Regime::kSingleRing:
            return "single ring (only d = 0 stable)";
        case swarm::guidance::Regime::kHysteresis:
            return "hysteresis (d = 0 and the double ring both stable)";
        case swarm::guidance::Regime::kDoubleRing:
            return "double ring (d = 0 unstable)";
    }
    return "?";
}

std::string plane_name(const Eigen::Vector3d& k) {
    if (k.norm() == 0.0) return "sphere (k = 0)";
    if (k.isApprox(Eigen::Vector3d::UnitX() * k.norm())) return "ring in the y-z plane";
    if (k.isApprox(Eigen::Vector3d::UnitY() * k.norm())) return "ring in the x-z plane";
    if (k.isApprox(Eigen::Vector3d::UnitZ() * k.norm())) return "ring in the x-y plane";
    return fmt::format("ring in the plane normal to ({:g}, {:g}, {:g})", k[0], k[1], k[2]);
}

// Share of agents spread uniformly on a sphere (or a ring) of radius rho that lie within
// distance R of one of them: the spherical cap R^2 / (4 rho^2), the arc 2 asin(R / 2 rho) / pi.
double share_within(double R, double rho, bool sphere) {
    if (!(rho > 0.0) || R >= 2.0 * rho) return 1.0;
    return sphere ? R * R / (4.0 * rho * rho) : 2.0 * std::asin(R / (2.0 * rho)) / M_PI;
}

template <class Warn>
void print_interest(const swarm::sim::Scenario& s, Warn&& warn) {
    using namespace swarm;
    const auto& im = s.network.interest;
    std::printf("\ninterest management: %s\n", im.enabled ? "on" : "off");
    if (!im.enabled) return;
    const sim::InterestTiming t = sim::interest_timing(s);
    const double dt = 1.0 / s.network.state_rate_hz;
    const double R = s.network.sensing_radius;
    std::printf(
        "  beacons every %lld steps (%g Hz), used %lld steps (%g s) after their step: the "
        "interest set lags the positions by at most %g s\n",
        static_cast<long long>(t.beacon_period), im.beacon_rate_hz,
        static_cast<long long>(t.discovery_delay), static_cast<double>(t.discovery_delay) * dt,
        t.staleness(dt));
    std::printf("  margin %g m (%s), full-rate states within %s m, kept up to %s m\n", t.margin,
                im.margin < 0.0 ? "auto: 2 max_speed_dev (lag + latency + jitter)" : "explicit",
                num(R + t.margin).c_str(), num(R + t.margin + im.hysteresis).c_str());
    if (!std::isfinite(R)) {
        warn("interest management with an infinite sensing radius: every agent is of interest");
        return;
    }
    if (im.margin >= 0.0 && std::isfinite(s.constraints.max_speed_dev) &&
        t.margin < sim::interest_auto_margin(s)) {
        warn(fmt::format(
            "margin {:g} m < {:.4g} m: two agents closing at 2 max_speed_dev can come within "
            "the sensing radius before each is in the other's interest set",
            t.margin, sim::interest_auto_margin(s)));
    }
    const auto n = static_cast<double>(std::max(1, s.agents.count));
    for (const auto& ph : s.phases) {
        double rho = 0.0;
        for (const auto& e : guidance::radial_equilibria(ph.params)) {
            if (e.stable) rho = std::max(rho, e.radius);
        }
        const bool sphere = ph.params.k.norm() == 0.0;
        std::printf(
            "  phase %s: %d agents spread on a %s of radius %.3g m (outermost single-agent "
            "equilibrium): about %.1f neighbours within R, %.1f within R + margin\n",
            ph.name.c_str(), s.agents.count, sphere ? "sphere" : "ring", rho,
            (n - 1.0) * share_within(R, rho, sphere),
            (n - 1.0) * share_within(R + t.margin, rho, sphere));
    }
}

int run_check(const CheckOptions& o) {
    using namespace swarm;
    if (o.schema) {
        std::fputs(sim::schema_markdown().c_str(), stdout);
        return kExitOk;
    }
    if (o.scenario.empty()) throw ConfigError("check: a SCENARIO file is required (or --schema)");
    const sim::Scenario s = sim::load_scenario(o.scenario, o.overrides);
    const auto n = static_cast<std::size_t>(s.agents.count);
    // The airframe is part of the scenario: a bad one is a bad scenario (exit 2), found here
    // rather than when a run starts.
    if (s.vehicle.model != "pointmass" || !s.vehicle.airframe.empty()) {
        const std::string file =
            s.vehicle.airframe.empty() ? plant::default_airframe_path() : s.vehicle.airframe;
        const auto af = plant::load_airframe(file);
        std::printf("airframe %s (%s)\n", af.name.c_str(), file.c_str());
    }
    int warnings = 0;
    auto warn = [&](const std::string& text) {
        std::printf("  WARN %s\n", text.c_str());
        ++warnings;
    };

    std::printf("scenario %s (%s): %zu agents, %s, dt %g s, duration %g s, sensing radius %s m\n",
                s.name.c_str(), o.scenario.c_str(), n, s.vehicle.model.c_str(), s.time.dt,
                s.time.duration, num(s.network.sensing_radius).c_str());
    std::printf(
        "constraints: |xdot - u_c| <= %s m/s, |x_ij| >= %s m; perturbation at switches: "
        "%s\n",
        num(s.constraints.max_speed_dev).c_str(), num(s.constraints.min_separation).c_str(),
        s.perturbation.enabled ? fmt::format("{:g} m", s.perturbation.amplitude).c_str() : "off");

    guidance::BoundLimits limits;
    limits.max_speed_dev = s.constraints.max_speed_dev;
    limits.min_separation = s.constraints.min_separation;
    const bool have_speed_limit = std::isfinite(limits.max_speed_dev);
    const bool have_sep = limits.min_separation > 0.0;

    for (std::size_t i = 0; i < s.phases.size(); ++i) {
        const auto& ph = s.phases[i];
        const auto& p = ph.params;
        if (ph.t_start >= s.time.duration && i > 0) {
            std::printf("\nphase %s starts at %g s, after the end of the run: skipped\n",
                        ph.name.c_str(), ph.t_start);
            continue;
        }
        std::printf("\nphase %s  [%g, %g) s  %s\n", ph.name.c_str(), ph.t_start, s.phase_end(i),
                    plane_name(p.k).c_str());
        std::printf(
            "  mu %g  r %g m  C_r %g  L_r %g m  C_h %g  C_e %g  L_e %g  k (%g, %g, %g)  "
            "u_x %g m/s\n",
            p.mu, p.r, p.c_r, p.l_r, p.c_h, p.c_e, p.l_e, p.k[0], p.k[1], p.k[2], p.u_x);

        const auto bif = guidance::classify_bifurcation(p);
        std::printf("  pitchfork: mu_c = C_h L_e / (2 C_e) = %s, %s (L_e %s 2)",
                    num(bif.mu_c).c_str(), bif.subcritical ? "subcritical" : "supercritical",
                    bif.subcritical ? ">" : "<=");
        if (bif.subcritical) {
            std::printf(", saddle-node at mu_sn = %s (|d| = %s m)", num(bif.mu_sn).c_str(),
                        num(bif.d_sn).c_str());
        }
        std::printf("\n  regime at mu = %g: %s\n", p.mu, regime_name(bif.regime));

        std::printf("  radial equilibria (single agent, sigma = 0):\n");
        std::printf("    %10s %10s %12s  %s\n", "d [m]", "radius [m]", "U'' [1/s]", "stability");
        for (const auto& e : guidance::radial_equilibria(p)) {
            std::printf("    %10.4f %10.4f %12.4g  %s\n", e.d, e.radius, e.curvature,
                        e.stable ? "stable" : "unstable");
        }
        if (p.k.norm() > 0.0) {
            for (const auto& e : guidance::radial_equilibria(p)) {
                if (!e.stable) continue;
                const double rr = guidance::uniform_ring_radius(p, n, e.d);
                std::printf(
                    "  uniform ring of all %zu agents from d = %+.3f: radius %s m%s\n", n, e.d,
                    num(rr).c_str(),
                    std::isnan(rr)
                        ? ""
                        : fmt::format(" (shift {:+.3f} m by repulsion)", rr - e.radius).c_str());
                if (std::isnan(rr)) {
                    warn(
                        fmt::format("no uniform {}-ring balance from d = {:+.3f}: the repulsion "
                                    "is stronger than the steering can hold",
                                    n, e.d));
                }
            }
        }
        // Double ring: the split between the rings is set by the initial conditions, so show
        // the force-balanced radii of every split (what the metrics expect for that split).
        std::vector<double> stable_d;
        for (const auto& e : guidance::radial_equilibria(p)) {
            if (e.stable && e.d != 0.0) stable_d.push_back(e.d);
        }
        if (p.k.norm() > 0.0 && stable_d.size() == 2 && n >= 2) {
            std::printf("  double ring, force-balanced radii per split (inner + outer agents):\n");
            const std::size_t step = n <= 12 ? 1 : n / 10;
            for (std::size_t inner = 1; inner < n; inner += step) {
                const std::size_t counts[2] = {inner, n - inner};
                const auto rr = guidance::concentric_ring_radii(p, counts, stable_d);
                std::printf("    %3zu + %-3zu  %s m, %s m\n", inner, n - inner, num(rr[0]).c_str(),
                            num(rr[1]).c_str());
            }
        }

        const auto b = guidance::compute_bounds(p, limits);
        std::printf("  bounds on the velocity [m/s]            analytic   numerical\n");
        std::printf("    Eq. 9   hyperbolic |v^S,h|max = C_h   %9s   %9s (in-plane sup |U'|)\n",
                    num(b.eq9_hyperbolic).c_str(), num(b.radial_numeric).c_str());
        std::printf("    Eq. 11  exponential (with |mu|)       %9s\n",
                    num(b.eq11_exponential).c_str());
        std::printf(
            "    Eq. 32  |grad U^S|max = 2 C_h         %9s   %9s (limit along k: %s; at "
            "x_n = (%.2f, %.2f, %.2f))\n",
            num(b.eq32_analytic).c_str(), num(b.eq32_numeric).c_str(), num(b.eq32_limit).c_str(),
            b.eq32_argmax[0], b.eq32_argmax[1], b.eq32_argmax[2]);
        if (have_sep) {
            std::printf(
                "    Eq. 13  one pair at |x_ij|min = %-5g   %9s   %9s (3 in a plane), %s "
                "(6 on a cap)\n",
                limits.min_separation, num(b.eq13_pair).c_str(), num(b.repulsion_planar3).c_str(),
                num(b.repulsion_cap6).c_str());
        }
        if (have_speed_limit) {
            std::printf("    Eq. 33  repulsion allowance           %9s\n",
                        num(b.eq33_allowed).c_str());
            if (have_sep) {
                std::printf("    Eq. 34  C_r meeting Eq. 33 [m^2/s]    %9s   (scenario: %g)\n",
                            num(b.eq34_c_r).c_str(), p.c_r);
            }
        }
        if (have_sep) {
            std::printf(
                "    total  2 C_h + Eq. 13                 %9s   %9s (numerical Eq. 32 + "
                "Eq. 13)\n",
                num(b.total_analytic).c_str(), num(b.total_numeric).c_str());
        }

        if (!b.eq32_holds) {
            warn(
                fmt::format("Eq. 32 violated: sup |grad U^S| = {:.4g} m/s > 2 C_h = {:.4g} m/s "
                            "(the exponential term adds to the hyperbolic one; errata item 5)",
                            b.eq32_numeric, b.eq32_analytic));
        }
        if (std::abs(p.k.norm() - 1.0) > 1e-12 && p.k.norm() > 0.0) {
            warn(fmt::format("|k| = {:.4g}: Eq. 32 assumes |k| = 1", p.k.norm()));
        }
        if (have_speed_limit && have_sep) {
            if (b.total_numeric > limits.max_speed_dev) {
                warn(fmt::format(
                    "speed limit cannot be guaranteed: steering sup {:.4g} + pair "
                    "repulsion {:.4g} = {:.4g} m/s > {:.4g} m/s",
                    b.eq32_numeric, b.eq13_pair, b.total_numeric, limits.max_speed_dev));
            }
            if (p.c_r > b.eq34_c_r * (1.0 + 1e-9)) {
                warn(
                    fmt::format("C_r = {:g} exceeds Eq. 34's {:.4g} m^2/s: one pair at "
                                "{:g} m already exceeds the Eq. 33 allowance {:.4g} m/s "
                                "(errata item 6)",
                                p.c_r, b.eq34_c_r, limits.min_separation, b.eq33_allowed));
            }
            if (b.eq32_analytic + b.repulsion_planar3 > limits.max_speed_dev) {
                warn(
                    fmt::format("three neighbours at {:g} m give {:.4g} m/s repulsion: with "
                                "2 C_h the total {:.4g} m/s exceeds {:.4g} m/s (Eq. 13 bounds "
                                "one pair only; errata item 6)",
                                limits.min_separation, b.repulsion_planar3,
                                b.eq32_analytic + b.repulsion_planar3, limits.max_speed_dev));
            }
        }
        if (bif.regime == guidance::Regime::kHysteresis) {
            warn(
                "mu is in the hysteresis interval (mu_sn, mu_c): whether a double ring forms "
                "depends on where the agents come from (errata item 3)");
        }
        if (i > 0 && (p.k - s.phases[i - 1].params.k).norm() > 0.0 && !s.perturbation.enabled) {
            warn(
                "k changes at this switch but the perturbation is off: the old ring plane is "
                "invariant and the switch may never happen (errata item 8)");
        }
    }
    print_interest(s, warn);
    std::printf("\n%d warning%s\n", warnings, warnings == 1 ? "" : "s");
    return kExitOk;
}

const swarm::app::CommandRegistrar kRegisterCheck{
    "check", "Analyse a scenario without running it: equilibria, bifurcation, bounds (Eqs. 9-34)",
    [](CLI::App& cmd) {
        auto o = std::make_shared<CheckOptions>();
        cmd.add_option("scenario", o->scenario, "Scenario YAML file")->check(CLI::ExistingFile);
        cmd.add_option("--set", o->overrides,
                       "Override a scenario field, validated like the file: FIELD=VALUE "
                       "(repeatable), e.g. --set phases[0].mu=0.5")
            ->allow_extra_args(false);
        cmd.add_flag("--schema", o->schema,
                     "Print the scenario schema (every field with type, unit, default and "
                     "allowed range) as a Markdown table and exit");
        cmd.footer(
            "For every phase: the pitchfork's mu_c and whether it is sub- or supercritical, the "
            "single-agent radial equilibria with their stability, the radius of a uniform ring "
            "of all agents (force balance with the repulsion), the radii the metrics expect, and "
            "the analytic velocity bounds of Eqs. 9, 11, 13, 32, 33, 34 next to numerical "
            "values. WARN lines mark a bound that is violated or a constraint that cannot be "
            "guaranteed.\nExit codes: 0 analysed (warnings included), 2 bad scenario.");
        return [o] { return run_check(*o); };
    }};

}  // namespace
