#include "sfrida/guidance/embedding.hpp"

#include <cmath>
#include <stdexcept>

namespace sfrida {
namespace {
constexpr double kTiny = 1e-12;
}

double cosine_similarity(std::span<const double> a, std::span<const double> b) {
  if (a.size() != b.size()) throw std::invalid_argument("cosine_similarity: size mismatch");
  double ab = 0.0, aa = 0.0, bb = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    ab += a[i] * b[i];
    aa += a[i] * a[i];
    bb += b[i] * b[i];
  }
  if (aa < kTiny || bb < kTiny) return 0.0;
  return ab / std::sqrt(aa * bb);
}

double cosine_loss(std::span<const double> a, std::span<const double> target, std::vector<double>* grad_a) {
  if (a.size() != target.size()) throw std::invalid_argument("cosine_loss: size mismatch");
  double ab = 0.0, aa = 0.0, bb = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    ab += a[i] * target[i];
    aa += a[i] * a[i];
    bb += target[i] * target[i];
  }
  if (grad_a) grad_a->assign(a.size(), 0.0);
  if (aa < kTiny || bb < kTiny) return 1.0;
  const double na = std::sqrt(aa), nb = std::sqrt(bb);
  const double c = ab / (na * nb);
  if (grad_a) {
    // d cos / d a = b / (|a||b|) - cos a / |a|^2
    for (std::size_t i = 0; i < a.size(); ++i) (*grad_a)[i] = -(target[i] / (na * nb) - c * a[i] / aa);
  }
  return 1.0 - c;
}

}  // namespace sfrida
