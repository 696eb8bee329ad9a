// Internal: OFF/PLY reading through OpenMesh (src/surface/openmesh_io.cpp).
#pragma once

#include <string>

#include "wrinkle/surface/mesh_io.hpp"

namespace wrinkle::surface {

/// Reads an OFF or PLY file (`ext` is "off" or "ply"); MeshError on failure or when
/// OpenMesh dropped faces (a count below the header's) or saw a complex edge.
ControlMesh read_with_openmesh(const std::string& path, const std::string& ext);

}  // namespace wrinkle::surface
