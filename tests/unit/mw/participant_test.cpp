// The seam's own contract: vendor names, configuration errors, entity lifetime.
#include "swarm/mw/participant.hpp"

#include <gtest/gtest.h>

#include "swarm/common/error.hpp"

namespace swarm::mw {
namespace {

constexpr std::uint32_t kDomain = 17;  // this test's own domain (mw range 10-29)

TEST(Vendor, ParsesBothNamesAndRejectsOthersListingAllowedValues) {
    EXPECT_EQ(parse_vendor("fastdds"), Vendor::kFastDds);
    EXPECT_EQ(parse_vendor("cyclonedds"), Vendor::kCycloneDds);
    EXPECT_EQ(vendor_name(parse_vendor(vendor_name(Vendor::kFastDds))), "fastdds");
    try {
        (void)parse_vendor("opendds");
        FAIL();
    } catch (const ConfigError& e) {
        EXPECT_NE(std::string(e.what()).find("cyclonedds"), std::string::npos);
    }
}

TEST(NetworkConfig, NamesMapToFilesAndOneVendorConfigurationsRejectTheOther) {
    EXPECT_EQ(network_config_path("loopback", Vendor::kFastDds), "");
    EXPECT_EQ(network_config_path("loopback", Vendor::kCycloneDds), "");
    const std::string shm = network_config_path("fastdds-shm-only", Vendor::kFastDds);
    EXPECT_NE(shm.find("fastdds_shm_only.xml"), std::string::npos) << shm;
    for (const char* bad : {"fastdds-shm", "", "udp"}) {
        try {
            (void)network_config_path(bad, Vendor::kFastDds);
            FAIL() << bad;
        } catch (const ConfigError& e) {
            EXPECT_NE(std::string(e.what()).find("fastdds-shm-only"), std::string::npos);
        }
    }
    try {
        (void)network_config_path("fastdds-shm-only", Vendor::kCycloneDds);
        FAIL();
    } catch (const ConfigError& e) {
        EXPECT_NE(std::string(e.what()).find("cyclonedds"), std::string::npos) << e.what();
    }
}

class Lifetime : public ::testing::TestWithParam<Vendor> {};

TEST_P(Lifetime, EntitiesMayOutliveTheirParticipantObject) {
    ParticipantConfig cfg{GetParam(), kDomain, "lifetime", {}, {}};
    auto p = make_participant(cfg);
    EXPECT_EQ(p->vendor(), GetParam());
    auto w = p->writer<msg::AgentState>("lifetime_state", "state");
    auto r = p->reader<msg::AgentState>("lifetime_state", "state");
    p.reset();
    EXPECT_TRUE(w->write(msg::AgentState{}));
    std::vector<Received<msg::AgentState>> got;
    (void)r->take(got);
    w.reset();
    r.reset();
}

TEST_P(Lifetime, MissingNetworkConfigIsAConfigError) {
    ParticipantConfig cfg{GetParam(), kDomain, "bad", "/nonexistent/swarm-dds.xml", {}};
    EXPECT_THROW((void)make_participant(cfg), ConfigError);
}

TEST_P(Lifetime, OneTopicNameCannotCarryTwoTypes) {
    ParticipantConfig cfg{GetParam(), kDomain, "types", {}, {}};
    auto p = make_participant(cfg);
    auto w = p->writer<msg::AgentState>("two_types", "state");
    EXPECT_THROW({ (void)p->writer<msg::FormationCommand>("two_types", "command"); }, ConfigError);
}

INSTANTIATE_TEST_SUITE_P(BothVendors, Lifetime,
                         ::testing::Values(Vendor::kFastDds, Vendor::kCycloneDds),
                         [](const auto& tp) { return std::string(vendor_name(tp.param)); });

}  // namespace
}  // namespace swarm::mw
