#pragma once
/// What the twin executes: timed joint samples of the arm, cut into labelled
/// segments (a stroke, a dip in a well, water, rag, travel). The painting
/// routine's trajectory is converted into this (twin_from_routine in twin.hpp).
#include <cstddef>
#include <string>
#include <vector>

namespace sfrida::sim {

/// What a segment of the routine does.
enum class SegmentKind { travel, stroke, dip, water, rag };

/// "travel", "stroke", "dip", "water", "rag".
const char* to_word(SegmentKind kind);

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

}  // namespace sfrida::sim
