#pragma once
// One writer per command topic (ros2_control's interface claiming): two components commanding the
// same actuator topic is a configuration error, found in each host and, when a bringup is
// loaded, across all of its processes (each host alone cannot see the other's writers).
#include <map>
#include <string>

#include "delta/runtime/bringup.hpp"
#include "delta/runtime/component.hpp"
#include "delta/runtime/registry.hpp"

namespace delta::runtime {

class CommandTopicClaims {
 public:
  // `context` starts the error ("process 'p'", "bringup 'f.yaml'").
  explicit CommandTopicClaims(std::string context) : context_(std::move(context)) {}
  // Claims the command topics `record` writes for `owner`; throws ConfigError naming both
  // writers when one of them is claimed already.
  void Claim(const std::string& owner, const ComponentRecord& record);

 private:
  std::string context_;
  std::map<std::string, std::string> owners_;  // topic -> owner
};

// Declares every component of every process of `bringup` (nothing is configured or started) and
// claims their command topics ("process/component" as the owner).
void CheckCommandWriters(const Bringup& bringup, const ComponentRegistry& registry);

}  // namespace delta::runtime
