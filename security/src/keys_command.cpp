// `swarm keys DIR --agents N`: the DDS Security keystore of a swarm (docs/security.md).
#include <spdlog/spdlog.h>

#include <memory>
#include <string>

#include "swarm/app/command.hpp"
#include "swarm/common/error.hpp"
#include "swarm/security/keystore.hpp"

namespace {

swarm::security::Protection parse_protection(const std::string& s, const char* option) {
    using swarm::security::Protection;
    if (s == "none") return Protection::kNone;
    if (s == "sign") return Protection::kSign;
    if (s == "encrypt") return Protection::kEncrypt;
    throw swarm::ConfigError(std::string(option) + " " + s + ": unknown (none|sign|encrypt)");
}

struct Cli {
    swarm::security::KeystoreOptions options;
    std::string discovery = "sign";
    std::string metadata = "sign";
    std::string control_data = "none";
};

const swarm::app::CommandRegistrar kRegisterKeys{
    "keys",
    "Make a DDS Security keystore: identity and permissions CAs, one certificate and signed "
    "permissions per agent, supervisor, recorder, launcher and replay, the signed governance",
    [](CLI::App& cmd) {
        auto cli = std::make_shared<Cli>();
        auto& o = cli->options;
        cmd.add_option("dir", o.dir, "Keystore directory (created)")->required();
        cmd.add_option("--agents", o.agents, "Agent identities agent_0 .. agent_<N-1>")->required();
        cmd.add_option("--days", o.days, "Validity of certificates and permissions [days]")
            ->capture_default_str();
        cmd.add_flag("--keep-ca", o.keep_ca,
                     "Rotate: keep DIR/ca (the trust anchors every participant has) and reissue "
                     "every identity, permissions document and the governance");
        cmd.add_option("--openssl", o.openssl, "The openssl executable")->capture_default_str();
        cmd.add_option("--discovery-protection", cli->discovery,
                       "Governance discovery_protection_kind: none|sign|encrypt")
            ->capture_default_str();
        cmd.add_option("--metadata-protection", cli->metadata,
                       "Governance metadata_protection_kind of every topic: none|sign|encrypt")
            ->capture_default_str();
        cmd.add_option("--control-data-protection", cli->control_data,
                       "data_protection_kind of swarm_command, swarm_run, swarm_clock")
            ->capture_default_str();
        return [cli] {
            auto& g = cli->options.governance;
            g.discovery = parse_protection(cli->discovery, "--discovery-protection");
            g.metadata = parse_protection(cli->metadata, "--metadata-protection");
            g.control_data = parse_protection(cli->control_data, "--control-data-protection");
            const auto names = swarm::security::make_keystore(cli->options);
            spdlog::info("keystore {}: {} identities ({} .. {}), valid {} days", cli->options.dir,
                         names.size(), names.front(), names.back(), cli->options.days);
            return 0;
        };
    }};

}  // namespace
