#pragma once
// A recorded joystick stream played into a scenario as the teleop client would play it:
// teleop::RecordedPad in simulated time, a TeleopCommand every 20 ms (the client's 50 Hz), its
// chords as the client's requests, and the supervisor's answers collected.
#include <string>
#include <vector>

#include "recorded_pad.hpp"
#include "scenario/scenario_session.hpp"

namespace delta::tools {

// A request the stream made and the supervisor's answer to it.
struct PadRequestLog {
  uint32_t id = 0;
  std::string name;
  double t_s = 0.0;
  bool answered = false, accepted = false;
  std::string error;
};

// "arm@0.5s accepted; stand@1.5s refused: ..." and the count not accepted.
std::string DescribeRequests(const std::vector<PadRequestLog>& log, int* refused);

class PadPlayer {
 public:
  // The stream at `stream` (tests/data/joystick/README.md), the layouts of config/joystick/.
  PadPlayer(ScenarioSession& s, const std::string& stream);
  void Tick(double t);  // every tick of the scenario
  // Armed, then out of ARM_ON: a failsafe or a disarm the stream did not ask for.
  bool dropped() const { return dropped_; }
  // After the run: "" when it went as the stream asked (never dropped, every request accepted,
  // the IK took over), else why; `requests` gets DescribeRequests' text, `refused` its count.
  std::string Problem(bool ik_took_over, std::string* requests, int* refused) const;
  double end_s() const { return t0_ + pad_.duration_s(); }
  const std::vector<PadRequestLog>& log() const { return log_; }
  const teleop::RecordedPad& pad() const { return pad_; }

 private:
  ScenarioSession& s_;
  teleop::RecordedPad pad_;
  double t0_, last_sent_ = -1.0;
  bool armed_ = false, dropped_ = false;
  std::string drop_reason_;
  std::vector<PadRequestLog> log_;
};

}  // namespace delta::tools
