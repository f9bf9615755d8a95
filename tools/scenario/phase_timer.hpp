#pragma once
// A mission's phases in order, each with a timeout: the timeline (start and end in mission time),
// and the first phase that failed or overran with its reason.
#include <functional>
#include <string>
#include <vector>

#include "scenario/scenario_metrics.hpp"

namespace delta::tools {

struct PhaseRecord {
  std::string name;
  double start_s = 0.0, end_s = 0.0, timeout_s = 0.0;
  bool completed = false;
};

class PhaseTimer {
 public:
  // `now()`: the mission clock.
  explicit PhaseTimer(std::function<double()> now) : now_(std::move(now)) {}
  // Runs `step` as phase `name` unless an earlier one failed; a step that fails or takes longer
  // than `timeout_s` fails the phase ("<name>: <why>" in failure()). Returns whether it completed.
  bool Run(const std::string& name, double timeout_s, const std::function<bool(std::string*)>& step);
  bool all_completed() const { return failure_.empty(); }
  const std::string& failure() const { return failure_; }
  const std::vector<PhaseRecord>& phases() const { return phases_; }
  // phases (names in order, completed ones), phase_durations_s, phase_timeline ("name a-b s").
  void SetMetrics(Metrics& m) const;

 private:
  std::function<double()> now_;
  std::vector<PhaseRecord> phases_;
  std::string failure_;
};

}  // namespace delta::tools
