#pragma once
// The middleware seam: one small interface over the project's domain messages, one
// implementation per vendor (mw/fastdds, mw/cyclonedds), chosen at run time. Nothing outside mw/
// includes a vendor header or generated IDL code.

#include <array>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "swarm/mw/messages.hpp"
#include "swarm/qos/profiles.hpp"

namespace swarm::mw {

enum class Vendor { kFastDds, kCycloneDds };

/// "fastdds" | "cyclonedds" -> Vendor; throws ConfigError naming the allowed values.
Vendor parse_vendor(std::string_view name);
std::string_view vendor_name(Vendor v) noexcept;

struct ParticipantConfig {
    Vendor vendor = Vendor::kCycloneDds;
    std::uint32_t domain = 0;
    std::string name = "swarm";  ///< participant name (shows in discovery tools)
    /// Vendor network configuration file (Fast DDS profiles XML / Cyclone XML). Empty = the
    /// project's loopback-only defaults: qos/fastdds_loopback.xml or qos/cyclonedds_loopback.xml
    /// in $SWARM_DDS_CONFIG_DIR, else in the source tree (docs/middleware.md).
    std::string network_config;
};

/// Metadata of a received sample.
struct SampleInfo {
    std::int64_t source_timestamp_ns = 0;        ///< writer's timestamp (CLOCK_REALTIME)
    std::int64_t reception_timestamp_ns = 0;     ///< when the reader took it (CLOCK_REALTIME)
    std::array<std::uint8_t, 16> writer_guid{};  ///< RTPS GUID of the writer
    std::uint64_t writer_seq = 0;                ///< RTPS sequence number of the sample
};

template <class T>
struct Received {
    T data;
    SampleInfo info;
};

template <class T>
class Writer {
  public:
    virtual ~Writer() = default;
    /// Publish one sample. Returns false (never throws) if the middleware refused it.
    [[nodiscard]] virtual bool write(const T& sample) noexcept = 0;
    /// Number of matched readers.
    [[nodiscard]] virtual int matched() const noexcept = 0;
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

/// One DDS participant. Topic names and QoS profile names are the project's (qos/profiles.hpp).
class Participant {
  public:
    virtual ~Participant() = default;
    [[nodiscard]] virtual Vendor vendor() const noexcept = 0;

    virtual std::unique_ptr<Writer<msg::AgentState>> state_writer(const std::string& topic,
                                                                  std::string_view qos) = 0;
    virtual std::unique_ptr<Reader<msg::AgentState>> state_reader(const std::string& topic,
                                                                  std::string_view qos) = 0;
    virtual std::unique_ptr<Writer<msg::FormationCommand>> command_writer(const std::string& topic,
                                                                          std::string_view qos) = 0;
    virtual std::unique_ptr<Reader<msg::FormationCommand>> command_reader(const std::string& topic,
                                                                          std::string_view qos) = 0;
    virtual std::unique_ptr<Writer<msg::RunControl>> run_writer(const std::string& topic,
                                                                std::string_view qos) = 0;
    virtual std::unique_ptr<Reader<msg::RunControl>> run_reader(const std::string& topic,
                                                                std::string_view qos) = 0;
    virtual std::unique_ptr<Writer<msg::ClockGrant>> clock_writer(const std::string& topic,
                                                                  std::string_view qos) = 0;
    virtual std::unique_ptr<Reader<msg::ClockGrant>> clock_reader(const std::string& topic,
                                                                  std::string_view qos) = 0;
    virtual std::unique_ptr<Writer<msg::LinkStats>> stats_writer(const std::string& topic,
                                                                 std::string_view qos) = 0;
    virtual std::unique_ptr<Reader<msg::LinkStats>> stats_reader(const std::string& topic,
                                                                 std::string_view qos) = 0;
};

/// Create a participant of the configured vendor. Throws RuntimeError with the vendor's reason.
std::unique_ptr<Participant> make_participant(const ParticipantConfig& config);

/// Default topic names.
inline constexpr std::string_view kStateTopic = "swarm_state";
inline constexpr std::string_view kCommandTopic = "swarm_command";
inline constexpr std::string_view kRunTopic = "swarm_run";
inline constexpr std::string_view kClockTopic = "swarm_clock";
inline constexpr std::string_view kLinkStatsTopic = "swarm_link_stats";

}  // namespace swarm::mw
