#pragma once
/// Inverse kinematics of the TCP: damped least squares (Levenberg-Marquardt)
/// inside the joint limits, a null-space pull towards a rest posture on
/// redundant arms, and random restarts. Deterministic: the same target, seed
/// and options give the same result, independent of earlier calls.
#include <cstdint>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "sfrida/robot/kinematics.hpp"
#include "sfrida/robot/robot_model.hpp"

namespace sfrida::sim {

/// What the TCP must match.
enum class IkMode {
  full_pose,     ///< position and orientation of the TCP (6 constraints)
  brush_normal,  ///< position, and the TCP z axis along a given direction; the
                 ///< rotation about that axis is free and stays closest to the seed (5 constraints)
};

/// Outcome of one solve. Never thrown: hot loops read it.
enum class IkStatus {
  converged,      ///< within the tolerances, inside the joint limits
  not_converged,  ///< best iterate returned; the error is above tolerance
  invalid_input,  ///< NaN/inf in the target or the seed, or a seed of the wrong size
};

/// Solver settings (in-class defaults are the project's defaults).
struct IkOptions {
  int max_iterations{200};           ///< LM iterations per attempt
  int restarts{0};                   ///< extra attempts from random configurations after a failed seed
  double position_tolerance{1e-10};  ///< [m]
  double rotation_tolerance{1e-10};  ///< [rad]
  double damping{1e-12};             ///< base LM damping lambda0 [m^2] (lambda = lambda0 + |e|^2)
  double rotation_weight{0.3};       ///< metres per radian in the error norm (orientation vs position)
  double nullspace_gain{0.1};        ///< fraction of (rest - q) applied per iteration in the null space (dof > task)
  int nullspace_iterations{3};       ///< the pull acts on the first iterations of an attempt only, so the finish is pure LM
  double max_step{0.5};              ///< largest joint change per iteration [rad] (the step is scaled down)
  std::uint64_t seed{0x5f1da};       ///< RNG seed of the restarts (reset at every solve)
};

/// Result of a solve.
struct IkResult {
  IkStatus status{IkStatus::invalid_input};
  JointVector q;              ///< solution (or best iterate), inside the joint limits
  double position_error{};    ///< |p_target - p_TCP| [m]
  double rotation_error{};    ///< full_pose: angle of R_target R^T; brush_normal: angle between axes [rad]
  int iterations{};           ///< total LM iterations over all attempts
  int attempts{};             ///< attempts made: the seed, the seed moved off its limits (when it touches one), restarts
  bool ok() const { return status == IkStatus::converged; }
};

/// A reusable solver for one robot: owns its scratch space, so solve() neither
/// allocates nor throws. The robot must outlive the solver.
class IkSolver {
 public:
  /// Rest posture defaults to the middle of each joint's range (0 for +-2 pi joints).
  explicit IkSolver(const RobotModel& robot, IkOptions options = {});

  const IkOptions& options() const { return options_; }
  void set_options(const IkOptions& options) { options_ = options; }
  /// Posture the null-space term pulls towards (clamped to the limits).
  /// Throws std::invalid_argument unless q_rest has dof() values.
  void set_rest(const JointVector& q_rest);
  const JointVector& rest() const { return rest_; }

  /// TCP pose X_WT in W from the seed (clamped into the limits first).
  IkResult solve(const Eigen::Isometry3d& X_WT_target, const JointVector& seed);

  /// Painting mode: TCP at p_W with its z axis along axis_W (unit; e.g. the
  /// canvas's -z so the brush points into the canvas); rotation about the axis
  /// free, kept closest to the seed (the last joint is not pulled to rest).
  IkResult solve_axis(const Eigen::Vector3d& p_W, const Eigen::Vector3d& axis_W, const JointVector& seed);

  /// Data of the last evaluated configuration (FK of result.q after a solve).
  const KinematicsData& data() const { return kinematics_; }

 private:
  struct Target {
    IkMode mode;
    Eigen::Vector3d p;
    Eigen::Matrix3d R;
    Eigen::Vector3d axis;
  };
  IkResult run(const Target& target, const JointVector& seed);
  bool attempt(const Target& target, JointVector& q, int& iterations);
  double error(const Target& target, Eigen::Matrix<double, 6, 1>& e) const;

  const RobotModel* robot_;
  IkOptions options_;
  JointVector lower_, upper_, rest_;
  KinematicsData kinematics_;
  Jacobian J_;
};

}  // namespace sfrida::sim
