#include "sfrida/motion/painting_routine.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "sfrida/core/color.hpp"
#include "sfrida/core/error.hpp"
#include "sfrida/motion/path_timing.hpp"
#include "sfrida/robot/ik.hpp"
#include "sfrida/robot/kinematics.hpp"

namespace sfrida::sim {

std::vector<Rgb> plan_well_colors(const planner::Plan& plan, std::size_t wells) {
  if (!plan.palette.empty()) {
    std::vector<Rgb> c = plan.palette;
    if (c.size() > wells) c.resize(wells);
    return c;
  }
  std::vector<Rgb> c;
  for (const planner::Stroke& s : plan.strokes)
    if (c.size() < wells && std::find(c.begin(), c.end(), s.color) == c.end()) c.push_back(s.color);
  return c;
}

int well_of_stroke(const planner::Plan& plan, const planner::Stroke& stroke, int wells) {
  if (wells <= 0) return 0;
  int index = 0;
  if (stroke.palette_index) {
    index = *stroke.palette_index;
  } else {
    // The plan's palette, or without one the colors the twin fills its wells with.
    const std::vector<Rgb> colors =
        plan.palette.empty() ? plan_well_colors(plan, static_cast<std::size_t>(wells)) : plan.palette;
    const Lab c = rgb_to_lab(stroke.color);
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < colors.size(); ++i) {
      const Lab p = rgb_to_lab(colors[i]);
      const double d = (c.L - p.L) * (c.L - p.L) + (c.a - p.a) * (c.a - p.a) + (c.b - p.b) * (c.b - p.b);
      if (d < best) {
        best = d;
        index = static_cast<int>(i);
      }
    }
  }
  return ((index % wells) + wells) % wells;
}

double bristle_trail(const BrushSpec& brush, double press, const DragLead& lead) {
  const double L = brush.tuft_length, p = std::clamp(press, 0.0, brush.tuft_length);
  const double scale = std::max(lead.scale.value_or(brush.drag_trail_scale), 0.0);
  return scale * std::sqrt(std::max(2.0 * L * p - p * p, 0.0));
}

std::vector<Eigen::Vector3d> drag_led_paint_points(const planner::Stroke& stroke, const BrushSpec& brush, const DragLead& lead,
                                                   double spacing) {
  // Arc-length table of the centreline: t_i and the length S_i up to t_i.
  constexpr int kArc = 512;
  std::vector<double> S(kArc + 1, 0.0);
  Eigen::Vector2d prev = planner::centerline_point(stroke, 0.0);
  for (int i = 1; i <= kArc; ++i) {
    const Eigen::Vector2d c = planner::centerline_point(stroke, static_cast<double>(i) / kArc);
    S[static_cast<std::size_t>(i)] = S[static_cast<std::size_t>(i - 1)] + (c - prev).norm();
    prev = c;
  }
  const double L = S.back();
  auto t_at = [&](double s) {  // Bézier parameter at arc length s in [0, L]
    if (L <= 0.0) return 0.0;
    s = std::clamp(s, 0.0, L);
    const auto it = std::upper_bound(S.begin(), S.end(), s);
    const std::size_t i = std::min<std::size_t>(std::max<std::size_t>(static_cast<std::size_t>(it - S.begin()), 1), kArc);
    const double a = S[i] - S[i - 1] > 0.0 ? (s - S[i - 1]) / (S[i] - S[i - 1]) : 0.0;
    return (static_cast<double>(i - 1) + a) / kArc;
  };
  auto press_at = [&](double s) { return planner::press_depth_at(stroke.z, t_at(s)) * brush.press_range; };
  auto tangent_at = [&](double s) -> Eigen::Vector2d {
    const Eigen::Vector2d d = planner::centerline_tangent(stroke, t_at(s));
    return d.norm() > 0.0 ? Eigen::Vector2d(d.normalized()) : Eigen::Vector2d(std::cos(stroke.angle), std::sin(stroke.angle));
  };

  // Fine samples over the patch position s in [0, L].
  std::vector<Eigen::Vector3d> fine;
  const double step = 0.1 * spacing;
  const int n = std::max(16, static_cast<int>(std::ceil(L / step)));
  if (!lead.enabled) {
    for (int i = 0; i <= n; ++i) {
      const double s = L * i / n;
      const Eigen::Vector2d c = planner::centerline_point(stroke, t_at(s));
      fine.emplace_back(c.x(), c.y(), -press_at(s));
    }
  } else {
    // The patch is dragged like a trailer: it moves towards the tip point, so
    // for the patch to run along the centreline the tip leads it along the
    // local tangent, by the trail at the local press depth.
    const Eigen::Vector2d c0 = planner::centerline_point(stroke, 0.0), T0 = tangent_at(0.0);
    const double p0 = press_at(0.0), lead0 = bristle_trail(brush, p0, lead);
    const int n0 = std::max(1, static_cast<int>(std::ceil(lead0 / step)));
    for (int i = 0; i < n0; ++i) {  // the bristles bend back while their patch stays at the start
      const Eigen::Vector2d c = c0 + (lead0 * i / n0) * T0;
      fine.emplace_back(c.x(), c.y(), -p0);
    }
    // The lead never reaches past the end's lead: where the press ramps down
    // faster than the patch runs out (short strokes), the tip waits at the end
    // and the shrinking trail brings the patch there.
    const double lead_end = bristle_trail(brush, press_at(L), lead);
    Eigen::Vector2d tip = c0;
    // The tip at patch position s (first: no previous tip to wait at).
    auto tip_at = [&](double s, bool first) -> Eigen::Vector3d {
      const double p = press_at(s);
      const Eigen::Vector2d T = tangent_at(s);
      const double ahead = std::min(bristle_trail(brush, p, lead), lead_end + (L - s));
      const Eigen::Vector2d next = planner::centerline_point(stroke, t_at(s)) + ahead * T;
      // Never backwards: where the trail shrinks faster than the patch moves, the tip waits.
      const Eigen::Vector2d at = first || (next - tip).dot(T) >= 0.0 ? next : tip;
      return {at.x(), at.y(), -p};
    };
    fine.push_back(tip_at(0.0, true));
    tip = fine.back().head<2>();
    for (int i = 1; i <= n; ++i) {
      const double s0 = L * (i - 1) / n, s1 = L * i / n;
      // Where the press ramps steeply the lead (and the tip) runs faster than
      // the patch: subdivide so the tip moves at most about `step` a sample.
      const double jump = (tip_at(s1, false) - fine.back()).norm();
      const int m = std::clamp(static_cast<int>(std::ceil(jump / step)), 1, 1000);
      for (int j = 1; j <= m; ++j) {
        fine.push_back(tip_at(s0 + (s1 - s0) * j / m, false));
        tip = fine.back().head<2>();
      }
    }
  }
  // Keep a point when skipping it would leave a gap over `spacing`.
  std::vector<Eigen::Vector3d> out{fine.front()};
  for (std::size_t i = 1; i + 1 < fine.size(); ++i)
    if ((fine[i + 1] - out.back()).norm() > spacing) out.push_back(fine[i]);
  out.push_back(fine.back());
  return out;
}

namespace {

using Vec3 = Eigen::Vector3d;

constexpr double kCanvasMargin = 0.02;       // margin around the canvas in which travel keeps the clearance [m]
constexpr double kCupRim = 0.01;             // the water cup's rim above its water surface [m]
constexpr double kToolFloorMargin = 0.0005;  // a tool point lower than the canvas is reached this far above its plane [m]
constexpr double kMaxSampleIkError = 1e-4;   // largest IK position error of a min-jerk sample [m]
constexpr double kMinJerkPeak = 1.875;       // peak / mean speed of a minimum-jerk move

// Minimum-jerk time scaling s(u) in [0, 1].
double min_jerk_scaling(double u) { return u * u * u * (10.0 + u * (-15.0 + 6.0 * u)); }

class Builder {
 public:
  Builder(const planner::Plan& plan, const RobotModel& robot, const SceneLayout& scene, const BrushSpec& brush,
          const JointVector& home, const PaintingRoutineOptions& o)
      : plan_(plan), robot_(robot), scene_(scene), brush_(brush), options_(o), ik_(robot), kin_(robot),
        otg_(static_cast<std::size_t>(robot.dof())), out_{JointTrajectory(robot.dof()), 0, 0, 0, {}} {
    const int n = robot.dof();
    const JointVector vmax = robot.velocity_limits();
    for (PathTimingLimits* l : {&contact_, &free_}) {
      PathTimingLimits& m = *l;
      m.max_velocity.resize(n);
      m.max_acceleration.assign(n, o.joint_acceleration);
      m.max_jerk.assign(n, o.joint_jerk);
      for (int j = 0; j < n; ++j) m.max_velocity[j] = vmax[j] * o.velocity_scale;
    }
    contact_.max_path_speed = o.max_brush_speed;
    free_.max_path_speed = o.max_tool_speed;
    free_.max_path_acceleration = 2.0;
    otg_in_ = OtgInput::zeros(n);
    otg_in_.max_velocity = free_.max_velocity;
    otg_in_.max_acceleration = free_.max_acceleration;
    otg_in_.max_jerk = free_.max_jerk;
    axis_ = -scene.canvas.normal_W();
    // The safe travel height clears the canvas, the wells, the cup and the rag.
    double top = scene.canvas.origin_W.z();
    for (const Vec3& w : scene.palette.wells) top = std::max(top, w.z());
    top = std::max({top, scene.water.position.z() + kCupRim, scene.rag.position.z()});
    z_safe_ = top + o.safe_height;
    q_now_ = home;
    home_ = home;
    tcp_now_ = tcp(home);
    if (min_jerk()) min_jerk_tcp_.push_back(tcp_now_);
  }

  PaintingRoutine run() {
    const int wells = static_cast<int>(scene_.palette.wells.size());
    if (wells == 0) throw InputError("scene", "palette.wells", "the routine needs at least one paint well");
    int prev_well = -1, since_clean = 0;
    for (std::size_t k = 0; k < plan_.strokes.size(); ++k) {
      const planner::Stroke& s = plan_.strokes[k];
      const int well = well_of_stroke(plan_, s, wells);
      const bool color_change = prev_well >= 0 && well != prev_well;
      const bool clean = color_change || (since_clean >= options_.clean_every);
      const bool dip = k == 0 || clean || (k % static_cast<std::size_t>(options_.dip_every) == 0);
      if (clean) {
        water();
        rag();
        ++out_.cleanings;
        since_clean = 0;
      }
      if (dip) {
        dip_well(well);
        ++out_.dips;
      }
      stroke(static_cast<int>(k), s, !dip);
      ++since_clean;
      prev_well = well;
    }
    go_home();
    if (min_jerk()) mj_finish();
    out_.strokes = static_cast<int>(plan_.strokes.size());
    return std::move(out_);
  }

 private:
  Vec3 tcp(const JointVector& q) {
    forward_kinematics(robot_, kin_, q);
    return kin_.X_WT.translation();
  }

  JointVector solve(const Vec3& p_W, const JointVector& seed, const std::string& what) {
    const IkResult r = ik_.solve_axis(p_W, axis_, seed);
    if (!r.ok())
      throw InputError("plan", what,
                       "unreachable: the brush cannot reach (" + format_number(p_W.x()) + ", " +
                           format_number(p_W.y()) + ", " + format_number(p_W.z()) + ") m in W (IK error " +
                           format_number(r.position_error) + " m)");
    return r.q;
  }

  /// A Cartesian path of tip points in W, IK'd point by point and timed.
  void cartesian(const std::vector<Vec3>& pts, SegmentLabel label, bool contact, const std::string& what) {
    std::vector<double> s;
    std::vector<Eigen::VectorXd> qs;
    s.reserve(pts.size());
    qs.reserve(pts.size());
    // Knots at equal steps: the IK's null-space pull moves each solution by
    // an amount that depends on the step from the last one, so uneven knots
    // put kinks into the joint path, and the timing's jerk bound pays for a
    // kink on the whole piece (docs/trajectory.md#timing-a-path).
    const std::vector<Vec3> knots = evenly_spaced(pts);
    JointVector q = q_now_;
    for (std::size_t i = 0; i < knots.size(); ++i) {
      q = solve(knots[i], q, what);
      s.push_back(i == 0 ? 0.0 : s.back() + (knots[i] - knots[i - 1]).norm());
      qs.emplace_back(q);
    }
    if (s.size() < 2) return;
    out_.trajectory.append_path(TimedPath(std::move(s), qs, contact ? contact_ : free_), label, contact);
    q_now_ = q;
    tcp_now_ = pts.back();
  }

  /// A rest-to-rest OTG move in joint space.
  OtgResult move(const JointVector& target, OtgTrajectory& tr) {
    for (int j = 0; j < robot_.dof(); ++j) {
      otg_in_.current_position[j] = q_now_[j];
      otg_in_.target_position[j] = target[j];
    }
    return otg_.calculate(otg_in_, tr);
  }

  /// Lowest tip height of a move over the canvas (C's z), and lowest W z anywhere.
  void lowest(const OtgTrajectory& tr, double& z_canvas, double& z_world) {
    z_canvas = z_world = std::numeric_limits<double>::infinity();
    const std::size_t n = static_cast<std::size_t>(robot_.dof());
    std::vector<double> q(n);
    JointVector qv(robot_.dof());
    const CanvasSize& size = scene_.canvas.size;
    for (int i = 0; i <= 64; ++i) {
      tr.at_time(tr.duration() * i / 64.0, q, {}, {});
      for (int j = 0; j < robot_.dof(); ++j) qv[j] = q[j];
      const Vec3 p = tcp(qv), c = scene_.canvas.to_canvas(p);
      z_world = std::min(z_world, p.z());
      const double m = kCanvasMargin;
      if (c.x() > -m && c.x() < size.width + m && c.y() > -m && c.y() < size.height + m)
        z_canvas = std::min(z_canvas, c.z());
    }
  }

  void append_move(const JointVector& target, const std::string& what) {
    OtgTrajectory tr;
    const OtgResult r = move(target, tr);
    if (r != OtgResult::ok) throw InputError("plan", what, "travel move failed: " + std::string(to_word(r)));
    out_.trajectory.append_move(tr, {SegmentKind::travel, -1});
    q_now_ = target;
    tcp_now_ = tcp(q_now_);
  }

  /// Travel to a tip point: straight over the canvas when `direct` and the
  /// move keeps the clearance, else up to the safe height, across, down.
  void travel_to(const Vec3& target, bool direct, const std::string& what) {
    const SegmentLabel travel{SegmentKind::travel, -1};
    if (direct) {
      const JointVector qt = solve(target, q_now_, what);
      OtgTrajectory tr;
      if (move(qt, tr) == OtgResult::ok) {
        double zc, zw;
        lowest(tr, zc, zw);
        if (zc >= 0.5 * options_.stroke_clearance) {
          out_.trajectory.append_move(tr, travel);
          q_now_ = qt;
          tcp_now_ = target;
          return;
        }
      }
    }
    if (tcp_now_.z() < z_safe_)
      cartesian(straight_path(tcp_now_, Vec3(tcp_now_.x(), tcp_now_.y(), z_safe_), options_.free_spacing), travel, false, what);
    const Vec3 above(target.x(), target.y(), std::max(z_safe_, target.z()));
    const JointVector q_above = solve(above, q_now_, what);
    OtgTrajectory tr;
    if (move(q_above, tr) != OtgResult::ok) throw InputError("plan", what, "travel move failed");
    double zc, zw;
    lowest(tr, zc, zw);
    if (zw < z_safe_ - 0.5 * options_.safe_height) {
      // The joint-space move sags: go through a higher point half-way.
      const Vec3 mid(0.5 * (tcp_now_.x() + above.x()), 0.5 * (tcp_now_.y() + above.y()), z_safe_ + options_.safe_height);
      append_move(solve(mid, q_now_, what), what);
      append_move(solve(above, q_now_, what), what);
    } else {
      out_.trajectory.append_move(tr, travel);
      q_now_ = q_above;
      tcp_now_ = above;
    }
    if (target.z() < tcp_now_.z()) cartesian(straight_path(tcp_now_, target, options_.free_spacing), travel, false, what);
  }

  void stroke(int k, const planner::Stroke& s, bool direct) {
    const std::string what = "strokes[" + std::to_string(k) + "]";
    StrokeBrushPath path = stroke_brush_path(s, brush_.press_range, options_.path);
    if (options_.drag.enabled) {
      // The paint piece led against the drag, then straight up from where the tip ends.
      Vec3 last = Vec3::Zero();
      for (BrushPathPiece& piece : path.pieces) {
        if (piece.kind == BrushPieceKind::paint) {
          piece.points_C = drag_led_paint_points(s, brush_, options_.drag, options_.path.spacing);
          last = piece.points_C.back();
        } else if (piece.kind == BrushPieceKind::lift) {
          piece.points_C = straight_path(last, Vec3(last.x(), last.y(), options_.path.lift_height), options_.path.spacing);
        }
      }
    }
    auto to_w = [&](const std::vector<Vec3>& pts_C) {
      std::vector<Vec3> w;
      w.reserve(pts_C.size());
      for (const Vec3& c : pts_C) w.push_back(scene_.canvas.to_world(c));
      return w;
    };
    const SegmentLabel label{SegmentKind::stroke, k};
    if (min_jerk()) {
      mj_stroke(label, path, to_w, what);
      return;
    }
    travel_to(scene_.canvas.to_world(path.hover_C()), direct, what);
    for (const BrushPathPiece& piece : path.pieces) {
      const bool contact = piece.kind != BrushPieceKind::descend;
      const double t0 = out_.trajectory.duration();
      // Paint pieces with their corners blended (the press profile's knees):
      // the timing's jerk bound would hold the whole piece to the speed a corner allows.
      const bool blend = piece.kind == BrushPieceKind::paint && options_.paint_blend_radius > 0.0;
      cartesian(to_w(blend ? blend_corners(piece.points_C, options_.paint_blend_radius) : piece.points_C), label, contact,
                what);
      if (piece.kind == BrushPieceKind::paint) out_.paint_times.emplace_back(t0, out_.trajectory.duration());
    }
  }

  /// Down into a point, optional moves there, back up (tool actions).
  void tool_action(const Vec3& above, const std::vector<Vec3>& inside, SegmentLabel label, const std::string& what) {
    std::vector<Vec3> pts{above};
    // The brush goes below the canvas plane only when pressing a stroke: a
    // well, the cup or the rag lower than the canvas is reached 0.5 mm above the plane.
    const double floor = scene_.canvas.origin_W.z() + kToolFloorMargin;  // margin for the spline between IK points
    for (Vec3 p : inside) {
      p.z() = std::max(p.z(), floor);
      pts.push_back(p);
    }
    pts.push_back(above);
    if (min_jerk()) {
      mj_tool_action(pts, label, what);
      return;
    }
    travel_to(above, false, what);
    for (std::size_t i = 0; i + 1 < pts.size(); ++i)
      cartesian(straight_path(pts[i], pts[i + 1], options_.free_spacing), label, false, what);
  }

  void dip_well(int i) {
    const Vec3 w = scene_.palette.wells[static_cast<std::size_t>(i)];
    tool_action(w + Vec3(0, 0, options_.tool_approach), {w - Vec3(0, 0, options_.dip_depth)}, {SegmentKind::dip, i},
                "palette.wells[" + std::to_string(i) + "]");
  }

  void water() {
    const Vec3 c = scene_.water.position, d = c - Vec3(0, 0, options_.water_depth);
    const double r = 0.25 * scene_.water.diameter;
    tool_action(c + Vec3(0, 0, options_.tool_approach), {d, d + Vec3(r, 0, 0), d - Vec3(r, 0, 0), d}, {SegmentKind::water, -1}, "water");
  }

  void rag() {
    const Vec3 c = scene_.rag.position, d = c - Vec3(0, 0, options_.rag_press);
    tool_action(c + Vec3(0, 0, options_.tool_approach), {d, d + Vec3(options_.rag_wipe, 0, 0)}, {SegmentKind::rag, -1}, "rag");
  }

  void go_home() {
    if (min_jerk()) {
      mj_begin({SegmentKind::travel, -1}, false, "home");
      mj_move(tcp(home_), options_.min_jerk.travel_speed, options_.min_jerk.min_move_time);
      return;
    }
    if (tcp_now_.z() < z_safe_)
      cartesian(straight_path(tcp_now_, Vec3(tcp_now_.x(), tcp_now_.y(), z_safe_), options_.free_spacing), {SegmentKind::travel, -1}, false,
                "home");
    append_move(home_, "home");
  }

  // --- Motion::cartesian_min_jerk: straight TCP moves sampled every
  // min_jerk.sample_period, IK at every sample once the routine is laid out.

  bool min_jerk() const { return options_.motion == Motion::cartesian_min_jerk; }

  /// Samples from here on belong to `label`; a segment starts at the current (last) sample.
  void mj_begin(SegmentLabel label, bool contact, const std::string& what) {
    if (!min_jerk_segments_.empty() && min_jerk_segments_.back().label == label && min_jerk_segments_.back().contact == contact) return;
    min_jerk_segments_.push_back({label, contact, min_jerk_tcp_.size() - 1, what});
  }

  /// Straight to `target` with minimum-jerk timing, peaking at `speed` [m/s].
  void mj_move(const Vec3& target, double speed, double min_time) {
    const Vec3 a = min_jerk_tcp_.back();
    const double T = std::max(min_time, kMinJerkPeak * (target - a).norm() / speed);
    const int n = std::max(1, static_cast<int>(std::ceil(T / options_.min_jerk.sample_period)));
    for (int i = 1; i <= n; ++i) min_jerk_tcp_.push_back(a + (target - a) * min_jerk_scaling(static_cast<double>(i) / n));
  }

  void mj_hold(double T) {
    const int n = static_cast<int>(std::ceil(T / options_.min_jerk.sample_period));
    for (int i = 0; i < n; ++i) min_jerk_tcp_.push_back(min_jerk_tcp_.back());
  }

  /// Along a polyline (starting at the current point) with minimum-jerk timing over its length at mean `speed`.
  void mj_polyline(const std::vector<Vec3>& pts, double speed) {
    std::vector<double> along(pts.size(), 0.0);
    for (std::size_t i = 1; i < pts.size(); ++i) along[i] = along[i - 1] + (pts[i] - pts[i - 1]).norm();
    if (pts.size() < 2) return;
    const double L = std::max(along.back(), 1e-4);
    const int n = std::max(2, static_cast<int>(std::ceil(L / speed / options_.min_jerk.sample_period)));
    std::size_t seg = 1;
    for (int i = 1; i <= n; ++i) {
      const double u = min_jerk_scaling(static_cast<double>(i) / n) * along.back();
      while (seg + 1 < pts.size() && along[seg] < u) ++seg;
      const double len = along[seg] - along[seg - 1];
      const double a = len > 0.0 ? std::clamp((u - along[seg - 1]) / len, 0.0, 1.0) : 1.0;
      min_jerk_tcp_.push_back(pts[seg - 1] + a * (pts[seg] - pts[seg - 1]));
    }
  }

  template <class ToWorld>
  void mj_stroke(SegmentLabel label, const StrokeBrushPath& path, const ToWorld& to_w, const std::string& what) {
    const MinJerkTiming& m = options_.min_jerk;
    const double dt = m.sample_period;
    mj_begin({SegmentKind::travel, -1}, false, what);
    mj_move(scene_.canvas.to_world(path.hover_C()), m.travel_speed, m.min_move_time);
    for (const BrushPathPiece& piece : path.pieces) {
      const std::vector<Vec3> pts = to_w(piece.points_C);
      mj_begin(label, piece.kind != BrushPieceKind::descend, what);
      switch (piece.kind) {
        case BrushPieceKind::descend:
        case BrushPieceKind::lift: mj_move(pts.back(), 0.5 * m.travel_speed, m.min_move_time); break;
        case BrushPieceKind::press: mj_move(pts.back(), m.press_speed, m.min_press_time); break;
        case BrushPieceKind::paint: {
          const double t0 = static_cast<double>(min_jerk_tcp_.size() - 1) * dt;
          mj_polyline(pts, m.stroke_speed);
          out_.paint_times.emplace_back(t0, static_cast<double>(min_jerk_tcp_.size() - 1) * dt);
          break;
        }
      }
    }
  }

  /// Through `pts` (above, the points inside, above): down, a dwell in a well or the water, moves inside, up.
  void mj_tool_action(const std::vector<Vec3>& pts, SegmentLabel label, const std::string& what) {
    const MinJerkTiming& m = options_.min_jerk;
    mj_begin({SegmentKind::travel, -1}, false, what);
    mj_move(pts.front(), m.travel_speed, m.min_move_time);
    mj_begin(label, false, what);
    for (std::size_t i = 1; i < pts.size(); ++i) {
      const bool down = i == 1, up = i + 1 == pts.size();
      mj_move(pts[i], down || up ? 0.5 * m.travel_speed : m.wipe_speed, m.min_move_time);
      if (down && label.kind != SegmentKind::rag) mj_hold(m.dwell);
    }
  }

  /// IK at every sample (seeded by the previous solution, pulled towards home),
  /// velocities and accelerations by central differences, one piece per segment.
  void mj_finish() {
    const int dof = robot_.dof();
    const double dt = options_.min_jerk.sample_period;
    const std::size_t n = min_jerk_tcp_.size();
    std::vector<Eigen::VectorXd> q(n), qd(n, Eigen::VectorXd::Zero(dof)), qdd(n, Eigen::VectorXd::Zero(dof));
    ik_.set_rest(home_);
    JointVector qi = home_;
    std::size_t seg = 0;
    for (std::size_t i = 0; i < n; ++i) {
      while (seg + 1 < min_jerk_segments_.size() && i > min_jerk_segments_[seg + 1].first) ++seg;
      const IkResult r = ik_.solve_axis(min_jerk_tcp_[i], axis_, qi);
      if (!r.ok() || r.position_error > kMaxSampleIkError) {
        const MjSegment& s = min_jerk_segments_[seg];
        throw InputError("plan", s.what,
                         "unreachable: the brush cannot reach (" + format_number(min_jerk_tcp_[i].x()) + ", " +
                             format_number(min_jerk_tcp_[i].y()) + ", " + format_number(min_jerk_tcp_[i].z()) + ") m in W in the " +
                             std::string(to_word(s.label.kind)) + " (IK error " + format_number(r.position_error) +
                             " m)");
      }
      qi = r.q;
      q[i] = qi;
    }
    // Feed-forward accelerations bounded so that corners of the path do not kick the arm.
    const double amax = options_.joint_acceleration;
    for (std::size_t i = 1; i + 1 < n; ++i) {
      qd[i] = (q[i + 1] - q[i - 1]) / (2 * dt);
      qdd[i] = ((q[i + 1] - 2 * q[i] + q[i - 1]) / (dt * dt)).cwiseMax(-amax).cwiseMin(amax);
    }
    for (std::size_t k = 0; k < min_jerk_segments_.size(); ++k) {
      const std::size_t first = min_jerk_segments_[k].first, last = k + 1 < min_jerk_segments_.size() ? min_jerk_segments_[k + 1].first : n - 1;
      if (last <= first) continue;
      SampledPath piece;
      piece.dt = dt;
      piece.q.assign(q.begin() + static_cast<std::ptrdiff_t>(first), q.begin() + static_cast<std::ptrdiff_t>(last + 1));
      piece.qd.assign(qd.begin() + static_cast<std::ptrdiff_t>(first), qd.begin() + static_cast<std::ptrdiff_t>(last + 1));
      piece.qdd.assign(qdd.begin() + static_cast<std::ptrdiff_t>(first),
                       qdd.begin() + static_cast<std::ptrdiff_t>(last + 1));
      out_.trajectory.append_samples(std::move(piece), min_jerk_segments_[k].label, min_jerk_segments_[k].contact);
    }
  }

  struct MjSegment {
    SegmentLabel label;
    bool contact{};
    std::size_t first{};  ///< its first sample (the last of the previous segment)
    std::string what;     ///< for errors: "strokes[k]", "palette.wells[i]", "water", "rag", "home"
  };

  const planner::Plan& plan_;
  const RobotModel& robot_;
  const SceneLayout& scene_;
  const BrushSpec& brush_;
  const PaintingRoutineOptions& options_;
  IkSolver ik_;
  KinematicsData kin_;
  Otg otg_;
  OtgInput otg_in_;
  PathTimingLimits contact_, free_;
  Vec3 axis_;
  double z_safe_{};
  JointVector q_now_, home_;
  Vec3 tcp_now_;                     // TCP position in W where the routine is
  PaintingRoutine out_;
  std::vector<Vec3> min_jerk_tcp_;           // TCP samples in W (Motion::cartesian_min_jerk)
  std::vector<MjSegment> min_jerk_segments_;
};

}  // namespace

PaintingRoutine build_painting_routine(const planner::Plan& plan, const RobotModel& robot, const SceneLayout& scene,
                                       const BrushSpec& brush, const JointVector& home,
                                       const PaintingRoutineOptions& options) {
  if (home.size() != robot.dof())
    throw InputError("scene", "home." + robot.name, "needs " + std::to_string(robot.dof()) + " joint values");
  if (options.dip_every < 1 || options.clean_every < 1)
    throw InputError("options", "dip_every/clean_every", "must be >= 1");
  if (options.motion == Motion::cartesian_min_jerk && !(options.min_jerk.sample_period > 0.0))
    throw InputError("options", "min_jerk.sample_period", "must be > 0");
  Builder b(plan, robot, scene, brush, home, options);
  return b.run();
}

}  // namespace sfrida::sim
