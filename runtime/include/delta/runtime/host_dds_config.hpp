#pragma once
// The Cyclone DDS configuration of one host of a deployment over a real network
// (deployment.hosts in the bringup: address and interface per host): that interface only,
// multicast off, every host a unicast peer (itself too: its own processes find each other only
// so without multicast), participant index auto (unicast discovery
// needs it), and the robot link's discovery timing — SPDP every 1 s and a 3 s lease, so that a
// lost link is seen in 3 s and the peer found again about 0.1 s after the link returns (Cyclone's
// defaults: 10 s and about 6 s; shared/reference/deployment-security-recording.md).
#include <string>

#include "delta/runtime/bringup.hpp"

namespace delta::runtime {

// ConfigError naming the file, the host and what is wrong: a host not in deployment.hosts, one
// without an interface, an interface this machine does not have (`check_interface`: the
// launcher and `delta dds-config` check it; the interface of another machine cannot be), or a
// deployment with no other host to find. With deployment.security, the <Security> element of
// `identity` ("": the host's role, security_config.hpp).
std::string HostCycloneXml(const Bringup& b, const std::string& host, bool check_interface = true,
                           const std::string& identity = "");

}  // namespace delta::runtime
