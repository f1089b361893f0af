// The keystore maker (keystore.hpp): every cryptographic step is one openssl command.

#include "swarm/security/keystore.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "swarm/common/error.hpp"
#include "swarm/common/file.hpp"
#include "swarm/mw/security.hpp"

extern char** environ;

namespace swarm::security {
namespace {

namespace fs = std::filesystem;

std::string read_text(const fs::path& p) {
    std::ifstream in(p);
    std::ostringstream os;
    os << in.rdbuf();
    return os.str();
}

// Runs argv with stdout/stderr into `log`; throws RuntimeError with the command and its output
// if it does not exit 0.
void run(const std::vector<std::string>& argv, const fs::path& log) {
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                     0600);
    posix_spawn_file_actions_adddup2(&fa, STDOUT_FILENO, STDERR_FILENO);
    posix_spawn_file_actions_addopen(&fa, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    pid_t pid = -1;
    const int rc = posix_spawnp(&pid, args[0], &fa, nullptr, args.data(), environ);
    posix_spawn_file_actions_destroy(&fa);
    std::string cmd;
    for (const auto& a : argv) cmd += (cmd.empty() ? "" : " ") + a;
    if (rc != 0) throw RuntimeError("cannot run '" + cmd + "': " + std::strerror(rc));
    int status = 0;
    while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        throw RuntimeError("'" + cmd + "' failed:\n" + read_text(log));
    }
}

std::string utc(std::chrono::system_clock::time_point t) {
    const std::time_t tt = std::chrono::system_clock::to_time_t(t);
    std::tm tm{};
    gmtime_r(&tt, &tm);
    char buf[32];
    std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
    return buf;
}

void write_text(const fs::path& p, const std::string& text) {
    if (!write_file_atomic(p.string(), text)) throw RuntimeError(p.string() + ": cannot write");
}

}  // namespace

std::vector<std::string> make_keystore(const KeystoreOptions& o) {
    if (o.dir.empty()) throw ConfigError("swarm keys: DIR is empty");
    if (o.agents < 1 || o.agents > 1000) {
        throw ConfigError("swarm keys --agents " + std::to_string(o.agents) +
                          ": out of range [1, 1000]");
    }
    if (o.days < 1 || o.days > 36500) {
        throw ConfigError("swarm keys --days " + std::to_string(o.days) +
                          ": out of range [1, 36500]");
    }
    const fs::path root = fs::absolute(o.dir);
    const fs::path ca = root / "ca";
    const fs::path log = root / "openssl.log";
    const std::string days = std::to_string(o.days);
    std::error_code ec;
    const bool have_ca =
        fs::exists(ca / "identity_ca.key") && fs::exists(ca / "permissions_ca.key");
    if (o.keep_ca && !have_ca) {
        throw ConfigError("swarm keys --keep-ca: " + ca.string() +
                          " has no identity_ca.key / permissions_ca.key to keep");
    }
    if (!o.keep_ca && fs::exists(root / "governance.p7s")) {
        throw ConfigError("swarm keys: " + root.string() +
                          " already holds a keystore (--keep-ca reissues it with the same CAs; "
                          "or choose an empty directory)");
    }
    fs::create_directories(ca, ec);
    if (ec) throw RuntimeError(ca.string() + ": cannot create: " + ec.message());
    fs::permissions(root, fs::perms::owner_all, fs::perm_options::replace, ec);

    const std::vector<std::string> ec_key{"-newkey", "ec", "-pkeyopt",
                                          "ec_paramgen_curve:prime256v1", "-nodes"};
    const auto make_ca = [&](const std::string& name, const std::string& cn) {
        std::vector<std::string> a{o.openssl, "req", "-x509"};
        a.insert(a.end(), ec_key.begin(), ec_key.end());
        a.insert(
            a.end(),
            {"-sha256", "-days", days, "-subj", std::string("/O=") + kOrganization + "/CN=" + cn,
             "-keyout", (ca / (name + ".key")).string(), "-out", (ca / (name + ".pem")).string()});
        run(a, log);
    };
    if (!o.keep_ca) {
        make_ca("identity_ca", "swarmfield identity CA");
        make_ca("permissions_ca", "swarmfield permissions CA");
    }
    const auto sign = [&](const fs::path& in, const fs::path& out) {
        run({o.openssl, "smime", "-sign", "-text", "-in", in.string(), "-out", out.string(),
             "-signer", (ca / "permissions_ca.pem").string(), "-inkey",
             (ca / "permissions_ca.key").string()},
            log);
    };
    write_text(root / "governance.xml", governance_xml(o.governance));
    sign(root / "governance.xml", root / "governance.p7s");

    const auto now = std::chrono::system_clock::now();
    const auto grants = swarm_grants(o.agents, utc(now - std::chrono::hours(24)),
                                     utc(now + std::chrono::hours(24) * o.days));
    std::vector<std::string> names;
    const auto serial_base =
        std::chrono::duration_cast<std::chrono::seconds>(now.time_since_epoch()).count() * 10000;
    std::int64_t serial = serial_base;
    for (const Grant& g : grants) {
        const fs::path d = root / "identities" / g.name;
        fs::create_directories(d, ec);
        if (ec) throw RuntimeError(d.string() + ": cannot create: " + ec.message());
        std::vector<std::string> req{o.openssl, "req", "-new"};
        req.insert(req.end(), ec_key.begin(), ec_key.end());
        req.insert(req.end(),
                   {"-subj", std::string("/O=") + kOrganization + "/CN=" + g.name, "-keyout",
                    (d / "key.pem").string(), "-out", (d / "cert.csr").string()});
        run(req, log);
        run({o.openssl, "x509", "-req", "-sha256", "-days", days, "-in", (d / "cert.csr").string(),
             "-CA", (ca / "identity_ca.pem").string(), "-CAkey", (ca / "identity_ca.key").string(),
             "-set_serial", std::to_string(++serial), "-out", (d / "cert.pem").string()},
            log);
        fs::remove(d / "cert.csr", ec);
        fs::permissions(d / "key.pem", fs::perms::owner_read | fs::perms::owner_write,
                        fs::perm_options::replace, ec);
        write_text(d / "permissions.xml", permissions_xml(g));
        sign(d / "permissions.xml", d / "permissions.p7s");
        names.push_back(g.name);
    }
    fs::remove(log, ec);
    return names;
}

}  // namespace swarm::security
