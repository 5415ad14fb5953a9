#include "render_footprint.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sfrida::planner::detail {

ModelConstants model_constants(const CanvasRaster& raster, const BrushModel& model) {
  ModelConstants mc;
  const double s = raster.scale();
  mc.edge_px = model.edge_softness * s;
  mc.depletion_px = model.depletion / s;
  mc.opacity = model.opacity;
  mc.sig0 = 1.0 / (1.0 + std::exp(kEdgeCut));
  mc.inv_one_minus_sig0 = 1.0 / (1.0 - mc.sig0);
  mc.cut_px = kEdgeCut * mc.edge_px;
  return mc;
}

namespace {

/// The off-tracking of a dragged tuft (docs/stroke_model.md, step 1):
/// c = sign(q) 1.5 (1 - exp(-2 |q|)), q = l |l| z / Lp^2, and its derivatives.
struct OffTrack {
  double c{0.0};
  double dc_dz{0.0}, dc_dlength{0.0};
};

OffTrack off_track(double trail_length, double z, double Lp, double dLp_dlength) {
  OffTrack o;
  if (trail_length == 0.0) return o;
  const double k = trail_length * std::abs(trail_length) / (Lp * Lp);
  const double q = k * z;
  const double e = std::exp(-2.0 * std::abs(q));
  const double dc_dq = 3.0 * e;
  o.c = std::copysign(1.5 * (1.0 - e), q);
  o.dc_dz = dc_dq * k;
  o.dc_dlength = dc_dq * (-2.0 * q / Lp * dLp_dlength);
  return o;
}

}  // namespace

void build_footprint(const Stroke& st, const CanvasRaster& raster, const BrushModel& model, const ModelConstants& mc,
                     Footprint& g) {
  const double scale = raster.scale();
  // Painted length and bend (the brush's response to the planned ones).
  double Lp = model.length_gain * st.length + model.length_offset;
  double dLp = model.length_gain;
  if (Lp < kMinPaintedLength) {
    Lp = kMinPaintedLength;
    dLp = 0.0;
  }
  const double Bp_raw = model.bend_gain * st.bend;
  // Off-tracking moves the centreline in by 2 c B_eff t (1 - t) and grows the
  // radius by 2 |c| B_eff t (1 - t). B_eff is |B| while the planned bend is
  // within the largest the model was fitted on (trail_bend_limit), and that
  // bend's beyond: the model does not extrapolate the drag to bends it has
  // never seen.
  const OffTrack trail = off_track(model.trail_length, st.z, Lp, dLp);
  const double B_sign = std::copysign(1.0, Bp_raw);
  const bool within = std::abs(st.bend) < model.trail_bend_limit;
  const double B_eff = within ? std::abs(Bp_raw) : std::abs(model.bend_gain) * model.trail_bend_limit;
  const double dBeff_dbend = within ? B_sign * model.bend_gain : 0.0;
  const double Bp = Bp_raw - B_sign * (2.0 / 3.0) * trail.c * B_eff;
  const double dBp = model.bend_gain - B_sign * (2.0 / 3.0) * trail.c * dBeff_dbend;
  const double dBp_dz = -B_sign * (2.0 / 3.0) * trail.dc_dz * B_eff;
  const double dBp_dlength = -B_sign * (2.0 / 3.0) * trail.dc_dlength * B_eff;
  const double c_abs = std::abs(trail.c), c_sign = trail.c < 0.0 ? -1.0 : 1.0;
  const double c = std::cos(st.angle), sn = std::sin(st.angle);
  const double dw = model.width_max - model.width_min;

  // The Bézier of local_control_points() with control points (0,0), (L/3,B),
  // (2L/3,B), (L,0) is exactly (L t, 3 B t (1 - t)) in the stroke's frame.
  for (int i = 0; i < kPoints; ++i) {
    const double t = static_cast<double>(i) / kSegments;
    const double lx = model.start_offset + Lp * t, ly = 3.0 * Bp * t * (1.0 - t);
    const Eigen::Vector2d p_C(st.x + c * lx - sn * ly, st.y + sn * lx + c * ly);
    const Eigen::Vector2d uv = raster.to_pixel(p_C);
    g.P[i] = {uv.x(), uv.y()};
    auto dir = [&](double dx, double dy) {
      const Eigen::Vector2d d = raster.direction_to_pixel(Eigen::Vector2d(dx, dy));
      return V2{d.x(), d.y()};
    };
    g.dP[kPx][i] = dir(1.0, 0.0);
    g.dP[kPy][i] = dir(0.0, 1.0);
    g.dP[kPangle][i] = dir(-sn * lx - c * ly, c * lx - sn * ly);
    g.dP[kPlength][i] = dir(c * t * dLp, sn * t * dLp);
    const double tt = t * (1.0 - t);
    const double bt = 3.0 * t * (1.0 - t) * dBp;  // not 3 tt dBp: the bits of a version 2 model stay
    g.dP[kPbend][i] = dir(-sn * bt, c * bt);
    // Through the off-tracking, the centreline's bend moves with z and length.
    const double ly_z = 3.0 * tt * dBp_dz, ly_len = 3.0 * tt * dBp_dlength;
    g.dP[kPz][i] = dir(-sn * ly_z, c * ly_z);
    const V2 dP_len_trail = dir(-sn * ly_len, c * ly_len);
    g.dP[kPlength][i].x += dP_len_trail.x;
    g.dP[kPlength][i].y += dP_len_trail.y;

    // Width from the model's depth profile (start_depth, z, z, end_depth),
    // linear in t piecewise, read depth_lead further along the stroke:
    // tw = t + depth_lead / Lp, clamped to [0, 1]. dp/dz does not depend on
    // the end depths; through tw the width also depends on the length.
    const double tw_raw = t + model.depth_lead / Lp;
    const double tw = std::clamp(tw_raw, 0.0, 1.0);
    const double p = model.depth_at(st.z, tw);
    const double dp_dz = tw < 1.0 / 3.0 ? 3.0 * tw : (tw <= 2.0 / 3.0 ? 1.0 : 3.0 - 3.0 * tw);
    const double dp_dtw = tw < 1.0 / 3.0 ? 3.0 * (st.z - model.start_depth) : (tw <= 2.0 / 3.0 ? 0.0 : 3.0 * (model.end_depth - st.z));
    const bool lead_moves = model.depth_lead != 0.0 && tw_raw > 0.0 && tw_raw < 1.0;
    const double dtw_dlength = lead_moves ? -model.depth_lead / (Lp * Lp) * dLp : 0.0;
    const double dw_dp =
        dw * model.width_gamma * std::pow(std::max(p, 1e-12), model.width_gamma - 1.0);
    // Touch-down and lift-off tapers, by distance from the painted ends
    // (Lp t and Lp (1 - t): the stroke's local x is Lp t exactly).
    const EndTaper in = end_taper(Lp * t, model.touchdown_width, model.touchdown_length);
    const EndTaper out = end_taper(Lp * (1.0 - t), model.liftoff_width, model.liftoff_length);
    const double taper = in.value * out.value;
    const double dtaper_dLp = in.d_distance * t * out.value + in.value * out.d_distance * (1.0 - t);
    const double width = model.width_at(p);
    // The inward (or outward) growth of the off-tracking: 2 |c| B_eff t (1 - t).
    const double grow = 2.0 * c_abs * B_eff * tt;
    g.r[i] = (0.5 * width * taper + grow) * scale;
    g.dr_dz[i] = (0.5 * dw_dp * dp_dz * taper + 2.0 * c_sign * trail.dc_dz * B_eff * tt) * scale;
    g.dr_dlength[i] = (0.5 * (dw_dp * dp_dtw * dtw_dlength * taper + width * dtaper_dLp * dLp) +
                       2.0 * c_sign * trail.dc_dlength * B_eff * tt) *
                      scale;
    g.dr_dbend[i] = 2.0 * c_abs * dBeff_dbend * tt * scale;
  }

  const double inf = std::numeric_limits<double>::infinity();
  double umin = inf, umax = -inf, vmin = inf, vmax = -inf;
  double cum = 0.0;
  for (int k = 0; k < kSegments; ++k) {
    const V2 a = g.P[k], b = g.P[k + 1];
    const V2 D{b.x - a.x, b.y - a.y};
    const double d2 = D.x * D.x + D.y * D.y;
    const double len = std::sqrt(d2);
    g.D[k] = D;
    g.inv_d2[k] = 1.0 / d2;
    g.inv_len[k] = 1.0 / len;
    g.len[k] = len;
    g.cum[k] = cum;
    cum += len;
    const double dr = g.r[k + 1] - g.r[k];
    g.dr[k] = dr;
    // Closest point of a tapered capsule: f = f0 + taper * h (docs/stroke_model.md).
    if (std::abs(dr) < len * (1.0 - 1e-9)) {
      g.dominated[k] = 0;
      g.taper[k] = dr / (len * std::sqrt(d2 - dr * dr));
    } else {
      g.dominated[k] = dr > 0.0 ? 1 : -1;
      g.taper[k] = 0.0;
    }
    const double reach = std::max(g.r[k], g.r[k + 1]) + mc.cut_px;
    g.bu0[k] = std::min(a.x, b.x) - reach;
    g.bu1[k] = std::max(a.x, b.x) + reach;
    g.bv0[k] = std::min(a.y, b.y) - reach;
    g.bv1[k] = std::max(a.y, b.y) + reach;
    g.mid[k] = {0.5 * (a.x + b.x), 0.5 * (a.y + b.y)};
    const double rb = reach + 0.5 * len;
    g.rb2[k] = rb * rb;
    umin = std::min(umin, g.bu0[k]);
    umax = std::max(umax, g.bu1[k]);
    vmin = std::min(vmin, g.bv0[k]);
    vmax = std::max(vmax, g.bv1[k]);
  }
  g.E = {g.P[kSegments].x - g.P[0].x, g.P[kSegments].y - g.P[0].y};
  g.inv_e2 = 1.0 / (g.E.x * g.E.x + g.E.y * g.E.y);
  g.color = st.color;

  // Pixel i's centre is at i + 0.5; keep the pixels whose centre is in the box.
  auto first = [](double lo) { return static_cast<int>(std::ceil(lo - 0.5)); };
  auto last = [](double hi) { return static_cast<int>(std::floor(hi - 0.5)); };
  const bool finite = std::isfinite(umin) && std::isfinite(umax) && std::isfinite(vmin) && std::isfinite(vmax);
  if (!finite || umax < -1.0 || vmax < -1.0 || umin > raster.width_px + 1.0 || vmin > raster.height_px + 1.0) {
    g.visible = false;
    return;
  }
  g.u0 = std::max(0, first(umin));
  g.u1 = std::min(raster.width_px - 1, last(umax));
  g.v0 = std::max(0, first(vmin));
  g.v1 = std::min(raster.height_px - 1, last(vmax));
  g.visible = g.u0 <= g.u1 && g.v0 <= g.v1;
}

}  // namespace sfrida::planner::detail
