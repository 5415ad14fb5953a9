#pragma once
// Private: the linear filters of the sketch and style terms on single-channel
// maps (row-major, w x h), each with its exact transpose for the backward pass.
#include <vector>

namespace sfrida::detail {

using Map = std::vector<double>;

/// Gaussian blur, normalised at the borders (weights renormalised to 1).
Map blur(const Map& x, int w, int h, double sigma);
/// Transpose of blur().
Map blur_backward(const Map& gy, int w, int h, double sigma);

/// Central differences (x + 1 - x - 1) / 2, zero on the border column/row.
Map diff_x(const Map& x, int w, int h);
Map diff_x_backward(const Map& gy, int w, int h);
Map diff_y(const Map& x, int w, int h);
Map diff_y_backward(const Map& gy, int w, int h);
/// Second differences x+1 - 2 x + x-1, zero on the border.
Map diff_xx(const Map& x, int w, int h);
Map diff_xx_backward(const Map& gy, int w, int h);
Map diff_yy(const Map& x, int w, int h);
Map diff_yy_backward(const Map& gy, int w, int h);

/// 2x2 box average (odd last row/column dropped); output (w/2) x (h/2).
Map downsample2(const Map& x, int w, int h);
Map downsample2_backward(const Map& gy, int w, int h);  // w, h of the input

}  // namespace sfrida::detail
