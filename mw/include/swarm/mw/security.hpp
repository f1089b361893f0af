#pragma once
// DDS Security (OMG DDS Security 1.1 builtin plugins: PKI-DH authentication, permissions access
// control, AES-GCM-GMAC crypto) as the seam sees it: the six files one identity needs, found in
// a keystore made by `swarm keys` (docs/security.md). Both backends turn them into their own
// participant properties; nothing else of the project knows the vendors' property names.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace swarm::mw {

/// The files of one identity. Absolute paths to existing files.
struct SecurityFiles {
    std::string identity;              ///< identity name, e.g. "agent_3" (for messages)
    std::string identity_ca;           ///< PEM certificate of the identity CA
    std::string identity_certificate;  ///< PEM certificate of this identity (signed by the CA)
    std::string private_key;           ///< PEM private key of this identity (unencrypted)
    std::string permissions_ca;        ///< PEM certificate of the permissions CA
    std::string governance;            ///< S/MIME document signed by the permissions CA
    std::string permissions;           ///< this identity's S/MIME permissions document
};

/// Keystore layout (written by `swarm keys`, read here):
///   DIR/ca/identity_ca.pem, DIR/ca/permissions_ca.pem, DIR/governance.p7s,
///   DIR/identities/NAME/{cert.pem, key.pem, permissions.p7s}
/// Throws ConfigError naming the first missing file (and the identity) if any is missing.
SecurityFiles security_files(const std::string& dir, const std::string& identity);

/// Security off (nullopt) if `dir` is empty, else security_files(dir, identity).
std::optional<SecurityFiles> maybe_security(const std::string& dir, const std::string& identity);

/// The identity names of the swarm's processes (also the certificates' CN and the permission
/// grants' names): agent_<id>, supervisor, recorder, launcher, replay.
inline std::string agent_identity(std::uint32_t id) { return "agent_" + std::to_string(id); }
inline constexpr const char* kSupervisorIdentity = "supervisor";
inline constexpr const char* kRecorderIdentity = "recorder";
inline constexpr const char* kLauncherIdentity = "launcher";
inline constexpr const char* kReplayIdentity = "replay";

/// True if a writer in `writer_partitions` may speak for agent `id`: its partitions include
/// agent/<id> (the permissions let only agent_<id> and the supervisor's relay write there).
[[nodiscard]] bool writer_speaks_for(const std::vector<std::string>& writer_partitions,
                                     std::uint32_t id);

}  // namespace swarm::mw
