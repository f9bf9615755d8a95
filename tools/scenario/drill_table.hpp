#pragma once
// The fault-drill matrix: which onboard process fails (killed or hung for 1 s) in which phase,
// and what must follow. The README's "Fault drills" table is this one, with measured figures.
#include <string>
#include <string_view>
#include <vector>

#include "delta/runtime/error.hpp"

namespace delta::tools {

enum class DrillProcess { kBridge, kEstimator, kFlight, kGround, kSupervisor };
enum class DrillFault { kKill, kHang };
enum class DrillPhase { kTakeoff, kHover, kLand, kStanding, kRolling };
// kSafe: a failsafe acts and the robot ends disarmed on the floor; kContinues: the mission goes
// on under control (the failed process is not in the active chain and is restarted).
enum class DrillOutcome { kSafe, kContinues };

struct DrillCell {
  DrillProcess process;
  DrillFault fault;
  DrillPhase phase;
};

struct DrillExpectation {
  DrillOutcome outcome;
  double max_reaction_s;  // fault -> first failsafe action (supervisor or board)
  std::string_view why;   // the mechanism, for the table
};

inline constexpr DrillProcess kDrillProcesses[] = {DrillProcess::kBridge, DrillProcess::kEstimator,
                                                   DrillProcess::kFlight, DrillProcess::kGround,
                                                   DrillProcess::kSupervisor};
inline constexpr DrillFault kDrillFaults[] = {DrillFault::kKill, DrillFault::kHang};
inline constexpr DrillPhase kDrillPhases[] = {DrillPhase::kTakeoff, DrillPhase::kHover, DrillPhase::kLand,
                                              DrillPhase::kStanding, DrillPhase::kRolling};

// The process names of bringup/sil_flight.yaml (and robot.yaml).
inline std::string_view DrillProcessName(DrillProcess p) {
  constexpr std::string_view names[] = {"bridge", "estimator", "flight", "ground", "supervisor"};
  return names[static_cast<int>(p)];
}
inline std::string_view DrillFaultName(DrillFault f) { return f == DrillFault::kKill ? "kill" : "hang"; }
inline std::string_view DrillPhaseName(DrillPhase p) {
  constexpr std::string_view names[] = {"takeoff", "hover", "land", "standing", "rolling"};
  return names[static_cast<int>(p)];
}
inline std::string_view OutcomeName(DrillOutcome o) { return o == DrillOutcome::kSafe ? "safe" : "continues"; }
inline bool IsGroundPhase(DrillPhase p) { return p == DrillPhase::kStanding || p == DrillPhase::kRolling; }

inline std::string DrillName(const DrillCell& c) {
  return std::string(DrillProcessName(c.process)) + ":" + std::string(DrillFaultName(c.fault)) + ":" +
         std::string(DrillPhaseName(c.phase));
}

// "PROCESS:FAULT:PHASE", e.g. "bridge:kill:hover"; ConfigError naming the bad part otherwise.
inline DrillCell ParseDrillCell(const std::string& text) {
  const auto a = text.find(':'), b = text.find(':', a == std::string::npos ? a : a + 1);
  if (a == std::string::npos || b == std::string::npos) {
    throw runtime::ConfigError("--drill '" + text + "': expected PROCESS:FAULT:PHASE (e.g. bridge:kill:hover)");
  }
  const std::string p = text.substr(0, a), f = text.substr(a + 1, b - a - 1), ph = text.substr(b + 1);
  DrillCell c{};
  auto find = [&](const auto& all, auto name_of, const std::string& v, const char* what, const char* choices) {
    for (auto x : all) {
      if (name_of(x) == v) return x;
    }
    throw runtime::ConfigError("--drill '" + text + "': unknown " + what + " '" + v + "' (" + choices + ")");
  };
  c.process = find(kDrillProcesses, DrillProcessName, p, "process", "bridge|estimator|flight|ground|supervisor");
  c.fault = find(kDrillFaults, DrillFaultName, f, "fault", "kill|hang");
  c.phase = find(kDrillPhases, DrillPhaseName, ph, "phase", "takeoff|hover|land|standing|rolling");
  return c;
}

inline DrillExpectation ExpectedOutcome(const DrillCell& c) {
  const bool ground = IsGroundPhase(c.phase);
  switch (c.process) {
    case DrillProcess::kBridge:
      return {DrillOutcome::kSafe, 0.75,
              ground ? "IMU stops: estimator unhealthy, ground failsafe stops the motors; the board's 500 ms failsafe; "
                       "the returning bridge sends ARM_OFF"
                     : "IMU stops: estimator unhealthy, FORCE_LANDING; the board's 500 ms failsafe lands; the "
                       "returning bridge disarms at rest"};
    case DrillProcess::kEstimator:
      return {DrillOutcome::kSafe, 0.25,
              ground ? "state stale: the ground allocator's safe value, motors stopped"
                     : "state stale: the flight allocator's safe value, FORCE_LANDING"};
    case DrillProcess::kFlight:
      if (ground)
        return {DrillOutcome::kContinues, 0.0, "not in the ground chain: restarted, the robot keeps standing/rolling"};
      return {DrillOutcome::kSafe, 0.25, "flight command stale (100 ms): FORCE_LANDING"};
    case DrillProcess::kGround:
      if (!ground) return {DrillOutcome::kContinues, 0.0, "not in the flight chain: restarted, the flight goes on"};
      return {DrillOutcome::kSafe, 0.25, "ground command stale (100 ms): motors stopped"};
    case DrillProcess::kSupervisor:
      return {DrillOutcome::kSafe, 0.4,
              "board command stale (200 ms): the bridge sends FORCE_LANDING; the supervisor (back, or restarted over "
              "the armed board) follows and disarms at rest"};
  }
  return {DrillOutcome::kSafe, 0.0, ""};
}

inline std::vector<DrillCell> AllDrillCells() {
  std::vector<DrillCell> v;
  for (auto p : kDrillProcesses) {
    for (auto f : kDrillFaults) {
      for (auto ph : kDrillPhases) v.push_back({p, f, ph});
    }
  }
  return v;
}

}  // namespace delta::tools
