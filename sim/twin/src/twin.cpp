#include "sfrida/twin/twin.hpp"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <sstream>
#include <stdexcept>

#include "sfrida/core/atomic_file.hpp"
#include "sfrida/core/error.hpp"
#include "sfrida/core/stopwatch.hpp"
#include "sfrida/robot/ik.hpp"
#include "sfrida/render/mujoco_runtime.hpp"
#include "sfrida/render/video_overlay.hpp"
#include "sfrida/twin/paint_transfer.hpp"
#include "sfrida/twin/paint_thread.hpp"
#include "video_pipeline.hpp"

namespace sfrida::sim {
namespace {
using Clock = SteadyClock;

std::vector<KsColor> well_ks_from(const std::vector<Rgb>& colors) {
  std::vector<KsColor> ks;
  for (const Rgb& c : colors) ks.push_back(ks_from_rgb(c));
  return ks;
}

mjModel* compile_xml(const std::string& xml) {
  mjVFS vfs;
  mj_defaultVFS(&vfs);
  const int size = static_cast<int>(xml.size());
  if (mj_makeEmptyFileVFS(&vfs, "scene.xml", size) != 0) throw RuntimeFailure("MuJoCo VFS is full");
  std::memcpy(vfs.filedata[vfs.nfile - 1], xml.data(), xml.size());
  char error[1024] = "";
  mjModel* m = mj_loadXML("scene.xml", &vfs, error, sizeof error);
  mj_deleteVFS(&vfs);
  if (m == nullptr) throw RuntimeFailure(std::string("the generated scene does not compile: ") + error);
  return m;
}

}  // namespace

TwinTrajectory sample_for_twin(const JointTrajectory& trajectory, double dt) {
  TwinTrajectory t;
  t.dt = dt;
  t.dof = trajectory.dof();
  const double T = trajectory.duration();
  const std::size_t n = static_cast<std::size_t>(std::floor(T / dt + 1e-9)) + 1;
  Eigen::VectorXd q, qd, qdd;
  t.q.reserve(n * static_cast<std::size_t>(t.dof));
  std::size_t last_piece = static_cast<std::size_t>(-1);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t piece = trajectory.at_time(std::min(static_cast<double>(i) * dt, T), q, qd, qdd);
    for (int j = 0; j < t.dof; ++j) {
      t.q.push_back(q[j]);
      t.qd.push_back(qd[j]);
      t.qdd.push_back(qdd[j]);
    }
    if (piece != last_piece) {
      const SegmentLabel& label = trajectory.pieces()[piece].label;
      const bool same = !t.segments.empty() && t.segments.back().kind == label.kind &&
                        (label.kind == SegmentKind::stroke ? t.segments.back().stroke == label.index
                                                           : t.segments.back().well == label.index);
      if (!same) {
        if (!t.segments.empty()) t.segments.back().end = i;
        TwinSegment s;
        s.kind = label.kind;
        s.stroke = label.kind == SegmentKind::stroke ? label.index : -1;
        s.well = label.kind == SegmentKind::stroke ? -1 : label.index;
        s.first = i;
        s.end = i + 1;
        t.segments.push_back(s);
      }
      last_piece = piece;
    }
  }
  if (!t.segments.empty()) t.segments.back().end = n;
  // Non-stroke segments belong to the stroke that follows them.
  int next = -1;
  for (auto it = t.segments.rbegin(); it != t.segments.rend(); ++it) {
    if (it->kind == SegmentKind::stroke) next = it->stroke;
    else it->stroke = next;
  }
  return t;
}

std::string_view to_word(TwinStatus status) {
  switch (status) {
    case TwinStatus::ok: return "ok";
    case TwinStatus::arm_contact: return "arm_contact";
    case TwinStatus::no_contact: return "no_contact";
    case TwinStatus::unstable: return "unstable";
    case TwinStatus::contact_full: return "contact_full";
  }
  return "?";
}

double TwinStats::rms_tracking_error() const {
  return tracking_samples > 0 ? std::sqrt(sum_sq_tracking_error / static_cast<double>(tracking_samples)) : 0.0;
}

BrushSpec simulated_brush(const BrushSpec& spec, const TuftBudget& budget) {
  BrushSpec b = spec;
  b.bristle_count = std::min(spec.bristle_count, budget.max_bristles);
  b.segments_per_bristle = std::min(spec.segments_per_bristle, budget.max_segments);
  // A chain of n equal hinges of stiffness k bends at the tip by ~ F L^2 n / (3 k):
  // keep the tuft's tip compliance by scaling k with n and with the chains each stands for.
  const double scale = (static_cast<double>(b.segments_per_bristle) / spec.segments_per_bristle) *
                       (static_cast<double>(spec.bristle_count) / b.bristle_count);
  b.bristle_stiffness = spec.bristle_stiffness * scale;
  b.bristle_damping = spec.bristle_damping * scale;
  // Each chain stands for a thicker bundle of hairs.
  b.bristle_diameter = spec.bristle_diameter * std::sqrt(static_cast<double>(spec.bristle_count) / b.bristle_count);
  b.bristle_diameter = std::min(b.bristle_diameter, 0.5 * spec.tuft_diameter);
  return b;
}

Twin::Twin(TwinConfig config)
    : config_(std::move(config)),
      sim_brush_(sfrida::sim::simulated_brush(config_.brush, config_.budget)),
      paint_(config_.layout.canvas.size, config_.paint.texel_size, config_.paint.hiding),
      load_(sim_brush_.bristle_count, config_.brush.paint_capacity / config_.paint.coat_thickness, config_.paint),
      // The film reaches past the outermost contact points by a bristle radius.
      deposition_(paint_, load_, config_.paint, well_ks_from(config_.well_colors), 0.5 * sim_brush_.bristle_diameter) {
  install_mujoco_handlers();
  SceneOptions scene = config_.scene;
  scene.texture_width = paint_.width();
  scene.texture_height = paint_.height();
  const int photo_h = static_cast<int>(std::lround(config_.photo_width * config_.layout.canvas.size.height /
                                                   config_.layout.canvas.size.width));
  scene.offscreen_width = std::max(config_.video_width, config_.photo_width);
  scene.offscreen_height = std::max(config_.video_height, photo_h);
  config_.scene = scene;
  xml_ = build_scene_xml(config_.robot, sim_brush_, config_.layout, config_.well_colors, config_.home, scene);
  m_ = compile_xml(xml_);
  d_ = mj_makeData(m_);
  classify_geoms();
  const auto nb = static_cast<std::size_t>(sim_brush_.bristle_count);
  step_.resize(arm_qpos_.size(), static_cast<std::size_t>(m_->nv), nb);
  if (config_.canvas_markers) {
    Image ground(paint_.width(), paint_.height());
    std::fill(ground.rgb.begin(), ground.rgb.end(), 1.0);
    draw_canvas_markers(ground, paint_.raster(), *config_.canvas_markers);
    paint_.set_ground(ground);
  }
  if (!config_.home.empty()) set_arm(config_.home);
  mj_forward(m_, d_);
}

Twin::~Twin() {
  paint_thread_.reset();
  video_pipeline_.reset();
  photo_view_.renderer.reset();
  video_view_.renderer.reset();
  if (d_ != nullptr) mj_deleteData(d_);
  if (m_ != nullptr) mj_deleteModel(m_);
}

void Twin::classify_geoms() {
  const int ng = m_->ngeom;
  geom_bristle_.assign(static_cast<std::size_t>(ng), -1);
  geom_well_.assign(static_cast<std::size_t>(ng), -1);
  geom_arm_.assign(static_cast<std::size_t>(ng), 0);
  const int nb = sim_brush_.bristle_count, ns = sim_brush_.segments_per_bristle;
  tip_geoms_.assign(static_cast<std::size_t>(nb), -1);
  for (int k = 0; k < nb; ++k)
    for (int s = 0; s < ns; ++s) {
      const int g = mj_name2id(m_, mjOBJ_GEOM, bristle_geom_name(k, s).c_str());
      if (g < 0) throw RuntimeFailure("scene: missing geom " + bristle_geom_name(k, s));
      geom_bristle_[static_cast<std::size_t>(g)] = k;
      if (s == ns - 1) tip_geoms_[static_cast<std::size_t>(k)] = g;
      // The segment's two hinges (docs/twin.md#the-brush): their angles are the tuft's bend.
      const int body = m_->geom_bodyid[g];
      for (int j = m_->body_jntadr[body]; j >= 0 && j < m_->body_jntadr[body] + m_->body_jntnum[body]; ++j)
        bristle_hinge_qpos_.push_back(m_->jnt_qposadr[j]);
    }
  for (std::size_t i = 0; i < config_.layout.palette.wells.size(); ++i) {
    const int g = mj_name2id(m_, mjOBJ_GEOM, SceneNames::well(static_cast<int>(i)).c_str());
    if (g >= 0) geom_well_[static_cast<std::size_t>(g)] = static_cast<int>(i);
  }
  auto geom = [&](const char* name) {
    const int g = mj_name2id(m_, mjOBJ_GEOM, name);
    if (g < 0) throw RuntimeFailure(std::string("scene: missing geom ") + name);
    return g;
  };
  canvas_geom_ = geom(SceneNames::canvas);
  table_geom_ = geom(SceneNames::table);
  water_geom_ = geom(SceneNames::water);
  rag_geom_ = geom(SceneNames::rag);
  ferrule_geom_ = geom("ferrule");
  for (int g = 0; g < ng; ++g)
    if (m_->geom_contype[g] == 2 && g != ferrule_geom_) geom_arm_[static_cast<std::size_t>(g)] = 1;
  overview_cam_ = mj_name2id(m_, mjOBJ_CAMERA, SceneNames::overview_camera);
  top_cam_ = mj_name2id(m_, mjOBJ_CAMERA, SceneNames::top_camera);
  paint_tex_ = mj_name2id(m_, mjOBJ_TEXTURE, SceneNames::paint_texture);
  for (const RobotJoint& j : config_.robot.joints) {
    const int id = mj_name2id(m_, mjOBJ_JOINT, j.name.c_str());
    const int pa = mj_name2id(m_, mjOBJ_ACTUATOR, SceneNames::position_actuator(j.name).c_str());
    const int va = mj_name2id(m_, mjOBJ_ACTUATOR, SceneNames::velocity_actuator(j.name).c_str());
    if (id < 0 || pa < 0 || va < 0) throw RuntimeFailure("scene: missing joint or actuator of " + j.name);
    arm_qpos_.push_back(m_->jnt_qposadr[id]);
    arm_dof_.push_back(m_->jnt_dofadr[id]);
    pos_act_.push_back(pa);
    vel_act_.push_back(va);
    arm_effort_.push_back(j.effort);
  }
}

void Twin::set_arm(const std::vector<double>& q) {
  if (q.size() != arm_qpos_.size())
    throw std::invalid_argument("Twin::set_arm: expected " + std::to_string(arm_qpos_.size()) + " joint values, got " +
                                std::to_string(q.size()));
  const double t = d_->time;
  mj_resetData(m_, d_);
  d_->time = t;
  for (std::size_t i = 0; i < q.size(); ++i) {
    d_->qpos[arm_qpos_[i]] = q[i];
    d_->ctrl[pos_act_[i]] = q[i];
    d_->ctrl[vel_act_[i]] = 0.0;
  }
  mj_forward(m_, d_);
}

// One physics step of a run, in its stages: the desired state from the
// trajectory, tracking, the step and its checks, the contacts, paint, the
// video frame (docs/twin.md#control).

void Twin::desired_state(const TwinTrajectory& traj, double t0) {
  const int dof = static_cast<int>(arm_qpos_.size());
  const std::size_t n = traj.samples();
  // Linear between samples.
  const double s = std::clamp((d_->time - t0) / traj.dt, 0.0, static_cast<double>(n - 1));
  const std::size_t i0 = std::min(static_cast<std::size_t>(s), n - 1), i1 = std::min(i0 + 1, n - 1);
  const double a = s - static_cast<double>(i0);
  for (int j = 0; j < dof; ++j) {
    const std::size_t k0 = i0 * dof + j, k1 = i1 * dof + j;
    step_.q_des[j] = (1 - a) * traj.q[k0] + a * traj.q[k1];
    step_.qd_des[j] = (1 - a) * traj.qd[k0] + a * traj.qd[k1];
    step_.qdd_des[j] = (1 - a) * traj.qdd[k0] + a * traj.qdd[k1];
  }
}

void Twin::track() {
  const std::size_t dof = arm_qpos_.size();
  // Tracking error of the state we are in.
  for (std::size_t j = 0; j < dof; ++j) {
    const double e = d_->qpos[arm_qpos_[j]] - step_.q_des[j];
    stats_.max_tracking_error = std::max(stats_.max_tracking_error, std::abs(e));
    stats_.sum_sq_tracking_error += e * e;
    ++stats_.tracking_samples;
  }
  // PD through the actuators; gravity, Coriolis and M*qdd_des as feed-forward
  // (qfrc_bias and qM are from the forward pass of the last step).
  std::fill(step_.acc.begin(), step_.acc.end(), 0.0);
  for (std::size_t j = 0; j < dof; ++j) {
    d_->ctrl[pos_act_[j]] = step_.q_des[j];
    d_->ctrl[vel_act_[j]] = step_.qd_des[j];
    step_.acc[arm_dof_[j]] = step_.qdd_des[j];
  }
  mj_mulM(m_, d_, step_.tau.data(), step_.acc.data());
  // The total torque at a joint, actuators + feed-forward, stays within its
  // URDF effort: the feed-forward gives way (docs/twin.md#control).
  for (std::size_t j = 0; j < dof; ++j) {
    const double effort = arm_effort_[j];
    // The servo's torque: position actuator, kv q̇_des, and the -kv q̇ that
    // the joint damping carries (the scene's joint damping is kv + friction).
    const double kv = m_->actuator_gainprm[mjNGAIN * vel_act_[j]];
    const double pd = actuator_force(pos_act_[j]) + actuator_force(vel_act_[j]) - kv * d_->qvel[arm_dof_[j]];
    const double feed_forward = d_->qfrc_bias[arm_dof_[j]] + step_.tau[arm_dof_[j]];
    const double clamped = std::clamp(feed_forward, -effort - pd, effort - pd);
    stats_.max_effort_demand = std::max(stats_.max_effort_demand, std::abs(pd + feed_forward) / effort);
    if (clamped != feed_forward) {
      ++stats_.effort_clamped_steps;
      if (stats_.first_effort_clamp_time < 0.0) stats_.first_effort_clamp_time = d_->time;
    }
    d_->qfrc_applied[arm_dof_[j]] = clamped;
  }
}

double Twin::actuator_force(int a) const {
  // What mj_step will compute from the state it starts in (mj_fwdActuation
  // for a fixed-gain, affine-bias actuator on a hinge with gear 1): the
  // position and velocity actuators are exactly that.
  const int joint = m_->actuator_trnid[2 * a];
  double ctrl = d_->ctrl[a];
  if (m_->actuator_ctrllimited[a]) ctrl = std::clamp(ctrl, m_->actuator_ctrlrange[2 * a], m_->actuator_ctrlrange[2 * a + 1]);
  const mjtNum* gain = m_->actuator_gainprm + mjNGAIN * a;
  const mjtNum* bias = m_->actuator_biasprm + mjNBIAS * a;
  const double force = gain[0] * ctrl + bias[0] + bias[1] * d_->qpos[m_->jnt_qposadr[joint]] +
                       bias[2] * d_->qvel[m_->jnt_dofadr[joint]];
  return m_->actuator_forcelimited[a]
             ? std::clamp(force, m_->actuator_forcerange[2 * a], m_->actuator_forcerange[2 * a + 1])
             : force;
}

std::optional<std::pair<TwinStatus, std::string>> Twin::step_and_check(const int* warn_before) {
  const auto w0 = std::chrono::steady_clock::now();
  mj_step(m_, d_);
  stats_.wall_physics += std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
  ++stats_.steps;
  stats_.sim_time = d_->time;
  ++times_.solver_steps;
  times_.solver_iterations += d_->solver_iter;
  if (d_->solver_iter >= m_->opt.iterations) ++times_.solver_steps_at_limit;
  const auto grew = [&](int w) { return d_->warning[w].number > warn_before[w]; };
  if (grew(mjWARN_CONTACTFULL) || grew(mjWARN_CNSTRFULL))
    return std::pair{TwinStatus::contact_full, std::string("the contact buffer is full (raise nconmax/njmax)")};
  if (grew(mjWARN_BADQACC) || grew(mjWARN_BADQPOS) || grew(mjWARN_BADQVEL))
    return std::pair{TwinStatus::unstable, std::string("the simulation went unstable (MuJoCo reset the state)")};
  for (int j = 0; j < m_->nq; ++j)
    if (!std::isfinite(d_->qpos[j])) return std::pair{TwinStatus::unstable, std::string("NaN in the joint positions")};
  for (const int a : bristle_hinge_qpos_) stats_.max_bristle_bend = std::max(stats_.max_bristle_bend, std::abs(d_->qpos[a]));
  return std::nullopt;
}

std::optional<std::string> Twin::gather_contacts() {
  TuftContacts& w = step_.contacts;
  w.clear(w.f_canvas.size());
  stats_.max_contacts = std::max(stats_.max_contacts, d_->ncon);
  const Eigen::Isometry3d X_CW = config_.layout.canvas.X_WC().inverse();
  for (int c = 0; c < d_->ncon; ++c) {
    const mjContact& con = d_->contact[c];
    int g = con.geom1, other = con.geom2;
    if (geom_bristle_[static_cast<std::size_t>(g)] < 0 && geom_arm_[static_cast<std::size_t>(g)] == 0 &&
        g != ferrule_geom_)
      std::swap(g, other);
    if (geom_arm_[static_cast<std::size_t>(g)] != 0 && (other == canvas_geom_ || other == table_geom_)) {
      const char* body = mj_id2name(m_, mjOBJ_BODY, m_->geom_bodyid[g]);
      return std::string(body ? body : "an arm link") + " touched the " + (other == canvas_geom_ ? "canvas" : "table");
    }
    if (g == ferrule_geom_) {
      if (other == canvas_geom_) ++stats_.ferrule_contacts;
      continue;
    }
    const int k = geom_bristle_[static_cast<std::size_t>(g)];
    if (k < 0) continue;
    const auto kk = static_cast<std::size_t>(k);
    if (other == canvas_geom_) {
      mjtNum f[6];
      mj_contactForce(m_, d_, c, f);
      const double fn = std::max<double>(f[0], 0.0);
      const Eigen::Vector2d p_C = (X_CW * Eigen::Vector3d(con.pos[0], con.pos[1], con.pos[2])).head<2>();
      w.touch_points.push_back(p_C);
      w.f_canvas[kk] += fn;
      w.p_canvas[kk] += fn * p_C;
      ++stats_.canvas_contacts;
    } else if (other == water_geom_) {
      w.in_water[kk] = 1;
      ++stats_.water_contacts;
    } else if (other == rag_geom_) {
      w.on_rag[kk] = 1;
      ++stats_.rag_contacts;
    } else if (geom_well_[static_cast<std::size_t>(other)] >= 0) {
      w.in_well[kk] = geom_well_[static_cast<std::size_t>(other)];
      ++stats_.well_contacts;
    }
  }
  return std::nullopt;
}

void Twin::deposit(double h, double pass_start, SegmentPaint& segment) {
  if (paint_thread_) {
    auto t = Clock::now();
    paint_thread_->push(step_.contacts, h, d_->time, pass_start);
    lap(t, times_.paint_handoff);
    return;
  }
  const double before = segment.seconds;
  deposition_.step(step_.contacts, h, d_->time, pass_start, segment);
  times_.paint += segment.seconds - before;
}

void Twin::settle_paint(SegmentPaint& segment) {
  if (!paint_thread_) return;
  auto t = Clock::now();
  const double before = segment.seconds;
  // The thread's sums run over the whole segment, so that they add up in
  // the steps' order, as in line.
  segment = paint_thread_->settle();
  lap(t, times_.paint_handoff);
  times_.paint_thread += segment.seconds - before;
}

TwinRunResult Twin::run(const TwinTrajectory& traj, std::size_t first, std::size_t last, double t0,
                        const TwinCallbacks& cb) {
  if (config_.paint_thread && !paint_thread_)
    paint_thread_ = std::make_unique<PaintThread>(deposition_);
  try {
    return run_segments(traj, first, last, t0, cb);
  } catch (...) {
    // Whoever catches this may read the paint: no step may still be applying.
    // A paint failure is the lesser news here.
    try {
      if (paint_thread_) paint_thread_->settle();
    } catch (...) {
    }
    throw;
  }
}

TwinRunResult Twin::run_segments(const TwinTrajectory& traj, std::size_t first, std::size_t last, double t0,
                                 const TwinCallbacks& cb) {
  if (traj.dof != static_cast<int>(arm_qpos_.size()))
    throw std::invalid_argument("Twin::run: the trajectory has " + std::to_string(traj.dof) + " DoFs, the arm " +
                                std::to_string(arm_qpos_.size()));
  last = std::min(last, traj.segments.size());
  const double h = m_->opt.timestep;
  // Video frames are due at the multiples of their period, counted like the
  // samples. A step at time t has shown every multiple up to t (within 1e-9 s),
  // so a run that starts where the last one stopped starts at the next one;
  // only before the first step is the multiple at t itself still due. (Taking
  // the next multiple from t alone showed a frame twice when a segment ended
  // on a multiple.)
  long next_frame = 0;
  if (cb.video_period > 0)
    next_frame = stats_.steps == 0 ? std::lround(std::ceil(d_->time / cb.video_period - 1e-9))
                                   : std::lround(std::floor((d_->time + 1e-9) / cb.video_period)) + 1;
  // Samples are due at the multiples of their period after now; counted, so that their times do not drift.
  long next_sample = cb.sample_period > 0 ? std::lround(std::floor((d_->time + 1e-9) / cb.sample_period)) + 1 : 0;
  int warn_before[mjNWARNING];
  for (int w = 0; w < mjNWARNING; ++w) warn_before[w] = d_->warning[w].number;

  for (std::size_t si = first; si < last; ++si) {
    const TwinSegment& seg = traj.segments[si];
    const double seg_t1 = t0 + std::max<double>(static_cast<double>(seg.end) - 1.0, 0.0) * traj.dt;
    StrokeRecord rec;
    rec.stroke = seg.stroke;
    rec.t_start = d_->time;
    rec.load_before = load_.total_volume();
    SegmentPaint painted;
    if (paint_thread_) paint_thread_->restart();  // settled at the last segment's end
    auto fail = [&](TwinStatus status, const std::string& what) {
      settle_paint(painted);
      TwinRunResult r;
      r.status = status;
      r.segment = si;
      r.stroke = seg.stroke;
      std::ostringstream msg;
      if (seg.stroke >= 0) msg << "stroke " << seg.stroke << " (" << std::string(to_word(seg.kind)) << "): ";
      else msg << std::string(to_word(seg.kind)) << " segment " << si << ": ";
      msg << what << " at t = " << format_number(std::round(d_->time * 1000.0) / 1000.0) << " s";
      r.message = msg.str();
      return r;
    };
    // Paint left alone for the open time has dried (docs/twin.md#paint-transfer).
    // (The paint thread has settled at the last segment's end.)
    auto t_dry = Clock::now();
    paint_.dry(d_->time - config_.paint.open_time);
    lap(t_dry, times_.paint);
    while (d_->time < seg_t1 - 0.5 * h) {
      auto t = Clock::now();
      desired_state(traj, t0);
      track();
      lap(t, times_.control);
      if (const auto failure = step_and_check(warn_before)) return fail(failure->first, failure->second);
      lap(t, times_.physics);
      if (const auto arm = gather_contacts()) return fail(TwinStatus::arm_contact, *arm);
      lap(t, times_.contacts);
      deposit(h, rec.t_start, painted);
      if (cb.video_period > 0 && video_pipeline_ && d_->time + 1e-9 >= next_frame * cb.video_period) {
        settle_paint(painted);  // the frame shows the paint and the tips' load
        submit_video_frame(cb);
        ++next_frame;
      }
      if (cb.sample_period > 0 && cb.sample && d_->time + 1e-9 >= next_sample * cb.sample_period) {
        if (cb.sample_reads_paint) settle_paint(painted);
        cb.sample(d_->time);
        ++next_sample;
      }
    }
    settle_paint(painted);
    rec.contact_steps = painted.contact_steps;
    rec.max_force = painted.max_force;
    rec.deposited = painted.deposited;
    rec.picked_up = painted.picked_up;
    if (seg.kind == SegmentKind::stroke && rec.contact_steps == 0)
      return fail(TwinStatus::no_contact, "the brush never touched the canvas");
    rec.t_end = d_->time;
    rec.load_after = load_.total_volume();
    if (seg.kind == SegmentKind::stroke) stats_.strokes.push_back(rec);
    if (cb.segment_done) cb.segment_done(si);
  }
  TwinRunResult ok;
  ok.segment = last;
  return ok;
}

void Twin::upload_paint() {
  auto t = Clock::now();
  const TexelRect dirty = paint_.take_dirty();
  if (dirty.empty()) return;
  const auto& bytes = paint_.shown_rgb8();
  const int adr = m_->tex_adr[paint_tex_];
  // The buffer's rows run like an image's (row 0 = the canvas's top edge,
  // y = height), and so do the texture's rows as MuJoCo maps them onto the
  // canvas face: copied as they are. (Flipping them mirrored the canvas in
  // the renders: a straight-down photo then showed mirrored markers.)
  // Only the changed rows' span: most steps touch a few texels.
  const std::size_t row = 3 * static_cast<std::size_t>(paint_.width());
  const std::size_t first = row * dirty.v0 + 3 * static_cast<std::size_t>(dirty.u0);
  const std::size_t span = row * (dirty.v1 - dirty.v0 - 1) + 3 * static_cast<std::size_t>(dirty.u1 - dirty.u0);
  std::memcpy(m_->tex_rgb + adr + first, bytes.data() + first, span);
  for (RenderView* v : {&photo_view_, &video_view_}) v->texture_stale = unite(v->texture_stale, dirty);
  video_stale_ = unite(video_stale_, dirty);
  lap(t, times_.texture_copy);
}

TwinStageTimes Twin::stage_times() const {
  TwinStageTimes t = times_;
  if (video_view_.renderer) t.video = video_view_.renderer->times();
  if (photo_view_.renderer) t.photo = photo_view_.renderer->times();
  if (video_pipeline_) t.video += video_pipeline_->times();
  return t;
}

Twin::ContextVisual Twin::photo_visual() const {
  const int h = static_cast<int>(std::lround(config_.photo_width * config_.layout.canvas.size.height /
                                             config_.layout.canvas.size.width));
  return {config_.photo_width, h, m_->vis.quality.offsamples, m_->vis.quality.numslices, m_->vis.quality.numstacks};
}

Twin::ContextVisual Twin::video_visual() const {
  const SceneOptions& s = config_.scene;
  return {config_.video_width, config_.video_height, s.video_multisamples, s.video_slices, s.video_stacks};
}

template <class Make>
auto Twin::with_context_visual(const ContextVisual& v, Make&& make) {
  // mjr_makeContext sizes the buffer, its anti-aliasing and the capsules'
  // display lists from the model's <visual>: one context each for the photos
  // and the video (docs/twin.md#video).
  const mjVisual saved = m_->vis;
  m_->vis.global.offwidth = v.width;
  m_->vis.global.offheight = v.height;
  m_->vis.quality.offsamples = v.samples;
  m_->vis.quality.numslices = v.slices;
  m_->vis.quality.numstacks = v.stacks;
  try {
    auto made = make();
    m_->vis = saved;
    return made;
  } catch (...) {
    m_->vis = saved;
    throw;
  }
}

OffscreenRenderer& Twin::renderer(RenderView& view, const ContextVisual& v) {
  upload_paint();
  if (!view.renderer) {
    view.renderer = with_context_visual(v, [&] { return std::make_unique<OffscreenRenderer>(m_); });
    view.texture_stale = {};  // the context was made from the texture as it is now
  }
  if (!view.texture_stale.empty()) {
    const TexelRect& r = view.texture_stale;
    view.renderer->upload_texture_region(m_, paint_tex_, r.u0, r.v0, r.u1, r.v1);
    view.texture_stale = {};
  }
  return *view.renderer;
}

void Twin::set_bristle_colors() {
  // The tips show the color they carry (white when clean).
  for (int k = 0; k < sim_brush_.bristle_count; ++k) {
    const BristleLoad& b = load_.bristle(k);
    const double fill = std::clamp(b.volume / std::max(load_.capacity_per_bristle(), 1e-30), 0.0, 1.0);
    const Rgb paint = rgb_from_ks(b.ks);
    const Rgb base{0.85, 0.75, 0.55};
    float* rgba = m_->geom_rgba + 4 * tip_geoms_[static_cast<std::size_t>(k)];
    for (int c = 0; c < 3; ++c) rgba[c] = static_cast<float>((1 - fill) * base[c] + fill * paint[c]);
  }
}

RgbFrame Twin::render_overview() {
  set_bristle_colors();
  OffscreenRenderer& r = renderer(video_view_, video_visual());
  RgbFrame f;
  r.render(m_, d_, overview_cam_, f, config_.video_width, config_.video_height);
  if (config_.video_inset_width > 0) {
    const CanvasSize& cs = config_.layout.canvas.size;
    const FrameBox box = top_right_inset(f.width, f.height, config_.video_inset_width, cs.width / cs.height);
    render_top(r, inset_, box.width, box.height, true);
    draw_inset(f, inset_, box);
  }
  return f;
}

std::vector<double> Twin::arm_positions() const {
  std::vector<double> q(arm_qpos_.size());
  for (std::size_t j = 0; j < q.size(); ++j) q[j] = d_->qpos[arm_qpos_[j]];
  return q;
}

template <class Draw>
void Twin::with_top_view_groups(bool show_brush, Draw&& draw) {
  // Geom group 5 is not drawn: the arm always (it would cover the canvas), the brush in photos.
  const std::vector<unsigned char> saved(m_->geom_group, m_->geom_group + m_->ngeom);
  for (int g = 0; g < m_->ngeom; ++g) {
    const bool brush = geom_bristle_[static_cast<std::size_t>(g)] >= 0 || g == ferrule_geom_;
    if (geom_arm_[static_cast<std::size_t>(g)] || (brush && !show_brush)) m_->geom_group[g] = 5;
  }
  draw();
  for (int g = 0; g < m_->ngeom; ++g) m_->geom_group[g] = static_cast<int>(saved[static_cast<std::size_t>(g)]);
}

void Twin::render_top(OffscreenRenderer& r, RgbFrame& frame, int width, int height, bool show_brush) {
  with_top_view_groups(show_brush, [&] { r.render(m_, d_, top_cam_, frame, width, height); });
}

void Twin::start_video(std::function<void(const RgbFrame& frame)> sink) {
  video_pipeline_.reset();
  // The photo context first: contexts are made one at a time, never while
  // the video thread draws (MuJoCo loads its GL entry points as it makes one).
  renderer(photo_view_, photo_visual());
  upload_paint();  // the video context is made from the texture as it is now
  video_stale_ = {};
  VideoLayout layout;
  layout.width = config_.video_width;
  layout.height = config_.video_height;
  layout.paint_texture = paint_tex_;
  if (config_.video_inset_width > 0) {
    const CanvasSize& cs = config_.layout.canvas.size;
    layout.inset = top_right_inset(layout.width, layout.height, config_.video_inset_width, cs.width / cs.height);
  }
  video_pipeline_ =
      with_context_visual(video_visual(), [&] { return std::make_unique<VideoPipeline>(m_, layout, std::move(sink)); });
}

void Twin::finish_video() {
  if (video_pipeline_) video_pipeline_->drain();
}

void Twin::stop_video() { video_pipeline_.reset(); }

void Twin::submit_video_frame(const TwinCallbacks& cb) {
  auto t0 = Clock::now();
  VideoFrameJob& job = video_pipeline_->next_job();
  lap(t0, times_.video_wait);
  set_bristle_colors();
  upload_paint();
  // The texels changed since the last frame, packed row by row.
  job.texels = video_stale_;
  video_stale_ = {};
  const TexelRect& t = job.texels;
  if (!t.empty()) {
    const std::size_t width = static_cast<std::size_t>(t.u1 - t.u0);
    const unsigned char* tex = m_->tex_rgb + m_->tex_adr[paint_tex_];
    job.texel_rgb.resize(3 * width * static_cast<std::size_t>(t.v1 - t.v0));
    for (int v = t.v0; v < t.v1; ++v)
      std::memcpy(job.texel_rgb.data() + 3 * width * static_cast<std::size_t>(v - t.v0),
                  tex + 3 * (static_cast<std::size_t>(v) * paint_.width() + t.u0), 3 * width);
  }
  update_scene(m_, d_, overview_cam_, job.overview);
  if (config_.video_inset_width > 0)
    with_top_view_groups(true, [&] { update_scene(m_, d_, top_cam_, job.inset); });
  job.caption = cb.video_caption ? cb.video_caption() : std::vector<std::string>{};
  video_pipeline_->submit();
  lap(t0, times_.video_scene);
}

RgbFrame Twin::photograph_top() {
  const ContextVisual v = photo_visual();
  // The photo shows the canvas, not the arm and brush above it.
  RgbFrame f;
  render_top(renderer(photo_view_, v), f, v.width, v.height, false);
  return f;
}

}  // namespace sfrida::sim

namespace sfrida::sim {

TwinConfig make_twin_config(const std::filesystem::path& models_dir, const std::string& robot,
                            const std::filesystem::path& brush_file, const std::string& brush_name,
                            const std::vector<Rgb>& well_colors, const std::filesystem::path& scene_file) {
  TwinConfig c;
  c.robot = load_robot_model(robot_urdf_path(models_dir, robot));
  c.brush = brush_file.empty() ? load_brush(models_dir, brush_name) : read_brush_spec(brush_file);
  attach_brush(c.robot, c.brush);
  const std::filesystem::path scene = scene_file.empty() ? models_dir / "scene.json" : scene_file;
  if (!scene_file.empty() || std::filesystem::exists(scene)) {
    c.layout = read_scene_layout(scene);
  } else {
    // No scene file: a row of 12 wells and the cleaning station beside the canvas.
    for (int i = 0; i < 12; ++i)
      c.layout.palette.wells.emplace_back(0.33 + 0.026 * (i % 6), 0.15 + 0.03 * (i / 6), 0.015);
  }
  c.well_colors = well_colors;
  if (c.well_colors.size() > c.layout.palette.wells.size()) c.well_colors.resize(c.layout.palette.wells.size());
  const auto it = c.layout.home.find(robot);
  if (it != c.layout.home.end()) {
    c.home = it->second;
  } else {
    // Home: the brush 10 cm over the canvas centre, pointing down.
    IkSolver ik(c.robot);
    JointVector seed = JointVector::Zero(c.robot.dof());
    if (c.robot.dof() >= 6) {
      seed[1] = 0.3;
      seed[3] = c.robot.dof() == 7 ? 0.8 : -0.8;
    }
    const IkResult r = ik.solve_axis(c.layout.canvas.center_W() + c.layout.canvas.normal_W() * 0.1,
                                     -c.layout.canvas.normal_W(), seed);
    if (!r.ok()) throw InputError("scene", "home", "no home configuration and none found over the canvas");
    c.home.assign(r.q.data(), r.q.data() + r.q.size());
  }
  return c;
}

}  // namespace sfrida::sim
