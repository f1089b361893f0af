#pragma once
// Domain messages <-> idlc types (swarm.h generated from idl/swarm.idl at build time), for every
// described message (messages.hpp): the i-th field of the description is the i-th member of the
// generated C struct. A description and the IDL that disagree in field count or type do not
// compile (structured bindings count the members; put/get check each type).
//
// to_wire() may point into `in` (a sequence borrows the vector's buffer): `out` must not outlive
// `in` and must never be freed with dds_sample_free.

#include <algorithm>
#include <array>
#include <cstddef>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#include "swarm/mw/messages.hpp"
#include "swarm_idl_cyclone/swarm.h"

namespace swarm::mw::cyclonedds {
namespace detail {

/// References to the N members of a generated C struct, in declaration order.
template <std::size_t N, class W>
auto tie_members(W& w) {
    if constexpr (N == 1) {
        auto& [m0] = w;
        return std::tie(m0);
    } else if constexpr (N == 2) {
        auto& [m0, m1] = w;
        return std::tie(m0, m1);
    } else if constexpr (N == 3) {
        auto& [m0, m1, m2] = w;
        return std::tie(m0, m1, m2);
    } else if constexpr (N == 4) {
        auto& [m0, m1, m2, m3] = w;
        return std::tie(m0, m1, m2, m3);
    } else if constexpr (N == 5) {
        auto& [m0, m1, m2, m3, m4] = w;
        return std::tie(m0, m1, m2, m3, m4);
    } else if constexpr (N == 6) {
        auto& [m0, m1, m2, m3, m4, m5] = w;
        return std::tie(m0, m1, m2, m3, m4, m5);
    } else if constexpr (N == 7) {
        auto& [m0, m1, m2, m3, m4, m5, m6] = w;
        return std::tie(m0, m1, m2, m3, m4, m5, m6);
    } else if constexpr (N == 8) {
        auto& [m0, m1, m2, m3, m4, m5, m6, m7] = w;
        return std::tie(m0, m1, m2, m3, m4, m5, m6, m7);
    } else if constexpr (N == 9) {
        auto& [m0, m1, m2, m3, m4, m5, m6, m7, m8] = w;
        return std::tie(m0, m1, m2, m3, m4, m5, m6, m7, m8);
    } else if constexpr (N == 10) {
        auto& [m0, m1, m2, m3, m4, m5, m6, m7, m8, m9] = w;
        return std::tie(m0, m1, m2, m3, m4, m5, m6, m7, m8, m9);
    } else if constexpr (N == 11) {
        auto& [m0, m1, m2, m3, m4, m5, m6, m7, m8, m9, m10] = w;
        return std::tie(m0, m1, m2, m3, m4, m5, m6, m7, m8, m9, m10);
    } else if constexpr (N == 12) {
        auto& [m0, m1, m2, m3, m4, m5, m6, m7, m8, m9, m10, m11] = w;
        return std::tie(m0, m1, m2, m3, m4, m5, m6, m7, m8, m9, m10, m11);
    } else if constexpr (N == 13) {
        auto& [m0, m1, m2, m3, m4, m5, m6, m7, m8, m9, m10, m11, m12] = w;
        return std::tie(m0, m1, m2, m3, m4, m5, m6, m7, m8, m9, m10, m11, m12);
    } else if constexpr (N == 14) {
        auto& [m0, m1, m2, m3, m4, m5, m6, m7, m8, m9, m10, m11, m12, m13] = w;
        return std::tie(m0, m1, m2, m3, m4, m5, m6, m7, m8, m9, m10, m11, m12, m13);
    } else if constexpr (N == 15) {
        auto& [m0, m1, m2, m3, m4, m5, m6, m7, m8, m9, m10, m11, m12, m13, m14] = w;
        return std::tie(m0, m1, m2, m3, m4, m5, m6, m7, m8, m9, m10, m11, m12, m13, m14);
    } else if constexpr (N == 16) {
        auto& [m0, m1, m2, m3, m4, m5, m6, m7, m8, m9, m10, m11, m12, m13, m14, m15] = w;
        return std::tie(m0, m1, m2, m3, m4, m5, m6, m7, m8, m9, m10, m11, m12, m13, m14, m15);
    } else {
        static_assert(N <= 16, "extend tie_members");
    }
}

template <class D, class W>
constexpr void check_scalar() {
    static_assert(std::is_arithmetic_v<W> && sizeof(D) == sizeof(W) &&
                      std::is_integral_v<D> == std::is_integral_v<W> &&
                      std::is_signed_v<D> == std::is_signed_v<W>,
                  "a field of the description does not match the IDL member at its position");
}

template <class D, class W>
void put(const D& in, W& out) {
    if constexpr (std::is_arithmetic_v<D>) {
        check_scalar<D, W>();
        out = in;
    } else if constexpr (requires { std::tuple_size<D>::value; }) {  // std::array -> T[N]
        static_assert(std::extent_v<W> == std::tuple_size_v<D>, "array length differs from IDL");
        check_scalar<typename D::value_type, std::remove_extent_t<W>>();
        std::copy(in.begin(), in.end(), out);
    } else {  // std::vector -> dds_sequence_*: borrows the buffer (dds_write only reads it)
        check_scalar<typename D::value_type, std::remove_pointer_t<decltype(out._buffer)>>();
        const auto n = static_cast<std::uint32_t>(in.size());
        out._maximum = n;
        out._length = n;
        out._buffer = const_cast<typename D::value_type*>(in.data());
        out._release = false;
    }
}

template <class W, class D>
void get(const W& in, D& out) {
    if constexpr (std::is_arithmetic_v<D>) {
        check_scalar<D, W>();
        out = in;
    } else if constexpr (requires { std::tuple_size<D>::value; }) {
        static_assert(std::extent_v<W> == std::tuple_size_v<D>, "array length differs from IDL");
        std::copy(in, in + std::extent_v<W>, out.begin());
    } else {
        if (in._buffer == nullptr) {
            out.clear();
        } else {
            out.assign(in._buffer, in._buffer + in._length);
        }
    }
}

}  // namespace detail

template <Described T, class Wire>
void to_wire(const T& in, Wire& out) {
    auto members = detail::tie_members<kFieldCount<T>>(out);
    [&]<std::size_t... I>(std::index_sequence<I...>) {
        (detail::put(std::get<I>(Description<T>::kFields).of(in), std::get<I>(members)), ...);
    }
    (std::make_index_sequence<kFieldCount<T>>{});
}

template <Described T, class Wire>
void from_wire(const Wire& in, T& out) {
    auto members = detail::tie_members<kFieldCount<T>>(in);
    [&]<std::size_t... I>(std::index_sequence<I...>) {
        (detail::get(std::get<I>(members), std::get<I>(Description<T>::kFields).of(out)), ...);
    }
    (std::make_index_sequence<kFieldCount<T>>{});
}

}  // namespace swarm::mw::cyclonedds
