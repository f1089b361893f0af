#pragma once
// Threshold search over one scalar parameter (issue 19): where does a run's outcome flip?
//
// The parameter lives on the grid x_i = from + i * step, i = 0..n (step: the resolution asked,
// e.g. one control period of 0.02 s for a latency). Near a threshold the outcome need not be
// monotone (a seed can fail at one latency and succeed at a larger one), so this is not a
// bisection:
//   1. coarse scan: every `stride`-th grid point (and the last);
//   2. around every coarse interval whose ends differ, a fine scan of every grid point from one
//      coarse interval below to one coarse interval above it (clipped to the grid); repeated
//      while the fine scan finds differing ends at its own border;
//   3. every pair of neighbouring evaluated points (in grid order) with different outcomes is a
//      flip. A flip between fine neighbours is resolved to one step; between coarse points it
//      cannot remain (step 2 scans every such interval).
// What this cannot see: a window of the other outcome that lies strictly inside a coarse
// interval whose ends agree and is more than one coarse interval away from any flip.

#include <cstddef>
#include <functional>
#include <optional>
#include <vector>

namespace swarm::sweep {

struct ThresholdGrid {
    double from = 0.0;       ///< first value of the parameter
    double step = 0.02;      ///< resolution (> 0)
    std::size_t n = 0;       ///< last grid index: values from .. from + n step
    std::size_t stride = 5;  ///< coarse scan: every stride-th grid index (>= 1)
    /// Value of grid index i: from + i * step rounded to 12 significant digits (so that 7 x
    /// 0.02 is 0.14, not 0.14000000000000001), the same for every caller.
    [[nodiscard]] double value(std::size_t i) const noexcept;
};

/// A change of outcome between neighbouring evaluated grid points lo < hi.
struct Flip {
    std::size_t lo = 0, hi = 0;  ///< grid indices (hi - lo == 1 when resolved)
    bool outcome_lo = false;     ///< outcome at lo (true: success)
    bool outcome_hi = false;
};

struct ThresholdResult {
    /// Every evaluated point, ascending grid index: (index, outcome).
    std::vector<std::pair<std::size_t, bool>> points;
    std::vector<Flip> flips;  ///< ascending
    /// Lowest grid index with a failure (outcome false), if any.
    std::optional<std::size_t> first_failure;
    /// Lowest grid index from which every evaluated point fails (the "last" threshold).
    std::optional<std::size_t> last_success_to_failure;
    std::size_t batches = 0;  ///< evaluation rounds (coarse + fine)
};

/// Evaluates the outcomes of a batch of grid indices (may run them in parallel); returns one
/// outcome per index, same order. Must be a pure function of the index for the result to mean
/// anything.
using ThresholdEval = std::function<std::vector<bool>(const std::vector<std::size_t>&)>;

/// Runs the search (header comment). Throws swarm::ConfigError for a bad grid (step <= 0,
/// stride 0, non-finite values) or when eval returns the wrong number of outcomes.
[[nodiscard]] ThresholdResult find_thresholds(const ThresholdGrid& grid, const ThresholdEval& eval);

}  // namespace swarm::sweep
