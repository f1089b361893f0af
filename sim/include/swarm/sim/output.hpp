#pragma once
// Run outputs shared by every engine: trajectory.csv, telemetry.csv and summary.json.
//
// The summary is computed from frames only (frames in, summary.json out), so the in-process
// engine, the recorder and the distributed launcher produce it through the same code.

#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "swarm/guidance/metrics.hpp"
#include "swarm/sim/scenario.hpp"

namespace swarm::sim {

/// DIR/trajectory.csv: `t,id,x,y,z,vx,vy,vz` (world frame; s, -, m, m/s), shortest round-trip
/// decimal representation of every double. Throws RuntimeError on I/O failure.
void write_trajectory_csv(const std::filesystem::path& file, std::span<const guidance::Frame> frames);

/// DIR/telemetry.csv: `t,id,<names>`; telemetry[frame][agent][value].
void write_telemetry_csv(const std::filesystem::path& file, std::span<const guidance::Frame> frames,
                         const std::vector<std::string>& names,
                         const std::vector<std::vector<std::vector<double>>>& telemetry);

/// Reads a trajectory.csv back into frames (origin is not stored: it is recomputed by the
/// caller, e.g. from the scenario's Schedule). Throws RuntimeError on a malformed file.
[[nodiscard]] std::vector<guidance::Frame> read_trajectory_csv(const std::filesystem::path& file);

/// Who produced the run, recorded in summary.json.
struct RunInfo {
    std::string engine = "sim";   ///< "sim", "dds", ...
    std::string command_line;     ///< as typed
    bool interrupted = false;     ///< stopped before the end
    double wall_time_s = 0.0;     ///< elapsed wall-clock time [s]
    nlohmann::json extra = nlohmann::json::object();  ///< engine-specific fields, merged in
};

/// The summary of a run from its frames: scenario, seed, engine, version, command line, the
/// effective parameters, per-phase metrics (guidance::compute_metrics) with the expected radii
/// and the constraints' verdicts, global metrics, and the mean/max over agents of every vehicle
/// statistic.
[[nodiscard]] nlohmann::json make_summary(
    const Scenario& scenario, std::span<const guidance::Frame> frames, const RunInfo& info,
    const std::vector<std::vector<std::pair<std::string, double>>>& vehicle_statistics = {});

/// Writes JSON (pretty, NaN/inf as null) to the file. Throws RuntimeError on I/O failure.
void write_json(const std::filesystem::path& file, const nlohmann::json& json);

}  // namespace swarm::sim
