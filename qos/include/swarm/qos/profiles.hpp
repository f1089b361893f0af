#pragma once
// The project's DDS QoS profiles, defined once by name as plain values (no DDS headers). Each
// middleware backend maps a Profile onto its vendor's QoS objects in code (Cyclone 0.10 has no
// XML QoS), and tests/unit/qos reads the effective QoS back from entities of both vendors and
// checks that it equals the definition. docs/middleware.md has the table.

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace swarm::qos {

enum class Reliability : std::uint8_t { kBestEffort, kReliable };
enum class Durability : std::uint8_t { kVolatile, kTransientLocal };
enum class History : std::uint8_t { kKeepLast, kKeepAll };
enum class Liveliness : std::uint8_t { kAutomatic, kManualByParticipant, kManualByTopic };

/// A duration that means "never" (infinite lease, no deadline).
inline constexpr std::int64_t kInfinite = -1;

struct ResourceLimits {
    std::int32_t max_samples = 0;               ///< samples in a reader/writer history [-]
    std::int32_t max_instances = 0;             ///< instances (keys) [-]; Fast DDS default 10!
    std::int32_t max_samples_per_instance = 0;  ///< samples per instance [-]
    friend bool operator==(const ResourceLimits&, const ResourceLimits&) = default;
};

/// One named QoS profile, applied identically to topics, writers and readers of both vendors.
struct Profile {
    std::string name;
    Reliability reliability = Reliability::kBestEffort;
    std::int64_t max_blocking_time_ns = 100'000'000;  ///< reliable write may block this long [ns]
    Durability durability = Durability::kVolatile;
    History history = History::kKeepLast;
    std::int32_t depth = 1;  ///< KEEP_LAST depth per instance [-]
    ResourceLimits limits{};
    Liveliness liveliness = Liveliness::kAutomatic;
    std::int64_t lease_ns = kInfinite;     ///< liveliness lease duration [ns]
    std::int64_t deadline_ns = kInfinite;  ///< deadline period [ns]
    /// Reliable writer heartbeat period [ns]. Set on Fast DDS writers (its default is 3 s, which
    /// delays TRANSIENT_LOCAL history to Cyclone late joiners); Cyclone's heartbeat is a domain
    /// setting (Internal/HeartbeatInterval, default 100 ms), not a QoS, so it is not read back.
    std::int64_t heartbeat_period_ns = 100'000'000;
    /// Readers do not receive the samples of writers of their own participant. Cyclone:
    /// IGNORELOCAL = PARTICIPANT (read back); Fast DDS 2.9 has no such QoS: its backend drops
    /// them in take() by the writer's GUID prefix. Lockstep agents write from within their state
    /// reader's listener, and Cyclone would otherwise deliver that write to the same reader and
    /// wait for the running listener to return first: a deadlock.
    bool ignore_local = false;
    /// DDS partitions of the endpoint's publisher / subscriber (empty: the default partition).
    /// Not part of a named profile: set per endpoint (Participant::writer/reader, issue 14);
    /// a reader and a writer match only if a partition of one matches one of the other
    /// (wildcards "*" and "?" allowed; {"", "*"} matches every writer, docs/middleware.md).
    std::vector<std::string> partitions;

    friend bool operator==(const Profile&, const Profile&) = default;
};

/// Upper bound of agents (keyed State instances) every profile is sized for.
inline constexpr std::int32_t kMaxAgents = 1024;

/// All profiles, in definition order.
[[nodiscard]] std::span<const Profile> profiles() noexcept;

/// The profile of that name; throws swarm::ConfigError listing the known names.
[[nodiscard]] const Profile& profile(std::string_view name);

/// Human-readable one-line description (for logs and test failure messages).
[[nodiscard]] std::string describe(const Profile& p);

// ---- Network (domain) configuration files -------------------------------------------------
// The vendor XML files live in qos/ (loopback only). At run time the directory is, in order:
// the environment variable SWARM_DDS_CONFIG_DIR, else the source directory compiled in.

inline constexpr std::string_view kFastDdsConfigFile = "fastdds_loopback.xml";
inline constexpr std::string_view kCycloneConfigFile = "cyclonedds_loopback.xml";
/// Name of the participant profile in the Fast DDS XML that the backend loads.
inline constexpr std::string_view kFastDdsParticipantProfile = "swarm_participant";

/// Directory holding the vendor XML files (see above). Never empty.
[[nodiscard]] std::string config_dir();
/// config_dir() + "/" + file; throws swarm::ConfigError if the file does not exist.
[[nodiscard]] std::string config_file(std::string_view file);

}  // namespace swarm::qos
