#include "wrinkle/texture/sampler.hpp"

#include <algorithm>
#include <cmath>

#include "detail/texels.hpp"

namespace wrinkle::texture {

int wrap_index(int i, int n, Wrap wrap) {
  switch (wrap) {
    case Wrap::repeat:
      return ((i % n) + n) % n;
    case Wrap::clamp_to_edge:
      return std::clamp(i, 0, n - 1);
    case Wrap::mirrored_repeat: {
      const int m = ((i % (2 * n)) + 2 * n) % (2 * n);  // i mod 2n
      const int a = m - n;
      const int mirror = a >= 0 ? a : -1 - a;
      return (n - 1) - mirror;
    }
  }
  return 0;
}

namespace {

// Weights of source texels [k, k+1) under the destination texel [i·r, (i+1)·r), r = n/m.
struct Footprint {
  int first;
  std::vector<double> weights;
};

std::vector<Footprint> footprints(int n, int m) {
  std::vector<Footprint> f(static_cast<std::size_t>(m));
  const double r = static_cast<double>(n) / m;
  for (int i = 0; i < m; ++i) {
    const double a = i * r, b = (i + 1) * r;
    const int k0 = static_cast<int>(std::floor(a)),
              k1 = std::min(n - 1, static_cast<int>(std::ceil(b)) - 1);
    Footprint& fp = f[static_cast<std::size_t>(i)];
    fp.first = k0;
    double total = 0;
    for (int k = k0; k <= k1; ++k) {
      const double w = std::min(b, k + 1.0) - std::max(a, static_cast<double>(k));
      fp.weights.push_back(w);
      total += w;
    }
    for (double& w : fp.weights) w /= total;
  }
  return f;
}

}  // namespace

Image downsample(const Image& in) {
  const int w = std::max(1, in.width() / 2), h = std::max(1, in.height() / 2), ch = in.channels();
  const std::vector<Footprint> fx = footprints(in.width(), w), fy = footprints(in.height(), h);
  Image out(w, h, ch);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < ch; ++c) {
        double sum = 0;
        const Footprint &px = fx[static_cast<std::size_t>(x)],
                        &py = fy[static_cast<std::size_t>(y)];
        for (std::size_t j = 0; j < py.weights.size(); ++j)
          for (std::size_t i = 0; i < px.weights.size(); ++i)
            sum += px.weights[i] * py.weights[j] *
                   in.at(px.first + static_cast<int>(i), py.first + static_cast<int>(j), c);
        out.at(x, y, c) = static_cast<float>(sum);
      }
  return out;
}

Texture::Texture(const Image& image, bool srgb) {
  if (image.empty()) throw ImageError("Texture: empty image");
  levels_.push_back(srgb ? srgb_to_linear(image) : image);
  while (levels_.back().width() > 1 || levels_.back().height() > 1)
    levels_.push_back(downsample(levels_.back()));
}

Eigen::Vector4d Texture::nearest(const Image& img, double s, double t,
                                 const SamplerOptions& o) const {
  const int i = wrap_index(detail::texel_cell(std::floor(s * img.width()), img.width(), o.wrap_s),
                           img.width(), o.wrap_s);
  const int j = wrap_index(detail::texel_cell(std::floor(t * img.height()), img.height(), o.wrap_t),
                           img.height(), o.wrap_t);
  return img.texel(i, j);
}

Eigen::Vector4d Texture::bilinear(const Image& img, double s, double t,
                                  const SamplerOptions& o) const {
  const double x = s * img.width() - 0.5, y = t * img.height() - 0.5;
  const double fx = std::floor(x), fy = std::floor(y);
  const double a = x - fx, b = y - fy;
  const int i0 = detail::texel_cell(fx, img.width(), o.wrap_s),
            j0 = detail::texel_cell(fy, img.height(), o.wrap_t);
  const int i = wrap_index(i0, img.width(), o.wrap_s),
            i1 = wrap_index(i0 + 1, img.width(), o.wrap_s);
  const int j = wrap_index(j0, img.height(), o.wrap_t),
            j1 = wrap_index(j0 + 1, img.height(), o.wrap_t);
  return (1 - a) * (1 - b) * img.texel(i, j) + a * (1 - b) * img.texel(i1, j) +
         (1 - a) * b * img.texel(i, j1) + a * b * img.texel(i1, j1);
}

Eigen::Vector4d Texture::sample(double s, double t, const SamplerOptions& o, double lod) const {
  const double l = std::clamp(lod, 0.0, static_cast<double>(levels() - 1));
  if (o.filter == Filter::trilinear) {
    const int k = static_cast<int>(std::floor(l));
    const double f = l - k;
    const Eigen::Vector4d a = bilinear(level(k), s, t, o);
    if (f == 0 || k + 1 >= levels()) return a;
    return (1 - f) * a + f * bilinear(level(k + 1), s, t, o);
  }
  const int k = static_cast<int>(std::floor(l + 0.5));
  return o.filter == Filter::nearest ? nearest(level(k), s, t, o) : bilinear(level(k), s, t, o);
}

double Texture::lod(const Vec2& dx, const Vec2& dy) const {
  const Vec2 size(level(0).width(), level(0).height());
  const double rho = std::max(dx.cwiseProduct(size).norm(), dy.cwiseProduct(size).norm());
  return std::log2(rho);
}

Eigen::Vector4d Texture::sample(double s, double t, const Vec2& dx, const Vec2& dy,
                                const SamplerOptions& o) const {
  return sample(s, t, o, lod(dx, dy));
}

}  // namespace wrinkle::texture
