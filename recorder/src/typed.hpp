#pragma once
// Internal: the five swarm message types behind one dispatch, and the bridge to mw/codec.hpp.
// The only place in recorder/ that knows how a message becomes bytes.

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "swarm/mw/codec.hpp"
#include "swarm/mw/messages.hpp"
#include "swarm/mw/participant.hpp"

namespace swarm::recorder::detail {

enum class Kind { kState, kCommand, kRun, kClock, kStats };

template <class T>
struct Tag {
    using type = T;
};

/// Calls fn(Tag<T>{}) for the message type of the kind.
template <class Fn>
decltype(auto) visit_kind(Kind k, Fn&& fn) {
    switch (k) {
        case Kind::kState:
            return fn(Tag<msg::AgentState>{});
        case Kind::kCommand:
            return fn(Tag<msg::FormationCommand>{});
        case Kind::kRun:
            return fn(Tag<msg::RunControl>{});
        case Kind::kClock:
            return fn(Tag<msg::ClockGrant>{});
        case Kind::kStats:
            break;
    }
    return fn(Tag<msg::LinkStats>{});
}

inline constexpr Kind kAllKinds[] = {Kind::kState, Kind::kCommand, Kind::kRun, Kind::kClock,
                                     Kind::kStats};

/// Default topic name and QoS profile of each kind.
inline std::string_view default_topic(Kind k) {
    switch (k) {
        case Kind::kState:
            return mw::kStateTopic;
        case Kind::kCommand:
            return mw::kCommandTopic;
        case Kind::kRun:
            return mw::kRunTopic;
        case Kind::kClock:
            return mw::kClockTopic;
        case Kind::kStats:
            break;
    }
    return mw::kLinkStatsTopic;
}
/// QoS profile of the swarm's own writers (used by replay).
inline std::string_view default_qos(Kind k) {
    switch (k) {
        case Kind::kState:
            return "state";
        case Kind::kCommand:
            return "command";
        case Kind::kRun:
            return "run";
        case Kind::kClock:
            return "clock";
        case Kind::kStats:
            break;
    }
    return "stats";
}

/// QoS profile of a recorder's reader: matches the swarm's writers, deeper history for states.
inline std::string_view record_qos(Kind k) {
    return k == Kind::kState ? std::string_view("state_record") : default_qos(k);
}

/// The message's own per-writer sequence number, where it has one (used when the middleware
/// does not expose the RTPS one: Cyclone 0.10).
inline std::optional<std::uint64_t> app_sequence(const msg::AgentState& m) { return m.seq; }
inline std::optional<std::uint64_t> app_sequence(const msg::FormationCommand& m) { return m.seq; }
// Grants carry a horizon that advances by several steps (and repeats after a removal): no
// per-sample number; arrivals are counted.
inline std::optional<std::uint64_t> app_sequence(const msg::ClockGrant&) { return std::nullopt; }
inline std::optional<std::uint64_t> app_sequence(const msg::RunControl&) { return std::nullopt; }
inline std::optional<std::uint64_t> app_sequence(const msg::LinkStats&) { return std::nullopt; }

inline std::optional<Kind> kind_of_topic(std::string_view topic) {
    for (Kind k : kAllKinds) {
        if (default_topic(k) == topic) return k;
    }
    return std::nullopt;
}

// ---- codec bridge -----------------------------------------------------------------------
template <class T>
std::string type_name_of() {
    return std::string(mw::codec::type_name<T>());
}

inline std::optional<Kind> kind_of_type(std::string_view type) {
    for (Kind k : kAllKinds) {
        const bool match = visit_kind(
            k, [&](auto tag) { return type_name_of<typename decltype(tag)::type>() == type; });
        if (match) return k;
    }
    return std::nullopt;
}

template <class T>
std::vector<std::uint8_t> encode(const T& sample) {
    return mw::codec::encode(sample);
}

/// false if the bytes are not a valid serialized T.
template <class T>
bool decode(std::span<const std::uint8_t> bytes, T& out) {
    return mw::codec::decode(bytes, out);
}

// ---- typed participant access -------------------------------------------------------------
template <class T>
std::unique_ptr<mw::Reader<T>> make_reader(mw::Participant& p, const std::string& topic,
                                           std::string_view qos) {
    if constexpr (std::is_same_v<T, msg::AgentState>) return p.state_reader(topic, qos);
    if constexpr (std::is_same_v<T, msg::FormationCommand>) return p.command_reader(topic, qos);
    if constexpr (std::is_same_v<T, msg::RunControl>) return p.run_reader(topic, qos);
    if constexpr (std::is_same_v<T, msg::ClockGrant>) return p.clock_reader(topic, qos);
    if constexpr (std::is_same_v<T, msg::LinkStats>) return p.stats_reader(topic, qos);
}

template <class T>
std::unique_ptr<mw::Writer<T>> make_writer(mw::Participant& p, const std::string& topic,
                                           std::string_view qos) {
    if constexpr (std::is_same_v<T, msg::AgentState>) return p.state_writer(topic, qos);
    if constexpr (std::is_same_v<T, msg::FormationCommand>) return p.command_writer(topic, qos);
    if constexpr (std::is_same_v<T, msg::RunControl>) return p.run_writer(topic, qos);
    if constexpr (std::is_same_v<T, msg::ClockGrant>) return p.clock_writer(topic, qos);
    if constexpr (std::is_same_v<T, msg::LinkStats>) return p.stats_writer(topic, qos);
}

}  // namespace swarm::recorder::detail
