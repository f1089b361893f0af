// The codec's bytes equal what Fast DDS's generated serializer puts on the wire, and the codec
// decodes Fast DDS's bytes back to the same message.
#include <gtest/gtest.h>

#include "codec_samples.hpp"
#include "convert.hpp"
#include "swarm/mw/codec.hpp"
#include "swarm_idl_fastdds/swarmPubSubTypes.h"

namespace swarm::mw {
namespace {

using test::operator==;

template <class PubSubType, class Wire, class Msg>
void expect_same_bytes(const Msg& m) {
    PubSubType type;
    EXPECT_EQ(type.getName(), codec::type_name<Msg>());
    Wire wire;
    fastdds::to_wire(m, wire);
    eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&wire)());
    ASSERT_TRUE(type.serialize(&wire, &payload));
    const codec::Bytes fast(payload.data, payload.data + payload.length);
    EXPECT_EQ(codec::encode(m), fast) << codec::type_name<Msg>();
    const auto back = codec::decode_as<Msg>(fast);
    ASSERT_TRUE(back.has_value());
    EXPECT_TRUE(*back == m);
    // And Fast DDS reads the codec's bytes.
    const codec::Bytes ours = codec::encode(m);
    eprosima::fastrtps::rtps::SerializedPayload_t in(static_cast<std::uint32_t>(ours.size()));
    std::copy(ours.begin(), ours.end(), in.data);
    in.length = static_cast<std::uint32_t>(ours.size());
    Wire decoded;
    ASSERT_TRUE(type.deserialize(&in, &decoded));
    Msg again;
    fastdds::from_wire(decoded, again);
    EXPECT_TRUE(again == m);
}

TEST(CodecFastDds, BytesEqualTheGeneratedSerializer) {
    test::Samples s;
    for (int i = 0; i < 5; ++i) {
        expect_same_bytes<::swarm::StatePubSubType, ::swarm::State>(s.state());
        expect_same_bytes<::swarm::FormationCommandPubSubType, ::swarm::FormationCommand>(
            s.command());
        expect_same_bytes<::swarm::RunControlPubSubType, ::swarm::RunControl>(s.run());
        expect_same_bytes<::swarm::ClockGrantPubSubType, ::swarm::ClockGrant>(
            s.clock(static_cast<std::size_t>(3 * i)));
        expect_same_bytes<::swarm::LinkStatsPubSubType, ::swarm::LinkStats>(s.stats());
    }
}

}  // namespace
}  // namespace swarm::mw
