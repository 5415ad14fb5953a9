#include "sfrida/objective/objective.hpp"

#include <algorithm>
#include <string>
#include <typeinfo>

namespace sfrida::planner {

double ObjectiveTerm::stroke_loss(std::span<const Stroke>, double, std::span<StrokeGradient>) const { return 0.0; }

std::unique_ptr<TermWorkspace> ObjectiveTerm::make_workspace() const { return nullptr; }

double ObjectiveTerm::image_loss_once(const Image& painting, double scale, std::span<double> grad_image) const {
  const std::unique_ptr<TermWorkspace> workspace = make_workspace();
  return image_loss(painting, scale, grad_image, workspace.get());
}

void Objective::add(std::shared_ptr<const ObjectiveTerm> term, double weight, std::string input) {
  require_in_range(weight, ObjectiveLimits::weight, "objective", term->name() + " weight");
  entries_.push_back(Entry{std::move(term), weight, std::move(input)});
}

ObjectiveWorkspace Objective::make_workspace(int threads) const {
  ObjectiveWorkspace workspace;
  const auto pool = threads == 1 ? nullptr : std::make_shared<ThreadPool>(threads);
  for (const auto& e : entries_) {
    std::shared_ptr<TermWorkspace> made = e.term->make_workspace();
    if (made && made->shareable())
      for (const auto& earlier : workspace.terms)
        if (earlier && typeid(*earlier) == typeid(*made)) made = earlier;
    if (made) {
      made->set_pool(pool);
      made->set_deferred_gradients(true);  // evaluate() calls finish()
    }
    workspace.terms.push_back(std::move(made));
  }
  return workspace;
}

double Objective::evaluate(const Image& painting, std::span<const Stroke> strokes, std::span<double> grad_image,
                           std::span<StrokeGradient> grad_strokes, ObjectiveWorkspace& workspace,
                           std::vector<double>* per_term) const {
  if (workspace.terms.size() != entries_.size())
    throw std::logic_error("Objective::evaluate: the workspace has " + std::to_string(workspace.terms.size()) +
                           " terms, the objective " + std::to_string(entries_.size()) +
                           " (make it again after add())");
  std::fill(grad_image.begin(), grad_image.end(), 0.0);
  std::fill(grad_strokes.begin(), grad_strokes.end(), StrokeGradient{});
  if (per_term) per_term->assign(entries_.size(), 0.0);
  for (const auto& w : workspace.terms)
    if (w) w->begin_evaluation(painting);
  double total = 0.0;
  for (std::size_t i = 0; i < entries_.size(); ++i) {
    const auto& e = entries_[i];
    const double loss = e.term->image_loss(painting, e.weight, grad_image, workspace.terms[i].get()) +
                        e.term->stroke_loss(strokes, e.weight, grad_strokes);
    if (per_term) (*per_term)[i] = loss;
    total += e.weight * loss;
  }
  // A shared workspace is met once per term; after its first finish() nothing is pending.
  for (const auto& w : workspace.terms)
    if (w) w->finish(grad_image);
  return total;
}

}  // namespace sfrida::planner
