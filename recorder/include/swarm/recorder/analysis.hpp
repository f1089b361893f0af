#pragma once
// The analysis of a recording (what `swarm analyze FILE --out DIR` does, and how `swarm launch`
// gets its summary): decode the recorded agent states, resample them onto frames
// (resample.hpp), compute the metrics and summary.json through the same sim::make_summary as
// `swarm sim`, and write DIR/summary.json, DIR/trajectory.csv (the format scripts/plot.py reads),
// DIR/link_stats.csv and optionally DIR/states.csv.
//
// No DDS and no printing: the samples are decoded with the middleware-neutral codec; notes for
// the user come back in AnalysisResult::warnings.

#include <cstdint>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "swarm/sim/output.hpp"
#include "swarm/sim/scenario.hpp"

namespace swarm::recorder {

struct AnalysisOptions {
    /// The run's scenario. Default: the one stored in the recording (run.scenario) with the
    /// recorded overrides (run.scenario_overrides) and seed (run.seed) applied.
    std::optional<sim::Scenario> scenario;
    /// Frame spacing [s]; <= 0: the scenario's time.output_interval.
    double frame_dt = 0.0;
    /// Frames hold the agents present around each frame time (late joiners, killed agents)
    /// instead of requiring every agent in every frame (ResampleOptions::partial).
    bool partial = true;
    /// Partial frames: an agent whose samples around t are further apart is left out [s].
    double max_gap_s = 0.5;
    /// An agent's latest state is held in frames up to this long after it when no later state
    /// follows within max_gap_s (ResampleOptions::hold_s) [s]; 0: never held.
    double hold_s = 0.0;
    /// Partial frames: agent id -> simulation time it stopped flying (killed) [s]; its last
    /// state is never held past it.
    std::map<std::uint32_t, double> end_at;
    std::string state_topic = "swarm_state";
    std::string stats_topic = "swarm_link_stats";
    /// Also write DIR/states.csv: every used state sample,
    /// `t,id,step,seq,phase,neighbours,x,y,z,vx,vy,vz,reception_ns` (sorted by id, then t).
    bool write_states_csv = false;
    /// Engine, command line, wall time and engine-specific blocks of summary.json (merged in).
    sim::RunInfo info;
};

/// Sums over the latest LinkStats (largest t) of every directed link receiver <- sender.
struct LinkTotals {
    std::size_t links = 0;  ///< directed links with at least one LinkStats
    std::uint64_t offered = 0, dropped = 0, delayed = 0, used = 0, rejected = 0;
};

struct AnalysisResult {
    nlohmann::json summary;       ///< what was written to summary.json
    std::size_t states_used = 0;  ///< state samples in the frames' source (repeated steps removed)
    std::size_t states_skipped = 0;  ///< foreign ids, non-finite or absurd (|x| > 1e6 m) states
    std::size_t agents = 0;
    std::size_t frames = 0;
    double grid_dt_s = 0.0;
    std::size_t interpolated = 0;
    std::size_t held = 0;               ///< agent-frame values holding an older state (hold_s)
    std::optional<LinkTotals> links;    ///< none if the recording holds no LinkStats
    std::vector<std::string> warnings;  ///< for the caller's log
};

/// What `swarm launch` knows of how its agents flew (its --kill and --start-late events and
/// the agents that ended before the run did), for the frames of its summary.
struct Flights {
    std::map<std::uint32_t, double> killed_at;  ///< agent -> simulation time of its SIGKILL [s]
    std::set<std::uint32_t> started_late;       ///< agents started after t = 0 (--start-late)
    /// Agents that failed, died from a signal not the launcher's, or were stopped (SIGSTOP)
    /// during the run: their record has a hole or an early end that is not packet loss.
    std::set<std::uint32_t> irregular;
};

/// How long a launched run's analysis holds an agent's latest state [s]: 25 control periods at
/// 50 Hz, so a final state is missing from the frames only if 25 in a row were lost (0.6^25 =
/// 3e-6 at 60 % loss).
inline constexpr double kLaunchHoldS = 0.5;

/// The frames of `swarm launch`'s summary. When every agent flew the whole run: full frames
/// (every agent in every frame, from the time every agent has a recorded state), each agent's
/// latest state held for up to kLaunchHoldS, so states lost at the end under real packet loss
/// neither shorten the run nor leave agents out of the phase-end frame. Otherwise (killed,
/// late, failed or stopped agents): partial frames with the same hold, never past a killed agent's
/// kill time; a late joiner enters at its first recorded state; an irregular agent is held up to
/// kLaunchHoldS after its last recorded state before a hole or its end.
void apply_flights(AnalysisOptions& options, const Flights& flights);

/// Analyses the recording `file` into `out_dir` (created if missing). summary.json gets a
/// "recording" block (file, vendor, closed cleanly, grid, interpolation, skipped samples) and a
/// top-level "links" object {offered, dropped, delayed, used, rejected} (null without LinkStats).
/// @throws RecordingFormatError for an unreadable recording or a state that does not decode,
///         ConfigError when there is no scenario or no usable state, RuntimeError on I/O failure.
AnalysisResult analyze_recording(const std::string& file, const std::filesystem::path& out_dir,
                                 const AnalysisOptions& options = {});

}  // namespace swarm::recorder
