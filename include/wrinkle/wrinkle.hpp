// wrinkle/wrinkle.hpp — the whole public API in one include.
#pragma once

#include "wrinkle/bump/accuracy.hpp"
#include "wrinkle/bump/displacement.hpp"
#include "wrinkle/bump/formula.hpp"
#include "wrinkle/bump/normals.hpp"
#include "wrinkle/bump/procedural.hpp"
#include "wrinkle/core/error.hpp"
#include "wrinkle/core/math.hpp"
#include "wrinkle/core/types.hpp"
#include "wrinkle/scene/spec.hpp"
#include "wrinkle/surface/analytic.hpp"
#include "wrinkle/surface/formula.hpp"
#include "wrinkle/surface/frame.hpp"
#include "wrinkle/surface/mesh_io.hpp"
#include "wrinkle/surface/subdivision.hpp"
#include "wrinkle/surface/surface.hpp"
