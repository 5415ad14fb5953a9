#pragma once
/// What the twin executes: timed joint samples of the arm, cut into labelled
/// segments (a stroke, a dip in a well, water, rag, travel). The painting
/// routine's trajectory is converted into this (twin_from_routine in twin.hpp).
#include <cstddef>
#include <string>
#include <vector>

#include "sfrida/motion/joint_trajectory.hpp"

namespace sfrida::sim {

/// The period the twin's trajectories are sampled at (its control period) [s].
inline constexpr double kTwinSamplePeriod = 0.004;

/// Samples [first, end) of a TwinTrajectory.
struct TwinSegment {
  SegmentKind kind{SegmentKind::travel};
  int stroke{-1};  ///< the plan's stroke index this segment belongs to (-1: none, e.g. the final travel home)
  int well{-1};    ///< well index for a dip
  std::size_t first{}, end{};  ///< sample range
};

/// Joint samples at a fixed period; q, qd, qdd are row-major (samples x dof).
struct TwinTrajectory {
  double dt{0.001};  ///< sample period [s]
  int dof{};
  std::vector<double> q, qd, qdd;  ///< [rad], [rad/s], [rad/s^2]
  std::vector<TwinSegment> segments;  ///< consecutive, covering every sample
  std::size_t samples() const { return dof > 0 ? q.size() / static_cast<std::size_t>(dof) : 0; }
  double duration() const { return samples() > 1 ? (samples() - 1) * dt : 0.0; }
};

/// Samples the painting routine's joint trajectory every `dt` [s]. Pieces with
/// the same label make one segment; a segment that is not a stroke belongs to
/// the stroke that follows it (-1 after the last stroke).
TwinTrajectory sample_for_twin(const JointTrajectory& trajectory, double dt);

}  // namespace sfrida::sim
