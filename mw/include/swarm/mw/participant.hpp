#pragma once
// The middleware seam: one small interface over the project's domain messages, one
// implementation per vendor (mw/fastdds, mw/cyclonedds), chosen at run time. Nothing outside mw/
// includes a vendor header or generated IDL code. writer<T>() / reader<T>() serve every described
// message (messages.hpp) through one type-erased hook per vendor (open_writer / open_reader).

#include <array>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "swarm/mw/codec.hpp"
#include "swarm/mw/messages.hpp"
#include "swarm/mw/security.hpp"
#include "swarm/qos/profiles.hpp"

namespace swarm::mw {

enum class Vendor { kFastDds, kCycloneDds };

/// "fastdds" | "cyclonedds" -> Vendor; throws ConfigError naming the allowed values.
Vendor parse_vendor(std::string_view name);
std::string_view vendor_name(Vendor v) noexcept;

/// Named network configurations of a run (`swarm launch --network`), each a pair of vendor
/// files in qos/: "loopback" (the default files: UDP on 127.0.0.1) and "fastdds-shm-only"
/// (qos/fastdds_shm_only.xml: Fast DDS shared memory only, discovery included; Fast DDS
/// processes only: no Cyclone participant or other host can be reached).
/// Returns the file for `vendor` (empty = the vendor's default file); ConfigError for an unknown
/// name or a vendor the configuration cannot serve (the message names both).
[[nodiscard]] std::string network_config_path(std::string_view network, Vendor vendor);

struct ParticipantConfig {
    Vendor vendor = Vendor::kCycloneDds;
    std::uint32_t domain = 0;
    std::string name = "swarm";  ///< participant name (shows in discovery tools)
    /// Vendor network configuration file (Fast DDS profiles XML / Cyclone XML). Empty = the
    /// project's loopback-only defaults: qos/fastdds_loopback.xml or qos/cyclonedds_loopback.xml
    /// in $SWARM_DDS_CONFIG_DIR, else in the source tree (docs/middleware.md).
    std::string network_config;
    /// DDS Security (security.hpp): authenticate with this identity, apply the keystore's
    /// governance and this identity's permissions. Empty = an unsecured participant, which
    /// never matches a secured one.
    std::optional<SecurityFiles> security;
};

/// The participant of a command-line tool from its options (`Options` has dds, domain,
/// network_config and security_dir, as add_security_options fills them): vendor by
/// parse_vendor (ConfigError for an unknown name), security with `identity` if a keystore is
/// given. One place for `swarm record`, `swarm replay` and `swarm view --live`.
template <class Options>
ParticipantConfig participant_config(const Options& o, std::string name,
                                     const std::string& identity) {
    ParticipantConfig pc;
    pc.vendor = parse_vendor(o.dds);
    pc.domain = o.domain;
    pc.name = std::move(name);
    pc.network_config = o.network_config;
    pc.security = maybe_security(o.security_dir, identity);
    return pc;
}

/// Metadata of a received sample.
struct SampleInfo {
    std::int64_t source_timestamp_ns = 0;        ///< writer's timestamp (CLOCK_REALTIME)
    std::int64_t reception_timestamp_ns = 0;     ///< when the reader took it (CLOCK_REALTIME)
    std::array<std::uint8_t, 16> writer_guid{};  ///< RTPS GUID of the writer
    std::uint64_t writer_seq = 0;                ///< RTPS sequence number of the sample
    /// The writer's DDS partitions as discovery announced them (empty list: the default
    /// partition); null if discovery did not know the writer. Shared by its samples. With DDS
    /// Security the permissions bind a partition to an identity (writer_speaks_for()).
    std::shared_ptr<const std::vector<std::string>> writer_partitions;
};

template <class T>
struct Received {
    T data;
    SampleInfo info;
};

/// DDS Security binds an agent id to a partition (docs/security.md): removes from `v`, from index
/// `from` on, every sample whose writer may not speak for the sample's `id` (its partitions do
/// not include agent/<id>, or discovery did not know them). Returns the number removed.
template <class T>
std::size_t drop_forged(std::vector<Received<T>>& v, std::size_t from = 0) {
    std::size_t w = from;
    for (std::size_t i = from; i < v.size(); ++i) {
        const auto& parts = v[i].info.writer_partitions;
        if (!parts || !writer_speaks_for(*parts, v[i].data.id)) continue;
        if (w != i) v[w] = std::move(v[i]);
        ++w;
    }
    const std::size_t dropped = v.size() - w;
    v.resize(w);
    return dropped;
}

template <class T>
class Writer {
  public:
    virtual ~Writer() = default;
    /// Publish one sample. Returns false (never throws) if the middleware refused it.
    [[nodiscard]] virtual bool write(const T& sample) noexcept = 0;
    /// Number of matched readers.
    [[nodiscard]] virtual int matched() const noexcept = 0;
    /// RELIABLE writers: block until every matched reader acknowledged every sample written so
    /// far, or `timeout` passed. True if all were acknowledged (a reader that went away no longer
    /// counts); false on timeout or error. A BEST_EFFORT writer returns true at once.
    [[nodiscard]] virtual bool wait_for_acks(std::chrono::milliseconds timeout) noexcept = 0;
    /// The QoS the vendor entity actually has, read back from it (for tests and diagnostics);
    /// nullopt if the implementation has no DDS entity (e.g. a test fake).
    [[nodiscard]] virtual std::optional<qos::Profile> effective_qos() const { return std::nullopt; }
};

template <class T>
class Reader {
  public:
    virtual ~Reader() = default;
    /// Append every available sample to out (non-blocking). Returns the number appended.
    virtual std::size_t take(std::vector<Received<T>>& out) noexcept = 0;
    /// Block until data is available or the timeout expires. Returns true if data is available.
    virtual bool wait(std::chrono::milliseconds timeout) noexcept = 0;
    /// Calls `fn` on a middleware thread each time samples arrive (and on the writing thread for
    /// a local writer's sample, inside its write()). Set once, before the samples of interest
    /// arrive; it stays set for the reader's lifetime. `fn` may call take() but must never
    /// block on a lock that a thread calling into the middleware could hold (use try_lock and
    /// leave the work to the holder): the vendor may hold its own locks while calling it.
    virtual void on_data(std::function<void()> fn) = 0;
    [[nodiscard]] virtual int matched() const noexcept = 0;
    /// See Writer::effective_qos().
    [[nodiscard]] virtual std::optional<qos::Profile> effective_qos() const { return std::nullopt; }
};

namespace detail {

/// What a backend needs to know of a message type it is not compiled against: its description's
/// name and the codec, behind function pointers (type_support<T>() below).
struct TypeSupport {
    std::string_view type_name;  ///< Description<T>::kType
    std::size_t max_size = 0;    ///< codec::max_size<T>()
    bool has_key = false;        ///< some field is a key_field
    std::size_t key_size = 0;    ///< codec::key_max_size<T>()
    codec::Bytes (*encode)(const void* sample) = nullptr;
    bool (*decode)(std::span<const std::uint8_t> bytes, void* sample) noexcept = nullptr;
    std::array<std::uint8_t, 16> (*key_hash)(const void* sample) = nullptr;
    void* (*create)() = nullptr;  ///< new T{}
    void (*destroy)(void* sample) noexcept = nullptr;
};

template <Described T>
const TypeSupport& type_support() {
    static const TypeSupport ts{
        Description<T>::kType,
        codec::max_size<T>(),
        codec::has_key<T>(),
        codec::key_max_size<T>(),
        [](const void* s) { return codec::encode(*static_cast<const T*>(s)); },
        [](std::span<const std::uint8_t> b, void* s) noexcept {
            return codec::decode(b, *static_cast<T*>(s));
        },
        [](const void* s) {
            if constexpr (codec::has_key<T>()) {
                return codec::key_hash(*static_cast<const T*>(s));
            } else {
                return std::array<std::uint8_t, 16>{};
            }
        },
        []() -> void* { return new T{}; },
        [](void* s) noexcept { delete static_cast<T*>(s); },
    };
    return ts;
}

/// A backend's writer of one type, seen through `const void*` (a T of its TypeSupport).
class UntypedWriter {
  public:
    virtual ~UntypedWriter() = default;
    [[nodiscard]] virtual bool write(const void* sample) noexcept = 0;
    [[nodiscard]] virtual int matched() const noexcept = 0;
    [[nodiscard]] virtual bool wait_for_acks(std::chrono::milliseconds timeout) noexcept = 0;
    [[nodiscard]] virtual std::optional<qos::Profile> effective_qos() const = 0;
};

/// Receives each taken sample (a T the callee may move from) with its metadata.
struct SampleSink {
    void* context = nullptr;
    void (*accept)(void* context, void* sample, const SampleInfo& info) = nullptr;
};

class UntypedReader {
  public:
    virtual ~UntypedReader() = default;
    virtual std::size_t take(SampleSink sink) noexcept = 0;
    virtual bool wait(std::chrono::milliseconds timeout) noexcept = 0;
    virtual void on_data(std::function<void()> fn) = 0;
    [[nodiscard]] virtual int matched() const noexcept = 0;
    [[nodiscard]] virtual std::optional<qos::Profile> effective_qos() const = 0;
};

template <class T>
class TypedWriter final : public Writer<T> {
  public:
    explicit TypedWriter(std::unique_ptr<UntypedWriter> w) : w_(std::move(w)) {}
    bool write(const T& sample) noexcept override { return w_->write(&sample); }
    int matched() const noexcept override { return w_->matched(); }
    bool wait_for_acks(std::chrono::milliseconds timeout) noexcept override {
        return w_->wait_for_acks(timeout);
    }
    std::optional<qos::Profile> effective_qos() const override { return w_->effective_qos(); }

  private:
    std::unique_ptr<UntypedWriter> w_;
};

template <class T>
class TypedReader final : public Reader<T> {
  public:
    explicit TypedReader(std::unique_ptr<UntypedReader> r) : r_(std::move(r)) {}
    std::size_t take(std::vector<Received<T>>& out) noexcept override {
        struct Context {
            std::vector<Received<T>>* out;
            std::size_t n = 0;
        } ctx{&out};
        r_->take({&ctx, [](void* c, void* sample, const SampleInfo& info) {
                      auto& x = *static_cast<Context*>(c);
                      try {
                          x.out->push_back({std::move(*static_cast<T*>(sample)), info});
                      } catch (...) {
                          return;  // allocation failure: the sample is lost, not the loop
                      }
                      ++x.n;
                  }});
        return ctx.n;
    }
    bool wait(std::chrono::milliseconds timeout) noexcept override { return r_->wait(timeout); }
    void on_data(std::function<void()> fn) override { r_->on_data(std::move(fn)); }
    int matched() const noexcept override { return r_->matched(); }
    std::optional<qos::Profile> effective_qos() const override { return r_->effective_qos(); }

  private:
    std::unique_ptr<UntypedReader> r_;
};

}  // namespace detail

/// One DDS participant. Topic names and QoS profile names are the project's (qos/profiles.hpp);
/// both default to the message's description (messages.hpp).
class Participant {
  public:
    virtual ~Participant() = default;
    [[nodiscard]] virtual Vendor vendor() const noexcept = 0;

    /// `partitions`: the DDS partitions of the endpoint (empty: the default partition); the
    /// endpoint then has a publisher / subscriber of its own (interest management, issue 14).
    template <Described T>
    std::unique_ptr<Writer<T>> writer(
        const std::string& topic = std::string(Description<T>::kTopic),
        std::string_view qos = Description<T>::kQos,
        const std::vector<std::string>& partitions = {}) {
        return std::make_unique<detail::TypedWriter<T>>(
            open_writer(detail::type_support<T>(), topic, with_partitions(qos, partitions)));
    }
    template <Described T>
    std::unique_ptr<Reader<T>> reader(
        const std::string& topic = std::string(Description<T>::kTopic),
        std::string_view qos = Description<T>::kQos,
        const std::vector<std::string>& partitions = {}) {
        return std::make_unique<detail::TypedReader<T>>(
            open_reader(detail::type_support<T>(), topic, with_partitions(qos, partitions)));
    }

  protected:
    /// The per-vendor hook: one writer / reader of the type `ts` describes. Throws
    /// RuntimeError / ConfigError with the vendor's reason.
    virtual std::unique_ptr<detail::UntypedWriter> open_writer(const detail::TypeSupport& ts,
                                                               const std::string& topic,
                                                               const qos::Profile& qos) = 0;
    virtual std::unique_ptr<detail::UntypedReader> open_reader(const detail::TypeSupport& ts,
                                                               const std::string& topic,
                                                               const qos::Profile& qos) = 0;

  private:
    /// The named profile (throws ConfigError for an unknown name) with these partitions.
    static qos::Profile with_partitions(std::string_view name,
                                        const std::vector<std::string>& partitions) {
        qos::Profile p = qos::profile(name);
        p.partitions = partitions;
        return p;
    }
};

/// Create a participant of the configured vendor. Throws RuntimeError with the vendor's reason.
std::unique_ptr<Participant> make_participant(const ParticipantConfig& config);

/// Default topic names (from the descriptions).
inline constexpr std::string_view kStateTopic = Description<msg::AgentState>::kTopic;
inline constexpr std::string_view kCommandTopic = Description<msg::FormationCommand>::kTopic;
inline constexpr std::string_view kRunTopic = Description<msg::RunControl>::kTopic;
inline constexpr std::string_view kClockTopic = Description<msg::ClockGrant>::kTopic;
inline constexpr std::string_view kLinkStatsTopic = Description<msg::LinkStats>::kTopic;
inline constexpr std::string_view kBeaconTopic = Description<msg::Beacon>::kTopic;

/// Interest management (issue 14, docs/middleware.md): agent `id` writes its states into this
/// partition; an agent reads the partitions of the agents in its interest set.
inline std::string agent_partition(std::uint32_t id) { return "agent/" + std::to_string(id); }
/// Partitions of a reader that receives every writer, partitioned or not, in every vendor pair
/// (supervisor, recorder, monitor): "*" matches any non-empty name, "" the default partition.
inline const std::vector<std::string> kAllPartitions{"", "*"};

}  // namespace swarm::mw
