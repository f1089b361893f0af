// The hand-written codec: round trips, the CDR layout, and rejection of malformed payloads.
#include "swarm/mw/codec.hpp"

#include <gtest/gtest.h>

#include "codec_samples.hpp"

namespace swarm::mw {
namespace {

using test::operator==;

template <class T>
void expect_round_trip(const T& m) {
    const codec::Bytes b = codec::encode(m);
    const auto back = codec::decode_as<T>(b);
    ASSERT_TRUE(back.has_value()) << codec::type_name<T>();
    EXPECT_TRUE(*back == m) << codec::type_name<T>();
    // Every strict prefix is truncated: rejected, not misread.
    for (std::size_t n = 0; n < b.size(); ++n) {
        EXPECT_FALSE(codec::decode_as<T>(std::span(b.data(), n)).has_value())
            << codec::type_name<T>() << " prefix " << n;
    }
}

TEST(Codec, RoundTripsEveryMessageType) {
    test::Samples s;
    for (int i = 0; i < 20; ++i) {
        expect_round_trip(s.state());
        expect_round_trip(s.command());
        expect_round_trip(s.run());
        expect_round_trip(s.clock(static_cast<std::size_t>(i)));
        expect_round_trip(s.stats());
    }
}

TEST(Codec, StateLayoutIsLittleEndianCdrWithAlignment) {
    msg::AgentState m;
    m.id = 0x01020304;
    m.seq = 7;
    m.neighbours = 9;
    const codec::Bytes b = codec::encode(m);
    ASSERT_EQ(b.size(), 4u + 136u);  // header + u32, pad 4, 2 u64, 13 doubles, 2 u32
    EXPECT_EQ((codec::Bytes{b.begin(), b.begin() + 8}),
              (codec::Bytes{0x00, 0x01, 0x00, 0x00, 0x04, 0x03, 0x02, 0x01}));
    EXPECT_EQ(b[4 + 8], 7);    // seq aligned to 8 after the 4-byte id
    EXPECT_EQ(b[4 + 132], 9);  // neighbours is the last u32
}

TEST(Codec, DecodesBigEndianEncapsulation) {
    msg::LinkStats m{1, 2, 3.5, 4, 5, 6, 7, 8};
    codec::Bytes le = codec::encode(m);
    // Build the big-endian form by swapping every field in place (all fields are aligned).
    codec::Bytes be = le;
    be[1] = 0x00;
    auto swap = [&](std::size_t at, std::size_t n) {
        for (std::size_t i = 0; i < n / 2; ++i) std::swap(be[at + i], be[at + n - 1 - i]);
    };
    swap(4, 4);
    swap(8, 4);
    for (std::size_t at = 12; at < be.size(); at += 8) swap(at, 8);
    const auto back = codec::decode_as<msg::LinkStats>(be);
    ASSERT_TRUE(back.has_value());
    EXPECT_TRUE(*back == m);
}

TEST(Codec, RejectsMalformedPayloads) {
    test::Samples s;
    codec::Bytes b = codec::encode(s.state());
    codec::Bytes bad_header = b;
    bad_header[1] = 0x07;  // unknown encapsulation (e.g. XCDR2)
    EXPECT_FALSE(codec::decode_as<msg::AgentState>(bad_header).has_value());
    codec::Bytes too_long = b;
    too_long.insert(too_long.end(), 8, 0);
    EXPECT_FALSE(codec::decode_as<msg::AgentState>(too_long).has_value());
    // A sequence length far beyond the payload is rejected without allocating it.
    codec::Bytes g = codec::encode(s.clock(2));
    // The member count follows step, t, run_id and command_seq (4 x 8 bytes).
    g[4 + 32] = 0xff;
    g[4 + 33] = 0xff;
    g[4 + 34] = 0xff;
    g[4 + 35] = 0x7f;
    EXPECT_FALSE(codec::decode_as<msg::ClockGrant>(g).has_value());
    EXPECT_FALSE(codec::decode_as<msg::RunControl>(codec::Bytes{}).has_value());
}

TEST(Codec, TypeNamesAreTheDdsNames) {
    EXPECT_EQ(codec::type_name<msg::AgentState>(), "swarm::State");
    EXPECT_EQ(codec::type_name<msg::FormationCommand>(), "swarm::FormationCommand");
    EXPECT_EQ(codec::type_name<msg::RunControl>(), "swarm::RunControl");
    EXPECT_EQ(codec::type_name<msg::ClockGrant>(), "swarm::ClockGrant");
    EXPECT_EQ(codec::type_name<msg::LinkStats>(), "swarm::LinkStats");
}

}  // namespace
}  // namespace swarm::mw
