#pragma once
// The governance and permissions documents of a DELTA deployment. Governance: no
// unauthenticated participants, join access control, discovery and liveliness protection,
// every topic access-controlled and encrypted. Permissions, one grant per identity (every grant
// with the partition wildcard, both identities subscribe to everything):
//   operator — the commands of a person: mode requests, teleop, trajectories, end-effector
//              targets, parameter requests; and what a host PC feeds in (the lab's motion
//              capture, the DDS benchmark's ping);
//   onboard  — every other registered topic (sensors, states, the board's command, answers);
//   launcher — mode requests only (its safe stop asks the supervisor to land).
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace delta::security {

inline constexpr std::string_view kOrganisation = "DELTA";

// "CN=delta-operator,O=DELTA": the subject as permissions name it (the certificate's, reversed).
std::string SubjectName(std::string_view identity);
std::string CommonName(std::string_view identity);

// The topics `identity` may publish.
std::vector<std::string> PublishGrants(std::string_view identity);

// `domain`: the bringup's domain id; none: every domain id (0-230).
std::string GovernanceXml(std::optional<int> domain);
// Validity as ISO 8601 UTC (YYYY-MM-DDThh:mm:ss).
std::string PermissionsXml(std::optional<int> domain, const std::string& not_before, const std::string& not_after);

}  // namespace delta::security
