#include "security_documents.hpp"

#include <algorithm>
#include <sstream>

#include "delta/msg/topics.hpp"
#include "delta/runtime/security_config.hpp"

namespace delta::security {

namespace {

namespace t = msg::topic;

// Published by a person or the host PC; the onboard identity is refused these.
const std::vector<std::string_view>& OperatorCommands() {
  static const std::vector<std::string_view> k = {t::kModeCommand, t::kTeleop, t::kTrajectory, t::kEndEffectorTarget,
                                                  t::kParamRequest};
  return k;
}
// Fed in from the host PC as well as onboard (the lab's mocap bridge, the benchmark's ping).
const std::vector<std::string_view>& SharedInputs() {
  static const std::vector<std::string_view> k = {t::kMocapPose, t::kBenchPing, t::kDemoPose};
  return k;
}

bool Contains(const std::vector<std::string_view>& v, std::string_view s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

std::string Domains(std::optional<int> domain) {
  if (domain) return "<domains><id>" + std::to_string(*domain) + "</id></domains>";
  return "<domains><id_range><min>0</min><max>230</max></id_range></domains>";
}

const char* kHeader = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";

}  // namespace

std::string CommonName(std::string_view identity) { return "delta-" + std::string(identity); }

std::string SubjectName(std::string_view identity) {
  return "CN=" + CommonName(identity) + ",O=" + std::string(kOrganisation);
}

std::vector<std::string> PublishGrants(std::string_view identity) {
  std::vector<std::string> out;
  if (identity == "launcher") return {std::string(t::kModeCommand)};
  for (const auto& topic : msg::KnownTopics()) {
    const bool command = Contains(OperatorCommands(), topic.name), shared = Contains(SharedInputs(), topic.name);
    if (identity == "operator" ? (command || shared) : !command) out.emplace_back(topic.name);
  }
  return out;
}

std::string GovernanceXml(std::optional<int> domain) {
  std::ostringstream x;
  x << kHeader
    << "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
       "xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd\">\n"
    << "  <domain_access_rules>\n"
    << "    <domain_rule>\n"
    << "      " << Domains(domain) << "\n"
    << "      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>\n"
    << "      <enable_join_access_control>true</enable_join_access_control>\n"
    << "      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>\n"
    << "      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>\n"
    << "      <rtps_protection_kind>SIGN</rtps_protection_kind>\n"
    << "      <topic_access_rules>\n"
    << "        <topic_rule>\n"
    << "          <topic_expression>*</topic_expression>\n"
    << "          <enable_discovery_protection>true</enable_discovery_protection>\n"
    << "          <enable_liveliness_protection>true</enable_liveliness_protection>\n"
    << "          <enable_read_access_control>true</enable_read_access_control>\n"
    << "          <enable_write_access_control>true</enable_write_access_control>\n"
    << "          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>\n"
    << "          <data_protection_kind>ENCRYPT</data_protection_kind>\n"
    << "        </topic_rule>\n"
    << "      </topic_access_rules>\n"
    << "    </domain_rule>\n"
    << "  </domain_access_rules>\n"
    << "</dds>\n";
  return x.str();
}

std::string PermissionsXml(std::optional<int> domain, const std::string& not_before, const std::string& not_after) {
  // Without the partition wildcard a grant covers the default partition only, and every DELTA
  // process (tests, scenarios, replays) may run in one of its own.
  const std::string partitions = "<partitions><partition>*</partition></partitions>";
  std::ostringstream x;
  x << kHeader
    << "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
       "xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-SECURITY/20170901/"
       "omg_shared_ca_permissions.xsd\">\n"
    << "  <permissions>\n";
  for (const auto identity : runtime::kSecurityIdentities) {
    x << "    <grant name=\"" << CommonName(identity) << "\">\n"
      << "      <subject_name>" << SubjectName(identity) << "</subject_name>\n"
      << "      <validity><not_before>" << not_before << "</not_before><not_after>" << not_after
      << "</not_after></validity>\n"
      << "      <allow_rule>\n"
      << "        " << Domains(domain) << "\n"
      << "        <publish>\n"
      << "          <topics>\n";
    for (const auto& topic : PublishGrants(identity)) x << "            <topic>" << topic << "</topic>\n";
    x << "          </topics>\n"
      << "          " << partitions << "\n"
      << "        </publish>\n"
      << "        <subscribe>\n"
      << "          <topics><topic>*</topic></topics>\n"
      << "          " << partitions << "\n"
      << "        </subscribe>\n"
      << "      </allow_rule>\n"
      << "      <default>DENY</default>\n"
      << "    </grant>\n";
  }
  x << "  </permissions>\n"
    << "</dds>\n";
  return x.str();
}

}  // namespace delta::security
