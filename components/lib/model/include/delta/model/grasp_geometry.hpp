#pragma once
// The grasp between the end links (paper section "Payload Analysis", and the grasping flight):
// an object is squeezed between the free ends of link 1 and link N, both joints at the same
// angle. The gap between those ends for a shape, and the shape that closes them to a gap.
// The faces that touch the object are the contact frames' free ends (where the sponge goes): the
// frames reach past the links' tips (link 1's by 0.12 m) and are what closes the standard shape
// into a wheel, so it is they, not the tips, that meet an object (in the twin, whose only
// collision shapes on the links are the frames, as on the robot).
#include <optional>
#include <string>

#include <Eigen/Core>

#include "delta/model/kinematics.hpp"
#include "delta/model/robot_description.hpp"

namespace delta::model {

// The grasp faces of link 1 (its frame's start, by its free end) and of link N (its frame's end),
// in the CoG frame of `k` (after ComputeKinematics).
Eigen::Vector3d FirstGraspFace(const RobotDescription& d, const Kinematics& k);
Eigen::Vector3d LastGraspFace(const RobotDescription& d, const Kinematics& k);
// Their distance for the joints `q`.
double EndLinkGap(const RobotDescription& d, const Eigen::VectorXd& q);

// The held object as a point mass at `p_C` added to the shape's mass properties in `k` (after
// ComputeKinematics): the total mass, the CoG (every CoG-frame position moves with it), the
// inertia about the new CoG (parallel axes), and a body on link 1 for the joint torques. The
// paper adds the measured object to the control model at the release (the original's
// add_extra_module); a point mass keeps what the command knows (the mass) and nothing it does not.
void AttachPointMass(Kinematics& k, double mass_kg, const Eigen::Vector3d& p_C);
// The ideal grasp's object CoG: midway between the grasp faces.
Eigen::Vector3d GraspCentre(const RobotDescription& d, const Kinematics& k);

// Each joint's torque per newton of squeeze between the grasp faces (the object pushing the faces
// apart along the line between them), magnitudes: how a servo's load tells the squeeze.
Eigen::VectorXd SqueezeTorquePerNewton(const RobotDescription& d, const Kinematics& k);

// All joints at one angle within their limits such that the end links are `gap_m` apart; none
// (and `why`) when no angle in the range gives that gap.
std::optional<Eigen::VectorXd> EqualJointsForGap(const RobotDescription& d, double gap_m, std::string* why);

}  // namespace delta::model
