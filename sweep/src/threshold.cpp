#include "swarm/sweep/threshold.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>

#include "swarm/common/error.hpp"

namespace swarm::sweep {

double ThresholdGrid::value(std::size_t i) const noexcept {
    const double v = from + static_cast<double>(i) * step;
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.12g", v);
    return std::strtod(buf, nullptr);
}

ThresholdResult find_thresholds(const ThresholdGrid& grid, const ThresholdEval& eval) {
    if (!(grid.step > 0) || !std::isfinite(grid.step) || !std::isfinite(grid.from) ||
        !std::isfinite(grid.value(grid.n))) {
        throw ConfigError("threshold search: step must be > 0 and the grid finite");
    }
    if (grid.stride == 0) throw ConfigError("threshold search: coarse stride must be >= 1");

    std::map<std::size_t, bool> known;
    ThresholdResult res;
    auto run = [&](std::vector<std::size_t> want) {
        std::sort(want.begin(), want.end());
        want.erase(std::unique(want.begin(), want.end()), want.end());
        want.erase(std::remove_if(want.begin(), want.end(),
                                  [&](std::size_t i) { return known.contains(i); }),
                   want.end());
        if (want.empty()) return false;
        const auto out = eval(want);
        if (out.size() != want.size()) {
            throw ConfigError("threshold search: " + std::to_string(out.size()) + " outcomes for " +
                              std::to_string(want.size()) + " points");
        }
        for (std::size_t k = 0; k < want.size(); ++k) known[want[k]] = out[k];
        ++res.batches;
        return true;
    };

    // 1. Coarse scan.
    std::vector<std::size_t> coarse;
    for (std::size_t i = 0; i <= grid.n; i += grid.stride) coarse.push_back(i);
    if (coarse.back() != grid.n) coarse.push_back(grid.n);
    run(coarse);

    // 2. Fine scans around every interval of differing neighbours whose ends are more than one
    // step apart, one coarse interval beyond on each side; repeat until nothing new is asked.
    for (;;) {
        std::vector<std::size_t> want;
        for (auto it = known.begin(); std::next(it) != known.end(); ++it) {
            const auto nx = std::next(it);
            if (it->second == nx->second) continue;
            const std::size_t lo = it->first >= grid.stride ? it->first - grid.stride : 0;
            const std::size_t hi = std::min(grid.n, nx->first + grid.stride);
            for (std::size_t i = lo; i <= hi; ++i) want.push_back(i);
        }
        if (!run(want)) break;
    }

    // 3. Flips between neighbouring evaluated points.
    for (const auto& [i, ok] : known) res.points.emplace_back(i, ok);
    for (std::size_t k = 0; k + 1 < res.points.size(); ++k) {
        const auto& [a, oa] = res.points[k];
        const auto& [b, ob] = res.points[k + 1];
        if (oa != ob) res.flips.push_back({a, b, oa, ob});
    }
    for (const auto& [i, ok] : res.points) {
        if (!ok) {
            res.first_failure = i;
            break;
        }
    }
    if (!res.points.empty() && !res.points.back().second) {
        std::size_t k = res.points.size() - 1;
        while (k > 0 && !res.points[k - 1].second) --k;
        res.last_success_to_failure = res.points[k].first;
    }
    return res;
}

}  // namespace swarm::sweep
