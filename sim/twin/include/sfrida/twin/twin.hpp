#pragma once
/// The MuJoCo twin: the xArm with the compliant brush over the canvas, its
/// tracking controller, contact-driven paint and off-screen cameras. A library
/// class so that execution, calibration (photograph after each batch) and
/// tests share one implementation (docs/twin.md).
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "sfrida/core/color.hpp"
#include "sfrida/core/image.hpp"
#include "sfrida/robot/brush_spec.hpp"
#include "sfrida/capture/markers.hpp"
#include "sfrida/render/offscreen_renderer.hpp"
#include "sfrida/twin/checkpoint.hpp"
#include "sfrida/twin/contact_patch.hpp"
#include "sfrida/twin/paint_buffer.hpp"
#include "sfrida/twin/paint_deposition.hpp"
#include "sfrida/twin/paint_load.hpp"
#include "sfrida/robot/robot_model.hpp"
#include "sfrida/twin/scene_builder.hpp"
#include "sfrida/robot/scene_layout.hpp"
#include "sfrida/motion/twin_trajectory.hpp"

struct mjModel_;
struct mjData_;

namespace sfrida::sim {

class VideoPipeline;  // src/video_pipeline.hpp
class PaintThread;    // paint_thread.hpp

/// Physics budget of the twin's tuft: the spec's chains are replaced by an
/// equivalent tuft of at most this many chains and segments (same tip
/// compliance: joint stiffness scaled by segments and chain count).
struct TuftBudget {
  int max_bristles{16};
  int max_segments{3};
};

/// The spec as the twin simulates it (see TuftBudget).
BrushSpec simulated_brush(const BrushSpec& spec, const TuftBudget& budget);

/// Everything a twin is built from.
struct TwinConfig {
  RobotModel robot;               ///< with the brush attached (attach_brush)
  BrushSpec brush;                ///< the spec (before the budget)
  SceneLayout layout;
  std::vector<Rgb> well_colors;   ///< the plan's palette in well order
  std::vector<double> home;       ///< initial arm configuration [rad]
  SceneOptions scene{.timestep = 0.002, .integrator = "Euler", .solver_iterations = 12};
  PaintParams paint{};
  TuftBudget budget{};
  int video_width{1280}, video_height{720};  ///< overview frames [px] (even)
  /// The top camera's view of the canvas (the brush shown, the arm not) as an
  /// inset in the overview frames' top-right corner, this wide [px]; 0: none.
  int video_inset_width{400};
  int photo_width{800};                     ///< top photo width [px]; height from the canvas aspect
  /// Apply each step's paint on a thread beside the physics (the same bits
  /// as in line; docs/performance.md#the-painting-run).
  bool paint_thread{true};
  /// ArUco markers printed at the canvas corners, under the paint (the
  /// canvas's texture shows them, canvas.png does not); nullopt: plain white.
  std::optional<MarkerLayout> canvas_markers{MarkerLayout{}};
};

/// Outcome of running segments. Never thrown from the step loop.
enum class TwinStatus {
  ok,
  arm_contact,    ///< a link of the arm touched the canvas or the table
  no_contact,     ///< a stroke segment in which no bristle touched the canvas
  unstable,       ///< NaN, or MuJoCo reset the state (bad qacc)
  contact_full,   ///< mjWARN_CONTACTFULL / mjWARN_CNSTRFULL: the buffers are too small
};
std::string_view to_word(TwinStatus status);

/// Per stroke segment.
struct StrokeRecord {
  int stroke{-1};
  double t_start{}, t_end{};     ///< sim time [s]
  long contact_steps{};          ///< steps with at least one bristle on the canvas
  double max_force{};            ///< largest total normal force on the canvas [N]
  double deposited{};            ///< paint volume put on the canvas [coat·m²]
  double picked_up{};            ///< wet paint taken back from the canvas [coat·m²]
  double load_before{}, load_after{};  ///< brush load [coat·m²]
};

/// Accumulated figures of a run (also saved in checkpoints).
struct TwinStats {
  long steps{};
  double sim_time{};               ///< [s]
  double wall_physics{};           ///< wall time inside mj_step [s]
  double max_tracking_error{};     ///< max over joints and steps of |q - q_des| [rad]
  double sum_sq_tracking_error{};  ///< for the RMS
  long tracking_samples{};
  long canvas_contacts{}, well_contacts{}, water_contacts{}, rag_contacts{}, ferrule_contacts{};
  int max_contacts{};              ///< largest ncon in one step
  /// The joint torque limits (docs/twin.md#control): joint-steps at which the
  /// feed-forward was clamped so that actuators + feed-forward stay within
  /// the URDF effort, the sim time of the first (-1: never), and the largest
  /// demanded |total| / effort before the clamp.
  long effort_clamped_steps{};
  double first_effort_clamp_time{-1.0};
  double max_effort_demand{};
  double max_bristle_bend{};       ///< largest |angle| of a bristle hinge in any step [rad]
  std::vector<StrokeRecord> strokes;
  double rms_tracking_error() const;
};

/// Wall time of each stage of the twin's runs in this process [s]
/// (docs/performance.md#the-painting-run). Not in checkpoints: a resumed
/// run counts from its resume.
struct TwinStageTimes {
  double physics{};       ///< mj_step
  double control{};       ///< the desired state and the tracking torques
  double contacts{};      ///< sorting the contacts, the arm-contact check
  double paint{};         ///< drying, and the steps' paint (contact patch, transfer) when in line (simulation thread)
  double paint_thread{};  ///< the steps' paint on the paint thread (TwinConfig::paint_thread)
  double paint_handoff{}; ///< the simulation queuing steps for the paint thread, waiting for it, applying those it had not taken
  double texture_copy{};  ///< the paint buffer into the model's texture
  double video_wait{};    ///< the simulation waiting for the video thread to free a frame
  double video_scene{};   ///< filling a frame's scenes and texels (simulation thread)
  RenderTimes video, photo;  ///< the video's and the photos' upload, draw and read-back (video: on its thread)
  /// mj_step's Newton solver, beside `physics` (counts, not times): steps,
  /// iterations summed over them, and steps that used every iteration of
  /// <option iterations> (its tolerance not reached).
  long solver_steps{}, solver_iterations{}, solver_steps_at_limit{};
};

/// The result of run(): status, and where it stopped.
struct TwinRunResult {
  TwinStatus status{TwinStatus::ok};
  std::size_t segment{};  ///< first segment not completed (== end when ok)
  int stroke{-1};         ///< stroke index of the failing segment (-1: none)
  std::string message;    ///< e.g. "stroke 12: link5 touched the canvas at t = 3.2 s"
};

/// Called after each completed segment (index) and for each video frame due.
/// segment_done and video_caption see the paint settled: they may read it.
struct TwinCallbacks {
  std::function<void(std::size_t segment)> segment_done;
  /// Sim seconds between video frames (0: no frames). Frames go to the sink
  /// given to Twin::start_video; none are made before it.
  double video_period{0.0};
  /// The caption of a frame due now (on the simulation thread; empty: none).
  std::function<std::vector<std::string>()> video_caption;
  /// Called every sample_period sim seconds (at multiples of it), with the
  /// sim time [s], e.g. to record arm_positions() (joints.csv). It may read
  /// the paint or the brush load (paint(), brush_load(), a render) only with
  /// `sample_reads_paint`: the paint thread may be applying steps meanwhile.
  std::function<void(double t)> sample;
  double sample_period{0.0};  ///< [s] (0: no samples)
  bool sample_reads_paint{false};  ///< settle the paint before each sample
};

class Twin {
 public:
  /// Builds the scene (MJCF), compiles it, creates the paint buffer and the
  /// renderer. Throws InputError / RuntimeFailure on a bad description.
  explicit Twin(TwinConfig config);
  ~Twin();
  Twin(const Twin&) = delete;
  Twin& operator=(const Twin&) = delete;

  const std::string& scene_xml() const { return xml_; }
  const TwinConfig& config() const { return config_; }
  const BrushSpec& simulated_brush() const { return sim_brush_; }

  /// Puts the arm at q (size dof), at rest, bristles straight (time unchanged).
  /// Throws std::invalid_argument when q has the wrong size.
  void set_arm(const std::vector<double>& q);
  /// Executes segments [first, last) of `traj`, from the current state. The
  /// trajectory's time origin is sim time `t0` (so resumed runs line up).
  /// Throws std::invalid_argument when the trajectory's DoFs are not the arm's.
  TwinRunResult run(const TwinTrajectory& traj, std::size_t first, std::size_t last, double t0,
                    const TwinCallbacks& callbacks = {});

  PaintBuffer& paint() { return paint_; }
  const BrushLoad& brush_load() const { return load_; }
  BrushLoad& brush_load() { return load_; }
  const TwinStats& stats() const { return stats_; }
  /// Where the wall time of this process's runs went.
  TwinStageTimes stage_times() const;

  /// The paint buffer as an image (canvas.png): exact texels, no camera.
  Image canvas_image() { return paint_.image(); }
  /// A photo by the top camera (arm and brush hidden), photo_width wide.
  RgbFrame photograph_top();
  /// A frame of the overview camera at video size, with the top view inset
  /// (video_inset_width).
  RgbFrame render_overview();
  /// Starts the video: from now on run() makes a frame every video_period
  /// of its callbacks, drawn on a thread of its own while the simulation goes
  /// on, with the same bytes as render_overview() plus the caption; `sink`
  /// gets them in order, on that thread.
  void start_video(std::function<void(const RgbFrame& frame)> sink);
  /// Waits until every frame made so far reached the sink; rethrows what
  /// drawing or the sink threw.
  void finish_video();
  /// Abandons the frames not yet drawn and stops the video thread.
  void stop_video();
  /// The arm's joint positions now [rad], in the robot's joint order.
  std::vector<double> arm_positions() const;

  /// Writes what resuming needs (integration state, paint, loads, stats) and
  /// the caller's `extra` text to `path` atomically (checkpoint.hpp).
  void save_checkpoint(const std::filesystem::path& path, const std::string& extra) const;
  /// What save_checkpoint writes, before it is encoded (compressed): taken
  /// now, so that encode_checkpoint and the write can run on another thread.
  CheckpointFile checkpoint(const std::string& extra) const;
  /// Restores a checkpoint written by a twin of the same scene; returns `extra`.
  /// `accept` sees `extra` first and may refuse it by throwing. Throws
  /// InputError naming the file when it is corrupt or from another scene;
  /// a refused or corrupt checkpoint changes nothing.
  std::string load_checkpoint(const std::filesystem::path& path,
                              const std::function<void(const std::string& extra)>& accept = {});

 private:
  /// What a GL context is made with (mjr_makeContext reads it from the
  /// model's <visual>): its buffer, anti-aliasing and capsule tessellation.
  struct ContextVisual {
    int width{}, height{}, samples{}, slices{}, stacks{};
  };
  struct RenderView {
    std::unique_ptr<OffscreenRenderer> renderer;
    TexelRect texture_stale{};  // the texels of the paint texture changed since its last upload
  };
  /// Buffers of one step, sized once (the contact patch's outline is still
  /// built anew in each step that has contacts).
  struct StepWorkspace {
    std::vector<double> q_des, qd_des, qdd_des;  // per arm joint
    std::vector<double> acc, tau;                // per DoF of the model
    TuftContacts contacts;                       // the tuft's, gathered after each step
    void resize(std::size_t dof, std::size_t nv, std::size_t bristles) {
      q_des.assign(dof, 0.0);
      qd_des.assign(dof, 0.0);
      qdd_des.assign(dof, 0.0);
      acc.assign(nv, 0.0);
      tau.assign(nv, 0.0);
      contacts.clear(bristles);
    }
  };
  std::string checkpoint_state() const;                  // checkpoint.cpp
  std::size_t checkpoint_state_size(std::size_t stroke_records) const;  // checkpoint.cpp
  void restore_checkpoint_state(std::string_view state);  // checkpoint.cpp
  void desired_state(const TwinTrajectory& traj, double t0);
  void track();
  double actuator_force(int actuator) const;  // the force mj_step will give actuator `actuator` now [N m]
  std::optional<std::pair<TwinStatus, std::string>> step_and_check(const int* warn_before);
  std::optional<std::string> gather_contacts();  ///< the failure when an arm link touched
  /// This step's paint: queued for the paint thread, or applied in line.
  void deposit(double h, double pass_start, SegmentPaint& segment);
  /// Applies the paint thread's queued steps; `segment` becomes the thread's
  /// sums over the segment so far (in line: nothing to do).
  void settle_paint(SegmentPaint& segment);
  TwinRunResult run_segments(const TwinTrajectory& traj, std::size_t first, std::size_t last, double t0,
                             const TwinCallbacks& cb);
  void classify_geoms();
  void upload_paint();
  void submit_video_frame(const TwinCallbacks& cb);
  /// The top camera's geom groups: the arm hidden, and the brush too unless
  /// `show_brush`; restored when `draw` returns.
  template <class Draw>
  void with_top_view_groups(bool show_brush, Draw&& draw);
  void set_bristle_colors();
  ContextVisual photo_visual() const;  ///< the photos: <visual>'s anti-aliasing and tessellation
  ContextVisual video_visual() const;  ///< the video frames: SceneOptions' video_* fields
  /// `make()` with the model's <visual> set to `v`, restored afterwards (also when it throws).
  template <class Make>
  auto with_context_visual(const ContextVisual& v, Make&& make);
  /// `view`'s renderer (made with `v` on first use), with the paint texture up to date.
  OffscreenRenderer& renderer(RenderView& view, const ContextVisual& v);
  /// The top camera at width x height; the arm hidden, and the brush too unless `show_brush`.
  void render_top(OffscreenRenderer& r, RgbFrame& frame, int width, int height, bool show_brush);

  TwinConfig config_;
  BrushSpec sim_brush_;
  std::string xml_;
  mjModel_* m_{nullptr};
  mjData_* d_{nullptr};
  PaintBuffer paint_;
  BrushLoad load_;
  TwinStats stats_;
  TwinStageTimes times_;  // without the renderers' (they keep their own)
  // The photos and the video render through a context each (their buffer
  // sizes and anti-aliasing differ), made on first use.
  RenderView photo_view_, video_view_;
  RgbFrame inset_;  // the top view of the video frames, reused
  std::unique_ptr<VideoPipeline> video_pipeline_;
  TexelRect video_stale_{};  // paint texels changed since the last frame handed to the pipeline
  // geom id -> role
  std::vector<int> geom_bristle_;   // bristle index or -1
  std::vector<int> geom_well_;      // well index or -1
  std::vector<char> geom_arm_;      // 1 for arm links
  std::vector<int> tip_geoms_;      // per bristle: its last segment (colored by its load)
  int canvas_geom_{-1}, table_geom_{-1}, water_geom_{-1}, rag_geom_{-1}, ferrule_geom_{-1};
  int overview_cam_{-1}, top_cam_{-1}, paint_tex_{-1};
  std::vector<int> arm_qpos_, arm_dof_, pos_act_, vel_act_;
  std::vector<double> arm_effort_;             // per arm joint: the URDF torque limit [N m]
  std::vector<int> bristle_hinge_qpos_;        // qpos address of every bristle hinge
  StepWorkspace step_;
  PaintDeposition deposition_;  // changes paint_ and load_
  // Declared last, so destroyed first: it holds deposition_ (made at the first run).
  std::unique_ptr<PaintThread> paint_thread_;
};

}  // namespace sfrida::sim

namespace sfrida::sim {

/// The standard twin set-up from the models folder: models/<robot>.urdf with
/// the brush attached, the brush spec (`brush_file` or models/brushes/<plan
/// brush>.json), the scene (`scene_file`, or models/scene.json and the
/// built-in SceneLayout defaults when that is absent), and the plan's
/// palette in the wells.
TwinConfig make_twin_config(const std::filesystem::path& models_dir, const std::string& robot,
                            const std::filesystem::path& brush_file, const std::string& brush_name,
                            const std::vector<Rgb>& well_colors, const std::filesystem::path& scene_file = {});

}  // namespace sfrida::sim
