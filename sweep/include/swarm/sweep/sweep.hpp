#pragma once
// Sweep files (YAML): a base scenario plus axes of scenario-field values, expanded into runs.
//
//   name: paper_comm_study            # optional, default: the file stem
//   scenario: ../scenarios/paper_table2_pointmass.yaml   # required, relative to this file
//   seeds: [1, 2, 3, 4, 5]            # required: a list, or {first: 1, count: 5}
//   set:                              # optional overrides for every run (references too)
//     time.duration: 60
//   vendor: cyclonedds                # optional, lockstep vendor when no `vendor` axis
//   axes:                             # one grid (the cartesian product of the axes) ...
//     - {name: loss, field: network.links.loss, values: [0, 0.5]}
//   grids:                            # ... or several grids; the runs are their union
//     - {name: latency, axes: [...]}
//   reference:                        # the ideal-communication run of each run (see below)
//     enabled: true
//     set: {network.links.loss: 0}    # ideal value of a field (adds to the built-in table)
//
// Axis `field` is a scenario field as `swarm check --schema` lists it (phases[i].x allowed) or
// the special field `vendor` (fastdds | cyclonedds | mixed). `name` is the results.csv column,
// [a-z][a-z0-9_]*, default: the last component of the field.
//
// Canonical values: a value that reads as a number is written as the shortest decimal that
// reads back to the same double ("0.10" -> "0.1", ".inf" -> "inf", "1e+20" -> "1e20"), booleans as
// true/false. A value equal to the base value of its field (the base scenario's value, else the
// schema default; unknown for phases[] fields) is the same as not setting it, so equal runs of
// different grids are one run.
//
// Run id: `<name>=<value>` of every axis field the run sets (in first-declaration order),
// then `seed=<S>`, joined by '+' (e.g. loss=0.3+latency=0.2+seed=1). It depends only on the run's
// own settings, so it is stable when values or axes are added to the sweep.
//
// Reference run of a run: the same run with every axis field that has an ideal value (built-in:
// network.links.{loss, latency, jitter, range_loss_start, range_loss_end, ge_p_good_to_bad,
// ge_loss_good, ge_loss_bad} = 0, ge_p_bad_to_good = 1, network.links.gilbert_elliott = false,
// network.sensing_radius = inf,
// network.dead_reckoning = false, network.transport_loss = 0, network.state_qos = best_effort;
// plus reference.set) set to it.
// Axis fields under `network.`
// without an ideal value are a ConfigError. Errors are ConfigError `FILE:LINE: field '...': ...`.

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace swarm::sweep {

/// One axis: a field and the values it takes (canonical text).
struct Axis {
    std::string name;                 ///< results.csv column
    std::string field;                ///< scenario field path or "vendor"
    std::vector<std::string> values;  ///< canonical values, in file order
    int line = 0;                     ///< 1-based line in the sweep file (messages)
};

struct Grid {
    std::string name;  ///< "" for the top-level `axes`
    std::vector<Axis> axes;
};

struct SweepSpec {
    std::string name;
    std::filesystem::path source;    ///< the sweep file
    std::filesystem::path scenario;  ///< base scenario, absolute or relative to the cwd
    std::vector<std::uint64_t> seeds;
    std::vector<std::pair<std::string, std::string>> set;  ///< fixed overrides, file order
    std::string vendor = "cyclonedds";                     ///< default lockstep vendor
    std::vector<Grid> grids;
    bool reference = true;
    std::map<std::string, std::string> ideal;  ///< field -> ideal value (built-in + file)
    /// field -> base value (canonical) where known; filled by resolve_base_values().
    std::map<std::string, std::string> base;
    /// Axis fields in first-declaration order with their column names.
    std::vector<std::pair<std::string, std::string>> fields;  ///< (field, name)
};

/// A value's canonical text (see the header comment).
[[nodiscard]] std::string canonical_value(const std::string& text);
/// The shortest decimal of v that reads back to v; "inf", "-inf", "nan" when not finite.
[[nodiscard]] std::string format_number(double v);

/// Parses a sweep file; `source_name` appears in messages, `base_dir` resolves `scenario`.
/// Does not read the scenario (see resolve_base_values). Throws ConfigError.
[[nodiscard]] SweepSpec parse_sweep(const std::string& yaml_text, const std::string& source_name,
                                    const std::filesystem::path& base_dir = {});
/// Reads and parses a sweep file, then resolve_base_values(). Throws ConfigError.
[[nodiscard]] SweepSpec load_sweep(const std::filesystem::path& file);

/// Fills spec.base for every axis field: the value at that path in the base scenario's YAML
/// text, else `schema_default` (field -> default text, e.g. from sim::scenario_schema()).
/// phases[] fields get no base value.
void resolve_base_values(SweepSpec& spec, const std::string& scenario_yaml,
                         const std::map<std::string, std::string>& schema_default);

/// One run of the sweep.
struct RunSpec {
    std::string id;
    /// Axis fields the run sets (canonical, base values removed), in spec.fields order.
    std::vector<std::pair<std::string, std::string>> assignment;
    std::uint64_t seed = 0;
    std::string vendor;        ///< from a `vendor` axis or spec.vendor
    std::string reference_id;  ///< id of its ideal-communication run (== id for itself)
    bool grid = true;          ///< false: only present as some run's reference
};

/// The run id of an assignment and seed (see the header comment).
[[nodiscard]] std::string run_id(const SweepSpec& spec,
                                 const std::vector<std::pair<std::string, std::string>>& assignment,
                                 std::uint64_t seed);

/// Every run: grids in order (first axis outermost, seeds innermost), duplicates dropped (first
/// kept), then the reference runs that are not grid runs. Throws ConfigError when a reference
/// cannot be built.
[[nodiscard]] std::vector<RunSpec> expand(const SweepSpec& spec);

/// The value a run has for an axis field: its assignment, else the base value, else "".
[[nodiscard]] std::string effective_value(const SweepSpec& spec, const RunSpec& run,
                                          const std::string& field);

/// The `--set FIELD=VALUE` overrides of a run: spec.set, then its assignment (without vendor).
[[nodiscard]] std::vector<std::string> run_overrides(const SweepSpec& spec, const RunSpec& run);

}  // namespace swarm::sweep
