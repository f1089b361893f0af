// The Fast DDS backend's experiment knobs (SWARM_FASTDDS_*, issue 15's comparison runs): read
// from the environment as numbers of milliseconds or 0/1 switches; a bad value is a ConfigError
// naming the variable and the value (a non-number used to become a 0 ms heartbeat silently).
#include <gtest/gtest.h>
#include <stdlib.h>

#include <string>

#include "qos_map.hpp"
#include "swarm/common/error.hpp"

namespace swarm::mw::fastdds {
namespace {

// Sets one variable for the scope of a test and restores the environment after it.
class EnvGuard {
  public:
    EnvGuard(const char* name, const char* value) : name_(name) {
        if (const char* old = ::getenv(name)) old_ = old;
        ::setenv(name, value, 1);
    }
    ~EnvGuard() {
        if (old_.empty()) {
            ::unsetenv(name_);
        } else {
            ::setenv(name_, old_.c_str(), 1);
        }
    }
    EnvGuard(const EnvGuard&) = delete;
    EnvGuard& operator=(const EnvGuard&) = delete;

  private:
    const char* name_;
    std::string old_;
};

TEST(FastDdsKnobs, ValuesAreMillisecondsAndSwitches) {
    const EnvGuard hb("SWARM_FASTDDS_HB_MS", "2.5");
    const EnvGuard async("SWARM_FASTDDS_ASYNC", "1");
    const Knobs k = read_knobs();
    ASSERT_TRUE(k.heartbeat_period_ns.has_value());
    EXPECT_EQ(*k.heartbeat_period_ns, 2'500'000);
    EXPECT_FALSE(k.nack_response_delay_ns.has_value());
    EXPECT_TRUE(k.async);
    EXPECT_FALSE(k.no_piggyback);
}

TEST(FastDdsKnobs, ABadValueIsAnErrorNamingTheVariableAndTheValue) {
    const struct {
        const char* name;
        const char* value;
    } cases[] = {{"SWARM_FASTDDS_HB_MS", "fast"},
                 {"SWARM_FASTDDS_NACK_RESP_MS", "-3"},
                 {"SWARM_FASTDDS_HB_RESP_MS", "nan"},
                 {"SWARM_FASTDDS_NO_PIGGYBACK", "yes"},
                 {"SWARM_FASTDDS_ASYNC", "2"}};
    for (const auto& c : cases) {
        const EnvGuard g(c.name, c.value);
        try {
            (void)read_knobs();
            ADD_FAILURE() << c.name << "=" << c.value << " was taken";
        } catch (const ConfigError& e) {
            const std::string want = std::string(c.name) + "='" + c.value + "'";
            EXPECT_NE(std::string(e.what()).find(want), std::string::npos) << e.what();
        }
    }
}

}  // namespace
}  // namespace swarm::mw::fastdds
