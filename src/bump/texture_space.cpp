#include "wrinkle/bump/texture_space.hpp"

#include <stdexcept>

#include "wrinkle/core/error.hpp"

namespace wrinkle::bump {

TextureSpaceDisplacement::TextureSpaceDisplacement(DisplacementPtr bump, SurfacePtr face)
    : bump_(std::move(bump)), face_(std::move(face)) {
  if (!face_->texture_coordinates(0.25, 0.25))
    throw ArgumentError("texture-space displacement: the mesh has no texture coordinates");
}

BumpSample TextureSpaceDisplacement::eval(double u, double v) const {
  const UVSample t = *face_->texture_coordinates(u, v);
  const BumpSample h = bump_->eval(t.st.x(), t.st.y());
  return {h.d, h.d_u * t.st_u.x() + h.d_v * t.st_u.y(), h.d_u * t.st_v.x() + h.d_v * t.st_v.y()};
}

GradientMoments TextureSpaceDisplacement::gradient_moments(double u, double v,
                                                           const Footprint& fp) const {
  const UVSample t = *face_->texture_coordinates(u, v);
  Eigen::Matrix2d J;  // ∂(s, t)/∂(u, v)
  J.col(0) = t.st_u, J.col(1) = t.st_v;
  GradientMoments m = bump_->gradient_moments(t.st.x(), t.st.y(), {J * fp.ax, J * fp.ay});
  m.mean = J.transpose() * m.mean;  // (d_u, d_v) = Jᵀ (h_s, h_t)
  m.cov = J.transpose() * m.cov * J;
  return m;
}

}  // namespace wrinkle::bump
