// transport (the paper's section VI-C, bringup/sim_manipulation.yaml with the scene
// config/scenes/transport.yaml), one mission in phases, each with a 60 s timeout: stand up and
// roll to the tool, MANIPULATION, the end effector onto the tool until the magnet picks it up,
// down to the standard shape on the frames, fly (take off from lying), fly to the person's hand
// while the joints open, hand the tool over once the magnet's point has been within 0.15 m of the
// hand for 1 s, back away and land. Pass: every phase in order, the tool on the magnet from the
// pick-up to the hand-over, hand-over height 1.8 +- 0.15 m, no force landing, allocator fallbacks
// <= 1 % of its results, the mean total thrust on the ground below that in flight.
#include <cmath>
#include <cstdio>

#include "scenario/phase_timer.hpp"
#include "scenario/scenario_result.hpp"
#include "scenario/transport_mission.hpp"

namespace delta::tools {

namespace {

constexpr double kPhaseTimeoutS = 60.0;
constexpr double kHandHeightM = 1.8, kHandHeightTolM = 0.15;

}  // namespace

ScenarioResult RunTransport(const runtime::DdsConfig& dds, const std::string& out, const ScenarioOptions& opt) {
  const ScenarioOptions o = WithScene(opt, "transport.yaml");
  GroundRun g(dds, out, "transport", o, {}, "", ManipulationBringup(o));
  TransportMission tm(g, ReadTransportScene(o.scene));
  PhaseTimer timer([&] { return g.session.Since(); });
  timer.Run("roll_to_tool", kPhaseTimeoutS, [&](std::string* w) { return tm.RollToTool(w); });
  timer.Run("pick_up", kPhaseTimeoutS, [&](std::string* w) { return tm.PickUp(w); });
  timer.Run("down", kPhaseTimeoutS, [&](std::string* w) { return tm.Down(w); });
  timer.Run("take_off", kPhaseTimeoutS, [&](std::string* w) { return tm.TakeOff(w); });
  timer.Run("fly_to_hand", kPhaseTimeoutS, [&](std::string* w) { return tm.FlyToHand(w); });
  timer.Run("hand_over", kPhaseTimeoutS, [&](std::string* w) { return tm.HandOver(w); });
  timer.Run("back_away_and_land", kPhaseTimeoutS, [&](std::string* w) { return tm.BackAwayAndLand(w); });
  ScenarioSession& s = g.session;
  // A failed phase ends safe: landed, or down on the frames; disarmed.
  std::string ended = "landed and disarmed";
  const bool safe = timer.all_completed() || tm.EndSafe(&ended);
  auto& m = g.result.metrics;
  m.Set("scenario", "transport");
  timer.SetMetrics(m);
  const double frac =
      g.recorder.allocations() ? static_cast<double>(g.recorder.fallbacks()) / g.recorder.allocations() : 0.0;
  const double h = tm.handover_height_m();
  m.Set("rolled_m", tm.rolled_m());
  m.Set("handover_height_m", h);
  m.Set("handover_distance_m", tm.handover_distance_m());
  m.Set("tool_attached_until_handover", tm.attached_until_handover());
  const auto* tool = FindProp(s.props(), "tool");
  m.Set("tool_in_hand", tool && tool->in_hand);
  m.Set("force_landing", tm.force_landed());
  m.Set("allocator_fallback_frac", frac);
  m.Set("mean_ground_thrust_N", tm.mean_ground_thrust_N());
  m.Set("mean_flight_thrust_N", tm.mean_flight_thrust_N());
  m.Set("touchdown_speed_mps", tm.touchdown_speed_mps());
  // The ground allocation's friction while manipulating (the run's whole-run figure includes the
  // lying take-off, where the contact's normal force goes to zero).
  const GroundConstraintStats& gc = tm.manipulation().constraints();
  m.Set("manipulation_max_friction_ratio", gc.max_friction_ratio);
  m.Set("manipulation_max_constraint_violation", gc.max_violation);
  m.Set("ended_safe", safe);
  m.Set("ended", ended);
  m.Set("max_thrust_N", g.recorder.Stats().max_thrust_run_N);
  const bool height_ok = std::abs(h - kHandHeightM) <= kHandHeightTolM;
  const bool energy = tm.mean_ground_thrust_N() < tm.mean_flight_thrust_N();
  g.result.passed = timer.all_completed() && tm.attached_until_handover() && height_ok && !tm.force_landed() &&
                    frac <= 0.01 && energy;
  char line[320];
  std::snprintf(line, sizeof line,
                "transport: %s; hand-over at %.2f m (%.3f m from the hand), tool attached until then %s, fallbacks "
                "%.2f %%, mean thrust ground %.1f N / flight %.1f N",
                timer.all_completed() ? "all phases completed" : timer.failure().c_str(), h, tm.handover_distance_m(),
                tm.attached_until_handover() ? "yes" : "no", 100.0 * frac, tm.mean_ground_thrust_N(),
                tm.mean_flight_thrust_N());
  g.result.summary = line;
  std::string failure = timer.failure();
  if (failure.empty() && !tm.attached_until_handover()) failure = "the tool left the magnet before the hand-over";
  if (failure.empty() && !height_ok) failure = "the hand-over was not at 1.8 +- 0.15 m";
  if (failure.empty() && tm.force_landed()) failure = "a force landing";
  if (failure.empty() && frac > 0.01) failure = "allocator fallbacks above 1 % of its results";
  if (failure.empty() && !energy) failure = "the mean thrust on the ground was not below that in flight";
  m.Set("completed", timer.all_completed());
  if (!failure.empty()) m.Set("failure", failure);
  g.Finish();
  g.result.failure = failure;
  return g.result;
}

}  // namespace delta::tools
