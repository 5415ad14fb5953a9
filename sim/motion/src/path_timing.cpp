#include "sfrida/motion/path_timing.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "sfrida/core/error.hpp"

namespace sfrida::sim {

TimedPath::TimedPath(std::vector<double> s, const std::vector<Eigen::VectorXd>& q, const PathTimingLimits& limits)
    : s_(std::move(s)) {
  const std::size_t n = s_.size();
  if (n < 2 || q.size() != n) throw InputError("path", "s", "need >= 2 path positions and one joint vector each");
  dofs_ = static_cast<int>(q[0].size());
  if (dofs_ < 1 || limits.max_velocity.size() != static_cast<std::size_t>(dofs_) ||
      limits.max_acceleration.size() != limits.max_velocity.size() || limits.max_jerk.size() != limits.max_velocity.size())
    throw InputError("path", "limits", "one velocity, acceleration and jerk limit per joint");
  for (std::size_t k = 1; k < n; ++k)
    if (!(s_[k] > s_[k - 1])) throw InputError("path", "s[" + std::to_string(k) + "]", "must increase strictly");
  q_.resize(n * dofs_);
  for (std::size_t k = 0; k < n; ++k) {
    if (q[k].size() != dofs_) throw InputError("path", "q[" + std::to_string(k) + "]", "wrong size");
    for (int j = 0; j < dofs_; ++j) q_[k * dofs_ + j] = q[k][j];
  }
  // Cubic spline per joint with parabolic run-out ends (m0 = m1, m[n-1] =
  // m[n-2]): tridiagonal system for the second derivatives m at the knots.
  // Not the natural ends (m = 0): those force the curvature to zero within
  // the first and last interval, a third derivative of m/h there that bounded
  // the timing's speed on most pieces (docs/trajectory.md#timing-a-path).
  m_.assign(n * dofs_, 0.0);
  if (n > 2) {
    std::vector<double> c(n), d(n);
    for (int j = 0; j < dofs_; ++j) {
      c[0] = -1.0;  // m0 = m1
      d[0] = 0.0;
      for (std::size_t k = 1; k + 1 < n; ++k) {
        const double h0 = s_[k] - s_[k - 1], h1 = s_[k + 1] - s_[k];
        const double rhs = 6.0 * ((q_[(k + 1) * dofs_ + j] - q_[k * dofs_ + j]) / h1 -
                                  (q_[k * dofs_ + j] - q_[(k - 1) * dofs_ + j]) / h0);
        const double last_row = k + 2 == n ? h1 : 0.0;  // m[n-1] = m[n-2] folded in
        const double diag = 2.0 * (h0 + h1) + last_row - h0 * c[k - 1];
        c[k] = k + 2 == n ? 0.0 : h1 / diag;
        d[k] = (rhs - h0 * d[k - 1]) / diag;
      }
      double next = 0.0;
      for (std::size_t k = n - 2; k >= 1; --k) {
        next = d[k] - c[k] * next;
        m_[k * dofs_ + j] = next;
      }
      m_[j] = m_[dofs_ + j];
      m_[(n - 1) * dofs_ + j] = m_[(n - 2) * dofs_ + j];
    }
  }
  // Bounds of |q'|, |q''|, |q'''| over the spline, per joint.
  std::vector<double> d1(dofs_, 0.0), d2(dofs_, 0.0), d3(dofs_, 0.0);
  for (std::size_t k = 0; k + 1 < n; ++k) {
    const double h = s_[k + 1] - s_[k];
    for (int j = 0; j < dofs_; ++j) {
      const double m0 = m_[k * dofs_ + j], m1 = m_[(k + 1) * dofs_ + j];
      const double slope = (q_[(k + 1) * dofs_ + j] - q_[k * dofs_ + j]) / h;
      auto dq = [&](double u) { return slope - h * (2.0 * m0 + m1) / 6.0 + m0 * u + (m1 - m0) * u * u / (2.0 * h); };
      double best = std::max(std::abs(dq(0.0)), std::abs(dq(h)));
      if (m1 != m0) {
        const double u = -m0 * h / (m1 - m0);
        if (u > 0.0 && u < h) best = std::max(best, std::abs(dq(u)));
      }
      d1[j] = std::max(d1[j], best);
      d2[j] = std::max({d2[j], std::abs(m0), std::abs(m1)});
      d3[j] = std::max(d3[j], std::abs(m1 - m0) / h);
    }
  }
  // Path limits that keep every joint inside its limits (docs/trajectory.md):
  //   |qd|  <= d1 V,  |qdd| <= d2 V² + d1 A,  |qddd| <= d3 V³ + 3 d2 V A + d1 J.
  double V = limits.max_path_speed, A = limits.max_path_acceleration, J = limits.max_path_jerk;
  if (!(V > 0 && A > 0 && J > 0)) throw InputError("path", "limits", "path limits must be > 0");
  for (int j = 0; j < dofs_; ++j) {
    const double vm = limits.max_velocity[j], am = limits.max_acceleration[j], jm = limits.max_jerk[j];
    if (!(vm > 0 && am > 0 && jm > 0)) throw InputError("path", "limits", "joint limits must be > 0");
    if (d1[j] > 0) V = std::min(V, 0.95 * vm / d1[j]);
    if (d2[j] > 0) V = std::min(V, std::sqrt(0.5 * am / d2[j]));
    if (d3[j] > 0) V = std::min(V, std::cbrt(0.3 * jm / d3[j]));
  }
  for (int j = 0; j < dofs_; ++j) {
    const double am = limits.max_acceleration[j], jm = limits.max_jerk[j];
    if (d1[j] > 0) A = std::min(A, (am - d2[j] * V * V) / d1[j]);
    if (d2[j] > 0) A = std::min(A, 0.3 * jm / (3.0 * d2[j] * V));
  }
  for (int j = 0; j < dofs_; ++j) {
    const double jm = limits.max_jerk[j];
    if (d1[j] > 0) J = std::min(J, (jm - d3[j] * V * V * V - 3.0 * d2[j] * V * A) / d1[j]);
  }
  V_ = V;
  A_ = A;
  J_ = J;
  OtgInput in = OtgInput::zeros(1);
  in.current_position = {0.0};
  in.target_position = {s_.back() - s_.front()};
  in.max_velocity = {V};
  in.max_acceleration = {A};
  in.max_jerk = {J};
  Otg otg(1);
  const OtgResult r = otg.calculate(in, profile_);
  if (r != OtgResult::ok)
    throw InputError("path", "timing", "the path profile could not be solved: " + std::string(to_word(r)));
}

void TimedPath::spline(double s, int j, double& q, double& dq, double& ddq) const {
  const std::size_t n = s_.size();
  s = std::clamp(s, s_.front(), s_.back());
  std::size_t k = static_cast<std::size_t>(std::upper_bound(s_.begin(), s_.end(), s) - s_.begin());
  k = std::min(std::max<std::size_t>(k, 1), n - 1) - 1;
  const double h = s_[k + 1] - s_[k], u = s - s_[k], w = s_[k + 1] - s;
  const double m0 = m_[k * dofs_ + j], m1 = m_[(k + 1) * dofs_ + j];
  const double q0 = q_[k * dofs_ + j], q1 = q_[(k + 1) * dofs_ + j];
  q = m0 * w * w * w / (6 * h) + m1 * u * u * u / (6 * h) + (q0 / h - m0 * h / 6) * w + (q1 / h - m1 * h / 6) * u;
  dq = -m0 * w * w / (2 * h) + m1 * u * u / (2 * h) - (q0 / h - m0 * h / 6) + (q1 / h - m1 * h / 6);
  ddq = m0 * w / h + m1 * u / h;
}

double TimedPath::path_position(double t) const {
  double p = 0, v = 0, a = 0;
  profile_.at_time(std::clamp(t, 0.0, duration()), {&p, 1}, {&v, 1}, {&a, 1});
  return s_.front() + p;
}

void TimedPath::at_time(double t, Eigen::VectorXd& q, Eigen::VectorXd& qd, Eigen::VectorXd& qdd) const {
  double p = 0, v = 0, a = 0;
  const double tc = std::clamp(t, 0.0, duration());
  profile_.at_time(tc, {&p, 1}, {&v, 1}, {&a, 1});
  if (t >= duration()) v = a = 0.0;  // at rest at the end
  q.resize(dofs_);
  qd.resize(dofs_);
  qdd.resize(dofs_);
  for (int j = 0; j < dofs_; ++j) {
    double x, dx, ddx;
    spline(s_.front() + p, j, x, dx, ddx);
    q[j] = x;
    qd[j] = dx * v;
    qdd[j] = ddx * v * v + dx * a;
  }
}

Eigen::VectorXd TimedPath::at_path(double s) const {
  Eigen::VectorXd q(dofs_);
  for (int j = 0; j < dofs_; ++j) {
    double dx, ddx;
    spline(s, j, q[j], dx, ddx);
  }
  return q;
}

}  // namespace sfrida::sim
