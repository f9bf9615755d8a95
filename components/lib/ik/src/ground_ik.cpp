#include "delta/ik/ground_ik.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include <Eigen/Cholesky>

namespace delta::ik {

namespace {

std::string Fmt(const char* fmt, double a, double b = 0, double c = 0) {
  char buf[200];
  std::snprintf(buf, sizeof buf, fmt, a, b, c);
  return buf;
}

double WrapNear(double a, double centre) { return centre + std::remainder(a - centre, 2.0 * M_PI); }

}  // namespace

struct GroundIk::Frame {
  PlanarPose pose;
  double beta = 0.0;  // the baselink's angle in P
  Eigen::Vector2d o_B, o_P;
  Eigen::Vector2d ToP(const Eigen::Vector2d& p_B) const { return o_P + Rot2(beta) * (p_B - o_B); }
};

GroundIk::GroundIk(const PlanarChain& chain, int contact_link, int ee_link, GroundIkConfig config)
    : chain_(chain), contact_(contact_link), ee_(ee_link), config_(std::move(config)) {
  const int last = chain.link_count() - 1;
  if ((contact_ != 0 && contact_ != last) || (ee_ != 0 && ee_ != last) || contact_ == ee_)
    throw std::invalid_argument("GroundIk: the contact and the end effector must be the two end links (link 1 and " +
                                std::to_string(last + 1) + "), got contact link " + std::to_string(contact_ + 1) +
                                " and end effector link " + std::to_string(ee_ + 1));
  if (config_.q_lower.size() == 0) config_.q_lower = Eigen::VectorXd::Constant(chain.joint_count(), 0.0);
  if (config_.q_upper.size() == 0) config_.q_upper = Eigen::VectorXd::Constant(chain.joint_count(), 2.0 * M_PI / 3);
  if (config_.q_lower.size() != chain.joint_count() || config_.q_upper.size() != chain.joint_count() ||
      (config_.q_lower.array() >= config_.q_upper.array()).any())
    throw std::invalid_argument("GroundIk: the joint range needs lower < upper for each of the " +
                                std::to_string(chain.joint_count()) + " joints");
  ee_point_L_ = chain.EePointL(ee_, config_.ee_point);
  // The lowest point of the contacting arc sits at arc angle pi/2 - psi (planar_chain.hpp).
  const PlanarLink& c = chain.link(contact_);
  psi_lo_ = M_PI / 2 - c.arc_end_rad + config_.arc_margin_rad;
  psi_hi_ = M_PI / 2 - c.arc_start_rad - config_.arc_margin_rad;
  if (psi_lo_ >= psi_hi_) throw std::invalid_argument("GroundIk: the contacting arc is shorter than its margins");
}

GroundIk::Frame GroundIk::Place(const GroundIkState& s) const {
  Frame f;
  chain_.Pose(s.q, f.pose);
  const PlanarLink& c = chain_.link(contact_);
  f.beta = s.psi_rad - f.pose.angle_rad[static_cast<size_t>(contact_)];
  f.o_B = PlanarChain::InPlane(f.pose, contact_, c.arc_centre_L);
  // Rolling without slip: a CCW turn moves the wheel backwards.
  f.o_P = Eigen::Vector2d(-c.arc_radius_m * (s.psi_rad - anchor_psi_), c.arc_radius_m);
  return f;
}

void GroundIk::SetAnchor(const GroundIkState& s) { anchor_psi_ = s.psi_rad; }

Eigen::Vector2d GroundIk::EndEffector(const GroundIkState& s) const {
  const Frame f = Place(s);
  return f.ToP(PlanarChain::InPlane(f.pose, ee_, ee_point_L_));
}

Eigen::Vector2d GroundIk::ContactPoint(const GroundIkState& s) const { return {Place(s).o_P.x(), 0.0}; }

SmallMatrix GroundIk::Jacobian(const GroundIkState& s) const {
  const Frame f = Place(s);
  const Eigen::Vector2d p = f.ToP(PlanarChain::InPlane(f.pose, ee_, ee_point_L_));
  SmallMatrix J(2, 1 + chain_.joint_count());
  J.col(0) = Perp(p - Eigen::Vector2d(f.o_P.x(), 0.0));
  // Joint j turns link j+1 against link j; with the contacting link held, the end effector's
  // side turns by +dq (contact on link 1) or -dq (contact on the last link) about the joint.
  const double side = contact_ == 0 ? 1.0 : -1.0;
  for (int j = 0; j < chain_.joint_count(); ++j)
    J.col(1 + j) = side * Perp(p - f.ToP(f.pose.origin[static_cast<size_t>(j + 1)]));
  return J;
}

GroundIkState GroundIk::FromBaselinkPitch(double pitch_rad, const Eigen::VectorXd& q) const {
  PlanarPose pose;
  chain_.Pose(q, pose);
  // R_WB = Ry(pitch) Rx(pi/2) turns the baselink's plane axes by -pitch in P.
  const double psi = -pitch_rad + pose.angle_rad[static_cast<size_t>(contact_)];
  return {WrapNear(psi, 0.5 * (psi_lo_ + psi_hi_)), q};
}

double GroundIk::BaselinkPitch(const GroundIkState& s) const { return -Place(s).beta; }

std::string GroundIk::CheckState(const GroundIkState& s) const {
  if (s.psi_rad < psi_lo_ || s.psi_rad > psi_hi_)
    return Fmt("the contact would leave link %.0f's arc (its pitch %.3f rad ", contact_ + 1.0, s.psi_rad) +
           Fmt("outside %.3f..%.3f rad)", psi_lo_, psi_hi_);
  for (int j = 0; j < chain_.joint_count(); ++j) {
    if (s.q[j] < config_.q_lower[j] - 1e-9 || s.q[j] > config_.q_upper[j] + 1e-9)
      return Fmt("joint %.0f at %.3f rad outside its range %.3f..", j + 1.0, s.q[j], config_.q_lower[j]) +
             Fmt("%.3f rad", config_.q_upper[j]);
  }
  const VarVector c = Clearances(s);
  for (int i = 0; i < chain_.link_count(); ++i) {
    if (c[i] < 0)
      return Fmt("link %.0f would come within %.3f m of the floor (needs %.3f m)", i + 1.0,
                 c[i] + config_.floor_clearance_m, config_.floor_clearance_m);
  }
  return "";
}

GroundIkState GroundIk::WithinBounds(const GroundIkState& s) const {
  return {std::clamp(s.psi_rad, psi_lo_, psi_hi_), s.q.cwiseMax(config_.q_lower).cwiseMin(config_.q_upper)};
}

void GroundIk::Bounds(Eigen::VectorXd& lower, Eigen::VectorXd& upper) const {
  lower.resize(1 + chain_.joint_count());
  upper.resize(1 + chain_.joint_count());
  lower << psi_lo_, config_.q_lower;
  upper << psi_hi_, config_.q_upper;
}

VarVector GroundIk::Clearances(const GroundIkState& s) const {
  const Frame f = Place(s);
  VarVector out(chain_.link_count());
  for (int i = 0; i < chain_.link_count(); ++i) {
    const PlanarLink& l = chain_.link(i);
    double lowest = f.ToP(chain_.FreeEnd(f.pose, i)).y();
    if (i != contact_) {
      const Eigen::Vector2d centre = f.ToP(PlanarChain::InPlane(f.pose, i, l.arc_centre_L));
      const double link_angle_P = f.beta + f.pose.angle_rad[static_cast<size_t>(i)];
      const double down = WrapNear(M_PI / 2 - link_angle_P, 0.5 * (l.arc_start_rad + l.arc_end_rad));
      const double a = std::clamp(down, l.arc_start_rad, l.arc_end_rad);
      const Eigen::Vector2d arc_point =
          centre + Rot2(link_angle_P) * Eigen::Vector2d(-std::cos(a), -std::sin(a)) * l.arc_radius_m;
      lowest = std::min(lowest, arc_point.y());
    }
    out[i] = lowest - config_.floor_clearance_m;
  }
  return out;
}

VarVector GroundIk::Step(const SmallMatrix& A, const VarVector& b, const VarVector& lo, const VarVector& hi,
                         double lambda) const {
  const Eigen::Index n = A.cols();
  VarVector dx = VarVector::Zero(n);
  std::vector<bool> fixed(static_cast<size_t>(n), false);
  for (Eigen::Index pass = 0; pass <= n; ++pass) {
    // Damped least squares on the free variables for what the clamped ones leave of b.
    VarVector rest = b;
    std::vector<Eigen::Index> free;
    for (Eigen::Index i = 0; i < n; ++i) {
      if (fixed[static_cast<size_t>(i)])
        rest -= A.col(i) * dx[i];
      else
        free.push_back(i);
    }
    if (free.empty()) break;
    const Eigen::Index m = static_cast<Eigen::Index>(free.size());
    SmallMatrix Af(A.rows(), m);
    for (Eigen::Index k = 0; k < m; ++k) Af.col(k) = A.col(free[static_cast<size_t>(k)]);
    const SmallMatrix H = Af.transpose() * Af + lambda * lambda * SmallMatrix::Identity(m, m);
    const VarVector dxf = H.ldlt().solve(Af.transpose() * rest);
    // Clamp the variable that overshoots its bound most and redistribute the rest.
    Eigen::Index worst = -1;
    double worst_excess = 0.0;
    for (Eigen::Index k = 0; k < m; ++k) {
      const Eigen::Index i = free[static_cast<size_t>(k)];
      dx[i] = dxf[k];
      const double excess = dx[i] > hi[i] ? dx[i] - hi[i] : (dx[i] < lo[i] ? lo[i] - dx[i] : 0.0);
      if (excess > worst_excess) worst_excess = excess, worst = i;
    }
    if (worst < 0) break;
    dx[worst] = std::clamp(dx[worst], lo[worst], hi[worst]);
    fixed[static_cast<size_t>(worst)] = true;
  }
  return dx;
}

VarVector GroundIk::ConstrainedStep(const VarVector& x, const SmallMatrix& J, const Eigen::Vector2d& e,
                                    const VarVector& lo, const VarVector& hi, double lambda) const {
  const Eigen::Index n = x.size();
  auto state_of = [&](const VarVector& v) { return GroundIkState{v[0], v.tail(n - 1)}; };
  const VarVector c0 = Clearances(state_of(x));
  SmallMatrix grad(c0.size(), n);  // d clearance / dx by forward differences, once, when needed
  bool have_grad = false;
  std::array<bool, kMaxLinks> active{};
  SmallMatrix A = J;
  VarVector b = e;
  VarVector dx = Step(A, b, lo, hi, lambda);
  for (int pass = 0; pass < c0.size(); ++pass) {
    bool added = false;
    for (Eigen::Index i = 0; i < c0.size(); ++i) {
      if (active[static_cast<size_t>(i)]) continue;
      // No point of the robot moves more than ~2 m per radian of any variable (1.6 m of links and
      // the rolling): a link further off the floor than that cannot reach it in this step.
      if (c0[i] > 2.0 * dx.cwiseAbs().sum()) continue;
      if (!have_grad) {
        for (Eigen::Index v = 0; v < n; ++v) {
          VarVector xh = x;
          xh[v] += 1e-7;
          grad.col(v) = (Clearances(state_of(xh)) - c0) / 1e-7;
        }
        have_grad = true;
      }
      if (c0[i] + grad.row(i).dot(dx) >= 0.0) continue;
      // Keep the link on the clearance: a row, weighted above the target's.
      active[static_cast<size_t>(i)] = added = true;
      A.conservativeResize(A.rows() + 1, Eigen::NoChange);
      b.conservativeResize(b.size() + 1);
      A.row(A.rows() - 1) = 10.0 * grad.row(i);
      b[b.size() - 1] = 10.0 * std::max(-c0[i], 0.0);
    }
    if (!added) break;
    dx = Step(A, b, lo, hi, lambda);
  }
  return dx;
}

GroundIkResult GroundIk::Descend(const GroundIkState& start, const Eigen::Vector2d& target) const {
  GroundIkResult r;
  r.state = start;
  if (!target.allFinite()) {
    r.reason = "end-effector target is not finite";
    return r;
  }
  if (start.q.size() != chain_.joint_count() || !start.q.allFinite() || !std::isfinite(start.psi_rad)) {
    r.reason = "start state is not finite or has the wrong number of joints";
    return r;
  }
  const Eigen::Index n = 1 + chain_.joint_count();
  Eigen::VectorXd lower_d, upper_d;
  Bounds(lower_d, upper_d);
  const VarVector lower = lower_d, upper = upper_d;
  VarVector x(n);
  x << start.psi_rad, start.q;
  x = x.cwiseMax(lower).cwiseMin(upper);
  auto state_of = [&](const VarVector& v) { return GroundIkState{v[0], v.tail(n - 1)}; };
  double lambda = config_.damping;
  int slow = 0;
  Eigen::Vector2d e = target - EndEffector(state_of(x));
  VarVector c_x = Clearances(state_of(x));
  while (r.iterations < config_.max_iterations && e.norm() > config_.tolerance_m) {
    ++r.iterations;
    const SmallMatrix J = Jacobian(state_of(x));
    const VarVector lo = (lower - x).cwiseMax(-config_.max_step_rad);
    const VarVector hi = (upper - x).cwiseMin(config_.max_step_rad);
    const VarVector x_new = x + ConstrainedStep(x, J, e, lo, hi, lambda);
    const Eigen::Vector2d e_new = target - EndEffector(state_of(x_new));
    // Accepted when it brings the end effector closer without taking a link into the floor.
    const VarVector c_new = Clearances(state_of(x_new));
    const bool clear = (c_new.array() >= c_x.array().min(0.0) - 1e-9).all();
    if (clear && e_new.norm() < e.norm()) {
      // Crawling far from the target (under 5 % per step, three times running): a local minimum
      // against a bound or the floor; leave it to a restart instead of spending the iterations.
      slow = e_new.norm() > 0.95 * e.norm() && e_new.norm() > 10.0 * config_.tolerance_m ? slow + 1 : 0;
      x = x_new, e = e_new, c_x = c_new;
      lambda = std::max(lambda / 3.0, 1e-6);
      if (slow >= 3) break;
    } else if ((lambda *= 10.0) > 1e2) {
      break;  // no step within the bounds reduces the error: a boundary minimum
    }
  }
  r.state = state_of(x);
  r.residual_m = e.norm();
  if (r.residual_m > config_.tolerance_m) {
    r.reason =
        Fmt("target (%.3f, %.3f) m out of reach: the closest pose within the joint range and the contact's "
            "arc is %.3f m away",
            target.x(), target.y(), r.residual_m);
    return r;
  }
  r.reason = CheckState(r.state);
  r.ok = r.reason.empty();
  return r;
}

GroundIkResult GroundIk::Solve(const GroundIkState& start, const Eigen::Vector2d& target) const {
  GroundIkResult best = Descend(start, target);
  const bool bad_input = best.iterations == 0 &&
                         (best.reason.rfind("end-effector target", 0) == 0 || best.reason.rfind("start state", 0) == 0);
  if (best.ok || !config_.restarts || bad_input) return best;
  int iterations = best.iterations;
  const Eigen::Index nq = chain_.joint_count();
  // The seeds spread over the bounds, tried nearest first (by where they put the end effector):
  // the first one usually converges.
  std::array<std::pair<double, GroundIkState>, 18> seeds;
  size_t k = 0;
  for (const double fp : {0.5, 0.2, 0.8}) {
    for (const double fq : {0.25, 0.75, 0.5}) {
      for (const double fr : {0.75, 0.25}) {
        GroundIkState seed{psi_lo_ + fp * (psi_hi_ - psi_lo_), VarVector(nq)};
        for (Eigen::Index j = 0; j < nq; ++j) {
          const double f = j % 2 == 0 ? fq : fr;
          seed.q[j] = config_.q_lower[j] + f * (config_.q_upper[j] - config_.q_lower[j]);
        }
        seeds[k++] = {(EndEffector(seed) - target).squaredNorm(), seed};
      }
    }
  }
  std::stable_sort(seeds.begin(), seeds.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  for (const auto& [distance, seed] : seeds) {
    GroundIkResult r = Descend(seed, target);
    iterations += r.iterations;
    if (r.ok || r.residual_m < best.residual_m) best = std::move(r);
    if (best.ok) break;
  }
  best.iterations = iterations;
  return best;
}

}  // namespace delta::ik
