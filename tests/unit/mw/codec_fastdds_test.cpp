// The codec's bytes equal what Fast DDS's generated serializer puts on the wire, and the codec
// decodes Fast DDS's bytes back to the same message. The Fast DDS backend serializes with the
// codec, so this test is what ties the descriptions (messages.hpp) to fastddsgen's code of
// idl/swarm.idl: bytes, type name, size and instance key.
#include <gtest/gtest.h>

#include "codec_samples.hpp"
#include "swarm/mw/codec.hpp"
#include "swarm_idl_fastdds/swarmPubSubTypes.h"

namespace swarm::mw {
namespace {

using test::operator==;

// The one place besides the IDL where the generated accessors are named: the reference the
// descriptions are checked against.
void to_generated(const msg::AgentState& in, ::swarm::State& out) {
    out.id(in.id);
    out.seq(in.seq);
    out.step(in.step);
    out.t(in.t);
    out.position(in.position);
    out.velocity(in.velocity);
    out.euler(in.euler);
    out.body_rates(in.body_rates);
    out.phase(in.phase);
    out.neighbours(in.neighbours);
}
void to_generated(const msg::FormationCommand& in, ::swarm::FormationCommand& out) {
    out.seq(in.seq);
    out.phase(in.phase);
    out.t_effective(in.t_effective);
    out.mu(in.mu);
    out.r(in.r);
    out.c_r(in.c_r);
    out.l_r(in.l_r);
    out.c_h(in.c_h);
    out.c_e(in.c_e);
    out.l_e(in.l_e);
    out.k(in.k);
    out.u_x(in.u_x);
}
void to_generated(const msg::RunControl& in, ::swarm::RunControl& out) {
    out.run_id(in.run_id);
    out.epoch_ns(in.epoch_ns);
    out.duration(in.duration);
    out.run_state(in.state);
    out.time_mode(in.time_mode);
}
void to_generated(const msg::ClockGrant& in, ::swarm::ClockGrant& out) {
    out.step(in.step);
    out.t(in.t);
    out.run_id(in.run_id);
    out.command_seq(in.command_seq);
    out.members(in.members);
}
void to_generated(const msg::LinkStats& in, ::swarm::LinkStats& out) {
    out.receiver(in.receiver);
    out.sender(in.sender);
    out.t(in.t);
    out.offered(in.offered);
    out.dropped(in.dropped);
    out.delayed(in.delayed);
    out.used(in.used);
    out.rejected(in.rejected);
}
void to_generated(const msg::Beacon& in, ::swarm::Beacon& out) {
    out.id(in.id);
    out.step(in.step);
    out.t(in.t);
    out.position(in.position);
    out.velocity(in.velocity);
}

template <class PubSubType, class Wire, class Msg>
void expect_same_bytes(const Msg& m) {
    PubSubType type;
    EXPECT_EQ(type.getName(), codec::type_name<Msg>());
    EXPECT_EQ(type.m_typeSize, codec::max_size<Msg>()) << codec::type_name<Msg>();
    EXPECT_EQ(type.m_isGetKeyDefined, codec::has_key<Msg>()) << codec::type_name<Msg>();
    Wire wire;
    to_generated(m, wire);
    eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&wire)());
    ASSERT_TRUE(type.serialize(&wire, &payload));
    const codec::Bytes fast(payload.data, payload.data + payload.length);
    EXPECT_EQ(codec::encode(m), fast) << codec::type_name<Msg>();
    const auto back = codec::decode_as<Msg>(fast);
    ASSERT_TRUE(back.has_value());
    EXPECT_TRUE(*back == m);
    if constexpr (codec::has_key<Msg>()) {
        eprosima::fastrtps::rtps::InstanceHandle_t h;
        ASSERT_TRUE(type.getKey(&wire, &h, false));
        const auto ours = codec::key_hash(m);
        for (std::size_t i = 0; i < ours.size(); ++i) {
            EXPECT_EQ(ours[i], h.value[i]) << codec::type_name<Msg>() << " key byte " << i;
        }
    }
    // And Fast DDS reads the codec's bytes to the same message (serialized again: same bytes).
    const codec::Bytes ours = codec::encode(m);
    eprosima::fastrtps::rtps::SerializedPayload_t in(static_cast<std::uint32_t>(ours.size()));
    std::copy(ours.begin(), ours.end(), in.data);
    in.length = static_cast<std::uint32_t>(ours.size());
    Wire decoded;
    ASSERT_TRUE(type.deserialize(&in, &decoded));
    eprosima::fastrtps::rtps::SerializedPayload_t again(type.getSerializedSizeProvider(&decoded)());
    ASSERT_TRUE(type.serialize(&decoded, &again));
    EXPECT_EQ(codec::Bytes(again.data, again.data + again.length), ours);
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
        expect_same_bytes<::swarm::BeaconPubSubType, ::swarm::Beacon>(s.make<msg::Beacon>());
    }
}

}  // namespace
}  // namespace swarm::mw
