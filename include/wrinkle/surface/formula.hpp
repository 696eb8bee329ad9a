// wrinkle/surface/formula.hpp — user surfaces from a C++ callable, derivatives by autodiff.
//
//   auto s = wrinkle::make_formula_surface([](auto u, auto v) {
//     using std::cos; using std::sin;
//     return std::array{cos(6.28318530717958648 * u), sin(6.28318530717958648 * u), v};
//   });
//
// The callable is written once, generically in its scalar type, and returns three
// coordinates (std::array<T,3> or anything indexable by [0..2]). p_u … p_vv come from
// second-order forward-mode AD (core/autodiff.hpp): exact to rounding.
#pragma once

#include <string>
#include <utility>

#include "wrinkle/core/autodiff.hpp"
#include "wrinkle/surface/surface.hpp"

namespace wrinkle {
inline namespace surface {

template <class F>
class FormulaSurface final : public Surface {
 public:
  explicit FormulaSurface(F f, Domain domain = {}) : f_(std::move(f)), domain_(domain) {}

  SurfaceSample eval(double u, double v) const override {
    const auto p = f_(autodiff::Jet::variable(u, 0), autodiff::Jet::variable(v, 1));
    SurfaceSample s;
    for (int c = 0; c < 3; ++c) {
      const autodiff::Derivatives2 d = autodiff::unpack(autodiff::Jet(p[c]));
      s.p[c] = d.f;
      s.p_u[c] = d.f_u;
      s.p_v[c] = d.f_v;
      s.p_uu[c] = d.f_uu;
      s.p_uv[c] = d.f_uv;
      s.p_vv[c] = d.f_vv;
    }
    return s;
  }
  Domain domain() const override { return domain_; }
  std::string type() const override { return "formula"; }

  /// The formula at plain doubles (no derivatives).
  Vec3 position(double u, double v) const {
    const auto p = f_(u, v);
    return Vec3(p[0], p[1], p[2]);
  }

 private:
  F f_;
  Domain domain_;
};

/// A shared FormulaSurface from a generic callable (see the header comment).
template <class F>
SurfacePtr make_formula_surface(F f, Domain domain = {}) {
  return std::make_shared<FormulaSurface<F>>(std::move(f), domain);
}

}  // namespace surface
}  // namespace wrinkle
