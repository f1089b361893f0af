// Bad configuration files are errors with FILE:LINE (exit 2), in the scenario, sweep and
// airframe loaders alike (probe findings 5 and 8): duplicate keys, non-scalar keys, several
// documents, quoted numbers, a dt of 1e-300.
#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <string>

#include "swarm/common/error.hpp"
#include "swarm/plant/airframe.hpp"
#include "swarm/sim/scenario.hpp"
#include "swarm/sweep/sweep.hpp"

namespace swarm {
namespace {

const std::string kPhases =
    "phases:\n  - {t_start: 0, mu: 2, r: 4, c_r: 10, l_r: 1, c_h: 1, c_e: 1.5, l_e: 1.5, k: [1, "
    "0, 0], u_x: 1}\n";

std::string scenario_error(const std::string& text) {
    try {
        (void)sim::parse_scenario(text, "s.yaml", {}, ".");
    } catch (const ConfigError& e) {
        return e.what();
    }
    return "";
}

TEST(StrictScenario, TheBaseScenarioLoads) { EXPECT_EQ(scenario_error(kPhases), ""); }

TEST(StrictScenario, DuplicateKeysAreErrorsAtTheirLine) {
    // Before: the last value won silently.
    EXPECT_EQ(scenario_error("time:\n  dt: 0.01\n  dt: 0.02\n" + kPhases),
              "s.yaml:3: duplicate key 'dt' (first at line 2)");
    EXPECT_EQ(scenario_error("seed: 1\n" + kPhases + "seed: 2\n"),
              "s.yaml:4: duplicate key 'seed' (first at line 1)");
}

TEST(StrictScenario, NonScalarKeysAndSeveralDocumentsAreErrors) {
    // Before: "fatal" (exit 1) from yaml-cpp's conversion, without a line.
    EXPECT_EQ(scenario_error("? [a, b]\n: 1\n" + kPhases),
              "s.yaml:1: a key must be a plain name, not a list");
    EXPECT_NE(scenario_error(kPhases + "---\n" + kPhases).find("s.yaml:3: a second YAML document"),
              std::string::npos);
}

TEST(StrictScenario, QuotedNumbersAreStrings) {
    EXPECT_EQ(scenario_error("time: {dt: \"0.01\"}\n" + kPhases),
              "s.yaml:1: field 'time.dt': value \"0.01\" is quoted: a string, not a number");
    EXPECT_EQ(scenario_error("agents: {count: '9'}\n" + kPhases),
              "s.yaml:1: field 'agents.count': value \"9\" is quoted: a string, not an integer");
    EXPECT_NE(scenario_error("perturbation: {enabled: \"true\"}\n" + kPhases)
                  .find("field 'perturbation.enabled'"),
              std::string::npos);
}

TEST(StrictScenario, TimeStepIsBounded) {
    // Before: 1e-300 passed the range (0, 1] and ended in "fatal" (exit 1).
    EXPECT_NE(scenario_error("time: {dt: 1e-300}\n" + kPhases)
                  .find("s.yaml:1: field 'time.dt': value 1e-300 out of range"),
              std::string::npos)
        << scenario_error("time: {dt: 1e-300}\n" + kPhases);
    EXPECT_NE(scenario_error("time: {dt: 1e-5, duration: 1e5, output_interval: 1}\n" + kPhases)
                  .find("steps"),
              std::string::npos);
}

std::string sweep_error(const std::string& text) {
    try {
        (void)sweep::parse_sweep(text, "w.yaml", ".");
    } catch (const ConfigError& e) {
        return e.what();
    }
    return "";
}

TEST(StrictSweep, DuplicateKeysAreErrors) {
    EXPECT_EQ(sweep_error("name: a\nscenario: s.yaml\nscenario: t.yaml\nseeds: [1]\n"),
              "w.yaml:3: duplicate key 'scenario' (first at line 2)");
}

TEST(StrictAirframe, DuplicateKeysAreErrors) {
    // Before: the first value won (lookup), silently.
    std::ifstream in(plant::default_airframe_path());
    std::string text((std::istreambuf_iterator<char>(in)), {});
    ASSERT_FALSE(text.empty());
    EXPECT_NO_THROW((void)plant::parse_airframe(text, "a.yaml"));
    try {
        (void)plant::parse_airframe(text + "name: twice\n", "a.yaml");
        FAIL() << "a duplicate 'name' was accepted";
    } catch (const ConfigError& e) {
        EXPECT_NE(std::string(e.what()).find("duplicate key 'name'"), std::string::npos)
            << e.what();
    }
}

}  // namespace
}  // namespace swarm
