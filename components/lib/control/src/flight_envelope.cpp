#include "delta/control/flight_envelope.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace delta::control {

bool BoundVerticalAcceleration(Eigen::Vector3d& acc_W, double floor_mps2) {
  if (acc_W.z() >= floor_mps2) return false;
  acc_W.z() = floor_mps2;
  return true;
}

unsigned ContinueVectoring(const Eigen::VectorXd& solved, const Eigen::VectorXd& previous, const EnvelopeLimits& lim,
                           Eigen::VectorXd& out) {
  out.resize(solved.size());
  unsigned mask = 0;
  for (Eigen::Index i = 0; i < solved.size(); ++i) {
    double target = previous[i] + std::remainder(solved[i] - previous[i], 2.0 * M_PI);
    // Near an end of the multi-turn range the nearest turn may lie outside it: take the other.
    if (target > lim.mech_upper_rad) target -= 2.0 * M_PI;
    if (target < lim.mech_lower_rad) target += 2.0 * M_PI;
    const double step = target - previous[i];
    if (std::abs(step) > lim.max_vectoring_step_rad) {
      mask |= 1u << i;
      out[i] = previous[i] + std::copysign(lim.max_vectoring_step_rad, step);
    } else {
      out[i] = target;
    }
  }
  return mask;
}

unsigned RemoveDownwardThrust(const std::vector<Eigen::Vector3d>& dir_W, double max_down_N, Eigen::VectorXd& lambda) {
  unsigned mask = 0;
  for (Eigen::Index i = 0; i < lambda.size(); ++i) {
    if (-lambda[i] * dir_W[static_cast<size_t>(i)].z() > max_down_N) {
      lambda[i] = 0.0;
      mask |= 1u << i;
    }
  }
  return mask;
}

unsigned ReturnCutThrust(const Eigen::VectorXd& previous, double step_N, unsigned& recovering,
                         Eigen::VectorXd& lambda) {
  unsigned held = 0;
  for (Eigen::Index i = 0; i < lambda.size(); ++i) {
    const unsigned bit = 1u << i;
    if (!(recovering & bit)) continue;
    if (lambda[i] > previous[i] + step_N) {
      lambda[i] = previous[i] + step_N;
      held |= bit;
    } else {
      recovering &= ~bit;
    }
  }
  return held;
}

double MaxDownwardThrust(const std::vector<Eigen::Vector3d>& dir_W, const Eigen::VectorXd& lambda) {
  double worst = 0.0;
  for (Eigen::Index i = 0; i < lambda.size(); ++i)
    worst = std::max(worst, -lambda[i] * dir_W[static_cast<size_t>(i)].z());
  return worst;
}

namespace {

std::string Rotors(unsigned mask) {
  std::string s;
  for (int i = 0; i < 32; ++i) {
    if (!(mask & (1u << i))) continue;
    if (!s.empty()) s += ',';
    s += std::to_string(i + 1);
  }
  return s;
}

}  // namespace

std::string EnvelopeNote(bool lift_bounded, double min_lift_fraction, unsigned step_mask, double max_step,
                         unsigned down_mask, unsigned returning_mask) {
  std::string note;
  auto add = [&](const std::string& part) {
    if (!note.empty()) note += "; ";
    note += part;
  };
  char b[96];
  if (lift_bounded) {
    std::snprintf(b, sizeof b, "vertical force target raised to %.0f %% of the weight", 100.0 * min_lift_fraction);
    add(b);
  }
  if (step_mask) {
    std::snprintf(b, sizeof b, "vectoring step of rotor(s) %s limited to %.3f rad", Rotors(step_mask).c_str(),
                  max_step);
    add(b);
  }
  if (down_mask) {
    std::string part = "downward thrust of rotor(s) ";
    part += Rotors(down_mask);
    part += " removed";
    add(part);
  }
  if (returning_mask) {
    std::string part = "thrust of rotor(s) ";
    part += Rotors(returning_mask);
    part += " returning after a cut";
    add(part);
  }
  return note;
}

}  // namespace delta::control
