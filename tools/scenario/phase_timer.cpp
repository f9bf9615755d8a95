#include "scenario/phase_timer.hpp"

#include <cstdio>

namespace delta::tools {

bool PhaseTimer::Run(const std::string& name, double timeout_s, const std::function<bool(std::string*)>& step) {
  if (!failure_.empty()) return false;
  PhaseRecord r{name, now_(), 0.0, timeout_s, false};
  std::string why;
  const bool ok = step(&why);
  r.end_s = now_();
  if (ok && r.end_s - r.start_s > timeout_s) {
    char b[120];
    std::snprintf(b, sizeof b, "took %.1f s, more than its %.0f s", r.end_s - r.start_s, timeout_s);
    why = b;
  }
  r.completed = ok && why.empty();
  if (!r.completed) failure_ = name + ": " + (why.empty() ? std::string("failed (no reason given)") : why);
  phases_.push_back(r);
  return r.completed;
}

void PhaseTimer::SetMetrics(Metrics& m) const {
  std::vector<std::string> done, timeline;
  std::vector<double> durations;
  for (const auto& p : phases_) {
    if (p.completed) done.push_back(p.name);
    durations.push_back(p.end_s - p.start_s);
    char b[120];
    std::snprintf(b, sizeof b, "%s %.1f-%.1f s%s", p.name.c_str(), p.start_s, p.end_s, p.completed ? "" : " (failed)");
    timeline.push_back(b);
  }
  m.Set("phases", done);
  m.Set("phase_durations_s", durations);
  m.Set("phase_timeline", timeline);
}

}  // namespace delta::tools
