// Airframe loader: the data file's numbers arrive in SI units, bad files are rejected with
// file:line:column, the field and the allowed range.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>

#include "swarm/common/error.hpp"
#include "swarm/plant/airframe.hpp"

namespace swarm::plant {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

std::string default_text() {
    std::ifstream in(default_airframe_path());
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

std::string replace(std::string s, const std::string& from, const std::string& to) {
    const auto pos = s.find(from);
    EXPECT_NE(pos, std::string::npos) << from;
    if (pos != std::string::npos) s.replace(pos, from.size(), to);
    return s;
}

// Line (1-based) of the first occurrence of `needle` in `text`.
int line_of(const std::string& text, const std::string& needle) {
    const auto pos = text.find(needle);
    return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(pos), '\n'));
}

std::string error_of(const std::string& text) {
    try {
        (void)parse_airframe(text, "af.yaml");
    } catch (const ConfigError& e) {
        return e.what();
    }
    return "";
}

TEST(Airframe, DefaultFileCarriesTheNoteAndThePapersLimits) {
    const Airframe af = load_airframe(default_airframe_path());
    EXPECT_EQ(af.name, "ultrastick25e");
    EXPECT_NE(af.source.find("OpenFlightSim"), std::string::npos);
    EXPECT_DOUBLE_EQ(af.mass, 1.959);
    EXPECT_DOUBLE_EQ(af.ixz, -0.014);
    EXPECT_DOUBLE_EQ(af.aero.cd_k, 0.0814934);
    EXPECT_DOUBLE_EQ(af.aero.cn_dr, -0.1811);
    EXPECT_NEAR(af.actuators[kElevator].limit, 25 * kDeg, 1e-12);
    EXPECT_NEAR(af.actuators[kAileron].limit, 25 * kDeg, 1e-12);
    EXPECT_NEAR(af.actuators[kRudder].limit, 30 * kDeg, 1e-12);
    EXPECT_DOUBLE_EQ(af.actuators[kThrust].limit, 1.5);
    for (const auto& a : af.actuators) EXPECT_DOUBLE_EQ(a.bandwidth, 33.0);
    EXPECT_EQ(af.longitudinal_poles.size(), 8U);
    EXPECT_EQ(af.lateral_poles.size(), 9U);
}

TEST(Airframe, OutOfRangeNamesFileLineFieldAndRange) {
    const std::string text = replace(default_text(), "mass: 1.959", "mass: -3");
    const std::string err = error_of(text);
    const std::string where = "af.yaml:" + std::to_string(line_of(text, "mass: -3")) + ":";
    EXPECT_NE(err.find(where), std::string::npos) << err;
    EXPECT_NE(err.find("mass"), std::string::npos) << err;
    EXPECT_NE(err.find("out of range"), std::string::npos) << err;
}

TEST(Airframe, UnknownKeyRejected) {
    const std::string text = replace(default_text(), "  span: 1.27", "  spam: 1.27");
    const std::string err = error_of(text);
    EXPECT_NE(err.find("geometry.spam"), std::string::npos) << err;
    EXPECT_NE(err.find("unknown key"), std::string::npos) << err;
}

TEST(Airframe, MissingFieldRejected) {
    const std::string err = error_of(replace(default_text(), "cl_alpha: 4.58,", ""));
    EXPECT_NE(err.find("aero.lift.cl_alpha"), std::string::npos) << err;
    EXPECT_NE(err.find("missing"), std::string::npos) << err;
}

TEST(Airframe, PoleCountAndStabilityChecked) {
    EXPECT_NE(error_of(replace(default_text(), "- [-0.8, 0.0]", "")).find("need 8"),
              std::string::npos);
    EXPECT_NE(error_of(replace(default_text(), "[-0.8, 0.0]", "[0.8, 0.0]")).find("stable"),
              std::string::npos);
}

TEST(Airframe, MissingFileAndBadSyntax) {
    EXPECT_THROW((void)load_airframe("/nonexistent/af.yaml"), ConfigError);
    EXPECT_NE(error_of("mass: [1, 2").find("af.yaml:"), std::string::npos);
}

}  // namespace
}  // namespace swarm::plant
