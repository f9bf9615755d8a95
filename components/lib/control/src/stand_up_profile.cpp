#include "delta/control/stand_up_profile.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace delta::control {

StandUpProfile::StandUpProfile(double from_rad, double to_rad, double duration_s, StandUpShape shape)
    : from_(from_rad), delta_(to_rad - from_rad), duration_(duration_s), shape_(shape) {
  if (!std::isfinite(duration_s) || duration_s <= 0.0)
    throw std::invalid_argument("stand-up profile: duration must be > 0 s, got " + std::to_string(duration_s));
  if (!std::isfinite(from_rad) || !std::isfinite(to_rad))
    throw std::invalid_argument("stand-up profile: angles must be finite");
}

ProfileSample StandUpProfile::At(double t) const {
  ProfileSample s;
  if (t <= 0.0) {
    s.angle = from_;
    return s;
  }
  if (t >= duration_) {
    s.angle = from_ + delta_;
    return s;
  }
  const double tau = t / duration_;
  if (shape_ == StandUpShape::kLinear) {
    s.angle = from_ + delta_ * tau;
    s.rate = delta_ / duration_;
    return s;
  }
  const double tau2 = tau * tau, tau3 = tau2 * tau;
  s.angle = from_ + delta_ * (10.0 * tau3 - 15.0 * tau3 * tau + 6.0 * tau3 * tau2);
  s.rate = delta_ / duration_ * (30.0 * tau2 - 60.0 * tau3 + 30.0 * tau3 * tau);
  s.acceleration = delta_ / (duration_ * duration_) * (60.0 * tau - 180.0 * tau2 + 120.0 * tau3);
  return s;
}

}  // namespace delta::control
