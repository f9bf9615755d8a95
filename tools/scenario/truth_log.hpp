#pragma once
// The twin's ground truth (delta/sim/truth) as drills and stop tests read it: the latest sample,
// when the robot came to rest on the floor, and the last time a rotor pushed above idle.
#include <algorithm>
#include <cmath>
#include <vector>

#include "delta/msg/messages.hpp"
#include "delta/runtime/topic.hpp"

namespace delta::tools {

// An armed motor's idle duty makes 0.58 N (the original 6S fit): anything above 1 N is thrust.
constexpr double kIdleThrustN = 1.0;

struct TruthLog {
  // A deep history: every 100 Hz sample counts (the last one above idle ends a measurement).
  explicit TruthLog(runtime::Participant& p) : reader(p, msg::topic::kSimTruth, msg::QosClass::kStream, {256}) {}
  runtime::Reader<msg::SimTruth> reader;
  msg::SimTruth last{};
  bool seen = false;
  double on_floor_since_s = -1;  // start of the current stretch on the floor at rest (truth time)
  double last_thrust_s = -1;     // last truth sample with a rotor above idle
  double last_contact_s = -1;    // last truth sample touching the floor (a rolling frame may hop)
  void Pump() {
    std::vector<runtime::Received<msg::SimTruth>> got;
    reader.Take(got, 1024);
    for (const auto& r : got) {
      const auto& t = r.value;
      double th = 0;
      for (int i = 0; i < t.rotor_count; ++i) th = std::max(th, t.thrust_N[i]);
      if (th > kIdleThrustN) last_thrust_s = t.t_s;
      if (t.floor_contacts > 0) last_contact_s = t.t_s;
      const double speed = std::hypot(t.v_WB_mps[0], t.v_WB_mps[1], t.v_WB_mps[2]);
      const bool resting = t.floor_contacts > 0 && speed < 0.3;
      if (!resting)
        on_floor_since_s = -1;
      else if (on_floor_since_s < 0)
        on_floor_since_s = t.t_s;
      last = t;
      seen = true;
    }
  }
};

}  // namespace delta::tools
