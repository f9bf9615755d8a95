// safe_stop: the launcher is told to stop (SIGTERM, as Ctrl-C or systemd would) while the robot
// hovers, in real time (bringup/sil_flight.yaml). It must land through the supervisor and stop
// its processes only once the board has acknowledged ARM_OFF: checked against the twin's ground
// truth (the board disarmed before the simulator went away), the supervisor's LAND within 0.5 s
// of the signal, and the launcher's exit code 0. Metrics: land_after_signal_s,
// board_disarmed_after_signal_s, launcher_exit_after_signal_s, launcher_exit_code.
#include <cmath>
#include <filesystem>

#include <signal.h>

#include "scenario/flight_mission.hpp"
#include "scenario/scenario_result.hpp"
#include "scenario/truth_log.hpp"

namespace delta::tools {

ScenarioResult RunSafeStop(const runtime::DdsConfig& dds, const std::string& out, const ScenarioOptions& opt) {
  std::filesystem::create_directories(out);
  ScenarioResult r;
  r.name = "safe_stop";
  if (opt.lockstep)
    throw runtime::ConfigError("safe_stop: real time only (the launcher's stop is a wall-clock sequence)");
  ScenarioSession s(dds,
                    {opt.seed, 120.0, TwinEnvironment(opt), false, false, opt.bringup, false, {}, "", opt.record_file});
  runtime::Participant truth_participant(dds, {"delta-safe-stop", ""});
  TruthLog truth(truth_participant);
  FlightRecorder rec(s, out + "/safe_stop.csv");
  std::string why;
  Eigen::Vector3d from;
  double yaw = 0;
  const bool hovered = TakeOff(s, rec, &from, &yaw, &why);
  double land_after = NAN, disarmed_after = NAN, exit_after = NAN;
  int exit_code = -1;
  bool disarmed_before_exit = false;
  if (hovered) {
    s.RunFor(1.0, [&](double t) { return rec.Pump(t), truth.Pump(), true; });
    const double t0 = s.Since();
    s.SignalStack(SIGTERM);
    s.RunFor(60.0, [&](double t) {
      rec.Pump(t);
      truth.Pump();
      const auto fs = s.mode().flight_state;
      if (std::isnan(land_after) && fs == delta_msg_FS_LAND) land_after = t - t0;
      if (std::isnan(disarmed_after) && truth.seen && !truth.last.board_armed) disarmed_after = t - t0;
      if (const auto code = s.StackExit()) {
        exit_code = *code;
        exit_after = t - t0;
        truth.Pump();
        disarmed_before_exit = truth.seen && !truth.last.board_armed;
        return false;
      }
      return true;
    });
  }
  auto& m = r.metrics;
  m.Set("scenario", "safe_stop");
  m.Set("hovered", hovered);
  m.Set("land_after_signal_s", land_after);
  m.Set("board_disarmed_after_signal_s", disarmed_after);
  m.Set("launcher_exit_after_signal_s", exit_after);
  m.Set("launcher_exit_code", static_cast<double>(exit_code));
  m.Set("board_disarmed_before_exit", disarmed_before_exit);
  rec.FlushCsv();
  m.Set("plotted", PlotScenario(out, "safe_stop"));
  if (!hovered)
    r.failure = why;
  else if (!(land_after <= 0.5))
    r.failure = "no LAND within 0.5 s of SIGTERM";
  else if (!disarmed_before_exit)
    r.failure = "the launcher stopped the stack before the board was disarmed";
  else if (exit_code != 0)
    r.failure = "launcher exit code " + std::to_string(exit_code);
  r.passed = r.failure.empty();
  char b[256];
  std::snprintf(
      b, sizeof b,
      "safe_stop: LAND %.2f s after SIGTERM, board disarmed after %.2f s, launcher exited after %.2f s with %d",
      land_after, disarmed_after, exit_after, exit_code);
  r.summary = b;
  m.WriteJson(out + "/metrics.json");
  return r;
}

}  // namespace delta::tools
