#pragma once
// Internal: CSV columns of each swarm message, from its description (messages.hpp: each field's
// column names carry the unit suffix documented in docs/recording.md). Every row starts with the
// recording columns
//   reception_ns, source_ns, writer_guid, writer_seq.
// Doubles are written with 17 significant digits; a Vec3 is three columns; a sequence is one
// column of values separated by spaces.

#include <array>
#include <cstdio>
#include <string>
#include <type_traits>
#include <vector>

#include "swarm/mw/messages.hpp"

namespace swarm::recorder::detail {

/// A file name stem for a topic name read from a recording: the name is data, not a path, so
/// every character but [A-Za-z0-9_-] becomes '_' ('/' and '.' included: "../../x" cannot leave
/// the output directory, "/etc/x" cannot be absolute), at most 100 characters, never empty.
inline std::string csv_file_stem(const std::string& topic) {
    std::string out;
    for (const char c : topic) {
        if (out.size() >= 100) break;
        const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') ||
                        (c >= '0' && c <= '9') || c == '_' || c == '-';
        out += ok ? c : '_';
    }
    return out.empty() ? std::string("_") : out;
}

template <class V>
void csv_value(std::string& s, const V& v) {
    if constexpr (std::is_floating_point_v<V>) {
        char buf[32];
        std::snprintf(buf, sizeof buf, "%.17g", v);
        s += buf;
    } else if constexpr (std::is_integral_v<V>) {
        if constexpr (sizeof(V) == 1) {
            s += std::to_string(unsigned{v});  // an octet is a number, not a character
        } else {
            s += std::to_string(v);
        }
    } else if constexpr (requires { std::tuple_size<V>::value; }) {
        for (std::size_t i = 0; i < v.size(); ++i) {
            if (i) s += ',';
            csv_value(s, v[i]);
        }
    } else {
        for (std::size_t i = 0; i < v.size(); ++i) {
            if (i) s += ' ';
            csv_value(s, v[i]);
        }
    }
}

template <class T>
std::string csv_header() {
    std::string h;
    mw::for_each_field<T>([&](const auto& f) {
        if (!h.empty()) h += ',';
        h += f.csv;
    });
    return h;
}

template <class T>
void csv_fields(std::string& s, const T& m) {
    bool first = true;
    mw::for_each_field<T>([&](const auto& f) {
        if (!first) s += ',';
        first = false;
        csv_value(s, f.of(m));
    });
}

}  // namespace swarm::recorder::detail
