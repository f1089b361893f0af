#pragma once
// `swarm keys`: a project keystore made with the openssl command line (docs/security.md).
// Layout as mw::security_files() reads it.

#include <string>
#include <vector>

#include "swarm/security/documents.hpp"

namespace swarm::security {

struct KeystoreOptions {
    std::string dir;       ///< created if missing
    int agents = 0;        ///< identities agent_0 .. agent_<agents-1>
    int days = 365;        ///< validity of the certificates and permissions [days]
    bool keep_ca = false;  ///< rotate: reuse DIR/ca (same trust anchors), reissue the rest
    std::string openssl = "openssl";  ///< the openssl executable
    GovernanceOptions governance;
};

/// Makes (or, keep_ca, reissues) the keystore: ECDSA P-256 identity and permissions CAs, one
/// certificate + key + signed permissions per identity of swarm_grants(), the signed
/// governance. Returns the identity names. Throws ConfigError for bad options or a directory
/// that already holds a keystore (without keep_ca), RuntimeError naming the openssl command
/// that failed, with its output.
std::vector<std::string> make_keystore(const KeystoreOptions& o);

}  // namespace swarm::security
