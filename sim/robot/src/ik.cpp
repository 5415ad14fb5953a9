#include "sfrida/robot/ik.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>

#include <Eigen/Cholesky>

namespace sfrida::sim {
namespace {

using SquareMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxDof, kMaxDof>;
using TaskMatrix = Eigen::Matrix<double, 6, Eigen::Dynamic, Eigen::ColMajor, 6, kMaxDof>;
using Vector6 = Eigen::Matrix<double, 6, 1>;

// Null-space regularisation: N = eps (A^T A + eps I)^-1 is the damped
// projector onto the null space of the task Jacobian A (1 on null directions,
// eps / sigma^2 on task directions).
constexpr double kNullEps = 1e-8;
// Below this weighted error the null-space pull is switched off so the last
// iterations are pure Gauss-Newton steps with quadratic convergence.
constexpr double kNullCutoff = 1e-5;
// Largest null-space pull per iteration [rad], so the posture drifts, never jumps.
constexpr double kNullMaxStep = 0.05;
// How far a seed resting on a limit is moved inside for the second attempt [rad].
constexpr double kInset = 0.1;

double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

// Rotation vector (axis * angle) that turns the unit vector z onto the unit vector a.
Eigen::Vector3d axis_error(const Eigen::Vector3d& z, const Eigen::Vector3d& a, double& angle) {
  const Eigen::Vector3d c = z.cross(a);
  const double s = c.norm();
  angle = std::atan2(s, z.dot(a));
  if (s < 1e-300) return angle > 1.0 ? Eigen::Vector3d(z.unitOrthogonal() * angle) : Eigen::Vector3d::Zero();
  return c * (angle / s);
}

}  // namespace

IkSolver::IkSolver(const RobotModel& robot, IkOptions options)
    : robot_(&robot),
      options_(options),
      lower_(robot.lower_limits()),
      upper_(robot.upper_limits()),
      rest_(robot.dof()),
      kinematics_(robot),
      J_(6, robot.dof()) {
  for (int i = 0; i < robot.dof(); ++i) {
    // Middle of the range; joints that turn all the way round rest at 0.
    rest_[i] = (upper_[i] - lower_[i] >= 2.0 * std::numbers::pi) ? std::clamp(0.0, lower_[i], upper_[i])
                                                    : 0.5 * (lower_[i] + upper_[i]);
  }
}

void IkSolver::set_rest(const JointVector& q_rest) {
  if (q_rest.size() != robot_->dof())
    throw std::invalid_argument("IkSolver::set_rest: " + std::to_string(q_rest.size()) + " joint values for a " +
                                std::to_string(robot_->dof()) + "-joint robot");
  rest_ = q_rest.cwiseMax(lower_).cwiseMin(upper_);
}

IkResult IkSolver::solve(const Eigen::Isometry3d& X_WT_target, const JointVector& seed) {
  Target t{IkMode::full_pose, X_WT_target.translation(), X_WT_target.linear(), Eigen::Vector3d::UnitZ()};
  return run(t, seed);
}

IkResult IkSolver::solve_axis(const Eigen::Vector3d& p_W, const Eigen::Vector3d& axis_W, const JointVector& seed) {
  Target t{IkMode::brush_normal, p_W, Eigen::Matrix3d::Identity(), axis_W};
  const double n = axis_W.norm();
  if (std::isfinite(n) && n > 1e-12) t.axis = axis_W / n;
  else t.axis = Eigen::Vector3d::Constant(std::nan(""));
  return run(t, seed);
}

double IkSolver::error(const Target& t, Vector6& e) const {
  // Weighted task error: [p_target - p; w * rotation vector]. Returns |e|.
  e.head<3>() = t.p - kinematics_.X_WT.translation();
  double angle = 0.0;
  if (t.mode == IkMode::full_pose) {
    const Eigen::AngleAxisd aa(t.R * kinematics_.X_WT.linear().transpose());
    angle = std::abs(aa.angle());
    e.tail<3>() = aa.axis() * aa.angle();
  } else {
    e.tail<3>() = axis_error(kinematics_.X_WT.linear().col(2), t.axis, angle);
  }
  e.tail<3>() *= options_.rotation_weight;
  return e.norm();
}

bool IkSolver::attempt(const Target& t, JointVector& q, int& iterations) {
  const RobotModel& robot = *robot_;
  const int n = robot.dof();
  const double w = options_.rotation_weight;
  Vector6 e;
  TaskMatrix A(6, n);
  SquareMatrix AtA(n, n), M(n, n);
  JointVector step(n), q_new(n), pull(n), g(n);
  Vector6 e_new;
  Eigen::LDLT<SquareMatrix> ldlt(n);

  forward_kinematics(robot, kinematics_, q);
  double err = error(t, e);
  double boost = 1.0;      // grows on a rejected step (classic LM), shrinks on an accepted one
  bool use_null = true;    // dropped for one try after a rejected step
  for (int it = 0; it < options_.max_iterations; ++it) {
    const double pos_err = e.head<3>().norm();
    const double rot_err = e.tail<3>().norm() / w;
    if (pos_err <= options_.position_tolerance && rot_err <= options_.rotation_tolerance) return true;
    ++iterations;

    jacobian(robot, kinematics_, J_);
    A.topRows<3>() = J_.topRows<3>();
    if (t.mode == IkMode::full_pose) {
      A.bottomRows<3>() = w * J_.bottomRows<3>();
    } else {
      // Only the tilt of the brush axis is a task; its spin is free.
      const Eigen::Vector3d z = kinematics_.X_WT.linear().col(2);
      const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - z * z.transpose();
      A.bottomRows<3>() = w * (P * J_.bottomRows<3>());
    }
    // Levenberg-Marquardt with the error-scaled damping of Sugihara (2011).
    const double lambda = (options_.damping + err * err) * boost;
    // Active set: a joint resting on a limit that the step would push further
    // out is taken out of the problem (its column zeroed) and the step redone,
    // so clamping never stalls the descent.
    for (int pass = 0; pass <= n; ++pass) {
      AtA.noalias() = A.transpose() * A;
      g.noalias() = A.transpose() * e;
      M = AtA;
      M.diagonal().array() += lambda;
      ldlt.compute(M);
      step = ldlt.solve(g);
      bool locked = false;
      for (int i = 0; i < n; ++i) {
        const bool at_low = q[i] <= lower_[i] && step[i] < 0.0;
        const bool at_high = q[i] >= upper_[i] && step[i] > 0.0;
        if ((at_low || at_high) && A.col(i).squaredNorm() > 0.0) {
          A.col(i).setZero();
          locked = true;
        }
      }
      if (!locked) break;
    }

    // Redundancy: pull towards the rest posture inside the null space of A.
    if (use_null && it < options_.nullspace_iterations && options_.nullspace_gain > 0.0 && err > kNullCutoff) {
      pull = options_.nullspace_gain * (rest_ - q);
      if (t.mode == IkMode::brush_normal) pull[n - 1] = 0.0;  // keep the brush's spin at the seed
      const double big = pull.cwiseAbs().maxCoeff();
      if (big > kNullMaxStep) pull *= kNullMaxStep / big;
      M = AtA;
      M.diagonal().array() += kNullEps;
      ldlt.compute(M);
      step += kNullEps * ldlt.solve(pull);
    }
    use_null = true;

    const double largest = step.cwiseAbs().maxCoeff();
    if (!(largest > 1e-16)) return false;  // stalled (at a limit or a local minimum)
    if (largest > options_.max_step) step *= options_.max_step / largest;

    q_new = (q + step).cwiseMax(lower_).cwiseMin(upper_);
    forward_kinematics(robot, kinematics_, q_new);
    const double err_new = error(t, e_new);
    if (err_new < err) {
      q = q_new;
      e = e_new;
      err = err_new;
      boost = std::max(boost * 0.1, 1.0);
    } else {
      forward_kinematics(robot, kinematics_, q);
      boost *= 10.0;
      use_null = false;
      if (boost > 1e8) return false;  // no descent direction left
    }
  }
  const double pos_err = e.head<3>().norm();
  const double rot_err = e.tail<3>().norm() / w;
  return pos_err <= options_.position_tolerance && rot_err <= options_.rotation_tolerance;
}

IkResult IkSolver::run(const Target& t, const JointVector& seed) {
  const RobotModel& robot = *robot_;
  const int n = robot.dof();
  IkResult result;
  result.q = seed.size() == n ? seed : JointVector(JointVector::Zero(n));
  if (seed.size() != n || !seed.allFinite() || !t.p.allFinite() || !t.R.allFinite() || !t.axis.allFinite()) {
    result.status = IkStatus::invalid_input;
    return result;
  }

  JointVector q = seed.cwiseMax(lower_).cwiseMin(upper_);
  JointVector best = q;
  double best_err = std::numeric_limits<double>::infinity();
  std::mt19937_64 rng;  // seeded only when a restart is needed
  bool seeded = false;
  Vector6 e;
  // Attempt 0 starts at the seed; attempt 1 at the seed moved 0.1 rad off any
  // limit it touches (a seed pressed on a limit can trap LM in a corner of the
  // box); then the random restarts.
  for (int a = 0; a <= std::max(options_.restarts, 0) + 1; ++a) {
    if (a == 1) {
      JointVector inset = seed;
      for (int i = 0; i < n; ++i) {
        inset[i] = std::min(std::max(inset[i], lower_[i] + kInset), upper_[i] - kInset);
        inset[i] = std::min(std::max(inset[i], lower_[i]), upper_[i]);
      }
      if ((inset - seed.cwiseMax(lower_).cwiseMin(upper_)).cwiseAbs().maxCoeff() == 0.0) continue;
      q = inset;
    } else if (a > 1) {
      if (!seeded) {
        rng.seed(options_.seed);
        seeded = true;
      }
      for (int i = 0; i < n; ++i) {
        const double lo = std::max(lower_[i], -std::numbers::pi), hi = std::min(upper_[i], std::numbers::pi);
        q[i] = lo + (hi - lo) * uniform01(rng);
      }
    }
    ++result.attempts;
    const bool ok = attempt(t, q, result.iterations);
    const double err = error(t, e);
    if (ok || err < best_err) {
      best = q;
      best_err = err;
    }
    if (ok) {
      result.status = IkStatus::converged;
      break;
    }
  }
  if (result.status != IkStatus::converged) result.status = IkStatus::not_converged;
  result.q = best;
  forward_kinematics(robot, kinematics_, best);
  error(t, e);
  result.position_error = e.head<3>().norm();
  result.rotation_error = e.tail<3>().norm() / options_.rotation_weight;
  return result;
}

}  // namespace sfrida::sim
