// Governance and permissions documents (documents.hpp). Element order follows the OMG XSDs
// (omg_shared_ca_governance.xsd / omg_shared_ca_permissions.xsd): Fast DDS 2.9's parser
// insists on it.

#include "swarm/security/documents.hpp"

#include <sstream>

#include "swarm/mw/participant.hpp"
#include "swarm/mw/security.hpp"

namespace swarm::security {
namespace {

void domains(std::ostringstream& x, const std::string& indent, std::uint32_t lo, std::uint32_t hi) {
    x << indent << "<domains><id_range><min>" << lo << "</min><max>" << hi
      << "</max></id_range></domains>\n";
}

void topic_rule(std::ostringstream& x, const std::string& expr, Protection metadata,
                Protection data) {
    x << "        <topic_rule>\n"
      << "          <topic_expression>" << expr << "</topic_expression>\n"
      << "          <enable_discovery_protection>true</enable_discovery_protection>\n"
      << "          <enable_liveliness_protection>false</enable_liveliness_protection>\n"
      << "          <enable_read_access_control>true</enable_read_access_control>\n"
      << "          <enable_write_access_control>true</enable_write_access_control>\n"
      << "          <metadata_protection_kind>" << protection_name(metadata)
      << "</metadata_protection_kind>\n"
      << "          <data_protection_kind>" << protection_name(data) << "</data_protection_kind>\n"
      << "        </topic_rule>\n";
}

const std::vector<std::string> kControlTopics{
    std::string(mw::kCommandTopic), std::string(mw::kRunTopic), std::string(mw::kClockTopic)};

}  // namespace

std::string_view protection_name(Protection p) noexcept {
    switch (p) {
        case Protection::kNone:
            return "NONE";
        case Protection::kSign:
            return "SIGN";
        case Protection::kEncrypt:
            return "ENCRYPT";
    }
    return "NONE";
}

std::string governance_xml(const GovernanceOptions& o) {
    std::ostringstream x;
    x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<!-- swarmfield governance (swarm keys; docs/security.md) -->\n"
      << "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
         "xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-SECURITY/20170901/"
         "omg_shared_ca_governance.xsd\">\n"
      << "  <domain_access_rules>\n"
      << "    <domain_rule>\n";
    domains(x, "      ", o.domain_min, o.domain_max);
    x << "      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>\n"
      << "      <enable_join_access_control>true</enable_join_access_control>\n"
      << "      <discovery_protection_kind>" << protection_name(o.discovery)
      << "</discovery_protection_kind>\n"
      << "      <liveliness_protection_kind>NONE</liveliness_protection_kind>\n"
      << "      <rtps_protection_kind>NONE</rtps_protection_kind>\n"
      << "      <topic_access_rules>\n";
    for (const auto& t : kControlTopics) topic_rule(x, t, o.metadata, o.control_data);
    topic_rule(x, "*", o.metadata, Protection::kNone);
    x << "      </topic_access_rules>\n"
      << "    </domain_rule>\n"
      << "  </domain_access_rules>\n"
      << "</dds>\n";
    return x.str();
}

std::vector<Grant> swarm_grants(int agents, const std::string& not_before,
                                const std::string& not_after) {
    const std::string state(mw::kStateTopic);
    const std::string beacon(mw::kBeaconTopic);
    const std::string stats(mw::kLinkStatsTopic);
    const auto grant = [&](const std::string& name, std::vector<Rule> rules) {
        Grant g;
        g.name = name;
        g.subject = "CN=" + name + ",O=" + kOrganization;
        g.not_before = not_before;
        g.not_after = not_after;
        g.rules = std::move(rules);
        return g;
    };
    // Readers of every topic: the default partition, and any named one ("*" is also the
    // partition name of the all-partitions readers, mw::kAllPartitions).
    const std::vector<Rule> read_all{{false, {"*"}, {}}, {false, {"*"}, {"*"}}};
    std::vector<Grant> out;
    for (int i = 0; i < agents; ++i) {
        const auto id = static_cast<std::uint32_t>(i);
        out.push_back(
            grant(mw::agent_identity(id), {
                                              {true, {state, beacon}, {mw::agent_partition(id)}},
                                              {true, {stats}, {}},
                                              {false, {state, beacon}, {"*"}},
                                              {false, {state, beacon}, {}},
                                              {false, kControlTopics, {}},
                                          }));
    }
    std::vector<Rule> sup{{true, kControlTopics, {}}, {true, {state}, {"agent/*"}}};
    sup.insert(sup.end(), read_all.begin(), read_all.end());
    out.push_back(grant(mw::kSupervisorIdentity, sup));
    out.push_back(grant(mw::kRecorderIdentity, read_all));
    out.push_back(grant(mw::kLauncherIdentity, read_all));
    std::vector<Rule> replay{{true, {"*"}, {}}, {true, {"*"}, {"*"}}};
    replay.insert(replay.end(), read_all.begin(), read_all.end());
    out.push_back(grant(mw::kReplayIdentity, replay));
    return out;
}

std::string permissions_xml(const Grant& g) {
    std::ostringstream x;
    x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<!-- swarmfield permissions of '" << g.name << "' (swarm keys; docs/security.md) -->\n"
      << "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
         "xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-SECURITY/20170901/"
         "omg_shared_ca_permissions.xsd\">\n"
      << "  <permissions>\n"
      << "    <grant name=\"" << g.name << "\">\n"
      << "      <subject_name>" << g.subject << "</subject_name>\n"
      << "      <validity>\n"
      << "        <not_before>" << g.not_before << "</not_before>\n"
      << "        <not_after>" << g.not_after << "</not_after>\n"
      << "      </validity>\n"
      << "      <allow_rule>\n";
    domains(x, "        ", g.domain_min, g.domain_max);
    for (const Rule& r : g.rules) {
        const char* tag = r.publish ? "publish" : "subscribe";
        x << "        <" << tag << ">\n          <topics>\n";
        for (const auto& t : r.topics) x << "            <topic>" << t << "</topic>\n";
        x << "          </topics>\n";
        if (!r.partitions.empty()) {
            x << "          <partitions>\n";
            for (const auto& p : r.partitions) {
                x << "            <partition>" << p << "</partition>\n";
            }
            x << "          </partitions>\n";
        }
        x << "        </" << tag << ">\n";
    }
    x << "      </allow_rule>\n"
      << "      <default>DENY</default>\n"
      << "    </grant>\n"
      << "  </permissions>\n"
      << "</dds>\n";
    return x.str();
}

}  // namespace swarm::security
