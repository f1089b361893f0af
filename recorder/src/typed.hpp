#pragma once
// Internal: the swarm's message types (mw::Messages) behind one dispatch, and the bridge to
// mw/codec.hpp. The only place in recorder/ that knows how a message becomes bytes. Nothing here
// names a message type: a message added to mw::Messages is recorded, replayed and exported.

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

/// A message type by its position in mw::Messages.
using Kind = std::size_t;
inline constexpr std::size_t kKindCount = mw::Messages::size;

using mw::Tag;

/// Calls fn(Tag<T>{}) for the message type of the kind (k < kKindCount).
template <class Fn>
decltype(auto) visit_kind(Kind k, Fn&& fn) {
    return mw::Messages::visit(k, fn);
}

template <class T>
std::string_view topic_of() {
    return mw::Description<T>::kTopic;
}

/// Default topic name of each kind.
inline std::string_view default_topic(Kind k) {
    return visit_kind(k, [](auto tag) { return topic_of<typename decltype(tag)::type>(); });
}
/// QoS profile of the swarm's own writers (used by replay).
inline std::string_view default_qos(Kind k) {
    return visit_kind(k,
                      [](auto tag) { return mw::Description<typename decltype(tag)::type>::kQos; });
}
/// QoS profile of a recorder's reader: matches the swarm's writers (deeper history for states).
inline std::string_view record_qos(Kind k) {
    return visit_kind(k, [](auto tag) { return mw::record_qos<typename decltype(tag)::type>(); });
}

/// The message's own per-writer sequence number, where its description names one (used when the
/// middleware does not expose the RTPS one: Cyclone 0.10).
template <class T>
std::optional<std::uint64_t> app_sequence(const T& m) {
    if constexpr (requires { mw::Description<T>::kSequence; }) {
        return m.*mw::Description<T>::kSequence;
    } else {
        return std::nullopt;
    }
}

inline std::optional<Kind> kind_of_topic(std::string_view topic) {
    for (Kind k = 0; k < kKindCount; ++k) {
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
    for (Kind k = 0; k < kKindCount; ++k) {
        const bool match = visit_kind(k, [&](auto tag) {
            return mw::codec::type_name<typename decltype(tag)::type>() == type;
        });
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
    return p.reader<T>(topic, qos, mw::kAllPartitions);  // every agent's partition too
}

template <class T>
std::unique_ptr<mw::Writer<T>> make_writer(mw::Participant& p, const std::string& topic,
                                           std::string_view qos) {
    return p.writer<T>(topic, qos);
}

}  // namespace swarm::recorder::detail
