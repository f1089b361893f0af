#include "swarm/mw/codec.hpp"

#include <bit>
#include <cstring>
#include <new>

namespace swarm::mw::codec {
namespace {

static_assert(std::endian::native == std::endian::little, "codec assumes a little-endian host");

constexpr std::size_t kHeader = 4;  // encapsulation id (2 bytes, big endian) + options (2 bytes)
constexpr std::uint8_t kCdrLe = 0x01;
constexpr std::uint8_t kCdrBe = 0x00;

// CDR aligns each primitive to its size, relative to the first byte after the header.
class Writer {
  public:
    Writer() { buf_ = {0x00, kCdrLe, 0x00, 0x00}; }
    template <class T>
    void put(T v) {
        align(sizeof(T));
        const std::size_t at = buf_.size();
        buf_.resize(at + sizeof(T));
        std::memcpy(buf_.data() + at, &v, sizeof(T));
    }
    void put(const msg::Vec3& v) {
        for (double x : v) put(x);
    }
    Bytes take() && { return std::move(buf_); }

  private:
    void align(std::size_t n) {
        while ((buf_.size() - kHeader) % n != 0) buf_.push_back(0);
    }
    Bytes buf_;
};

class Reader {
  public:
    explicit Reader(std::span<const std::uint8_t> b) : b_(b) {
        if (b_.size() < kHeader || b_[0] != 0x00 || (b_[1] != kCdrLe && b_[1] != kCdrBe)) {
            ok_ = false;
            return;
        }
        swap_ = b_[1] == kCdrBe;
        pos_ = kHeader;
    }
    template <class T>
    T get() {
        T v{};
        if (!ok_) return v;
        while ((pos_ - kHeader) % sizeof(T) != 0) ++pos_;
        if (pos_ + sizeof(T) > b_.size()) {
            ok_ = false;
            return v;
        }
        std::uint8_t raw[sizeof(T)];
        std::memcpy(raw, b_.data() + pos_, sizeof(T));
        if (swap_) {
            for (std::size_t i = 0; i < sizeof(T) / 2; ++i)
                std::swap(raw[i], raw[sizeof(T) - 1 - i]);
        }
        std::memcpy(&v, raw, sizeof(T));
        pos_ += sizeof(T);
        return v;
    }
    void get(msg::Vec3& v) {
        for (double& x : v) x = get<double>();
    }
    [[nodiscard]] std::size_t remaining() const { return ok_ ? b_.size() - pos_ : 0; }
    void fail() { ok_ = false; }
    /// True if everything parsed and at most alignment padding (< 4 bytes) is left over.
    [[nodiscard]] bool done() const { return ok_ && b_.size() - pos_ < 4; }

  private:
    std::span<const std::uint8_t> b_;
    std::size_t pos_ = 0;
    bool ok_ = true;
    bool swap_ = false;
};

}  // namespace

Bytes encode(const msg::AgentState& m) {
    Writer w;
    w.put(m.id);
    w.put(m.seq);
    w.put(m.step);
    w.put(m.t);
    w.put(m.position);
    w.put(m.velocity);
    w.put(m.euler);
    w.put(m.body_rates);
    w.put(m.phase);
    w.put(m.neighbours);
    return std::move(w).take();
}

Bytes encode(const msg::FormationCommand& m) {
    Writer w;
    w.put(m.seq);
    w.put(m.phase);
    w.put(m.t_effective);
    w.put(m.mu);
    w.put(m.r);
    w.put(m.c_r);
    w.put(m.l_r);
    w.put(m.c_h);
    w.put(m.c_e);
    w.put(m.l_e);
    w.put(m.k);
    w.put(m.u_x);
    return std::move(w).take();
}

Bytes encode(const msg::RunControl& m) {
    Writer w;
    w.put(m.run_id);
    w.put(m.epoch_ns);
    w.put(m.duration);
    w.put(m.state);
    w.put(m.time_mode);
    return std::move(w).take();
}

Bytes encode(const msg::ClockGrant& m) {
    Writer w;
    w.put(m.step);
    w.put(m.t);
    w.put(m.run_id);
    w.put(m.command_seq);
    w.put(static_cast<std::uint32_t>(m.members.size()));
    for (std::uint32_t id : m.members) w.put(id);
    return std::move(w).take();
}

Bytes encode(const msg::LinkStats& m) {
    Writer w;
    w.put(m.receiver);
    w.put(m.sender);
    w.put(m.t);
    w.put(m.offered);
    w.put(m.dropped);
    w.put(m.delayed);
    w.put(m.used);
    w.put(m.rejected);
    return std::move(w).take();
}

bool decode(std::span<const std::uint8_t> bytes, msg::AgentState& m) noexcept {
    Reader r(bytes);
    m.id = r.get<std::uint32_t>();
    m.seq = r.get<std::uint64_t>();
    m.step = r.get<std::uint64_t>();
    m.t = r.get<double>();
    r.get(m.position);
    r.get(m.velocity);
    r.get(m.euler);
    r.get(m.body_rates);
    m.phase = r.get<std::uint32_t>();
    m.neighbours = r.get<std::uint32_t>();
    return r.done();
}

bool decode(std::span<const std::uint8_t> bytes, msg::FormationCommand& m) noexcept {
    Reader r(bytes);
    m.seq = r.get<std::uint64_t>();
    m.phase = r.get<std::uint32_t>();
    m.t_effective = r.get<double>();
    m.mu = r.get<double>();
    m.r = r.get<double>();
    m.c_r = r.get<double>();
    m.l_r = r.get<double>();
    m.c_h = r.get<double>();
    m.c_e = r.get<double>();
    m.l_e = r.get<double>();
    r.get(m.k);
    m.u_x = r.get<double>();
    return r.done();
}

bool decode(std::span<const std::uint8_t> bytes, msg::RunControl& m) noexcept {
    Reader r(bytes);
    m.run_id = r.get<std::uint64_t>();
    m.epoch_ns = r.get<std::int64_t>();
    m.duration = r.get<double>();
    m.state = r.get<std::uint8_t>();
    m.time_mode = r.get<std::uint8_t>();
    return r.done();
}

bool decode(std::span<const std::uint8_t> bytes, msg::ClockGrant& m) noexcept {
    Reader r(bytes);
    m.step = r.get<std::uint64_t>();
    m.t = r.get<double>();
    m.run_id = r.get<std::uint64_t>();
    m.command_seq = r.get<std::uint64_t>();
    const auto n = r.get<std::uint32_t>();
    if (n > r.remaining() / sizeof(std::uint32_t)) return false;  // length beyond the payload
    try {
        m.members.resize(n);
    } catch (const std::bad_alloc&) {
        return false;
    }
    for (std::uint32_t& id : m.members) id = r.get<std::uint32_t>();
    return r.done();
}

bool decode(std::span<const std::uint8_t> bytes, msg::LinkStats& m) noexcept {
    Reader r(bytes);
    m.receiver = r.get<std::uint32_t>();
    m.sender = r.get<std::uint32_t>();
    m.t = r.get<double>();
    m.offered = r.get<std::uint64_t>();
    m.dropped = r.get<std::uint64_t>();
    m.delayed = r.get<std::uint64_t>();
    m.used = r.get<std::uint64_t>();
    m.rejected = r.get<std::uint64_t>();
    return r.done();
}

}  // namespace swarm::mw::codec
