#include "scenario/reference_stream.hpp"

#include <cmath>

#include "delta/control/stand_up_profile.hpp"

namespace delta::tools {

void ReferenceStream::Hold(double seconds) {
  session_.RunFor(seconds, [&](double t) {
    observe_(t);
    return true;
  });
}

void ReferenceStream::Move(const Eigen::Vector3d& p, double yaw, double seconds) {
  const Reference from = ref_;
  const control::StandUpProfile s(0.0, 1.0, seconds, control::StandUpShape::kMinimumJerk);
  const double t0 = session_.Since();
  const double turn = std::remainder(yaw - from.yaw, 2.0 * M_PI);
  session_.RunFor(seconds + 0.05, [&](double t) {
    const control::ProfileSample k = s.At(t - t0);
    msg::PoseSetpoint sp{};
    sp.position_valid = sp.yaw_valid = true;
    const Eigen::Vector3d d = p - from.p;
    ref_.p = from.p + k.angle * d;
    ref_.yaw = std::remainder(from.yaw + k.angle * turn, 2.0 * M_PI);
    for (int i = 0; i < 3; ++i) {
      sp.p_WC_m[i] = ref_.p[i];
      sp.v_WC_mps[i] = k.rate * d[i];
      sp.a_WC_mps2[i] = k.acceleration * d[i];
    }
    sp.yaw_rad = ref_.yaw;
    sp.yaw_rate_ff_radps = k.rate * turn;
    sp.yaw_acc_ff_radps2 = k.acceleration * turn;
    session_.StreamTrajectory(sp);
    observe_(t);
    return true;
  });
}

}  // namespace delta::tools
