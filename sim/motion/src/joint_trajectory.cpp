#include "sfrida/motion/joint_trajectory.hpp"

#include <algorithm>
#include <cmath>

#include "sfrida/robot/kinematics.hpp"

namespace sfrida::sim {

std::string_view to_word(SegmentKind kind) {
  switch (kind) {
    case SegmentKind::travel: return "travel";
    case SegmentKind::stroke: return "stroke";
    case SegmentKind::dip: return "dip";
    case SegmentKind::water: return "water";
    case SegmentKind::rag: return "rag";
  }
  return "travel";
}

void JointTrajectory::append_move(const OtgTrajectory& move, SegmentLabel label) {
  pieces_.push_back({duration(), move.duration(), label, false, Piece::Type::move, moves_.size()});
  moves_.push_back(move);
}

void JointTrajectory::append_path(TimedPath path, SegmentLabel label, bool contact) {
  pieces_.push_back({duration(), path.duration(), label, contact, Piece::Type::path, paths_.size()});
  paths_.push_back(std::move(path));
}

void JointTrajectory::append_samples(SampledPath samples, SegmentLabel label, bool contact) {
  pieces_.push_back({duration(), samples.duration(), label, contact, Piece::Type::samples, samples_.size()});
  samples_.push_back(std::move(samples));
}

void SampledPath::at_time(double t, Eigen::VectorXd& q_out, Eigen::VectorXd& qd_out, Eigen::VectorXd& qdd_out) const {
  const std::size_t n = q.size();
  double u = std::clamp(t / dt, 0.0, static_cast<double>(n - 1));
  const double nearest = std::round(u);
  if (std::abs(u - nearest) < 1e-6) u = nearest;  // a time on the sample grid gives that sample exactly
  const std::size_t i = std::min(static_cast<std::size_t>(u), n - 1);
  const double a = u - static_cast<double>(i);
  if (i + 1 >= n || a == 0.0) {
    q_out = q[i];
    qd_out = qd[i];
    qdd_out = qdd[i];
  } else {
    q_out = (1.0 - a) * q[i] + a * q[i + 1];
    qd_out = (1.0 - a) * qd[i] + a * qd[i + 1];
    qdd_out = (1.0 - a) * qdd[i] + a * qdd[i + 1];
  }
}

std::size_t JointTrajectory::at_time(double t, Eigen::VectorXd& q, Eigen::VectorXd& qd, Eigen::VectorXd& qdd) const {
  q.resize(dof_);
  qd.resize(dof_);
  qdd.resize(dof_);
  if (pieces_.empty()) {
    q.setZero();
    qd.setZero();
    qdd.setZero();
    return 0;
  }
  // Last piece that starts at or before t.
  auto it = std::upper_bound(pieces_.begin(), pieces_.end(), t, [](double x, const Piece& p) { return x < p.start; });
  const std::size_t k = it == pieces_.begin() ? 0 : static_cast<std::size_t>(it - pieces_.begin()) - 1;
  const Piece& p = pieces_[k];
  const double local = std::clamp(t - p.start, 0.0, p.duration);
  if (p.type == Piece::Type::path) {
    paths_[p.index].at_time(local, q, qd, qdd);
  } else if (p.type == Piece::Type::samples) {
    samples_[p.index].at_time(local, q, qd, qdd);
  } else {
    const OtgTrajectory& m = moves_[p.index];
    m.at_time(local, {q.data(), static_cast<std::size_t>(dof_)}, {qd.data(), static_cast<std::size_t>(dof_)},
              {qdd.data(), static_cast<std::size_t>(dof_)});
    if (local >= m.duration()) {
      qd.setZero();
      qdd.setZero();
    }
  }
  return k;
}

std::vector<int> JointTrajectory::piece_segments() const {
  std::vector<int> out(pieces_.size());
  int seg = -1;
  for (std::size_t k = 0; k < pieces_.size(); ++k) {
    if (k == 0 || !(pieces_[k].label == pieces_[k - 1].label)) ++seg;
    out[k] = seg;
  }
  return out;
}

std::vector<TrajectorySegment> JointTrajectory::segments() const {
  std::vector<TrajectorySegment> out;
  for (std::size_t k = 0; k < pieces_.size(); ++k) {
    const Piece& p = pieces_[k];
    if (k > 0 && p.label == pieces_[k - 1].label) {
      out.back().end = p.start + p.duration;
      continue;
    }
    out.push_back({std::string(to_word(p.label.kind)), p.label.index, p.start, p.start + p.duration});
  }
  return out;
}

TrajectoryFile sample_trajectory(const JointTrajectory& trajectory, const RobotModel& robot, double rate) {
  TrajectoryFile out;
  out.robot = robot.name;
  out.rate = rate;
  out.duration = trajectory.duration();
  out.joint_names = robot.joint_names();
  out.segments = trajectory.segments();
  const std::vector<int> seg_of_piece = trajectory.piece_segments();
  const long n = static_cast<long>(std::floor(out.duration * rate)) + 1;
  out.samples.reserve(static_cast<std::size_t>(n) + 1);
  KinematicsData kin(robot);
  Eigen::VectorXd q, qd, qdd;
  JointVector qv(robot.dof());
  for (long i = 0; i <= n; ++i) {
    const double t = i < n ? static_cast<double>(i) / rate : out.duration;
    if (i == n && !out.samples.empty() && out.samples.back().t >= t) break;
    const std::size_t piece = trajectory.at_time(t, q, qd, qdd);
    for (int j = 0; j < robot.dof(); ++j) qv[j] = q[j];
    forward_kinematics(robot, kin, qv);
    TrajectorySample s;
    s.t = t;
    s.segment = seg_of_piece.empty() ? 0 : seg_of_piece[piece];
    s.q.assign(q.data(), q.data() + q.size());
    s.qd.assign(qd.data(), qd.data() + qd.size());
    const Eigen::Vector3d p = kin.X_WT.translation();
    const Eigen::Quaterniond r = canonical_quaternion(kin.X_WT.rotation());
    s.tcp = {p.x(), p.y(), p.z(), r.w(), r.x(), r.y(), r.z()};
    out.samples.push_back(std::move(s));
  }
  return out;
}

}  // namespace sfrida::sim
