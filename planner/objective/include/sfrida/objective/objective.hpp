#pragma once
/// The planner's objective: weighted terms summed, w_a L_{NS|S} + sum w_i l_i
/// (the paper's equation). Each term gives its loss and adds its gradient
/// with respect to the image (and, optionally, to the strokes).
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "sfrida/core/image.hpp"
#include "sfrida/core/range.hpp"
#include "sfrida/core/thread_pool.hpp"
#include "sfrida/stroke/render.hpp"
#include "sfrida/stroke/stroke.hpp"

namespace sfrida::planner {

/// What a term keeps from one evaluation to the next: its work buffers and
/// the forward pass its backward pass reads (docs/architecture.md#workspaces).
/// A term makes its own (ObjectiveTerm::make_workspace) and whoever evaluates
/// owns it and hands it back on every call, one per thread that evaluates:
/// the terms themselves hold no mutable state and can be shared, as a
/// RobotModel is shared and each caller keeps its KinematicsData.
class TermWorkspace {
 public:
  virtual ~TermWorkspace() = default;
  /// True when one workspace of this type may serve several terms of an
  /// objective, so that what they compute alike is computed once per
  /// painting (Objective::make_workspace then makes one for all of them).
  /// Such a workspace keys every cache by its inputs. Default: false.
  virtual bool shareable() const { return false; }

  /// Workers a term may split its work over (null: the calling thread only);
  /// Objective::make_workspace sets it. A term's results never depend on it.
  ThreadPool* pool() const { return pool_.get(); }
  void set_pool(std::shared_ptr<ThreadPool> pool) { pool_ = std::move(pool); }

  /// Objective::make_workspace turns this on for the workspaces it makes:
  /// the terms may then gather their image gradients in the workspace's own
  /// space and leave them to finish(), which Objective::evaluate calls once
  /// after every term (one spread for several terms instead of one each).
  /// Off, image_loss adds its whole gradient itself, as its contract says.
  virtual void set_deferred_gradients(bool /*on*/) {}
  /// Adds what the terms left gathered into `grad_image`; a no-op when
  /// nothing is pending (the default). Objective::evaluate calls it once
  /// after every term, which also ends the evaluation begun below.
  virtual void finish(std::span<double> /*grad_image*/) {}
  /// Objective::evaluate calls this before its terms: until finish(), every
  /// term sees the same `painting`, unchanged, so a workspace that derives
  /// something from it may compute it once without comparing the pixels.
  /// Default: nothing to do.
  virtual void begin_evaluation(const Image& /*painting*/) {}

 private:
  std::shared_ptr<ThreadPool> pool_;
};

/// One term of the objective. Implementations: image targets (L2,
/// multi-scale structure), stroke regularisers, and the guidance terms
/// (sound, speech, emotion, text, sketch, style).
class ObjectiveTerm {
 public:
  virtual ~ObjectiveTerm() = default;
  /// Short stable name, used in report.json (e.g. "target_l2").
  virtual std::string name() const = 0;
  /// A fresh workspace for image_loss; nullptr (the default) when the term needs none.
  virtual std::unique_ptr<TermWorkspace> make_workspace() const;
  /// Unweighted loss of `painting`; adds `scale` * d(loss)/d(image) into
  /// `grad_image` (layout of Image::rgb). `workspace` is one that this
  /// term's make_workspace() made (null when it makes none); its contents
  /// before the call do not change the result.
  virtual double image_loss(const Image& painting, double scale, std::span<double> grad_image,
                            TermWorkspace* workspace) const = 0;
  /// image_loss with a workspace made for this one call (tests, one-off evaluations).
  double image_loss_once(const Image& painting, double scale, std::span<double> grad_image) const;
  /// Unweighted loss on the strokes themselves; adds `scale` * d(loss)/d(stroke)
  /// into `grad_strokes`. Default: none.
  virtual double stroke_loss(std::span<const Stroke> strokes, double scale,
                             std::span<StrokeGradient> grad_strokes) const;
};

/// `workspace` as the type `W` a term made; throws std::logic_error naming
/// `term` when it is another (a caller mixed up the workspaces of two terms).
template <class W>
W& workspace_as(TermWorkspace* workspace, std::string_view term) {
  auto* typed = dynamic_cast<W*>(workspace);
  if (typed == nullptr)
    throw std::logic_error(std::string(term) + ": image_loss was given a workspace that this term did not make");
  return *typed;
}

/// The workspaces of an objective's terms, in entry order
/// (Objective::make_workspace); terms whose workspaces are shareable() and
/// of one type hold the same one.
struct ObjectiveWorkspace {
  std::vector<std::shared_ptr<TermWorkspace>> terms;
};

/// The range of a term's weight: Objective::add checks it, and the CLI checks
/// and documents its weight options (--w-target, --w-audio, ...) with it.
struct ObjectiveLimits {
  static constexpr Range weight{0.0, 1e6};
};

/// The weighted sum of terms.
class Objective {
 public:
  struct Entry {
    std::shared_ptr<const ObjectiveTerm> term;
    double weight{1.0};
    std::string input;  ///< what the term reads (file, word), for the record
  };

  /// Adds `term` with `weight`; throws InputError ("objective", "<name> weight
  /// = w") when the weight is outside ObjectiveLimits::weight.
  void add(std::shared_ptr<const ObjectiveTerm> term, double weight, std::string input = {});
  const std::vector<Entry>& entries() const { return entries_; }
  bool empty() const { return entries_.empty(); }

  /// The terms' workspaces, for evaluate(); make it again after add().
  /// `threads` (0: all hardware threads) is how many workers the terms that
  /// split their work (target_structure) may use; the results do not depend on it.
  ObjectiveWorkspace make_workspace(int threads = 1) const;

  /// Total weighted loss. `grad_image` (zeroed here) receives d(total)/d(image);
  /// `grad_strokes` (zeroed here) receives the stroke-space part.
  /// `workspace` is one that make_workspace() of this objective made (a
  /// std::logic_error otherwise). `per_term`, when given, receives each
  /// term's unweighted loss.
  double evaluate(const Image& painting, std::span<const Stroke> strokes, std::span<double> grad_image,
                  std::span<StrokeGradient> grad_strokes, ObjectiveWorkspace& workspace,
                  std::vector<double>* per_term = nullptr) const;

 private:
  std::vector<Entry> entries_;
};

}  // namespace sfrida::planner
