#pragma once
/// The paint a brush carries: one load per simulated bristle (volume and
/// Kubelka–Munk colour), and the rates of deposition, reloading and cleaning
/// (docs/twin.md, "Paint"). Volumes are in coat·m²: a volume V spread over an
/// area A gives V / A coats; one coat is `coat_thickness` of wet film.
#include <array>
#include <iosfwd>
#include <vector>

#include "sfrida/core/color.hpp"
#include "sfrida/twin/paint_mixing.hpp"

namespace sfrida::sim {

/// Parameters of the paint model (in-class defaults are the twin's defaults).
struct PaintParams {
  double texel_size{0.00025};    ///< canvas paint buffer resolution [m/texel]
  double coat_thickness{5e-5};   ///< wet film of one coat [m]; brush capacity [m^3] / this = coat·m²
  double hiding{3.0};            ///< opacity = 1 - exp(-hiding * coats)
  double deposit_rate{0.5};      ///< dV/dt = deposit_rate * F_bristle * V_bristle [1/(N s)]
  double reload_rate{6.0};       ///< in a well: V -> capacity at this rate [1/s]
  double water_rate{10.0};       ///< in water: V decays at this rate [1/s]
  double rag_rate{30.0};         ///< on the rag: V decays at this rate [1/s]
  double footprint_scale{1.0};   ///< bristle footprint radius multiplier
};

/// What one simulated bristle carries.
struct BristleLoad {
  double volume{};  ///< [coat·m²]
  KsColor ks{};     ///< K/S of the paint it carries
};

/// Loads of every bristle of a brush.
class BrushLoad {
 public:
  /// `bristles` chains sharing `capacity` [coat·m²] when fully loaded.
  BrushLoad(int bristles, double capacity, const PaintParams& params);

  int size() const { return static_cast<int>(loads_.size()); }
  const BristleLoad& bristle(int k) const { return loads_[static_cast<std::size_t>(k)]; }
  double capacity_per_bristle() const { return capacity_; }
  double total_volume() const;  ///< [coat·m²]
  /// Volume-weighted mean colour of the loads as sRGB (white when empty).
  Rgb mean_color() const;

  /// Volume bristle k gives to the canvas during `dt` [s] under normal force
  /// `force` [N], removed from its load: deposit_rate * force * dt * V (capped at V).
  double take_for_deposit(int k, double force, double dt);
  /// Bristle k in a well of colour `ks` for `dt`: the load tends to capacity,
  /// the colours mix by volume (the old paint stays in the mixture).
  void reload(int k, const KsColor& ks, double dt);
  /// Bristle k in water for `dt`: the load decays at water_rate.
  void rinse(int k, double dt);
  /// Bristle k on the rag for `dt`: the load decays at rag_rate.
  void wipe(int k, double dt);

  void save(std::ostream& out) const;
  void load(std::istream& in);  ///< throws RuntimeFailure on a size mismatch

 private:
  std::vector<BristleLoad> loads_;
  double capacity_;
  PaintParams params_;
};

}  // namespace sfrida::sim
