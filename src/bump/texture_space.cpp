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

}  // namespace wrinkle::bump
