#pragma once
// The vocabulary of a message description (messages.hpp gives one per message): its topic, DDS
// type name, default QoS profile and its fields in wire order. Templates visit the fields to
// serialize (codec.hpp), convert to a vendor's generated type (mw/cyclonedds), export CSV and
// dispatch by type (recorder/); so a field is spelled out in idl/swarm.idl, in its struct and in
// one line of its description, and nowhere else. No DDS headers here.

#include <cstddef>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <utility>

namespace swarm::mw {

/// One field of a message: its IDL member name, the struct member, its CSV column(s) (names with
/// the unit suffix of docs/recording.md; a Vec3 has three, comma separated) and whether it is
/// part of the DDS key.
template <class M, class V>
struct Field {
    using Message = M;
    using Value = V;
    std::string_view name;
    V M::*member;
    std::string_view csv;
    bool key = false;

    constexpr const V& of(const M& m) const { return m.*member; }
    constexpr V& of(M& m) const { return m.*member; }
};

template <class M, class V>
constexpr Field<M, V> field(std::string_view name, V M::*member, std::string_view csv) {
    return {name, member, csv, false};
}
/// A field of the DDS key (keys are written in field order).
template <class M, class V>
constexpr Field<M, V> key_field(std::string_view name, V M::*member, std::string_view csv) {
    return {name, member, csv, true};
}

/// Specialized once per message type in messages.hpp:
///   kTopic   default topic name            kType  DDS type name (idl module::struct)
///   kQos     QoS profile of its writers    kRecordQos (optional) profile of recorders' readers
///   kFields  std::tuple of field()/key_field() in IDL order
///   kSequence (optional) member holding a per-writer sequence number
template <class T>
struct Description;

/// True for the types that have a description (the messages of the swarm).
template <class T>
concept Described = requires {
    Description<T>::kTopic;
    Description<T>::kType;
    Description<T>::kQos;
    Description<T>::kFields;
};

/// Calls fn(field) for each field of T, in wire order.
template <Described T, class Fn>
constexpr void for_each_field(Fn&& fn) {
    std::apply([&](const auto&... f) { (fn(f), ...); }, Description<T>::kFields);
}

template <Described T>
inline constexpr std::size_t kFieldCount = std::tuple_size_v<decltype(Description<T>::kFields)>;

/// The QoS profile a recorder reads T with (kRecordQos if given, else kQos).
template <Described T>
constexpr std::string_view record_qos() {
    if constexpr (requires { Description<T>::kRecordQos; }) {
        return Description<T>::kRecordQos;
    } else {
        return Description<T>::kQos;
    }
}

template <class T>
struct Tag {
    using type = T;
};

/// A list of message types; visit() calls fn(Tag<T>{}) for each.
template <class... Ts>
struct TypeList {
    static constexpr std::size_t size = sizeof...(Ts);
    template <class Fn>
    static constexpr void for_each(Fn&& fn) {
        (fn(Tag<Ts>{}), ...);
    }
    /// fn(Tag<T>{}) for the i-th type (i < size); returns what fn returns.
    template <class Fn>
    static decltype(auto) visit(std::size_t i, Fn&& fn) {
        return visit_at<0, Ts...>(i, fn);
    }

  private:
    template <std::size_t I, class U, class... Us, class Fn>
    static decltype(auto) visit_at(std::size_t i, Fn& fn) {
        if constexpr (sizeof...(Us) == 0) {
            return fn(Tag<U>{});
        } else {
            if (i == I) return fn(Tag<U>{});
            return visit_at<I + 1, Us...>(i, fn);
        }
    }
};

}  // namespace swarm::mw
