// wrinkle/scene/spec.hpp — surfaces and displacements from JSON specs (no renderer: scenes
// are scene/scene.hpp).
//
// A spec is a JSON object with a `type` and the parameters of docs/MATH.md §1–2:
//   {"type": "torus", "major_radius": 1, "minor_radius": 0.4}
//   {"type": "waves", "amplitude": 0.01, "fu": 8, "fv": 8}
//   {"type": "sum", "terms": [{…}, {…}]}     {"type": "scale", "factor": 2, "bump": {…}}
//   {"type": "image", "path": "height.png", "amplitude": 0.01, "wrap": "repeat" | "clamp-to-edge" |
//    "mirrored-repeat", "channel": 0}   (bicubic height map, texture/height_map.hpp)
//   {"type": "solid", "amplitude": 0.02, "field": {"type": "noise" | "fbm" | "turbulence" | "marble" |
//    "wood" | "checker", "frequency": 1, "octaves": 1 (4 for fbm…), "seed": 0, "lacunarity": 2,
//    "gain": 0.5, "stripes": 4 (marble), "turbulence": 1 (marble, wood), "rings": 8 (wood),
//    "size": 0.25 (checker)}}   (a·T(p(u, v)), texture/solid.hpp; bound to each face it bumps)
//   {"type": "normal_map", "path": "n.png", "convention": "opengl" | "directx", "wrap": "repeat" …}
//    (texture/normal_map.hpp: d = 0 with the map's surface gradient; bound to each face)
// Every parameter is required unless documented with a default (noise: octaves 1, seed 0,
// lacunarity 2, gain 0.5; image: wrap repeat, channel 0). Unknown fields are errors (a typo never passes silently).
// Errors are SpecError whose field() is the JSON path, e.g. "surface.minor_radius".
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "wrinkle/bump/displacement.hpp"
#include "wrinkle/bump/surface_set.hpp"
#include "wrinkle/surface/surface.hpp"

namespace wrinkle {
inline namespace scene {

/// A one-face surface from JSON text; `root` names it in error messages. Subdivision
/// specs have one surface per face: use make_surface_set for them.
SurfacePtr make_surface(std::string_view json, std::string_view root = "surface");

/// Any surface spec, subdivision included:
///   {"type": "subdivision", "mesh": "cube.obj", "scheme": "catmull-clark" | "loop",
///    "level": 1 … 10 (10), "boundary": "edge-only" | "edge-and-corner",
///    "bump_coordinates": "ptex" | "uv"}
/// (defaults first). Relative file paths (`mesh`, an image bump's `path`) resolve against
/// `folder`; an empty folder leaves them relative to the working directory. Mesh and image
/// errors are MeshError / ImageError naming the JSON path and the resolved file.
SurfaceSet make_surface_set(std::string_view json, std::string_view root = "surface",
                            const std::filesystem::path& folder = {});

/// A displacement from JSON text; `root` names it in error messages; files as for make_surface_set.
DisplacementPtr make_displacement(std::string_view json, std::string_view root = "bump",
                                  const std::filesystem::path& folder = {});

/// JSON text and the folder its relative file paths resolve against (empty: the working directory).
struct SpecSource {
  std::string json;
  std::filesystem::path folder;
};

/// The contents of a spec or scene file, with the file's folder: paths inside a file are
/// relative to that file, as in pbrt, Mitsuba and glTF. Throws Error naming the file.
SpecSource read_spec_file(const std::filesystem::path& file);

/// A command-line spec argument: JSON text as is (paths relative to the working directory),
/// or read_spec_file(file) for "@file".
SpecSource read_spec_argument(std::string_view argument);

SurfaceSet make_surface_set(const SpecSource& spec, std::string_view root = "surface");
DisplacementPtr make_displacement(const SpecSource& spec, std::string_view root = "bump");

/// The accepted `type` names.
std::vector<std::string> surface_types();
std::vector<std::string> displacement_types();

}  // namespace scene
}  // namespace wrinkle
