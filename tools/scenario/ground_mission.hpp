#pragma once
// Steps shared by the ground scenarios: arm lying on the ground and stand up; the rolling
// measurements (distance, speed, wheel angle rolled, energy) over a window of a run.
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "scenario/flight_recorder.hpp"
#include "scenario/scenario_metrics.hpp"
#include "scenario/scenario_result.hpp"

namespace delta::tools {

// The options every ground scenario starts its session with: lockstep, bringup/sim_ground.yaml
// (sim_ground_container.yaml with opt.container), the stand-up profile of opt.
SessionOptions GroundSessionOptions(const ScenarioOptions& opt);

// One ground scenario run: its output folder, the stack (lockstep, sim_ground.yaml, with
// `edits` to the private bringup copy), the recorder writing OUT/<csv_name>.csv, the result.
struct GroundRun {
  GroundRun(const runtime::DdsConfig& dds, const std::string& out, const std::string& name, const ScenarioOptions& opt,
            const std::vector<std::pair<std::string, std::string>>& edits = {}, const std::string& csv_name = "",
            const std::string& lockstep_bringup = "");
  // Halts the motors, adds the common metrics, plots OUT/<csv_name>.csv, writes metrics.json.
  void Finish();
  struct OutDir {
    explicit OutDir(const std::string& d) { std::filesystem::create_directories(d); }
  } dir;
  std::string out, csv_name;
  ScenarioSession session;
  FlightRecorder recorder;
  ScenarioResult result;
};

// The link plane's tilt from horizontal (0 lying, pi/2 standing), from the baselink quaternion.
double PlaneTilt(const msg::RobotState& st);

// Ready, arm, `stand`, and wait until the supervisor reports STANDING with the link plane vertical
// and the stand-up profile done (6 s); false with the reason.
bool ArmAndStand(ScenarioSession& s, FlightRecorder& rec, std::string* why);

// Accumulates a rolling run from the robot state: CoG path length and the wheel angle rolled
// (about the CoG frame's y, the wheel axis when standing). Power comes from the recorder, which
// records over the same window.
class RollingMeter {
 public:
  void Add(double t, const msg::RobotState& st);
  double distance_m() const { return distance_; }
  double seconds() const { return t_last_ - t_first_; }
  double speed_mps() const { return seconds() > 0 ? distance_ / seconds() : 0.0; }
  double rolled_rad() const { return rolled_; }
  Eigen::Vector2d position() const { return last_; }

 private:
  bool started_ = false;
  double t_first_ = 0, t_last_ = 0, distance_ = 0, rolled_ = 0;
  Eigen::Vector2d last_ = Eigen::Vector2d::Zero();
};

// Rolling metrics shared by roll_straight and roll_circle (roll error = the CoG-frame roll, i.e.
// the link plane's lean from the commanded vertical).
void RollingMetrics(const RollingMeter& m, double arc_radius_m, const TrackingStats& t, Metrics& out);

}  // namespace delta::tools
