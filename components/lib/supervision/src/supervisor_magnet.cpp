// CMD_MAGNET: the end effector's magnet (magnet_switch.hpp). On is accepted in every state (it
// only attaches what the end effector touches); off is refused in flight unless the request says
// the tool is being handed over, since the tool would fall on whoever is below.
#include <cmath>

#include "delta/supervision/supervisor.hpp"

namespace delta::supervision {

bool Supervisor::SwitchMagnet(const Tick& k, const msg::ModeCommand& r, std::string* error) {
  const bool on = r.arg_count >= 1 && r.args[0] == 1.0, off = r.arg_count >= 1 && r.args[0] == 0.0;
  const bool handover = off && r.arg_count == 2 && r.args[1] == delta_msg_MAGNET_HANDOVER;
  const double mass_kg = on && r.arg_count == 2 ? r.args[1] : 0.0;
  if ((!on && !off) || r.arg_count > 2 || (off && r.arg_count == 2 && !handover)) {
    *error = "magnet: on [MASS], off or off handover expected (args 1 [kg] | 0 [" +
             std::to_string(static_cast<int>(delta_msg_MAGNET_HANDOVER)) + "])";
    return false;
  }
  if (!std::isfinite(mass_kg) || mass_kg < 0.0) {
    *error = "magnet: the tool's mass must be a finite number >= 0 kg (got " + std::to_string(mass_kg) + ")";
    return false;
  }
  if (desc_.magnet_link < 0) {
    *error = "magnet: " + desc_.source + " has no magnet (robot.magnet.link)";
    return false;
  }
  if (off && flying() && !handover) {
    *error = "magnet: off in flight (" + std::string(msg::EnumName(sm_.state())) +
             ") would drop the tool; hand it over (magnet off handover) or land first";
    return false;
  }
  const std::string why =
      std::string(r.source) + ", request " + std::to_string(r.request_id) + (handover ? ", hand-over" : "");
  magnet_.Set(on, mass_kg, k.f.now.seconds(), r.request_id, why);
  k.Log(LogLine::Level::kInfo, "magnet " + magnet_.status());
  return true;
}

}  // namespace delta::supervision
