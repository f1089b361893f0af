#pragma once
// Internal: each swarm message as a JSON object and its JSON Schema (draft 2020-12), both from
// the message's description (messages.hpp), so a field added there appears in the MCAP export
// without an edit here. Members are the IDL field names in wire order; a Vec3 is an array of 3
// numbers, a sequence an array; doubles are written in the shortest form that reads back to the
// same double (std::to_chars); a non-finite double (JSON has none) is written as null.

#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "swarm/mw/messages.hpp"

namespace swarm::recorder::detail {

inline void json_number(std::string& s, double v) {
    if (!std::isfinite(v)) {
        s += "null";
        return;
    }
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    s.append(buf, r.ptr);
}

template <class I>
requires std::is_integral_v<I>
void json_integer(std::string& s, I v) {
    char buf[24];
    const auto r = std::to_chars(buf, buf + sizeof buf, +v);  // + : an octet prints as a number
    s.append(buf, r.ptr);
}

/// Appends `text` as a JSON string (quotes and escapes).
inline void json_string(std::string& s, std::string_view text) {
    s += '"';
    for (const char c : text) {
        switch (c) {
            case '"':
                s += "\\\"";
                break;
            case '\\':
                s += "\\\\";
                break;
            case '\n':
                s += "\\n";
                break;
            case '\r':
                s += "\\r";
                break;
            case '\t':
                s += "\\t";
                break;
            default:
                if (static_cast<unsigned char>(c) < 0x20) {
                    static constexpr char kHex[] = "0123456789abcdef";
                    s += "\\u00";
                    s += kHex[(c >> 4) & 0xF];
                    s += kHex[c & 0xF];
                } else {
                    s += c;
                }
        }
    }
    s += '"';
}

template <class V>
void json_value(std::string& s, const V& v) {
    if constexpr (std::is_floating_point_v<V>) {
        json_number(s, v);
    } else if constexpr (std::is_integral_v<V>) {
        json_integer(s, v);
    } else {  // std::array or std::vector
        s += '[';
        for (std::size_t i = 0; i < v.size(); ++i) {
            if (i) s += ',';
            json_value(s, v[i]);
        }
        s += ']';
    }
}

/// Appends the message as one JSON object.
template <class T>
void json_message(std::string& s, const T& m) {
    s += '{';
    bool first = true;
    mw::for_each_field<T>([&](const auto& f) {
        if (!first) s += ',';
        first = false;
        s += '"';
        s += f.name;
        s += "\":";
        json_value(s, f.of(m));
    });
    s += '}';
}

template <class V>
void json_schema_of_value(std::string& s) {
    if constexpr (std::is_floating_point_v<V>) {
        s += R"({"type":["number","null"]})";
    } else if constexpr (std::is_integral_v<V>) {
        if constexpr (std::is_signed_v<V>) {
            s += R"({"type":"integer"})";
        } else {
            s += R"({"type":"integer","minimum":0})";
        }
    } else if constexpr (requires { std::tuple_size<V>::value; }) {
        const auto n = std::to_string(std::tuple_size<V>::value);
        s += R"({"type":"array","minItems":)" + n + R"(,"maxItems":)" + n + R"(,"items":)";
        json_schema_of_value<typename V::value_type>(s);
        s += '}';
    } else {
        s += R"({"type":"array","items":)";
        json_schema_of_value<typename V::value_type>(s);
        s += '}';
    }
}

/// The JSON Schema of json_message<T>'s output; each property's description names its CSV
/// column(s), whose suffixes are the units (docs/recording.md).
template <class T>
std::string json_schema() {
    std::string s = R"({"$schema":"https://json-schema.org/draft/2020-12/schema","title":)";
    json_string(s, mw::Description<T>::kType);
    s += R"(,"type":"object","properties":{)";
    std::string required;
    bool first = true;
    mw::for_each_field<T>([&](const auto& f) {
        using V = std::remove_cvref_t<decltype(f.of(std::declval<const T&>()))>;
        if (!first) {
            s += ',';
            required += ',';
        }
        first = false;
        json_string(s, f.name);
        s += ':';
        std::string prop;
        json_schema_of_value<V>(prop);
        prop.pop_back();  // add a description naming the CSV columns (their unit suffixes)
        prop += R"(,"description":)";
        json_string(prop, std::string("CSV column(s): ") + std::string(f.csv) +
                              (f.key ? " (DDS key)" : ""));
        prop += '}';
        s += prop;
        json_string(required, f.name);
    });
    s += R"(},"required":[)" + required + "]}";
    return s;
}

}  // namespace swarm::recorder::detail
