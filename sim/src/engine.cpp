#include "swarm/sim/engine.hpp"

#include <cmath>
#include <string>

#include "swarm/common/error.hpp"
#include "swarm/plant/factory.hpp"
#include "swarm/sim/random.hpp"
#include "swarm/sim/state_hash.hpp"

namespace swarm::sim {

std::vector<plant::VehicleState> initial_states(const Scenario& scenario) {
    const auto& init = scenario.agents.init;
    const auto n = static_cast<std::size_t>(scenario.agents.count);
    Rng rng(derive_seed(scenario.init_seed(), 0x1417ULL));
    std::vector<plant::VehicleState> out;
    out.reserve(n);
    const double sep2 = init.min_separation * init.min_separation;
    constexpr int kMaxAttempts = 100000;
    for (std::size_t i = 0; i < n; ++i) {
        bool placed = false;
        for (int attempt = 0; attempt < kMaxAttempts && !placed; ++attempt) {
            Eigen::Vector3d p;
            for (int c = 0; c < 3; ++c) p[c] = rng.uniform(init.box_min[c], init.box_max[c]);
            placed = true;
            for (const auto& q : out) {
                if ((q.position - p).squaredNorm() < sep2) {
                    placed = false;
                    break;
                }
            }
            if (placed) {
                plant::VehicleState s;
                s.position = p;
                s.velocity = init.velocity;
                const double horizontal = std::hypot(init.velocity.x(), init.velocity.y());
                s.euler = Eigen::Vector3d(0.0, std::atan2(init.velocity.z(), horizontal),
                                          std::atan2(init.velocity.y(), init.velocity.x()));
                out.push_back(s);
            }
        }
        if (!placed) {
            throw ConfigError("agents.init: cannot place agent " + std::to_string(i) + " of " +
                              std::to_string(n) + " at least " +
                              std::to_string(init.min_separation) +
                              " m from the others inside the box; enlarge the box or reduce "
                              "agents.count or agents.init.min_separation");
        }
    }
    return out;
}

Schedule::Schedule(const Scenario& scenario)
    : dt_(scenario.time.dt), total_steps_(std::llround(scenario.time.duration / scenario.time.dt)) {
    for (const auto& p : scenario.phases) {
        start_.push_back(std::llround(p.t_start / dt_));
        u_x_.push_back(p.params.u_x);
    }
}

std::size_t Schedule::phase_at(std::int64_t k) const noexcept {
    std::size_t i = 0;
    while (i + 1 < start_.size() && k >= start_[i + 1]) ++i;
    return i;
}

bool Schedule::is_switch(std::int64_t k) const noexcept {
    for (std::size_t i = 1; i < start_.size(); ++i) {
        if (start_[i] == k) return true;
    }
    return false;
}

Eigen::Vector3d Schedule::formation_origin(std::int64_t k) const noexcept {
    // Sum of u_x * (steps in phase) * dt over the completed phases plus the current one, each
    // product formed from integers so both engines get the same rounding.
    double x = 0.0;
    for (std::size_t i = 0; i < start_.size(); ++i) {
        const std::int64_t begin = start_[i];
        const std::int64_t end = i + 1 < start_.size() ? start_[i + 1] : k;
        const std::int64_t steps = std::min(end, k) - begin;
        if (steps <= 0) break;
        x += u_x_[i] * (static_cast<double>(steps) * dt_);
    }
    return {x, 0.0, 0.0};
}

Engine::Engine(const Scenario& scenario, NeighbourSearch search)
    : Engine(scenario, initial_states(scenario), search) {}

Engine::Engine(const Scenario& scenario, std::vector<plant::VehicleState> initial,
               NeighbourSearch search)
    : scenario_(scenario), schedule_(scenario), search_(search) {
    vehicles_.reserve(initial.size());
    for (const auto& s : initial) vehicles_.push_back(plant::make_vehicle(scenario.vehicle, s));
    const std::size_t n = vehicles_.size();
    positions_.resize(n);
    px_.resize(n);
    py_.resize(n);
    pz_.resize(n);
    set_threads(1);
}

void Engine::set_threads(int threads) {
    if (threads < 1) throw ConfigError("threads: must be >= 1, got " + std::to_string(threads));
    const std::size_t n = vehicles_.size();
    workers_.assign(static_cast<std::size_t>(threads), Worker{});
    for (auto& w : workers_) {
        w.neighbours.reserve(n);
        w.indices.reserve(n);
    }
    pool_ = threads > 1 ? std::make_unique<StepPool>(threads) : nullptr;
}

void Engine::step() noexcept {
    if (done()) return;
    const std::size_t n = vehicles_.size();
    for (std::size_t i = 0; i < n; ++i) {
        const Eigen::Vector3d p = vehicles_[i]->state().position;
        positions_[i] = p;
        px_[i] = p.x();
        py_[i] = p.y();
        pz_[i] = p.z();
    }

    const double radius = scenario_.network.sensing_radius;
    if (!std::isinf(radius)) {
        if (search_ == NeighbourSearch::kKdTree) index_.rebuild(positions_);
        if (search_ == NeighbourSearch::kCellList) cells_.rebuild(positions_, radius);
    }

    phase_ = schedule_.phase_at(k_);
    ctx_.t = schedule_.time(k_);
    ctx_.dt = schedule_.dt();
    ctx_.origin = schedule_.formation_origin(k_);
    ctx_.params = scenario_.phases[phase_].params;
    kick_ = scenario_.perturbation.enabled && scenario_.perturbation.amplitude > 0.0 &&
            phase_ > 0 && schedule_.start_step(phase_) == k_;

    if (pool_) {
        pool_->run([](void* self, int t) { static_cast<Engine*>(self)->step_range(t); }, this);
    } else {
        step_range(0);
    }
    neighbour_count_ = 0;
    for (const auto& w : workers_) neighbour_count_ += w.neighbour_count;
    ++k_;
}

void Engine::step_range(int thread) noexcept {
    const std::size_t n = vehicles_.size();
    const auto parts = workers_.size();
    const auto t = static_cast<std::size_t>(thread);
    const std::size_t begin = n * t / parts;
    const std::size_t end = n * (t + 1) / parts;
    Worker& w = workers_[t];
    w.neighbour_count = 0;
    const double radius = scenario_.network.sensing_radius;
    const bool everyone = std::isinf(radius);
    StepContext ctx = ctx_;
    for (std::size_t i = begin; i < end; ++i) {
        w.neighbours.clear();
        if (everyone) {
            w.neighbours.append(px_.data(), py_.data(), pz_.data(), 0, i);
            w.neighbours.append(px_.data(), py_.data(), pz_.data(), i + 1, n);
        } else {
            switch (search_) {
                case NeighbourSearch::kCellList:
                    cells_.radius_query(positions_[i], radius, w.indices);
                    break;
                case NeighbourSearch::kKdTree:
                    index_.radius_query(positions_[i], radius, w.indices);
                    break;
                case NeighbourSearch::kBruteForce:
                    guidance::brute_force_radius(positions_, positions_[i], radius, w.indices);
                    break;
            }
            for (const std::size_t j : w.indices) {  // ascending id
                if (j != i) w.neighbours.push_back(positions_[j]);
            }
        }
        w.neighbour_count += w.neighbours.size();
        ctx.kick =
            kick_
                ? Eigen::Vector3d(switch_perturbation(scenario_.seed, static_cast<std::uint32_t>(i),
                                                      phase_, scenario_.perturbation.amplitude) /
                                  ctx.dt)
                : Eigen::Vector3d::Zero();
        (void)step_agent(*vehicles_[i], w.neighbours.view(), ctx);
    }
}

void Stepper::snapshot(guidance::Frame& frame) const {
    const std::size_t n = size();
    frame.t = time();
    frame.origin = formation_origin();
    frame.ids.resize(n);
    frame.position.resize(n);
    frame.velocity.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        const auto s = vehicle(i).state();
        frame.ids[i] = static_cast<std::uint32_t>(i);
        frame.position[i] = s.position;
        frame.velocity[i] = s.velocity;
    }
}

RunOutput run(Stepper& engine, const Scenario& scenario, const RunHooks& hooks) {
    RunOutput out;
    const auto every =
        std::max<std::int64_t>(1, std::llround(scenario.time.output_interval / scenario.time.dt));
    const bool has_telemetry = engine.size() > 0 && !engine.vehicle(0).telemetry_names().empty();
    if (has_telemetry) out.telemetry_names = engine.vehicle(0).telemetry_names();
    const auto total = engine.total_steps();
    StateHash hash;
    const auto hash_states = [&] {
        const auto k = static_cast<std::uint64_t>(engine.step_index());
        for (std::size_t i = 0; i < engine.size(); ++i) {
            hash.add(static_cast<std::uint32_t>(i), k, engine.vehicle(i).state());
        }
    };
    out.frames.reserve(static_cast<std::size_t>(std::min<std::int64_t>(total / every + 2, 100000)));

    auto record = [&] {
        out.frames.emplace_back();
        engine.snapshot(out.frames.back());
        if (has_telemetry) {
            auto& rows = out.telemetry.emplace_back(engine.size());
            for (std::size_t i = 0; i < engine.size(); ++i) engine.vehicle(i).telemetry(rows[i]);
        }
    };
    hash_states();
    while (!engine.done()) {
        if (engine.step_index() % every == 0) record();
        if (hooks.stop && hooks.stop()) {
            out.interrupted = true;
            break;
        }
        engine.step();
        hash_states();
        if (hooks.progress && engine.step_index() % hooks.progress_interval_steps == 0) {
            hooks.progress(static_cast<double>(engine.step_index()) / static_cast<double>(total),
                           engine.time());
        }
    }
    if (!out.interrupted && (out.frames.empty() || out.frames.back().t < engine.time())) record();
    for (std::size_t i = 0; i < engine.size(); ++i) {
        out.vehicle_statistics.push_back(engine.vehicle(i).statistics());
    }
    out.state_hash = hash.value();
    out.state_count = hash.count();
    out.state_hash_hex = hash.hex();
    return out;
}

}  // namespace swarm::sim
