#include "swarm/recorder/resample.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>

#include "swarm/common/error.hpp"

namespace swarm::recorder {

ResampleResult resample(std::vector<StateSample> samples, double dt, bool align) {
    ResampleOptions o;
    o.dt = dt;
    o.align = align;
    return resample(std::move(samples), o);
}

ResampleResult resample(std::vector<StateSample> samples, const ResampleOptions& o) {
    if (samples.empty()) throw ConfigError("no agent states to analyse (topic swarm_state empty)");
    std::map<std::uint32_t, std::vector<StateSample>> per_agent;
    for (auto& s : samples) per_agent[s.id].push_back(s);

    ResampleResult out;
    out.agents = per_agent.size();
    std::vector<double> spacings;
    // Common span (every agent present) and union span (any agent present).
    constexpr double kInf = std::numeric_limits<double>::infinity();
    double t_begin = -kInf, t_end = kInf;
    double u_begin = kInf, u_end = -kInf;
    for (auto& [id, v] : per_agent) {
        std::stable_sort(v.begin(), v.end(),
                         [](const StateSample& a, const StateSample& b) { return a.t < b.t; });
        v.erase(std::unique(v.begin(), v.end(),
                            [](const StateSample& a, const StateSample& b) {
                                return std::abs(a.t - b.t) < 1e-9;
                            }),
                v.end());
        out.samples += v.size();
        for (std::size_t i = 1; i < v.size(); ++i) {
            spacings.push_back(v[i].t - v[i - 1].t);
            out.max_gap_s = std::max(out.max_gap_s, v[i].t - v[i - 1].t);
        }
        t_begin = std::max(t_begin, v.front().t);
        t_end = std::min(t_end, v.back().t);
        u_begin = std::min(u_begin, v.front().t);
        u_end = std::max(u_end, v.back().t);
    }
    if (o.partial) {
        t_begin = u_begin;
        t_end = u_end;
    } else if (t_end < t_begin - 1e-9) {
        throw ConfigError("the agents' recorded time spans do not overlap (no common frame)");
    } else if (o.hold_s > 0.0) {
        // The earliest last sample, extended by the hold, but no later than any sample exists.
        t_end = std::min(t_end + o.hold_s, u_end);
    }
    double dt = o.dt;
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

    // The grid's size is checked in double before any integer conversion or allocation: a
    // span of 1e7 s or a dt of 1e-9 s must be an error, not an overflow or std::bad_alloc.
    const double k_first_d = o.align ? std::ceil(t_begin / dt - 1e-6) : 0.0;
    const double k_last_d =
        o.align ? std::floor(t_end / dt + 1e-6) : std::floor((t_end - t_begin) / dt + 1e-6);
    const double values = (k_last_d - k_first_d + 1.0) * static_cast<double>(out.agents);
    if (!std::isfinite(values) || values > kMaxGridValues) {
        char buf[256];
        std::snprintf(buf, sizeof buf,
                      "the frame grid [%g, %g] s at dt = %g s for %zu agents is %.3g agent-frames, "
                      "more than the limit of %.3g (a larger dt, or states with absurd times)",
                      t_begin, t_end, dt, out.agents, values, kMaxGridValues);
        throw ConfigError(buf);
    }
    const auto k_first = static_cast<std::int64_t>(k_first_d);
    const auto k_last = static_cast<std::int64_t>(k_last_d);
    if (o.align) {
        if (k_last < k_first) {
            throw ConfigError("the agents' common time span is shorter than one grid step");
        }
    }
    const auto n_frames = static_cast<std::size_t>(k_last - k_first + 1);
    out.frames.resize(n_frames);
    std::vector<bool> t_fixed(n_frames, false);
    for (std::size_t i = 0; i < n_frames; ++i) {
        auto& f = out.frames[i];
        const double k = static_cast<double>(k_first + static_cast<std::int64_t>(i));
        f.t = o.align ? k * dt : t_begin + k * dt;
        f.ids.reserve(out.agents);
        f.position.reserve(out.agents);
        f.velocity.reserve(out.agents);
    }
    for (const auto& [id, v] : per_agent) {
        const auto end = o.end_at.find(id);
        const double end_t = end == o.end_at.end() ? kInf : end->second;
        std::size_t j = 0;  // v[j].t <= t < v[j+1].t, advanced monotonically
        for (std::size_t i = 0; i < n_frames; ++i) {
            auto& f = out.frames[i];
            while (j + 1 < v.size() && v[j + 1].t <= f.t + 1e-9) ++j;
            const bool on_sample = std::abs(v[j].t - f.t) < 1e-9;
            // Full mode: past the last sample (within the hold) the last sample is held.
            bool hold = !on_sample && j + 1 >= v.size();
            if (o.partial && !on_sample) {
                const bool before = f.t < v.front().t;
                const bool bridged = j + 1 < v.size() && v[j + 1].t - v[j].t <= o.max_gap_s;
                hold =
                    !before && !bridged && f.t - v[j].t <= o.hold_s + 1e-9 && f.t <= end_t + 1e-9;
                if (before || (!bridged && !hold)) continue;  // not present around t
            }
            f.ids.push_back(id);
            if (on_sample || hold) {
                if (hold) ++out.held;
                // A grid point on a sample takes the sample's own time (bit for bit what the
                // engine wrote, e.g. 30 * 0.01 rather than 3 * 0.1), from the first agent that
                // has one.
                if (on_sample && !t_fixed[i]) {
                    f.t = v[j].t;
                    t_fixed[i] = true;
                }
                // A held state is advanced by its own velocity (the agent flew on; the
                // formation moves at metres per second, a frozen position would lag it).
                const double ahead = hold ? f.t - v[j].t : 0.0;
                f.position.push_back(v[j].position + ahead * v[j].velocity);
                f.velocity.push_back(v[j].velocity);
                continue;
            }
            const double a = (f.t - v[j].t) / (v[j + 1].t - v[j].t);
            f.position.push_back((1.0 - a) * v[j].position + a * v[j + 1].position);
            f.velocity.push_back((1.0 - a) * v[j].velocity + a * v[j + 1].velocity);
            ++out.interpolated;
        }
    }
    if (o.partial) {
        std::erase_if(out.frames, [](const guidance::Frame& f) { return f.ids.empty(); });
    }
    return out;
}

}  // namespace swarm::recorder
