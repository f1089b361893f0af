// "Both backends create entities with the same effective QoS": for every profile, a writer and a
// reader on each vendor, whose QoS is read back from the vendor entity (Fast DDS get_qos(),
// Cyclone dds_get_qos + dds_qget_*), must equal the profile definition.
#include <gtest/gtest.h>

#include "swarm/common/error.hpp"
#include "swarm/mw/participant.hpp"

namespace swarm::mw {
namespace {

constexpr std::uint32_t kDomain = 10;  // this test's own domain (mw range 10-29)

void expect_equal(const qos::Profile& want, const qos::Profile& got, const char* what) {
    EXPECT_EQ(want, got) << what << "\n  want " << qos::describe(want) << "\n  got  "
                         << qos::describe(got);
}

class EffectiveQos : public ::testing::TestWithParam<Vendor> {};

TEST_P(EffectiveQos, EveryProfileOnWriterAndReaderEqualsDefinition) {
    ParticipantConfig cfg;
    cfg.vendor = GetParam();
    cfg.domain = kDomain;
    cfg.name = "qos_test";
    auto p = make_participant(cfg);
    for (const qos::Profile& profile : qos::profiles()) {
        SCOPED_TRACE(profile.name);
        const std::string topic = "qos_test_" + profile.name;
        auto w = p->writer<msg::AgentState>(topic, profile.name);
        auto r = p->reader<msg::AgentState>(topic, profile.name);
        const auto wq = w->effective_qos();
        const auto rq = r->effective_qos();
        ASSERT_TRUE(wq.has_value());
        ASSERT_TRUE(rq.has_value());
        expect_equal(profile, *wq, "writer");
        expect_equal(profile, *rq, "reader");
    }
}

TEST_P(EffectiveQos, ProfileAppliesToEveryMessageType) {
    ParticipantConfig cfg;
    cfg.vendor = GetParam();
    cfg.domain = kDomain;
    auto p = make_participant(cfg);
    const qos::Profile& c = qos::profile("command");
    expect_equal(c, *p->writer<msg::FormationCommand>("qos_cmd", "command")->effective_qos(),
                 "command writer");
    expect_equal(c, *p->reader<msg::RunControl>("qos_run", "command")->effective_qos(),
                 "run reader");
    expect_equal(c, *p->writer<msg::ClockGrant>("qos_clock", "command")->effective_qos(),
                 "clock writer");
    expect_equal(c, *p->reader<msg::LinkStats>("qos_stats", "command")->effective_qos(),
                 "stats reader");
}

TEST_P(EffectiveQos, UnknownProfileIsAConfigError) {
    ParticipantConfig cfg;
    cfg.vendor = GetParam();
    cfg.domain = kDomain;
    auto p = make_participant(cfg);
    EXPECT_THROW({ (void)p->writer<msg::AgentState>("qos_bad", "no_such_profile"); }, ConfigError);
}

INSTANTIATE_TEST_SUITE_P(BothVendors, EffectiveQos,
                         ::testing::Values(Vendor::kFastDds, Vendor::kCycloneDds),
                         [](const auto& tp) { return std::string(vendor_name(tp.param)); });

}  // namespace
}  // namespace swarm::mw
