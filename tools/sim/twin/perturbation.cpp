#include "twin/perturbation.hpp"

#include <cmath>
#include <cstdio>
#include <random>

namespace delta::sim {

Perturbation Perturbation::Nominal(int rotors) {
  Perturbation p;
  p.thrust_gain.assign(static_cast<size_t>(rotors), 1.0);
  return p;
}

Perturbation Perturbation::Draw(unsigned seed, int rotors, const PerturbationRanges& r) {
  // A fixed offset keeps this stream apart from the sensor models' (seeded with `seed` itself).
  std::mt19937 rng(seed ^ 0x9e3779b9u);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Perturbation p;
  p.start_xy = Eigen::Vector2d(u(rng), u(rng)) * r.position_m;
  p.start_yaw_rad = M_PI * u(rng);
  p.mass_scale = 1.0 + r.mass_frac * u(rng);
  p.cog_offset_m = Eigen::Vector3d(u(rng), u(rng), u(rng)) * r.cog_m;
  for (int i = 0; i < rotors; ++i) p.thrust_gain.push_back(1.0 + r.thrust_frac * u(rng));
  return p;
}

std::string Perturbation::Describe() const {
  char b[256];
  std::snprintf(b, sizeof b,
                "start (%.3f, %.3f) m yaw %.3f rad, mass x%.4f, CoG offset (%.1f, %.1f, %.1f) mm, thrust gains",
                start_xy.x(), start_xy.y(), start_yaw_rad, mass_scale, 1e3 * cog_offset_m.x(), 1e3 * cog_offset_m.y(),
                1e3 * cog_offset_m.z());
  std::string s = b;
  for (double g : thrust_gain) {
    std::snprintf(b, sizeof b, " %.4f", g);
    s += b;
  }
  return s;
}

}  // namespace delta::sim
