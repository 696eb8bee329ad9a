// sin 2πt and cos 2πt on one vector of t in turns, written once over an instruction set's
// operations V: sincos_avx2.cpp and sincos_avx512.cpp each instantiate it with a V of their own
// in an unnamed namespace, so every copy is compiled for its own instruction set and none is
// shared across translation units. Both use fused multiply-adds in the same order, so the two
// give the same bits.
//
// Reduction, exact at every magnitude: whole turns first, f = t − rint(t) in [−½, ½]; then
// k = rint(4f) quarter turns, in −2 … 2, and r = f − k/4 in [−1/8, 1/8] (each step exact in
// binary floating point, and 4f cannot overflow as 4t would beyond 4.5e307). Then
//   sin 2πr = 2π r + r z S(z),        cos 2πr = 1 − 2π² z + z² C(z),        z = r²,
// with S (degree 6) and C (degree 5) fitted by scripts/fit-sincos-turns (relative errors of
// the fits 8e-21 and 7e-19). 2π and −2π² are carried as hi + lo pairs, r² as z + its rounding
// error, and cos's leading 1 − 2π² z by its own rounding error, so that the result is rounded
// about once: measured worst errors 0.73 ulp (sin) and 0.71 ulp (cos) over 16 M seeded turns
// (tests/core/test_simd_math.cpp asserts ≤ 1 ulp). k swaps and negates the pair; exact quarter
// turns give exact 0 and ±1, zeros positive. NaN and ±∞ give NaN.
#pragma once

namespace wrinkle::detail::turns {

inline constexpr double kTwoPiHi = 0x1.921fb54442d18p+2, kTwoPiLo = 0x1.1a62633145c07p-52;
inline constexpr double kCos2Hi = -0x1.3bd3cc9be45dep+4, kCos2Lo = -0x1.692b71366cc04p-50;
// S and C, highest degree first.
inline constexpr double kS[7] = {
    -0x1.6cc577dadd922p-1, 0x1.e8f036bcd3237p+1, -0x1.e3074d2614b2dp+3, 0x1.50783486facaap+5,
    -0x1.32d2cce62b872p+6, 0x1.466bc6775aae1p+6, -0x1.4abbce625be53p+5};
inline constexpr double kC[6] = {-0x1.b38340f56931fp+0, 0x1.f9cfc07738157p+2,
                                 -0x1.a6d1f0ab7905cp+4, 0x1.e1f50688302c5p+5,
                                 -0x1.55d3c7e3cbd74p+6, 0x1.03c1f081b5ac4p+6};

// V supplies the vector type D and set, mul, sub, add, fma (a b + c), fms (a b − c),
// fnma (c − a b), round (to nearest, ties to even) and place(sin 2πr, cos 2πr, k + 4 + 2⁵², s, c),
// which reads k mod 4 from the low bits of the last argument.
template <class V>
inline void sincos(typename V::D t, typename V::D& s, typename V::D& c) {
  using D = typename V::D;
  const D f = V::sub(t, V::round(t));
  const D k = V::round(V::mul(f, V::set(4.0)));
  const D r = V::fnma(k, V::set(0.25), f);
  const D kb = V::add(k, V::set(0x1p52 + 4));  // k + 4 in the low mantissa bits: k mod 4
  const D z = V::mul(r, r), zl = V::fms(r, r, z);
  D p = V::set(kS[0]);
  for (int i = 1; i < 7; ++i) p = V::fma(p, z, V::set(kS[i]));
  const D sr = V::fma(r, V::set(kTwoPiHi), V::mul(r, V::fma(z, p, V::set(kTwoPiLo))));
  const D w = V::fma(z, V::set(kCos2Hi), V::set(1.0));
  D e = V::fms(z, V::set(kCos2Hi), V::sub(w, V::set(1.0)));  // w's rounding error
  e = V::fma(V::set(kCos2Hi), zl, e);
  e = V::fma(V::set(kCos2Lo), z, e);
  D h = V::set(kC[0]);
  for (int i = 1; i < 6; ++i) h = V::fma(h, z, V::set(kC[i]));
  const D cr = V::add(w, V::fma(V::mul(z, z), h, e));
  V::place(sr, cr, kb, s, c);
}

}  // namespace wrinkle::detail::turns
