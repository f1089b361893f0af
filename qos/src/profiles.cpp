#include "swarm/qos/profiles.hpp"

#include <array>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "swarm/common/error.hpp"

#ifndef SWARM_QOS_SOURCE_DIR
#error "SWARM_QOS_SOURCE_DIR must be defined by qos/CMakeLists.txt"
#endif

namespace swarm::qos {
namespace {

constexpr std::int32_t kMaxLinks = 16384;  // directed links (receiver, sender) of LinkStats

Profile keep_last(std::string name, Reliability rel, Durability dur, std::int32_t depth,
                  std::int32_t max_instances) {
    Profile p;
    p.name = std::move(name);
    p.reliability = rel;
    p.durability = dur;
    p.history = History::kKeepLast;
    p.depth = depth;
    p.limits = {depth * max_instances, max_instances, depth};
    return p;
}

const std::array<Profile, 11>& table() {
    using enum Reliability;
    using enum Durability;
    // Periodic state: the latest sample per agent is all that matters; a lost one is superseded
    // 20 ms later, so no retransmission (and BEST_EFFORT keeps Fast DDS on UDP, see dds-facts).
    static const std::array<Profile, 11> t{
        keep_last("state", kBestEffort, kVolatile, 1, kMaxAgents),
        // The state topic made reliable (issue 19, scenario network.state_qos): under real
        // packet loss a lost sample is repaired by retransmission, which turns loss into
        // latency; depth 1 repairs only the latest sample, depth 8 the last 160 ms.
        keep_last("state_reliable_1", kReliable, kVolatile, 1, kMaxAgents),
        keep_last("state_reliable_8", kReliable, kVolatile, 8, kMaxAgents),
        // Lockstep: a fast peer may publish step k+1 before a slow reader took step k, so keep
        // several samples per instance and repair losses. Deep enough that a recorder lagging
        // by a few dozen steps loses nothing (a KEEP_LAST writer drops unacknowledged samples
        // beyond the depth). Own samples are not delivered back (agents write from within their
        // state reader's listener; see Profile::ignore_local).
        [] {
            Profile p = keep_last("state_lockstep", kReliable, kVolatile, 64, kMaxAgents);
            p.ignore_local = true;
            return p;
        }(),
        // Lockstep with interest management (issue 14): an agent subscribes to a peer's
        // partition only when the peer enters its interest set; the peer may have written the
        // states it needs just before the match, so they are kept for late-joining readers.
        [] {
            Profile p = keep_last("state_lockstep_im", kReliable, kTransientLocal, 64, kMaxAgents);
            p.ignore_local = true;
            return p;
        }(),
        // Recorders of the state topic: matches both state writers (BEST_EFFORT reader), with a
        // deep per-instance history so that a take loop slower than 50 Hz loses nothing.
        keep_last("state_record", kBestEffort, kVolatile, 64, kMaxAgents),
        // Formation commands: late joiners (and restarted agents) get the recent phases at once.
        keep_last("command", kReliable, kTransientLocal, 16, kMaxAgents),
        keep_last("run", kReliable, kTransientLocal, 4, kMaxAgents),
        keep_last("clock", kReliable, kTransientLocal, 16, kMaxAgents),
        keep_last("stats", kReliable, kVolatile, 1, kMaxLinks),
        // Interest-management beacons (issue 14): everyone's position at a low rate, to
        // everyone. Reliable, so a lockstep agent can wait for them, and transient-local, so a
        // late joiner knows where everybody is at once. Depth 4: a lockstep member is at most
        // kMaxWindow (48) steps behind, 2 beacons at the default B = 25 (B >= 12 keeps it
        // within 4); 64 made every late joiner fetch 64 x N beacons, and a 100-agent start
        // drowned in them (285 beacons per agent-second, 42 of 100 agents announced in 100 s).
        // Own beacons are not delivered back (a lockstep agent writes its beacon from within
        // its state reader's listener: Cyclone would deliver it to the own beacon reader and
        // wait there for that reader's listener: a deadlock, seen in the first lockstep run).
        [] {
            Profile p = keep_last("beacon", kReliable, kTransientLocal, 4, kMaxAgents);
            p.ignore_local = true;
            return p;
        }(),
    };
    return t;
}

}  // namespace

std::span<const Profile> profiles() noexcept { return table(); }

const Profile& profile(std::string_view name) {
    for (const Profile& p : table()) {
        if (p.name == name) return p;
    }
    std::string known;
    for (const Profile& p : table()) known += (known.empty() ? "" : ", ") + p.name;
    throw ConfigError("unknown QoS profile '" + std::string(name) + "' (known: " + known + ")");
}

std::string describe(const Profile& p) {
    std::ostringstream os;
    os << p.name << ": " << (p.reliability == Reliability::kReliable ? "RELIABLE" : "BEST_EFFORT")
       << " max_blocking=" << p.max_blocking_time_ns << "ns "
       << (p.durability == Durability::kTransientLocal ? "TRANSIENT_LOCAL" : "VOLATILE") << ' '
       << (p.history == History::kKeepLast ? "KEEP_LAST " + std::to_string(p.depth) : "KEEP_ALL")
       << " limits=" << p.limits.max_samples << '/' << p.limits.max_instances << '/'
       << p.limits.max_samples_per_instance << " liveliness=" << static_cast<int>(p.liveliness)
       << (p.ignore_local ? " ignore_local" : "") << " lease=" << p.lease_ns
       << "ns deadline=" << p.deadline_ns << "ns heartbeat=" << p.heartbeat_period_ns << "ns";
    return os.str();
}

std::string config_dir() {
    if (const char* env = std::getenv("SWARM_DDS_CONFIG_DIR"); env != nullptr && *env != '\0') {
        return env;
    }
    return SWARM_QOS_SOURCE_DIR;
}

std::string config_file(std::string_view file) {
    const std::filesystem::path path = std::filesystem::path(config_dir()) / file;
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) {
        throw ConfigError("DDS network configuration '" + path.string() +
                          "' not found (directory from SWARM_DDS_CONFIG_DIR or the source tree)");
    }
    return path.string();
}

}  // namespace swarm::qos
