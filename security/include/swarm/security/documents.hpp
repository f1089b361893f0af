#pragma once
// The OMG DDS Security 1.1 documents of the swarm's keystore (docs/security.md): one governance
// document for the domain and one permissions grant per identity. Pure text, no I/O: `swarm
// keys` signs and writes them.

#include <cstdint>
#include <string>
#include <vector>

namespace swarm::security {

/// Protection of the submessages / payloads of a topic (governance `*_protection_kind`).
enum class Protection { kNone, kSign, kEncrypt };
std::string_view protection_name(Protection p) noexcept;  ///< "NONE" | "SIGN" | "ENCRYPT"

struct GovernanceOptions {
    std::uint32_t domain_min = 0;  ///< domains the rule covers
    std::uint32_t domain_max = 230;
    Protection discovery = Protection::kSign;  ///< builtin secure discovery endpoints
    /// Metadata (submessage) protection of every swarm topic: SIGN authenticates every
    /// submessage, so that a participant without keys cannot inject samples under a
    /// matched writer's GUID.
    Protection metadata = Protection::kSign;
    /// Payload protection of the command, run and clock topics; every topic's payload is
    /// already signed by the metadata protection (the submessage MAC covers it). Default NONE:
    /// with SIGN, Fast DDS 2.9 readers failed every payload ("Error decoding encoded payload",
    /// docs/security.md) while Cyclone 0.10 worked.
    Protection control_data = Protection::kNone;
};

/// The governance XML: unauthenticated participants refused, join access control on, read and
/// write access control on every topic.
std::string governance_xml(const GovernanceOptions& o);

/// What one identity may publish or subscribe: topics (patterns) in partitions (patterns;
/// empty = the default partition only).
struct Rule {
    bool publish = true;
    std::vector<std::string> topics;
    std::vector<std::string> partitions;
};

struct Grant {
    std::string name;        ///< identity name, the certificate's CN
    std::string subject;     ///< "CN=<name>,O=swarmfield", as in the certificate
    std::string not_before;  ///< validity, "YYYY-MM-DDTHH:MM:SS" (UTC)
    std::string not_after;
    std::uint32_t domain_min = 0;
    std::uint32_t domain_max = 230;
    std::vector<Rule> rules;  ///< allowed; everything else is denied
};

/// Organization of every subject (the certificate's O).
inline constexpr const char* kOrganization = "swarmfield";

/// The grants of the swarm's identities (docs/security.md, threat model):
///   agent_<i>   writes swarm_state and swarm_beacon only in partition agent/<i>, its own
///               swarm_link_stats; reads states, beacons (any partition), command, run, clock
///   supervisor  writes swarm_command, swarm_run, swarm_clock, and (lockstep relay)
///               swarm_state in every agent/<i>; reads every topic
///   recorder, launcher  read every topic, write nothing
///   replay      writes every topic in any partition (a recording's samples)
/// Validity strings as in Grant.
std::vector<Grant> swarm_grants(int agents, const std::string& not_before,
                                const std::string& not_after);

std::string permissions_xml(const Grant& g);

}  // namespace swarm::security
