#include "delta/runtime/command_claims.hpp"

namespace delta::runtime {

void CommandTopicClaims::Claim(const std::string& owner, const ComponentRecord& record) {
  for (const auto& o : record.outputs) {
    if (o->qos() != QosClass::kCommand) continue;
    const auto [it, fresh] = owners_.emplace(o->topic(), owner);
    if (!fresh) {
      throw ConfigError(context_ + ": command topic '" + o->topic() + "' written by both '" + it->second + "' and '" +
                        owner + "' (one writer per command topic)");
    }
  }
}

void CheckCommandWriters(const Bringup& bringup, const ComponentRegistry& registry) {
  CommandTopicClaims claims("bringup '" + bringup.path + "'");
  for (const auto& process : bringup.processes) {
    for (const auto& ci : process.components) {
      ComponentRecord record;
      registry.Declare(ci.type, ci.name, record);
      claims.Claim(process.name + "/" + ci.name, record);
    }
  }
}

}  // namespace delta::runtime
