// Properties of the profile definitions themselves (no DDS).
#include "swarm/qos/profiles.hpp"

#include <gtest/gtest.h>

#include <set>

#include "swarm/common/error.hpp"

namespace swarm::qos {
namespace {

TEST(QosProfiles, NamesAreUniqueAndLookupFindsEach) {
    std::set<std::string> names;
    for (const Profile& p : profiles()) {
        EXPECT_TRUE(names.insert(p.name).second) << p.name;
        EXPECT_EQ(&profile(p.name), &p);
    }
    for (const char* required : {"state", "state_lockstep", "command", "run", "clock", "stats"}) {
        EXPECT_TRUE(names.contains(required)) << required;
    }
}

TEST(QosProfiles, UnknownNameThrowsConfigErrorListingKnownNames) {
    try {
        (void)profile("nope");
        FAIL() << "no exception";
    } catch (const ConfigError& e) {
        EXPECT_NE(std::string(e.what()).find("state_lockstep"), std::string::npos) << e.what();
    }
}

TEST(QosProfiles, ResourceLimitsAreConsistentAndAboveFastDdsDefaults) {
    for (const Profile& p : profiles()) {
        SCOPED_TRACE(describe(p));
        // Fast DDS silently drops instances beyond max_instances (default 10).
        EXPECT_GE(p.limits.max_instances, 1000);
        EXPECT_GE(p.limits.max_samples_per_instance, p.depth);
        EXPECT_GE(p.limits.max_samples, p.limits.max_samples_per_instance);
        EXPECT_GE(static_cast<std::int64_t>(p.limits.max_samples),
                  static_cast<std::int64_t>(p.depth) * p.limits.max_instances);
        EXPECT_GE(p.depth, 1);
        EXPECT_GT(p.heartbeat_period_ns, 0);
        EXPECT_LE(p.heartbeat_period_ns, 200'000'000);  // Fast->Cyclone late joiners
    }
}

TEST(QosProfiles, CommandsAndRunControlReachLateJoiners) {
    for (const char* name : {"command", "run"}) {
        const Profile& p = profile(name);
        EXPECT_EQ(p.reliability, Reliability::kReliable) << name;
        EXPECT_EQ(p.durability, Durability::kTransientLocal) << name;
    }
}

TEST(QosProfiles, LockstepStateKeepsAtLeastTwoSamplesPerAgent) {
    const Profile& p = profile("state_lockstep");
    EXPECT_EQ(p.reliability, Reliability::kReliable);
    EXPECT_GE(p.depth, 2);
}

TEST(QosProfiles, ConfigFileHonoursEnvironmentDirectory) {
    const std::string dir = ::testing::TempDir();
    ASSERT_EQ(setenv("SWARM_DDS_CONFIG_DIR", dir.c_str(), 1), 0);
    EXPECT_EQ(config_dir(), dir);
    EXPECT_THROW((void)config_file("does-not-exist.xml"), ConfigError);
    ASSERT_EQ(unsetenv("SWARM_DDS_CONFIG_DIR"), 0);
    EXPECT_NO_THROW((void)config_file(kFastDdsConfigFile));
    EXPECT_NO_THROW((void)config_file(kCycloneConfigFile));
}

}  // namespace
}  // namespace swarm::qos
