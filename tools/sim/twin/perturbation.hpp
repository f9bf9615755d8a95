#pragma once
// What a seed varies in the twin beyond the sensor noise, so that a campaign over seeds tries
// robots and starts the controller was not tuned on: the start pose on the floor (position within
// +-0.5 m, any yaw), the total mass (+-5 %) and the CoG (+-5 mm per axis) within the robot
// description's tolerance, and each rotor's thrust coefficient (+-3 %). The controller keeps the
// nominal description. Drawn from its own generator, so the noise streams do not depend on it.
#include <string>
#include <vector>

#include <Eigen/Core>

namespace delta::sim {

struct PerturbationRanges {
  double position_m = 0.5;  // start x, y uniform in +-this
  double mass_frac = 0.05;
  double cog_m = 0.005;
  double thrust_frac = 0.03;
};

struct Perturbation {
  Eigen::Vector2d start_xy = Eigen::Vector2d::Zero();
  double start_yaw_rad = 0.0;
  double mass_scale = 1.0;
  Eigen::Vector3d cog_offset_m = Eigen::Vector3d::Zero();  // of the whole robot, baselink frame
  std::vector<double> thrust_gain;                         // per rotor, applied = gain x commanded

  static Perturbation Nominal(int rotors);
  static Perturbation Draw(unsigned seed, int rotors, const PerturbationRanges& r = {});
  std::string Describe() const;
};

}  // namespace delta::sim
