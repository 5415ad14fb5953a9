#pragma once
/// The paint a brush carries: one load per simulated bristle (volume and
/// Kubelka–Munk color), and the rates of deposition, reloading and cleaning
/// (docs/twin.md, "Paint"). Volumes are in coat·m²: a volume V spread over an
/// area A gives V / A coats; one coat is `coat_thickness` of wet film.
#include <array>
#include <iosfwd>
#include <string_view>
#include <vector>

#include "sfrida/core/color.hpp"
#include "sfrida/twin/paint_mixing.hpp"

namespace sfrida::sim {

/// Parameters of the paint model (in-class defaults are the twin's defaults;
/// docs/twin.md#paint-transfer gives each one's source).
struct PaintParams {
  double texel_size{0.00025};    ///< canvas paint buffer resolution [m/texel]
  double coat_thickness{5e-5};   ///< wet film of one coat [m]; brush capacity [m^3] / this = coat·m²
  double hiding{3.0};            ///< opacity = 1 - exp(-hiding * coats)
  double full_film{2.4};         ///< film the loaded tuft offers at the contact patch [coat]
  double film_knee{0.3};         ///< the tuft offers its full film while it holds more than this share of its capacity, less in proportion below
  double film_split{0.5};        ///< share of the film between tuft and canvas left on the canvas when they part
  double transfer_length{0.001}; ///< sliding distance over which a texel's film reaches the split [m]
  double dwell_time{2.0};        ///< pressing still this long transfers as much as sliding transfer_length [s]
  double tooth_depth{0.4};       ///< film [coat] the tuft must offer to reach the canvas's highest grain
  double open_time{15.0};        ///< wet paint dries (covers, no longer mixes) this long after it was last touched [s]
  double reload_rate{6.0};       ///< in a well: V -> capacity at this rate [1/s]
  double water_rate{10.0};       ///< in water: V decays at this rate [1/s]
  double rag_rate{30.0};         ///< on the rag: V decays at this rate [1/s]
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
  /// Volume-weighted mean color of the loads as sRGB (white when empty).
  Rgb mean_color() const;

  /// Load as a share of the capacity, in [0, 1].
  double fill() const;
  /// Volume-weighted mean K/S of the loads (0 when empty).
  KsColor mean_ks() const;
  /// Removes `volume` [coat·m²] (capped at the load) from every bristle in
  /// proportion to its load: the tuft's film is shared by its bristles.
  void take(double volume);
  /// Adds `volume` [coat·m²] of paint `ks` picked up from the canvas, shared
  /// equally among the bristles.
  void receive(double volume, const KsColor& ks);
  /// Bristle k in a well of color `ks` for `dt`: the load tends to capacity,
  /// the colors mix by volume (the old paint stays in the mixture).
  void reload(int k, const KsColor& ks, double dt);
  /// Bristle k in water for `dt`: the load decays at water_rate.
  void rinse(int k, double dt);
  /// Bristle k on the rag for `dt`: the load decays at rag_rate.
  void wipe(int k, double dt);

  void save(std::ostream& out) const;
  std::size_t saved_size() const;  ///< the bytes save() writes
  /// Throws RuntimeFailure unless `saved` begins with what save() of this brush writes.
  void check_saved(std::string_view saved) const;
  void load(std::istream& in);  ///< throws RuntimeFailure on a size mismatch

 private:
  std::vector<BristleLoad> loads_;
  double capacity_;
  PaintParams params_;
};

}  // namespace sfrida::sim
