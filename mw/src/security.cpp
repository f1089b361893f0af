// Keystore layout of `swarm keys` (security.hpp, docs/security.md).

#include "swarm/mw/security.hpp"

#include <algorithm>
#include <filesystem>

#include "swarm/common/error.hpp"
#include "swarm/mw/participant.hpp"

namespace swarm::mw {

SecurityFiles security_files(const std::string& dir, const std::string& identity) {
    namespace fs = std::filesystem;
    std::error_code ec;
    const fs::path root = fs::absolute(dir, ec);
    if (ec || !fs::is_directory(root)) {
        throw ConfigError("--security " + dir + ": not a directory (make one with `swarm keys`)");
    }
    if (identity.empty() || identity.find('/') != std::string::npos || identity == "." ||
        identity == "..") {
        throw ConfigError("security identity '" + identity + "': not a name");
    }
    const fs::path id_dir = root / "identities" / identity;
    SecurityFiles f;
    f.identity = identity;
    f.identity_ca = (root / "ca" / "identity_ca.pem").string();
    f.permissions_ca = (root / "ca" / "permissions_ca.pem").string();
    f.governance = (root / "governance.p7s").string();
    f.identity_certificate = (id_dir / "cert.pem").string();
    f.private_key = (id_dir / "key.pem").string();
    f.permissions = (id_dir / "permissions.p7s").string();
    for (const std::string* p : {&f.identity_ca, &f.permissions_ca, &f.governance,
                                 &f.identity_certificate, &f.private_key, &f.permissions}) {
        if (!fs::is_regular_file(*p, ec)) {
            throw ConfigError("--security " + dir + ": identity '" + identity + "' needs " + *p +
                              ", which does not exist (`swarm keys` makes it)");
        }
    }
    return f;
}

std::optional<SecurityFiles> maybe_security(const std::string& dir, const std::string& identity) {
    if (dir.empty()) return std::nullopt;
    return security_files(dir, identity);
}

bool writer_speaks_for(const std::vector<std::string>& writer_partitions, std::uint32_t id) {
    const std::string own = agent_partition(id);
    return std::find(writer_partitions.begin(), writer_partitions.end(), own) !=
           writer_partitions.end();
}

}  // namespace swarm::mw
