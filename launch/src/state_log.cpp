#include "swarm/launch/state_log.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>

#include "swarm/common/error.hpp"

namespace swarm::launch {

void StateLog::add(const msg::AgentState& s, std::int64_t reception_ns) {
    auto& steps = by_agent_[s.id];
    if (steps.emplace(s.step, Rec{s, reception_ns}).second) ++samples_;
}

std::map<std::uint32_t, std::size_t> StateLog::per_agent() const {
    std::map<std::uint32_t, std::size_t> out;
    for (const auto& [id, steps] : by_agent_) out[id] = steps.size();
    return out;
}

std::vector<guidance::Frame> StateLog::frames(
    double dt, double interval, double duration, double max_gap,
    const std::function<Eigen::Vector3d(double)>& origin) const {
    std::vector<guidance::Frame> out;
    const auto n = static_cast<std::int64_t>(std::floor(duration / interval + 1e-9));
    const auto v3 = [](const msg::Vec3& a) { return Eigen::Vector3d(a[0], a[1], a[2]); };
    for (std::int64_t f = 0; f <= n; ++f) {
        guidance::Frame fr;
        fr.t = static_cast<double>(f) * interval;
        fr.origin = origin(fr.t);
        const auto step = static_cast<std::uint64_t>(std::llround(fr.t / dt));
        for (const auto& [id, steps] : by_agent_) {
            auto hi = steps.lower_bound(step);
            Eigen::Vector3d p, v;
            if (hi != steps.end() && hi->first == step) {
                p = v3(hi->second.s.position);
                v = v3(hi->second.s.velocity);
            } else {
                if (hi == steps.end() || hi == steps.begin()) continue;
                auto lo = std::prev(hi);
                const double gap = static_cast<double>(hi->first - lo->first) * dt;
                if (gap > max_gap) continue;
                const double w = static_cast<double>(step - lo->first) /
                                 static_cast<double>(hi->first - lo->first);
                p = (1 - w) * v3(lo->second.s.position) + w * v3(hi->second.s.position);
                v = (1 - w) * v3(lo->second.s.velocity) + w * v3(hi->second.s.velocity);
            }
            fr.ids.push_back(id);
            fr.position.push_back(p);
            fr.velocity.push_back(v);
        }
        out.push_back(std::move(fr));
    }
    return out;
}

void StateLog::write_csv(const std::filesystem::path& file) const {
    std::ofstream out(file);
    if (!out) throw RuntimeError(file.string() + ": cannot write");
    out << "t,id,step,seq,phase,neighbours,x,y,z,vx,vy,vz,reception_ns\n";
    char buf[512];
    for (const auto& [id, steps] : by_agent_) {
        for (const auto& [step, r] : steps) {
            const auto& s = r.s;
            std::snprintf(buf, sizeof buf,
                          "%.17g,%u,%llu,%llu,%u,%u,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%lld\n",
                          s.t, s.id, static_cast<unsigned long long>(s.step),
                          static_cast<unsigned long long>(s.seq), s.phase, s.neighbours,
                          s.position[0], s.position[1], s.position[2], s.velocity[0], s.velocity[1],
                          s.velocity[2], static_cast<long long>(r.reception_ns));
            out << buf;
        }
    }
    if (!out) throw RuntimeError(file.string() + ": write failed");
}

}  // namespace swarm::launch
