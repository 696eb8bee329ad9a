#include "wrinkle/texture/height_map.hpp"

#include <cmath>

#include "../core/detail/validate.hpp"
#include "detail/texels.hpp"

namespace wrinkle::texture {

namespace {
// Catmull-Rom kernel weights for offsets m = −1 … 2 at fraction f, and their derivatives in f.
void catmull_rom(double f, double w[4], double dw[4]) {
  const double f2 = f * f, f3 = f2 * f;
  w[0] = 0.5 * (-f3 + 2 * f2 - f);
  w[1] = 0.5 * (3 * f3 - 5 * f2 + 2);
  w[2] = 0.5 * (-3 * f3 + 4 * f2 + f);
  w[3] = 0.5 * (f3 - f2);
  dw[0] = 0.5 * (-3 * f2 + 4 * f - 1);
  dw[1] = 0.5 * (9 * f2 - 10 * f);
  dw[2] = 0.5 * (-9 * f2 + 8 * f + 1);
  dw[3] = 0.5 * (3 * f2 - 2 * f);
}
}  // namespace

HeightMap::HeightMap(Image image, double amplitude, Wrap wrap, int channel)
    : image_(std::make_shared<const Image>(std::move(image))),
      amplitude_(amplitude),
      wrap_(wrap),
      channel_(channel) {
  detail::require_finite("amplitude", amplitude);
  if (image_->empty()) throw SpecError("path", "the height image is empty");
  if (channel < 0 || channel >= image_->channels())
    throw SpecError("channel", "must be from 0 to " + std::to_string(image_->channels() - 1) +
                                   ", got " + std::to_string(channel));
}

DisplacementPtr HeightMap::bound_to(const SurfacePtr& surface) const {
  const Domain d = surface->domain();
  if (d.u0 == 0 && d.u1 == 1 && d.v0 == 0 && d.v1 == 1) return nullptr;
  auto b = std::make_shared<HeightMap>(*this);
  b->domain_ = d;
  return b;
}

BumpSample HeightMap::eval(double u, double v) const {
  const Image& image = *image_;
  const int W = image.width(), H = image.height();
  // Domain-normalized texture coordinates (see the header).
  const double su = 1 / domain_.u_extent(), sv = 1 / domain_.v_extent();
  const double x = (u - domain_.u0) * su * W - 0.5, y = (v - domain_.v0) * sv * H - 0.5;
  const double fx = std::floor(x), fy = std::floor(y);
  double wx[4], dwx[4], wy[4], dwy[4];
  catmull_rom(x - fx, wx, dwx);
  catmull_rom(y - fy, wy, dwy);
  const int i0 = detail::texel_cell(fx, W, wrap_) - 1, j0 = detail::texel_cell(fy, H, wrap_) - 1;
  double h = 0, hu = 0, hv = 0;
  for (int n = 0; n < 4; ++n) {
    const int j = wrap_index(j0 + n, H, wrap_);
    double row = 0, drow = 0;
    for (int m = 0; m < 4; ++m) {
      const double t = image.at(wrap_index(i0 + m, W, wrap_), j, channel_);
      row += wx[m] * t;
      drow += dwx[m] * t;
    }
    h += wy[n] * row;
    hu += wy[n] * drow;
    hv += dwy[n] * row;
  }
  return {amplitude_ * h, amplitude_ * W * su * hu, amplitude_ * H * sv * hv};
}

}  // namespace wrinkle::texture
