#pragma once
/// A labelled joint trajectory: a sequence of timed pieces, each a
/// point-to-point OTG move in joint space, a timed Cartesian path (IK'd
/// joint waypoints) or joint samples at a fixed period, each carrying the routine segment it belongs to
/// (stroke k, dip well i, water, rag, travel).
#include <cstddef>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "sfrida/otg/otg.hpp"
#include "sfrida/motion/path_timing.hpp"
#include "sfrida/motion/trajectory_file.hpp"
#include "sfrida/robot/robot_model.hpp"

namespace sfrida::sim {

/// What a segment of the painting routine does.
enum class SegmentKind { travel, stroke, dip, water, rag };

/// The word used in trajectory files ("travel", "stroke", "dip", "water", "rag").
std::string_view to_word(SegmentKind kind);

/// Label of a piece: its kind and index (stroke index, well index, or -1).
struct SegmentLabel {
  SegmentKind kind{SegmentKind::travel};
  int index{-1};
  bool operator==(const SegmentLabel&) const = default;
};

/// Joint samples at a fixed period (e.g. IK at every sample of a Cartesian
/// path): sample i at time i * dt; linear between samples, the last one held.
struct SampledPath {
  double dt{};                                ///< [s] (> 0)
  std::vector<Eigen::VectorXd> q, qd, qdd;    ///< [rad], [rad/s], [rad/s²]; same size, >= 1
  double duration() const { return q.empty() ? 0.0 : static_cast<double>(q.size() - 1) * dt; }
  void at_time(double t, Eigen::VectorXd& q_out, Eigen::VectorXd& qd_out, Eigen::VectorXd& qdd_out) const;
};

/// The whole joint trajectory of a routine; it starts and ends at rest.
class JointTrajectory {
 public:
  /// One timed piece.
  struct Piece {
    double start{};       ///< [s]
    double duration{};    ///< [s]
    SegmentLabel label{};
    bool contact{};       ///< the brush may touch the canvas in this piece
    enum class Type { move, path, samples } type{Type::move};  ///< moves_, paths_ or samples_[index]
    std::size_t index{};
  };

  explicit JointTrajectory(int dof = 0) : dof_(dof) {}
  /// Appends a joint-space OTG move (rest to rest).
  void append_move(const OtgTrajectory& move, SegmentLabel label);
  /// Appends a timed path; `contact` marks pieces in which the brush presses.
  void append_path(TimedPath path, SegmentLabel label, bool contact);
  /// Appends fixed-period joint samples.
  void append_samples(SampledPath samples, SegmentLabel label, bool contact);

  int dof() const { return dof_; }
  double duration() const { return pieces_.empty() ? 0.0 : pieces_.back().start + pieces_.back().duration; }
  const std::vector<Piece>& pieces() const { return pieces_; }
  /// Joint positions, velocities, accelerations at t [s]; returns the piece index.
  std::size_t at_time(double t, Eigen::VectorXd& q, Eigen::VectorXd& qd, Eigen::VectorXd& qdd) const;
  /// Consecutive pieces with the same label merged into file segments.
  std::vector<TrajectorySegment> segments() const;
  /// The segment (index into segments()) each piece belongs to.
  std::vector<int> piece_segments() const;

 private:
  int dof_{};
  std::vector<Piece> pieces_;
  std::vector<OtgTrajectory> moves_;
  std::vector<TimedPath> paths_;
  std::vector<SampledPath> samples_;
};

/// Samples a trajectory at `rate` Hz (both ends included) with TCP poses from
/// forward kinematics, into a `sfrida.trajectory` file record.
TrajectoryFile sample_trajectory(const JointTrajectory& trajectory, const RobotModel& robot, double rate);

}  // namespace sfrida::sim
