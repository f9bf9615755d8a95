#include "delta/runtime/lockstep_parties.hpp"

#include <set>

#include "delta/runtime/component.hpp"

namespace delta::runtime {

int LockstepParties(const Bringup& bringup, const ComponentRegistry& registry) {
  int parties = 0;
  for (const auto& process : bringup.processes) {
    if (process.components.empty() || !process.hosted_by.empty()) continue;
    std::set<std::string> placed;  // "component.step", or "component" for all of its steps
    for (const auto& e : process.executors) placed.insert(e.members.begin(), e.members.end());
    parties += static_cast<int>(process.executors.size());
    for (const auto& ci : process.components) {
      ComponentRecord record;
      registry.Declare(ci.type, ci.name, record);
      for (const auto& s : record.steps) {
        if (!placed.count(ci.name) && !placed.count(ci.name + "." + s.name)) ++parties;
      }
    }
  }
  return parties;
}

}  // namespace delta::runtime
