#pragma once
// The physical envelope of a flight command, applied after the control law and the allocation
// whatever they asked for: a multirotor cannot pull itself down, and a gimbal turns at its rate
// limit, not by pi between two ticks. Each rule says when it acted (reported in the allocator's
// diagnostics), none acts silently.
#include <string>
#include <vector>

#include <Eigen/Core>

namespace delta::control {

struct EnvelopeLimits {
  // Floor of the world-vertical acceleration the thrust must produce, as a fraction of g: the
  // force target never asks for less lift than this share of the weight.
  double min_lift_fraction = 0.1;
  double max_vectoring_step_rad = 0.125;                 // gimbal rate limit x command period
  double max_downward_thrust_N = 0.5;                    // per rotor, world -z component
  double thrust_return_step_N = 1.0;                     // a cut rotor's thrust returns at most this per command
  double mech_lower_rad = -15.0, mech_upper_rad = 15.0;  // the gimbals' multi-turn range
};

// Raises the world-vertical component of the acceleration target (gravity included) to
// `floor_mps2`; true when it acted.
bool BoundVerticalAcceleration(Eigen::Vector3d& acc_W, double floor_mps2);

// Commanded vectoring angles continuous with `previous` (the last command, or the measured angles
// when the allocator takes control): each solved angle, taken modulo 2 pi, becomes the
// representative nearest `previous` inside the mechanical range, and then moves at most
// `max_step` towards it. Returns the mask of rotors whose step was limited.
unsigned ContinueVectoring(const Eigen::VectorXd& solved, const Eigen::VectorXd& previous, const EnvelopeLimits& lim,
                           Eigen::VectorXd& out);

// Zeroes the thrust of every rotor whose commanded force (lambda_i along the unit direction
// dir_W[i], world frame) points down by more than the bound. Returns the mask of rotors cut.
unsigned RemoveDownwardThrust(const std::vector<Eigen::Vector3d>& dir_W, double max_down_N, Eigen::VectorXd& lambda);

// A rotor cut for pushing down (bit in `recovering`) comes back at most `step_N` per command, not
// at once when its gimbal has turned past horizontal; the bit clears when it has caught up.
// Returns the mask of rotors held back this time.
unsigned ReturnCutThrust(const Eigen::VectorXd& previous, double step_N, unsigned& recovering, Eigen::VectorXd& lambda);

// Largest downward world component of any rotor's force, N (0 when none points down).
double MaxDownwardThrust(const std::vector<Eigen::Vector3d>& dir_W, const Eigen::VectorXd& lambda);

// "vertical force target raised to 10 % of the weight; vectoring step of rotors 1 limited to
// 0.125 rad", or empty when nothing acted.
std::string EnvelopeNote(bool lift_bounded, double min_lift_fraction, unsigned step_mask, double max_step,
                         unsigned down_mask, unsigned returning_mask = 0);

}  // namespace delta::control
