// The enum ↔ name tables (core/names.hpp): every table names each of its values once, parsing
// inverts naming, and an unknown name is refused listing the accepted ones.
#include <set>

#include <catch2/catch.hpp>

#include "wrinkle/wrinkle.hpp"

using namespace wrinkle;

namespace {

// Every value from `first` to `last` (the enum's declaration order) that the table names,
// names exactly one entry; names are unique and non-empty; parse ∘ name is the identity.
template <class E, std::size_t N>
void check_table(const NameTable<E, N>& table, int first, int last) {
  std::set<std::string> names;
  int named = 0;
  for (int i = first; i <= last; ++i) {
    const E e = static_cast<E>(i);
    const std::string_view n = table.name(e);
    if (n.empty()) continue;
    ++named;
    CHECK(names.insert(std::string(n)).second);
    CHECK(table.parse(n) == e);
  }
  CHECK(named == static_cast<int>(N));  // no entry names a value outside the enum
  CHECK(table.names().size() == N);
  const std::string unknown = "no-such-" + std::string(table.what);
  CHECK_THROWS_AS(table.parse(unknown), ArgumentError);
  CHECK_THROWS_WITH(table.parse(unknown),
                    Catch::Contains("unknown " + std::string(table.what)) &&
                        Catch::Contains(std::string(table.entries.back().name)));
}

}  // namespace

TEST_CASE("Every enum name table is a bijection onto its enum's values", "[names][issue16]") {
  check_table(kNormalMethodNames, 0, static_cast<int>(NormalMethod::course_printed));
  check_table(kBlendFactorNames, 0, static_cast<int>(BlendFactor::src_alpha_saturate));
  check_table(kBlendEquationNames, 0, static_cast<int>(BlendEquation::max));
  check_table(kWrapNames, 0, static_cast<int>(Wrap::mirrored_repeat));
  check_table(kFilterNames, 0, static_cast<int>(Filter::trilinear));
  check_table(kNormalMapConventionNames, 0, static_cast<int>(NormalMapConvention::directx));
  check_table(kSolidKindNames, 0, static_cast<int>(SolidKind::checker));
  check_table(kSubdivisionSchemeNames, 0, static_cast<int>(SubdivisionScheme::loop));
  check_table(kBoundaryInterpolationNames, 0,
              static_cast<int>(BoundaryInterpolation::edge_and_corner));
  check_table(kShadingModelNames, 0, static_cast<int>(ShadingModel::blinn_phong));
  check_table(kRenderTargetNames, 0, static_cast<int>(RenderTarget::float32));
  // Reflection::none has no name: it is the absence of a "reflection" object.
  CHECK(kReflectionNames.name(Reflection::none).empty());
  check_table(kReflectionNames, 1, static_cast<int>(Reflection::planar_mirror));
}

TEST_CASE("The names are those specs, the CLI and to_string use", "[names][issue16]") {
  CHECK(to_string(NormalMethod::first_order) == "first-order");
  CHECK(parse_normal_method("surface-gradient") == NormalMethod::surface_gradient);
  CHECK(to_string(BlendFactor::one_minus_src_alpha) == "ONE_MINUS_SRC_ALPHA");
  CHECK(parse_blend_factor("gl_one_minus_src_alpha") == BlendFactor::one_minus_src_alpha);
  CHECK(kNormalMethodNames.list() ==
        "exact, first-order, surface-gradient, finite-difference, none or course-printed");
  // A scene's material names its shading and sampler by the same tables.
  const Scene s = make_scene(std::string(
      R"({"camera":{"view":[]},"settings":{"target":"float"},"objects":[{"surface":{"type":"plane"},
      "material":{"shading":"lambert","bump":"first-order"}}]})"));
  CHECK(s.settings.target == RenderTarget::float32);
  CHECK(s.world.objects[0].material.shading == ShadingModel::lambert);
  CHECK(s.world.objects[0].material.bump_method == NormalMethod::first_order);
  CHECK_THROWS_WITH(make_scene(std::string(R"({"camera":{"view":[]},"objects":[{"surface":
      {"type":"plane"},"material":{"bump":"finite-difference"}}]})")),
                    Catch::Contains("scene.objects[0].material.bump: unknown value "
                                    "'finite-difference' (one of exact, first-order, "
                                    "surface-gradient, none)"));
}
