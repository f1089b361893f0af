#pragma once
// Vendor-neutral serialized form of the domain messages: exactly the CDR payload both vendors put
// on the wire for the @final types of idl/swarm.idl (XCDR1 = plain CDR, little endian, with the
// 4-byte RTPS encapsulation header 00 01 00 00 in front). Templates over each message's
// description (messages.hpp), no DDS headers; the unit tests check byte equality against the
// Fast DDS and Cyclone serializers. The Fast DDS backend serializes with this codec.
//
// The recorder stores these bytes (with type_name<T>()), replay decodes them and republishes via
// the typed writers, so a record made over one vendor replays over the other.

#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
#include <cstring>
#include <new>
#include <optional>
#include <span>
#include <string_view>
#include <type_traits>
#include <vector>

#include "swarm/mw/messages.hpp"

namespace swarm::mw::codec {

using Bytes = std::vector<std::uint8_t>;

/// DDS type name (as registered with both vendors and announced in discovery).
template <Described T>
constexpr std::string_view type_name() noexcept {
    return Description<T>::kType;
}
inline constexpr std::string_view kStateType = type_name<msg::AgentState>();
inline constexpr std::string_view kCommandType = type_name<msg::FormationCommand>();
inline constexpr std::string_view kRunType = type_name<msg::RunControl>();
inline constexpr std::string_view kClockType = type_name<msg::ClockGrant>();
inline constexpr std::string_view kLinkStatsType = type_name<msg::LinkStats>();

/// The bound fastddsgen gives an unbounded sequence when it sizes a type (max_size below).
inline constexpr std::size_t kDefaultSequenceBound = 100;

namespace detail {

static_assert(std::endian::native == std::endian::little, "codec assumes a little-endian host");

constexpr std::size_t kHeader = 4;  // encapsulation id (2 bytes, big endian) + options (2 bytes)
constexpr std::uint8_t kCdrLe = 0x01;
constexpr std::uint8_t kCdrBe = 0x00;

template <class T>
struct IsArray : std::false_type {};
template <class E, std::size_t N>
struct IsArray<std::array<E, N>> : std::true_type {};
template <class T>
struct IsVector : std::false_type {};
template <class E>
struct IsVector<std::vector<E>> : std::true_type {};

/// CDR writer: each primitive aligned to its size relative to `origin` (the first byte after the
/// encapsulation header; 0 for a key). Byte-swaps for big endian (keys).
class Out {
  public:
    Out(Bytes& buf, std::size_t origin, bool big_endian)
        : buf_(buf), origin_(origin), swap_(big_endian) {}
    template <class V>
    void put(const V& v) {
        if constexpr (std::is_arithmetic_v<V>) {
            while ((buf_.size() - origin_) % sizeof(V) != 0) buf_.push_back(0);
            std::uint8_t raw[sizeof(V)];
            std::memcpy(raw, &v, sizeof(V));
            if (swap_) {
                for (std::size_t i = 0; i < sizeof(V) / 2; ++i)
                    std::swap(raw[i], raw[sizeof(V) - 1 - i]);
            }
            buf_.insert(buf_.end(), raw, raw + sizeof(V));
        } else if constexpr (IsArray<V>::value) {
            for (const auto& e : v) put(e);
        } else {
            static_assert(IsVector<V>::value, "codec: field type has no CDR mapping");
            put(static_cast<std::uint32_t>(v.size()));
            for (const auto& e : v) put(e);
        }
    }

  private:
    Bytes& buf_;
    std::size_t origin_;
    bool swap_;
};

class In {
  public:
    explicit In(std::span<const std::uint8_t> b) : b_(b) {
        if (b_.size() < kHeader || b_[0] != 0x00 || (b_[1] != kCdrLe && b_[1] != kCdrBe)) {
            ok_ = false;
            return;
        }
        swap_ = b_[1] == kCdrBe;
        pos_ = kHeader;
    }
    template <class V>
    void get(V& v) noexcept {
        if constexpr (std::is_arithmetic_v<V>) {
            v = V{};
            if (!ok_) return;
            while ((pos_ - kHeader) % sizeof(V) != 0) ++pos_;
            if (pos_ + sizeof(V) > b_.size()) {
                ok_ = false;
                return;
            }
            std::uint8_t raw[sizeof(V)];
            std::memcpy(raw, b_.data() + pos_, sizeof(V));
            if (swap_) {
                for (std::size_t i = 0; i < sizeof(V) / 2; ++i)
                    std::swap(raw[i], raw[sizeof(V) - 1 - i]);
            }
            std::memcpy(&v, raw, sizeof(V));
            pos_ += sizeof(V);
        } else if constexpr (IsArray<V>::value) {
            for (auto& e : v) get(e);
        } else {
            static_assert(IsVector<V>::value, "codec: field type has no CDR mapping");
            std::uint32_t n = 0;
            get(n);
            using E = typename V::value_type;
            if (!ok_ || n > remaining() / sizeof(E)) {  // a length beyond the payload
                ok_ = false;
                return;
            }
            try {
                v.resize(n);
            } catch (const std::bad_alloc&) {
                ok_ = false;
                return;
            }
            for (auto& e : v) get(e);
        }
    }
    [[nodiscard]] std::size_t remaining() const { return ok_ ? b_.size() - pos_ : 0; }
    /// True if everything parsed and at most alignment padding (< 4 bytes) is left over.
    [[nodiscard]] bool done() const { return ok_ && b_.size() - pos_ < 4; }

  private:
    std::span<const std::uint8_t> b_;
    std::size_t pos_ = 0;
    bool ok_ = true;
    bool swap_ = false;
};

// Largest serialized size of one value starting at `at` (relative to the origin).
template <class V>
constexpr std::size_t max_end(std::size_t at) {
    if constexpr (std::is_arithmetic_v<V>) {
        return (at + sizeof(V) - 1) / sizeof(V) * sizeof(V) + sizeof(V);
    } else if constexpr (IsArray<V>::value) {
        for (std::size_t i = 0; i < std::tuple_size_v<V>; ++i)
            at = max_end<typename V::value_type>(at);
        return at;
    } else {
        at = max_end<std::uint32_t>(at);
        for (std::size_t i = 0; i < kDefaultSequenceBound; ++i)
            at = max_end<typename V::value_type>(at);
        return at;
    }
}

}  // namespace detail

/// Serialize (little-endian CDR with encapsulation header). Never throws except std::bad_alloc.
template <Described T>
Bytes encode(const T& m) {
    Bytes buf = {0x00, detail::kCdrLe, 0x00, 0x00};
    detail::Out out(buf, detail::kHeader, false);
    for_each_field<T>([&](const auto& f) { out.put(f.of(m)); });
    return buf;
}

/// Deserialize; accepts both CDR_LE (00 01) and CDR_BE (00 00) encapsulations and up to 3 bytes
/// of trailing padding. Returns false (out unspecified) on a truncated, oversized or otherwise
/// malformed payload; never throws.
template <Described T>
[[nodiscard]] bool decode(std::span<const std::uint8_t> bytes, T& out) noexcept {
    detail::In in(bytes);
    for_each_field<T>([&](const auto& f) { in.get(f.of(out)); });
    return in.done();
}

template <Described T>
[[nodiscard]] std::optional<T> decode_as(std::span<const std::uint8_t> bytes) noexcept {
    T out{};
    if (!decode(bytes, out)) return std::nullopt;
    return out;
}

namespace detail {
// Largest end offset of the fields (all, or only the key fields) serialized from offset 0.
template <Described T>
constexpr std::size_t fields_max_end(bool keys_only) {
    std::size_t at = 0;
    for_each_field<T>([&](const auto& f) {
        using V = typename std::remove_cvref_t<decltype(f)>::Value;
        if (!keys_only || f.key) at = max_end<V>(at);
    });
    return at;
}
}  // namespace detail

/// Upper bound of encode(m).size() with sequences of at most kDefaultSequenceBound elements, header
/// and a final alignment to 4 included: the size fastddsgen's generated type reports.
template <Described T>
constexpr std::size_t max_size() {
    return (detail::fields_max_end<T>(false) + 3) / 4 * 4 + detail::kHeader;
}

template <Described T>
constexpr bool has_key() {
    bool any = false;
    for_each_field<T>([&](const auto& f) { any = any || f.key; });
    return any;
}

/// Largest serialized size of the key fields (big-endian CDR, no header).
template <Described T>
constexpr std::size_t key_max_size() {
    return detail::fields_max_end<T>(true);
}

/// The key fields in big-endian CDR (no header), as DDS builds an instance's 16-byte key hash
/// when the key fits (RTPS 9.6.3.8); zero padded. The swarm's keys are at most 16 bytes.
template <Described T>
std::array<std::uint8_t, 16> key_hash(const T& m) {
    static_assert(key_max_size<T>() <= 16, "a key over 16 bytes needs an MD5 key hash");
    Bytes buf;
    detail::Out out(buf, 0, true);
    for_each_field<T>([&](const auto& f) {
        if (f.key) out.put(f.of(m));
    });
    std::array<std::uint8_t, 16> h{};
    std::memcpy(h.data(), buf.data(), std::min(buf.size(), h.size()));
    return h;
}

}  // namespace swarm::mw::codec
