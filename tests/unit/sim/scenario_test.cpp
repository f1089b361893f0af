// Scenario loader: schema defaults, inheritance between phases, overrides, and the documented
// error messages (file:line, field, range) for broken files.
#include "swarm/sim/scenario.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "swarm/common/error.hpp"

using swarm::ConfigError;
using swarm::sim::parse_scenario;

namespace {

const char* kMinimal = R"(name: t
agents:
  count: 4
phases:
  - {mu: 2, r: 4, k: [1, 0, 0]}
  - t_start: 5
    mu: -1
)";

// The message of the ConfigError thrown by parsing `text` with `overrides` ("" if none).
std::string error_of(const std::string& text, const std::vector<std::string>& overrides = {}) {
    try {
        (void)parse_scenario(text, "bad.yaml", overrides);
    } catch (const ConfigError& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST(Scenario, PhasesInheritOmittedFields) {
    const auto s = parse_scenario(kMinimal, "t.yaml");
    ASSERT_EQ(s.phases.size(), 2u);
    EXPECT_EQ(s.phases[0].name, "A");
    EXPECT_EQ(s.phases[1].name, "B");
    EXPECT_DOUBLE_EQ(s.phases[1].params.mu, -1.0);
    EXPECT_DOUBLE_EQ(s.phases[1].params.r, 4.0);                // inherited
    EXPECT_EQ(s.phases[1].params.k, Eigen::Vector3d(1, 0, 0));  // inherited
    EXPECT_DOUBLE_EQ(s.phases[1].t_start, 5.0);
    EXPECT_EQ(s.agents.count, 4);
    EXPECT_TRUE(std::isinf(s.network.sensing_radius));
    EXPECT_TRUE(s.perturbation.enabled);
}

TEST(Scenario, OverridesAreAppliedBeforeInheritance) {
    const auto s = parse_scenario(
        kMinimal, "t.yaml",
        {"phases[0].r=7", "network.sensing_radius=10", "agents.count=20", "phases[1].k=[0,0,1]"});
    EXPECT_DOUBLE_EQ(s.phases[1].params.r, 7.0);
    EXPECT_DOUBLE_EQ(s.network.sensing_radius, 10.0);
    EXPECT_EQ(s.agents.count, 20);
    EXPECT_EQ(s.phases[1].params.k, Eigen::Vector3d(0, 0, 1));
    EXPECT_EQ(s.phases[0].params.k, Eigen::Vector3d(1, 0, 0));
}

TEST(Scenario, InfinityIsAccepted) {
    const auto s =
        parse_scenario(std::string(kMinimal) + "network: {sensing_radius: inf}\n", "t.yaml");
    EXPECT_TRUE(std::isinf(s.network.sensing_radius));
}

TEST(Scenario, OutOfRangeNamesFileLineFieldAndRange) {
    const std::string text = "phases:\n  - {mu: 1}\n  - t_start: 3\n    mu: 99\n";
    EXPECT_EQ(error_of(text), "bad.yaml:4: field 'phases[1].mu': value 99 out of range [-10, 10]");
}

TEST(Scenario, UnknownKeyIsAnErrorWithSuggestion) {
    const std::string e = error_of("phases:\n  - {mu: 1, c_hh: 2}\n");
    EXPECT_NE(e.find("bad.yaml:2: field 'phases[0].c_hh': unknown key"), std::string::npos) << e;
    EXPECT_NE(e.find("did you mean 'c_h'"), std::string::npos) << e;
    const std::string e2 = error_of("agent:\n  count: 3\nphases:\n  - {mu: 1}\n");
    EXPECT_NE(e2.find("bad.yaml:1: field 'agent': unknown key (did you mean 'agents'?)"),
              std::string::npos)
        << e2;
}

TEST(Scenario, TypeErrors) {
    EXPECT_NE(error_of("agents: {count: 2.5}\nphases: [{mu: 1}]\n")
                  .find("bad.yaml:1: field 'agents.count': value '2.5' is not an integer"),
              std::string::npos);
    EXPECT_NE(error_of("phases: [{mu: fast}]\n")
                  .find("bad.yaml:1: field 'phases[0].mu': value 'fast' is not a number"),
              std::string::npos);
    EXPECT_NE(error_of("phases: [{k: [1, 0]}]\n")
                  .find("field 'phases[0].k': expected a list of 3 numbers"),
              std::string::npos);
    EXPECT_NE(error_of("vehicle: {model: jet}\nphases: [{mu: 1}]\n")
                  .find("field 'vehicle.model': value 'jet' is not one of: pointmass"),
              std::string::npos);
}

TEST(Scenario, CrossFieldErrors) {
    EXPECT_NE(error_of("phases:\n  - {mu: 1}\n  - {mu: 0}\n")
                  .find("bad.yaml:3: field 'phases[1]': 't_start' is required"),
              std::string::npos);
    EXPECT_NE(error_of("phases:\n  - {mu: 1}\n  - {t_start: 0, mu: 0}\n")
                  .find("bad.yaml:3: field 'phases[1].t_start': value 0 must be greater"),
              std::string::npos);
    EXPECT_EQ(error_of("phases: [{mu: 1}]\n"), "");
    EXPECT_NE(error_of("agents: {init: {box_min: [0, 0, 0], box_max: [1, 0, 1]}}\n"
                       "phases: [{mu: 1}]\n")
                  .find("field 'agents.init.box_max': box_max must exceed box_min"),
              std::string::npos);
    EXPECT_NE(error_of("agents: {init: {speed: 1, velocity: [1, 0, 0]}}\nphases: [{mu: 1}]\n")
                  .find("give either 'speed' or 'velocity'"),
              std::string::npos);
}

TEST(Scenario, SyntaxErrorNamesLine) {
    const std::string e = error_of("phases:\n  - {mu: 1\n");
    EXPECT_EQ(e.rfind("bad.yaml:", 0), 0u) << e;
    EXPECT_NE(e.find("YAML syntax error"), std::string::npos) << e;
}

TEST(Scenario, OverrideErrorsNameTheOverride) {
    EXPECT_EQ(error_of(kMinimal, {"phases[0].mu=99"}),
              "--set phases[0].mu=99: field 'phases[0].mu': value 99 out of range [-10, 10]");
    EXPECT_NE(error_of(kMinimal, {"phases[5].mu=1"}).find("index 5 out of range"),
              std::string::npos);
    EXPECT_NE(error_of(kMinimal, {"network.sensing_radus=3"})
                  .find("--set network.sensing_radus=3: field 'network.sensing_radus': unknown "
                        "key (did you mean 'sensing_radius'?)"),
              std::string::npos);
    EXPECT_NE(error_of(kMinimal, {"agents.count"}).find("expected FIELD=VALUE"), std::string::npos);
}

TEST(Scenario, SchemaRowsHaveUnitDefaultAndRange) {
    for (const auto& f : swarm::sim::scenario_schema()) {
        EXPECT_FALSE(f.unit.empty()) << f.path;
        EXPECT_FALSE(f.default_value.empty()) << f.path;
        EXPECT_FALSE(f.range.empty()) << f.path;
        EXPECT_FALSE(f.description.empty()) << f.path;
    }
}

TEST(Scenario, DocumentationListsEveryField) {
    std::ifstream in(std::string(SWARM_SOURCE_DIR) + "/docs/scenario-format.md");
    ASSERT_TRUE(in) << "docs/scenario-format.md missing";
    std::stringstream ss;
    ss << in.rdbuf();
    for (const auto& f : swarm::sim::scenario_schema()) {
        EXPECT_NE(ss.str().find("`" + f.path + "`"), std::string::npos)
            << f.path << " is not documented (regenerate with `swarm check --schema`)";
    }
}

TEST(Scenario, LargeSwarmScenariosLoad) {
    // The two 100-agent scenarios (issue 14): the sparse one spreads the same swarm over a wider
    // sphere (about half the neighbours in the interest set), with everything else equal.
    const auto dense =
        swarm::sim::load_scenario(std::string(SWARM_SOURCE_DIR) + "/scenarios/large_sphere.yaml");
    const auto sparse = swarm::sim::load_scenario(std::string(SWARM_SOURCE_DIR) +
                                                  "/scenarios/large_sphere_sparse.yaml");
    for (const auto* s : {&dense, &sparse}) {
        EXPECT_EQ(s->agents.count, 100);
        EXPECT_TRUE(s->network.interest.enabled);
        EXPECT_DOUBLE_EQ(s->network.sensing_radius, 10.0);
        ASSERT_EQ(s->phases.size(), 2u);
    }
    EXPECT_GT(sparse.phases[0].params.r, 1.4 * dense.phases[0].params.r);
    EXPECT_DOUBLE_EQ(sparse.phases[0].params.c_h, dense.phases[0].params.c_h);
}

TEST(Scenario, ShippedScenariosLoad) {
    for (const char* name : {"paper_table1.yaml", "paper_table2_pointmass.yaml"}) {
        const auto s =
            swarm::sim::load_scenario(std::string(SWARM_SOURCE_DIR) + "/scenarios/" + name);
        EXPECT_EQ(s.phases.size(), 3u) << name;
    }
}
