// wrinkle/bump/formula.hpp — user displacements from a C++ callable, derivatives by autodiff.
//
//   auto d = wrinkle::make_formula_displacement([](auto u, auto v) {
//     using std::sin;
//     return 0.01 * sin(20.0 * u) * v;
//   });
//
// d_u and d_v come from forward-mode AD (core/autodiff.hpp): exact to rounding.
#pragma once

#include <utility>

#include "wrinkle/bump/displacement.hpp"
#include "wrinkle/core/autodiff.hpp"

namespace wrinkle {
inline namespace bump {

template <class F>
class FormulaDisplacement final : public Displacement {
 public:
  explicit FormulaDisplacement(F f) : f_(std::move(f)) {}
  BumpSample eval(double u, double v) const override {
    const autodiff::Jet d(f_(autodiff::Jet::variable(u, 0), autodiff::Jet::variable(v, 1)));
    return {d.v, d.du, d.dv};
  }
  std::string type() const override { return "formula"; }

 private:
  F f_;
};

template <class F>
DisplacementPtr make_formula_displacement(F f) {
  return std::make_shared<FormulaDisplacement<F>>(std::move(f));
}

}  // namespace bump
}  // namespace wrinkle
