#pragma once
// A recording (any StorageReader) as an MCAP file that Foxglove and the MCAP tools read without
// anything from us (docs/recording.md, "MCAP export"): one channel per recorded topic, messages
// as JSON (message_encoding "json") with a JSON Schema per type (schema encoding "jsonschema"),
// log time = reception time, publish time = the writer's source time, sequence = the writer's
// sequence number (low 32 bits); the recording's metadata as a Metadata record "swarm.recording".
// Optionally a 3D scene: channel "/swarm/scene" (schema foxglove.SceneUpdate: a sphere and a
// label per UAV, trails, the expected rings of the current phase) and "/swarm/formation_frame"
// (foxglove.FrameTransform: the formation frame as the root, the world frame moving in it).
//
// Pure: storage interface, codec and mcap_writer only; no DDS, no printing.

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "swarm/recorder/mcap_writer.hpp"
#include "swarm/recorder/storage.hpp"

namespace swarm::recorder {

/// One formation phase as the scene draws it (from summary.json's phases, see analysis.hpp).
struct ScenePhase {
    std::string name;
    double t_start = 0.0, t_end = 0.0;   ///< simulation time window [s]
    std::array<double, 3> k{1, 0, 0};    ///< ring plane normal (formation vector) [-]
    std::vector<double> expected_radii;  ///< force-balanced ring radii [m]
};

struct McapExportOptions {
    std::vector<std::string> topics;  ///< topics to export; empty = all recorded
    bool scene = true;                ///< add the scene and formation-frame channels
    double scene_dt = 0.1;            ///< one scene update per this much simulation time [s]
    double trail_s = 10.0;            ///< trail length [s of simulation time]
    /// Rings to draw (empty: no rings). The formation origin always follows the recorded
    /// FormationCommands (x_o(t) = integral of u_x, world x).
    std::vector<ScenePhase> phases;
    std::uint64_t chunk_size = 1u << 20;  ///< [B]
    std::string compression;              ///< "" | "zstd" | "lz4" (mcap::WriterOptions)
};

struct McapExportResult {
    mcap::WriterStats stats;
    std::map<std::string, std::uint64_t> per_topic;  ///< messages per exported topic
    std::uint64_t scene_updates = 0;
    std::vector<std::string> skipped_topics;  ///< topics whose type is not a swarm message
};

/// Writes `reader`'s messages to the MCAP file `out` (replaced). `source` names the recording
/// in errors. @throws RecordingFormatError (a payload that does not decode), StorageWriteError.
McapExportResult export_mcap(const StorageReader& reader, const std::string& source,
                             const std::string& out, const McapExportOptions& options = {});

/// The JSON Schema (jsonschema encoding) this export declares for foxglove.SceneUpdate and
/// foxglove.FrameTransform: the subset of Foxglove's schemas that the scene uses.
[[nodiscard]] std::string scene_update_schema();
[[nodiscard]] std::string frame_transform_schema();

}  // namespace swarm::recorder
