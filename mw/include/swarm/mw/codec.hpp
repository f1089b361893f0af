#pragma once
// Vendor-neutral serialized form of the domain messages: exactly the CDR payload both vendors put
// on the wire for the @final types of idl/swarm.idl (XCDR1 = plain CDR, little endian, with the
// 4-byte RTPS encapsulation header 00 01 00 00 in front). Written by hand, no DDS headers; the
// unit test checks byte equality against the Fast DDS and Cyclone serializers.
//
// The recorder stores these bytes (with type_name<T>()), replay decodes them and republishes via
// the typed writers, so a record made over one vendor replays over the other.

#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "swarm/mw/messages.hpp"

namespace swarm::mw::codec {

using Bytes = std::vector<std::uint8_t>;

/// DDS type names (as registered with both vendors and announced in discovery).
inline constexpr std::string_view kStateType = "swarm::State";
inline constexpr std::string_view kCommandType = "swarm::FormationCommand";
inline constexpr std::string_view kRunType = "swarm::RunControl";
inline constexpr std::string_view kClockType = "swarm::ClockGrant";
inline constexpr std::string_view kLinkStatsType = "swarm::LinkStats";

template <class T>
constexpr std::string_view type_name() noexcept;
template <>
constexpr std::string_view type_name<msg::AgentState>() noexcept {
    return kStateType;
}
template <>
constexpr std::string_view type_name<msg::FormationCommand>() noexcept {
    return kCommandType;
}
template <>
constexpr std::string_view type_name<msg::RunControl>() noexcept {
    return kRunType;
}
template <>
constexpr std::string_view type_name<msg::ClockGrant>() noexcept {
    return kClockType;
}
template <>
constexpr std::string_view type_name<msg::LinkStats>() noexcept {
    return kLinkStatsType;
}

/// Serialize (little-endian CDR with encapsulation header). Never throws except std::bad_alloc.
Bytes encode(const msg::AgentState& m);
Bytes encode(const msg::FormationCommand& m);
Bytes encode(const msg::RunControl& m);
Bytes encode(const msg::ClockGrant& m);
Bytes encode(const msg::LinkStats& m);

/// Deserialize; accepts both CDR_LE (00 01) and CDR_BE (00 00) encapsulations and up to 3 bytes
/// of trailing padding. Returns false (out unspecified) on a truncated, oversized or otherwise
/// malformed payload; never throws.
[[nodiscard]] bool decode(std::span<const std::uint8_t> bytes, msg::AgentState& out) noexcept;
[[nodiscard]] bool decode(std::span<const std::uint8_t> bytes, msg::FormationCommand& out) noexcept;
[[nodiscard]] bool decode(std::span<const std::uint8_t> bytes, msg::RunControl& out) noexcept;
[[nodiscard]] bool decode(std::span<const std::uint8_t> bytes, msg::ClockGrant& out) noexcept;
[[nodiscard]] bool decode(std::span<const std::uint8_t> bytes, msg::LinkStats& out) noexcept;

template <class T>
[[nodiscard]] std::optional<T> decode_as(std::span<const std::uint8_t> bytes) noexcept {
    T out{};
    if (!decode(bytes, out)) return std::nullopt;
    return out;
}

}  // namespace swarm::mw::codec
