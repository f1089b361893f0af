#include "swarm/recorder/resample.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "swarm/common/error.hpp"

namespace swarm::recorder {

ResampleResult resample(std::vector<StateSample> samples, double dt) {
    if (samples.empty()) throw ConfigError("no agent states to analyse (topic swarm_state empty)");
    std::map<std::uint32_t, std::vector<StateSample>> per_agent;
    for (auto& s : samples) per_agent[s.id].push_back(s);

    ResampleResult out;
    out.agents = per_agent.size();
    std::vector<double> spacings;
    double t_begin = -INFINITY;
    double t_end = INFINITY;
    for (auto& [id, v] : per_agent) {
        std::stable_sort(v.begin(), v.end(),
                         [](const StateSample& a, const StateSample& b) { return a.t < b.t; });
        v.erase(std::unique(v.begin(), v.end(),
                            [](const StateSample& a, const StateSample& b) {
                                return std::abs(a.t - b.t) < 1e-9;
                            }),
                v.end());
        for (std::size_t i = 1; i < v.size(); ++i) {
            spacings.push_back(v[i].t - v[i - 1].t);
            out.max_gap_s = std::max(out.max_gap_s, v[i].t - v[i - 1].t);
        }
        t_begin = std::max(t_begin, v.front().t);
        t_end = std::min(t_end, v.back().t);
    }
    if (t_end < t_begin - 1e-9) {
        throw ConfigError("the agents' recorded time spans do not overlap (no common frame)");
    }
    if (!(dt > 0.0)) {
        if (spacings.empty()) {
            dt = 1.0;  // one sample per agent: a single frame
        } else {
            std::nth_element(spacings.begin(), spacings.begin() + spacings.size() / 2,
                             spacings.end());
            dt = spacings[spacings.size() / 2];
        }
    }
    out.dt = dt;

    const auto n_frames = static_cast<std::size_t>(std::floor((t_end - t_begin) / dt + 1e-6)) + 1;
    out.frames.resize(n_frames);
    for (std::size_t k = 0; k < n_frames; ++k) {
        auto& f = out.frames[k];
        f.t = t_begin + static_cast<double>(k) * dt;
        f.ids.reserve(out.agents);
        f.position.reserve(out.agents);
        f.velocity.reserve(out.agents);
    }
    for (const auto& [id, v] : per_agent) {
        std::size_t j = 0;  // v[j].t <= t < v[j+1].t, advanced monotonically
        for (auto& f : out.frames) {
            while (j + 1 < v.size() && v[j + 1].t <= f.t + 1e-9) ++j;
            f.ids.push_back(id);
            if (std::abs(v[j].t - f.t) < 1e-9 || j + 1 >= v.size()) {
                f.position.push_back(v[j].position);
                f.velocity.push_back(v[j].velocity);
                continue;
            }
            const double a = (f.t - v[j].t) / (v[j + 1].t - v[j].t);
            f.position.push_back((1.0 - a) * v[j].position + a * v[j + 1].position);
            f.velocity.push_back((1.0 - a) * v[j].velocity + a * v[j + 1].velocity);
            ++out.interpolated;
        }
    }
    return out;
}

}  // namespace swarm::recorder
