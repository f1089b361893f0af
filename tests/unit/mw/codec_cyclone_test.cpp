// The codec's bytes equal the serialized payload Cyclone DDS delivers (dds_takecdr on a reader of
// a local writer), and the codec decodes Cyclone's bytes back to the same message.
#include <dds/dds.h>
#include <dds/ddsi/ddsi_serdata.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>

#include "codec_samples.hpp"
#include "convert.hpp"
#include "qos_map.hpp"
#include "swarm/mw/codec.hpp"

namespace swarm::mw {
namespace {

using test::operator==;

constexpr dds_domainid_t kDomain = 11;  // this test's own domain (mw range 10-29)

class CodecCyclone : public ::testing::Test {
  protected:
    static void SetUpTestSuite() {
        std::ifstream in(qos::config_file(qos::kCycloneConfigFile));
        std::ostringstream xml;
        xml << in.rdbuf();
        domain_ = dds_create_domain(kDomain, xml.str().c_str());
        ASSERT_GT(domain_, 0) << dds_strretcode(domain_);
        participant_ = dds_create_participant(kDomain, nullptr, nullptr);
        ASSERT_GT(participant_, 0);
    }
    static void TearDownTestSuite() { dds_delete(domain_); }

    /// Writes `m` on a fresh topic and returns the serialized payload a local reader receives.
    template <class Wire, class Msg>
    codec::Bytes cyclone_bytes(const dds_topic_descriptor_t& desc, const Msg& m) {
        const std::string name = "codec_" + std::to_string(++topics_);
        const dds_entity_t topic =
            dds_create_topic(participant_, &desc, name.c_str(), nullptr, nullptr);
        EXPECT_GT(topic, 0);
        EXPECT_EQ(std::string(desc.m_typename), codec::type_name<Msg>());
        const auto q = cyclonedds::to_qos(qos::profile("command"));
        const dds_entity_t reader = dds_create_reader(participant_, topic, q.get(), nullptr);
        const dds_entity_t writer = dds_create_writer(participant_, topic, q.get(), nullptr);
        Wire wire{};
        cyclonedds::to_wire(m, wire);
        EXPECT_EQ(dds_write(writer, &wire), DDS_RETCODE_OK);
        codec::Bytes out;
        ddsi_serdata* sd = nullptr;
        dds_sample_info_t info;
        for (int i = 0; i < 200 && out.empty(); ++i) {
            if (dds_takecdr(reader, &sd, 1, &info, DDS_ANY_STATE) == 1) {
                out.resize(ddsi_serdata_size(sd));
                ddsi_serdata_to_ser(sd, 0, out.size(), out.data());
                ddsi_serdata_unref(sd);
            } else {
                dds_sleepfor(DDS_MSECS(5));
            }
        }
        dds_delete(writer);
        dds_delete(reader);
        dds_delete(topic);
        return out;
    }

    template <class Wire, class Msg>
    void expect_same_bytes(const dds_topic_descriptor_t& desc, const Msg& m) {
        const codec::Bytes cyc = cyclone_bytes<Wire>(desc, m);
        ASSERT_FALSE(cyc.empty()) << "no sample from Cyclone for " << codec::type_name<Msg>();
        const codec::Bytes ours = codec::encode(m);
        // Cyclone pads the payload to a multiple of 4 and records the padding in the low bits of
        // the encapsulation options (XTypes 7.6.3.1.2); the data bytes must be identical.
        const std::size_t pad = cyc[3] & 0x3u;
        if (pad != 0) {
            std::printf("%s: Cyclone payload %zu bytes = %zu data + %zu padding\n",
                        std::string(codec::type_name<Msg>()).c_str(), cyc.size(), ours.size(), pad);
        }
        ASSERT_EQ(cyc.size(), ours.size() + pad) << codec::type_name<Msg>();
        EXPECT_EQ(
            codec::Bytes(cyc.begin() + 4, cyc.begin() + 4 + static_cast<long>(ours.size()) - 4),
            codec::Bytes(ours.begin() + 4, ours.end()))
            << codec::type_name<Msg>();
        EXPECT_EQ(cyc[0], ours[0]);
        EXPECT_EQ(cyc[1], ours[1]);
        const auto back = codec::decode_as<Msg>(cyc);
        ASSERT_TRUE(back.has_value()) << codec::type_name<Msg>();
        EXPECT_TRUE(*back == m);
    }

    static inline dds_entity_t domain_ = 0;
    static inline dds_entity_t participant_ = 0;
    int topics_ = 0;
};

TEST_F(CodecCyclone, BytesEqualCycloneSerializedPayload) {
    test::Samples s;
    for (int i = 0; i < 3; ++i) {
        expect_same_bytes<swarm_State>(swarm_State_desc, s.state());
        expect_same_bytes<swarm_FormationCommand>(swarm_FormationCommand_desc, s.command());
        expect_same_bytes<swarm_RunControl>(swarm_RunControl_desc, s.run());
        const msg::ClockGrant g = s.clock(static_cast<std::size_t>(2 * i + 1));
        expect_same_bytes<swarm_ClockGrant>(swarm_ClockGrant_desc, g);
        expect_same_bytes<swarm_LinkStats>(swarm_LinkStats_desc, s.stats());
        expect_same_bytes<swarm_Beacon>(swarm_Beacon_desc, s.make<msg::Beacon>());
    }
}

}  // namespace
}  // namespace swarm::mw
