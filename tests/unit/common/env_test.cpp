// Experiment knobs from the environment: a bad value is an error naming the variable and the
// value (a non-number used to become 0 ms silently, a switch other than "1" silently off).
#include "swarm/common/env.hpp"

#include <gtest/gtest.h>

#include <string>

#include "swarm/common/error.hpp"

namespace swarm {
namespace {

std::string error_of(const char* value) {
    try {
        (void)parse_env_number("SWARM_X_MS", value, 0.0, 100.0);
    } catch (const ConfigError& e) {
        return e.what();
    }
    return "";
}

TEST(EnvKnob, ANumberInRangeIsTakenAndUnsetIsNone) {
    EXPECT_EQ(parse_env_number("SWARM_X_MS", nullptr, 0.0, 100.0), std::nullopt);
    EXPECT_EQ(parse_env_number("SWARM_X_MS", "", 0.0, 100.0), std::nullopt);
    EXPECT_EQ(parse_env_number("SWARM_X_MS", "0", 0.0, 100.0), 0.0);
    EXPECT_EQ(parse_env_number("SWARM_X_MS", "2.5", 0.0, 100.0), 2.5);
    EXPECT_EQ(parse_env_number("SWARM_X_MS", "1e2", 0.0, 100.0), 100.0);
}

TEST(EnvKnob, ABadNumberIsAnErrorNamingVariableAndValue) {
    for (const char* bad : {"abc", "5ms", " ", "nan", "inf", "-1", "100.5", "1e999", "0x"}) {
        const std::string e = error_of(bad);
        EXPECT_NE(e.find("SWARM_X_MS='" + std::string(bad) + "'"), std::string::npos)
            << bad << ": " << e;
        EXPECT_NE(e.find("[0, 100]"), std::string::npos) << e;
    }
}

TEST(EnvKnob, ASwitchIsZeroOrOne) {
    EXPECT_FALSE(parse_env_flag("SWARM_X", nullptr));
    EXPECT_FALSE(parse_env_flag("SWARM_X", ""));
    EXPECT_FALSE(parse_env_flag("SWARM_X", "0"));
    EXPECT_TRUE(parse_env_flag("SWARM_X", "1"));
    for (const char* bad : {"yes", "true", "10", "on", " 1"}) {
        try {
            (void)parse_env_flag("SWARM_X", bad);
            ADD_FAILURE() << bad << " was taken";
        } catch (const ConfigError& e) {
            EXPECT_NE(std::string(e.what()).find("SWARM_X='" + std::string(bad) + "'"),
                      std::string::npos)
                << e.what();
        }
    }
}

}  // namespace
}  // namespace swarm
