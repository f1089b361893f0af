// Sweep files: schema errors with FILE:LINE, axis expansion, stable run ids, reference runs.
#include "swarm/sweep/sweep.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <regex>
#include <set>
#include <string>

#include "swarm/common/error.hpp"

namespace swarm::sweep {
namespace {

const char* kTwoByTwo = R"(name: t
scenario: base.yaml
seeds: [1, 2]
axes:
  - name: loss
    field: network.links.loss
    values: [0, 0.3]
  - name: latency
    field: network.links.latency
    values: [0, 0.2]
)";

// The error message of parsing `text`, or "" if it parses.
std::string error_of(const std::string& text) {
    try {
        (void)parse_sweep(text, "s.yaml");
    } catch (const ConfigError& e) {
        return e.what();
    }
    return "";
}

TEST(SweepValues, CanonicalNumbersAndBools) {
    EXPECT_EQ(canonical_value("0.10"), "0.1");
    EXPECT_EQ(canonical_value("1e-3"), "0.001");
    EXPECT_EQ(canonical_value("1e20"), "1e20");  // no "+": it separates the parts of an id
    EXPECT_EQ(canonical_value(".inf"), "inf");
    EXPECT_EQ(canonical_value("inf"), "inf");
    EXPECT_EQ(canonical_value("20"), "20");
    EXPECT_EQ(canonical_value("-0"), "0");
    EXPECT_EQ(canonical_value("True"), "true");
    EXPECT_EQ(canonical_value("cyclonedds"), "cyclonedds");
    // Round trip: the canonical text reads back to the same double.
    for (const double v : {0.1, 1.0 / 3.0, 2.5e-7, 12345.678}) {
        EXPECT_EQ(std::stod(format_number(v)), v);
    }
}

TEST(SweepExpand, CartesianProductSeedsInnermost) {
    auto spec = parse_sweep(kTwoByTwo, "t.yaml");
    const auto runs = expand(spec);
    ASSERT_EQ(runs.size(), 8u);  // 2 x 2 x 2 seeds; reference (0, 0) is a grid run
    std::set<std::string> ids;
    for (const auto& r : runs) {
        ids.insert(r.id);
        EXPECT_TRUE(r.grid);
        EXPECT_TRUE(std::regex_match(r.id, std::regex("[a-z0-9_.=+-]+"))) << r.id;
    }
    EXPECT_EQ(ids.size(), runs.size());
    // Without base values the zeros are explicit assignments: first axis outermost.
    EXPECT_EQ(runs[0].id, "loss=0+latency=0+seed=1");
    EXPECT_EQ(runs[1].id, "loss=0+latency=0+seed=2");
    EXPECT_EQ(runs[2].id, "loss=0+latency=0.2+seed=1");
    EXPECT_EQ(runs[7].id, "loss=0.3+latency=0.2+seed=2");
    for (const auto& r : runs) {
        EXPECT_EQ(r.reference_id, "loss=0+latency=0+seed=" + std::to_string(r.seed));
    }
}

TEST(SweepExpand, BaseValuesAreDroppedSoGridsShareRuns) {
    const std::string text = R"(scenario: base.yaml
seeds: [3]
grids:
  - name: a
    axes:
      - {name: loss, field: network.links.loss, values: [0, 0.5]}
  - name: b
    axes:
      - {name: radius, field: network.sensing_radius, values: [.inf, 10]}
)";
    auto spec = parse_sweep(text, "t.yaml");
    resolve_base_values(spec, "network:\n  sensing_radius: inf\n",
                        {{"network.links.loss", "0"}, {"network.sensing_radius", "inf"}});
    const auto runs = expand(spec);
    // loss=0 and radius=inf are both the base scenario: one run, id "seed=3".
    ASSERT_EQ(runs.size(), 3u);
    EXPECT_EQ(runs[0].id, "seed=3");
    EXPECT_EQ(runs[1].id, "loss=0.5+seed=3");
    EXPECT_EQ(runs[2].id, "radius=10+seed=3");
    for (const auto& r : runs) EXPECT_EQ(r.reference_id, "seed=3");
    EXPECT_EQ(effective_value(spec, runs[1], "network.sensing_radius"), "inf");
    EXPECT_EQ(effective_value(spec, runs[1], "network.links.loss"), "0.5");
    EXPECT_EQ(run_overrides(spec, runs[2]), std::vector<std::string>{"network.sensing_radius=10"});
}

TEST(SweepIds, StableWhenValuesAndAxesAreAdded) {
    auto small = parse_sweep(kTwoByTwo, "t.yaml");
    std::string bigger = kTwoByTwo;
    bigger.replace(bigger.find("[0, 0.3]"), 8, "[0, 0.30, 0.9]");
    bigger += "  - {name: dead_reckoning, field: network.dead_reckoning, values: [false]}\n";
    auto big = parse_sweep(bigger, "t.yaml");
    resolve_base_values(small, "", {{"network.links.loss", "0"}, {"network.links.latency", "0"}});
    resolve_base_values(big, "",
                        {{"network.links.loss", "0"},
                         {"network.links.latency", "0"},
                         {"network.dead_reckoning", "false"}});
    std::set<std::string> big_ids;
    for (const auto& r : expand(big)) big_ids.insert(r.id);
    for (const auto& r : expand(small)) EXPECT_TRUE(big_ids.contains(r.id)) << r.id;
    EXPECT_EQ(expand(big).size(), 12u);
}

TEST(SweepExpand, ReferenceRunsAreAppendedWhenNotInTheGrid) {
    const std::string text = R"(scenario: base.yaml
seeds: {first: 5, count: 2}
axes:
  - {name: loss, field: network.links.loss, values: [0.5]}
  - {name: count, field: agents.count, values: [4, 6]}
)";
    const auto runs = expand(parse_sweep(text, "t.yaml"));
    ASSERT_EQ(runs.size(), 8u);  // 4 grid runs + 4 references (loss=0 for each count, seed)
    EXPECT_EQ(runs[0].id, "loss=0.5+count=4+seed=5");
    EXPECT_EQ(runs[0].reference_id, "loss=0+count=4+seed=5");
    EXPECT_FALSE(runs[4].grid);
    EXPECT_EQ(runs[4].id, "loss=0+count=4+seed=5");
    EXPECT_EQ(runs[4].reference_id, runs[4].id);
}

TEST(SweepExpand, TransportLossAndStateQosAxesHaveIdealReferences) {
    // Issue 19: real UDP loss and the state topic's QoS are communication fields whose ideal
    // values (0, best_effort) make the reference run.
    const std::string text = R"(scenario: base.yaml
seeds: [1]
axes:
  - {field: network.transport_loss, values: [0.3]}
  - {name: qos, field: network.state_qos, values: [reliable_8]}
)";
    const auto runs = expand(parse_sweep(text, "t.yaml"));
    ASSERT_EQ(runs.size(), 2u);
    EXPECT_EQ(runs[0].id, "transport_loss=0.3+qos=reliable_8+seed=1");
    EXPECT_EQ(runs[0].reference_id, "transport_loss=0+qos=best_effort+seed=1");
    EXPECT_FALSE(runs[1].grid);
    const auto set = run_overrides(parse_sweep(text, "t.yaml"), runs[0]);
    EXPECT_NE(std::find(set.begin(), set.end(), "network.transport_loss=0.3"), set.end());
    EXPECT_NE(std::find(set.begin(), set.end(), "network.state_qos=reliable_8"), set.end());
}

TEST(SweepSchema, NewTransportColumnNamesAreReserved) {
    EXPECT_NE(error_of("scenario: b.yaml\nseeds: [1]\naxes:\n  - {name: reproducible, field: "
                       "network.links.loss, values: [0]}\n")
                  .find("reserved column name"),
              std::string::npos);
}

TEST(SweepExpand, VendorAxisAndDefault) {
    const std::string text = R"(scenario: base.yaml
seeds: [1]
vendor: fastdds
axes:
  - {field: vendor, values: [fastdds, mixed]}
)";
    const auto runs = expand(parse_sweep(text, "t.yaml"));
    ASSERT_EQ(runs.size(), 2u);
    EXPECT_EQ(runs[0].vendor, "fastdds");
    EXPECT_EQ(runs[0].id, "seed=1");  // the default vendor is not part of the id
    EXPECT_EQ(runs[1].vendor, "mixed");
    EXPECT_EQ(runs[1].id, "vendor=mixed+seed=1");
}

TEST(SweepSchema, ErrorsNameFileLineAndField) {
    EXPECT_EQ(error_of("scenario: a.yaml\nseeds: [1]\naxes:\n  - field: network.links.loss\n"
                       "    values: []\n"),
              "s.yaml:5: field 'axes[0].values': expected a non-empty list of values");
    EXPECT_EQ(error_of("scenario: a.yaml\nseeds: [1]\naxis: []\n")
                  .rfind("s.yaml:3: field 'axis': unknown key", 0),
              0u);
    EXPECT_EQ(error_of("seeds: [1]\naxes: []\n"),
              "s.yaml:1: field 'scenario': required (the base scenario file)");
    EXPECT_EQ(error_of("scenario: a.yaml\nseeds: [1, x]\naxes: []\n"),
              "s.yaml:2: field 'seeds[1]': value 'x' is not a non-negative integer");
    EXPECT_EQ(error_of("scenario: a.yaml\nseeds: [1]\naxes:\n  - field: vendor\n"
                       "    values: [rti]\n"),
              "s.yaml:5: field 'axes[0].values[0]': value 'rti' is not a vendor (fastdds, "
              "cyclonedds, mixed)");
    EXPECT_EQ(error_of("scenario: a.yaml\nseeds: [1]\naxes:\n  - field: network.links.loss\n"
                       "    values: [0.1, 0.10]\n"),
              "s.yaml:5: field 'axes[0].values[1]': duplicate value '0.1'");
    EXPECT_EQ(error_of("scenario: a.yaml\nseeds: [1]\naxes:\n  - field: network.state_rate_hz\n"
                       "    values: [10]\n"),
              "s.yaml:4: field 'network.state_rate_hz': no ideal-communication value known; "
              "give it in reference.set");
    EXPECT_EQ(error_of("scenario: a.yaml\nseeds: [1]\naxes:\n  - field: agents.count\n"
                       "    name: Count\n    values: [1]\n"),
              "s.yaml:5: field 'axes[0].name': 'Count' is not a valid column name "
              "([a-z][a-z0-9_]*)");
    EXPECT_EQ(error_of("scenario: a.yaml\nseeds: [1]\naxes: [\n").rfind("s.yaml:", 0), 0u);
    EXPECT_NE(error_of("scenario: a.yaml\nseeds: [1]\naxes: [\n").find("YAML syntax error"),
              std::string::npos);
    // The same field under two names in two grids.
    EXPECT_EQ(error_of("scenario: a.yaml\nseeds: [1]\ngrids:\n"
                       "  - axes: [{name: a, field: agents.count, values: [1]}]\n"
                       "  - axes: [{name: b, field: agents.count, values: [2]}]\n"),
              "s.yaml:5: field 'agents.count': named 'b' here and 'a' elsewhere");
    // reference.set supplies the missing ideal value.
    EXPECT_EQ(error_of("scenario: a.yaml\nseeds: [1]\naxes:\n  - field: network.state_rate_hz\n"
                       "    values: [10]\nreference:\n  set: {network.state_rate_hz: 50}\n"),
              "");
}

TEST(SweepSchema, ScenarioPathIsRelativeToTheSweepFile) {
    const auto spec = parse_sweep(kTwoByTwo, "dir/t.yaml", "/some/dir");
    EXPECT_EQ(spec.scenario, std::filesystem::path("/some/dir/base.yaml"));
    EXPECT_EQ(spec.name, "t");
}

}  // namespace
}  // namespace swarm::sweep
