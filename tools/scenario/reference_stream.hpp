#pragma once
// A flight mission's own reference, streamed to the supervisor (delta/trajectory) while it
// hovers: holds and minimum-jerk moves of the CoG position and yaw with their rates and
// accelerations as feed-forward. `observe(t)` runs every tick (the mission's measurements).
#include <functional>

#include <Eigen/Core>

#include "scenario/flight_recorder.hpp"
#include "scenario/scenario_session.hpp"

namespace delta::tools {

class ReferenceStream {
 public:
  ReferenceStream(ScenarioSession& s, std::function<void(double)> observe)
      : session_(s), observe_(std::move(observe)) {}
  // The reference the supervisor holds now (after the take-off).
  void Start(const Reference& hover) { ref_ = hover; }
  void Hold(double seconds);
  // From the reference to (p, yaw) in `seconds`, minimum-jerk, the nearer way round in yaw.
  void Move(const Eigen::Vector3d& p, double yaw, double seconds);
  const Reference& ref() const { return ref_; }
  // The observer of every tick, for a mission's own loops in flight.
  void Observe(double t) const { observe_(t); }

 private:
  ScenarioSession& session_;
  std::function<void(double)> observe_;
  Reference ref_;
};

}  // namespace delta::tools
