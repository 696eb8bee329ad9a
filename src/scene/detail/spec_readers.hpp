// scene/detail: the surface, bump and solid-field readers of spec.cpp, for the scene reader.
#pragma once

#include <string>

#include "json_reader.hpp"
#include "wrinkle/bump/displacement.hpp"
#include "wrinkle/bump/surface_set.hpp"
#include "wrinkle/surface/mesh_io.hpp"
#include "wrinkle/texture/sampler.hpp"
#include "wrinkle/texture/solid.hpp"

namespace wrinkle::detail {

SolidFieldPtr solid_from(const json& j, const std::string& path);
/// The optional "wrap" field of texture-backed specs (GL's names, lower case with hyphens).
Wrap wrap_of(Reader& r);
SurfaceSet surface_set_from(const json& j, const std::string& path, const Context& cx);
DisplacementPtr bump_from(const json& j, const std::string& path, const Context& cx);
/// A triangle mesh as a surface set (`name` names its faces): corner tangents from MikkTSpace
/// unless it has its own; bumps in its texture coordinates when `uv` (if it has them).
SurfaceSet asset_surface_set(TriangleMesh&& mesh, const std::string& name, bool uv);

}  // namespace wrinkle::detail
