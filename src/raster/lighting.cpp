// Per-pixel lighting on SoA batches (src/raster/detail/lighting.hpp).
#include "detail/lighting.hpp"

#include <algorithm>
#include <cmath>

#include "../core/detail/simd.hpp"
#include "wrinkle/core/simd_math.hpp"

namespace wrinkle::lighting {

void Batch::resize(std::size_t count) {
  n = count;
  for (std::vector<double>* v :
       {&px, &py, &pz, &nx, &ny, &nz, &vx, &vy, &vz, &kr, &kg, &kb, &cr, &cg, &cb, &t0, &t1})
    v->resize(count);
}

namespace {

WRINKLE_CLONES void transform_kernel(const double* __restrict A, const double* __restrict M,
                                     const double* __restrict p, const double* __restrict q,
                                     bool two_sided, std::size_t n, double* __restrict px,
                                     double* __restrict py, double* __restrict pz,
                                     double* __restrict nx, double* __restrict ny,
                                     double* __restrict nz, double* __restrict vx,
                                     double* __restrict vy, double* __restrict vz) {
  for (std::size_t k = 0; k < n; ++k) {
    const double x = p[3 * k], y = p[3 * k + 1], z = p[3 * k + 2];
    const double ex = ((A[0] * x + A[1] * y) + A[2] * z) + A[3];
    const double ey = ((A[4] * x + A[5] * y) + A[6] * z) + A[7];
    const double ez = ((A[8] * x + A[9] * y) + A[10] * z) + A[11];
    const double a = q[3 * k], b = q[3 * k + 1], c = q[3 * k + 2];
    double mx = (M[0] * a + M[1] * b) + M[2] * c;
    double my = (M[3] * a + M[4] * b) + M[5] * c;
    double mz = (M[6] * a + M[7] * b) + M[8] * c;
    const double il = 1.0 / std::sqrt((mx * mx + my * my) + mz * mz);
    mx *= il, my *= il, mz *= il;
    const double iv = 1.0 / std::sqrt((ex * ex + ey * ey) + ez * ez);
    const double wx = -ex * iv, wy = -ey * iv, wz = -ez * iv;
    const double s = two_sided && (mx * wx + my * wy) + mz * wz < 0 ? -1.0 : 1.0;
    px[k] = ex, py[k] = ey, pz[k] = ez;
    nx[k] = s * mx, ny[k] = s * my, nz[k] = s * mz;
    vx[k] = wx, vy[k] = wy, vz[k] = wz;
  }
}

template <bool directional, bool blinn>
[[gnu::always_inline]] inline void light_body(
    double lx, double ly, double lz, std::size_t n, const double* __restrict px,
    const double* __restrict py, const double* __restrict pz, const double* __restrict nx,
    const double* __restrict ny, const double* __restrict nz, const double* __restrict vx,
    const double* __restrict vy, const double* __restrict vz, double* __restrict t0,
    double* __restrict t1) {
  for (std::size_t k = 0; k < n; ++k) {
    double Lx = lx, Ly = ly, Lz = lz;
    if constexpr (!directional) {
      Lx = lx - px[k], Ly = ly - py[k], Lz = lz - pz[k];
      const double il = 1.0 / std::sqrt((Lx * Lx + Ly * Ly) + Lz * Lz);
      Lx *= il, Ly *= il, Lz *= il;
    }
    const double nl = (nx[k] * Lx + ny[k] * Ly) + nz[k] * Lz;
    double x;
    if constexpr (blinn) {
      const double hx = Lx + vx[k], hy = Ly + vy[k], hz = Lz + vz[k];
      const double ih = 1.0 / std::sqrt((hx * hx + hy * hy) + hz * hz);
      x = ((nx[k] * hx + ny[k] * hy) + nz[k] * hz) * ih;
    } else {
      const double rx = 2 * nl * nx[k] - Lx, ry = 2 * nl * ny[k] - Ly, rz = 2 * nl * nz[k] - Lz;
      x = (rx * vx[k] + ry * vy[k]) + rz * vz[k];
    }
    t0[k] = nl;
    t1[k] = x > 0 ? x : 0.0;
  }
}

// The light's kind and the lobe as template arguments, so that each loop is branch-free and
// vectorizes (the same arithmetic in the same order as one loop with the branches inside).
WRINKLE_CLONES void light_kernel(double lx, double ly, double lz, bool directional, bool blinn,
                                 std::size_t n, const double* __restrict px,
                                 const double* __restrict py, const double* __restrict pz,
                                 const double* __restrict nx, const double* __restrict ny,
                                 const double* __restrict nz, const double* __restrict vx,
                                 const double* __restrict vy, const double* __restrict vz,
                                 double* __restrict t0, double* __restrict t1) {
  if (directional)
    blinn ? light_body<true, true>(lx, ly, lz, n, px, py, pz, nx, ny, nz, vx, vy, vz, t0, t1)
          : light_body<true, false>(lx, ly, lz, n, px, py, pz, nx, ny, nz, vx, vy, vz, t0, t1);
  else
    blinn ? light_body<false, true>(lx, ly, lz, n, px, py, pz, nx, ny, nz, vx, vy, vz, t0, t1)
          : light_body<false, false>(lx, ly, lz, n, px, py, pz, nx, ny, nz, vx, vy, vz, t0, t1);
}

// t1 ← t1^e for a non-negative integer e, by repeated squaring (uniform over the batch).
WRINKLE_CLONES void power_kernel(unsigned e, std::size_t n, double* __restrict t1,
                                 double* __restrict r) {
  for (std::size_t k = 0; k < n; ++k) r[k] = 1.0;
  while (e) {
    if (e & 1u)
      for (std::size_t k = 0; k < n; ++k) r[k] *= t1[k];
    e >>= 1;
    if (e)
      for (std::size_t k = 0; k < n; ++k) t1[k] *= t1[k];
  }
  for (std::size_t k = 0; k < n; ++k) t1[k] = r[k];
}

// x[k] ← n·H (0 where H is below the surface), e[k] ← dᵀQd − 2, d the direction of
// H − (n·H) n (Batch::anisotropic); pow and the lobe follow.
WRINKLE_CLONES void anisotropic_kernel(
    double lx, double ly, double lz, bool directional, std::size_t n, const double* __restrict px,
    const double* __restrict py, const double* __restrict pz, const double* __restrict nx,
    const double* __restrict ny, const double* __restrict nz, const double* __restrict vx,
    const double* __restrict vy, const double* __restrict vz, const double* __restrict q0,
    const double* __restrict q1, const double* __restrict q2, const double* __restrict q3,
    const double* __restrict q4, const double* __restrict q5, double* __restrict xo,
    double* __restrict eo, double* __restrict t0) {
  const double at = directional ? 0.0 : 1.0;  // a point light: L = light − P (no branch)
  for (std::size_t k = 0; k < n; ++k) {
    double Lx = lx - at * px[k], Ly = ly - at * py[k], Lz = lz - at * pz[k];
    const double il = 1.0 / std::sqrt((Lx * Lx + Ly * Ly) + Lz * Lz);
    Lx *= il, Ly *= il, Lz *= il;
    t0[k] = (nx[k] * Lx + ny[k] * Ly) + nz[k] * Lz;
    double hx = Lx + vx[k], hy = Ly + vy[k], hz = Lz + vz[k];
    const double ih = 1.0 / std::sqrt((hx * hx + hy * hy) + hz * hz);
    hx *= ih, hy *= ih, hz *= ih;
    const double x = (nx[k] * hx + ny[k] * hy) + nz[k] * hz;
    const double tx = hx - x * nx[k], ty = hy - x * ny[k], tz = hz - x * nz[k];
    const double t2 = (tx * tx + ty * ty) + tz * tz;
    const double qq = q0[k] * tx * tx + q3[k] * ty * ty + q5[k] * tz * tz +
                      2 * (q1[k] * tx * ty + q2[k] * tx * tz + q4[k] * ty * tz);
    const double e = qq / (t2 > 0 ? t2 : 1.0) - 2;
    xo[k] = x > 0 ? x : 0.0;
    eo[k] = t2 > 0 && e > 0 ? e : 0.0;
  }
}

// t1 ← lobe · t1 where x > 0, else 0 (t1 holding pow(x, e)).
WRINKLE_CLONES void lobe_kernel(std::size_t n, const double* __restrict x,
                                const double* __restrict lobe, double* __restrict t1) {
  for (std::size_t k = 0; k < n; ++k) t1[k] = x[k] > 0 ? lobe[k] * t1[k] : 0.0;
}

WRINKLE_CLONES void accumulate_kernel(double cr_l, double cg_l, double cb_l, double ks,
                                      std::size_t n, const double* __restrict t0,
                                      const double* __restrict t1, const double* __restrict kr,
                                      const double* __restrict kg, const double* __restrict kb,
                                      double* __restrict cr, double* __restrict cg,
                                      double* __restrict cb) {
  for (std::size_t k = 0; k < n; ++k) {
    const bool lit = t0[k] > 0;
    const double d = lit ? t0[k] : 0.0;
    const double s = lit ? ks * t1[k] : 0.0;
    cr[k] += cr_l * (d * kr[k] + s);
    cg[k] += cg_l * (d * kg[k] + s);
    cb[k] += cb_l * (d * kb[k] + s);
  }
}

// The same, each pixel's contribution times w[k] (shadows, the terminator term).
WRINKLE_CLONES void accumulate_weighted_kernel(
    double cr_l, double cg_l, double cb_l, double ks, std::size_t n, const double* __restrict t0,
    const double* __restrict t1, const double* __restrict w, const double* __restrict kr,
    const double* __restrict kg, const double* __restrict kb, double* __restrict cr,
    double* __restrict cg, double* __restrict cb) {
  for (std::size_t k = 0; k < n; ++k) {
    const bool lit = t0[k] > 0;
    const double d = lit ? t0[k] : 0.0;
    const double s = lit ? ks * t1[k] : 0.0;
    cr[k] += cr_l * (d * kr[k] + s) * w[k];
    cg[k] += cg_l * (d * kg[k] + s) * w[k];
    cb[k] += cb_l * (d * kb[k] + s) * w[k];
  }
}

// Every array a __restrict parameter: GCC does not trust restrict-qualified locals taken from a
// struct, and versioning the loop for 24 arrays exceeds its limit of 10 run-time alias checks.
#define WRINKLE_SPREAD_PARAMS                                                                     \
  const double *__restrict M, const double *__restrict pm, const double *__restrict p0,           \
      const double *__restrict p1, const double *__restrict p2, const double *__restrict p3,      \
      const double *__restrict p4, const double *__restrict p5, const double *__restrict len,     \
      double cs, double s, std::size_t n, const double *__restrict nx,                            \
      const double *__restrict ny, const double *__restrict nz, double *__restrict shine,         \
      double *__restrict lobe, double *__restrict diffuse, double *__restrict q0,                 \
      double *__restrict q1, double *__restrict q2, double *__restrict q3, double *__restrict q4, \
      double *__restrict q5
#define WRINKLE_SPREAD_ARGS                                                                       \
  M, pm, p0, p1, p2, p3, p4, p5, len, cs, s, n, nx, ny, nz, shine, lobe, diffuse, q0, q1, q2, q3, \
      q4, q5

template <int mode>  // 0 toksvig, 1 isotropic footprint (phong), 2 anisotropic footprint
[[gnu::always_inline]] inline void spread_body(WRINKLE_SPREAD_PARAMS) {
  const double base = 1 / (s + 2);
  for (std::size_t k = 0; k < n; ++k) {
    const double c00 = cs * p0[k], c01 = cs * p1[k], c02 = cs * p2[k], c11 = cs * p3[k],
                 c12 = cs * p4[k], c22 = cs * p5[k];
    // W = M C Mᵀ (symmetric): rows r_i = M_i C.
    const double r00 = M[0] * c00 + M[1] * c01 + M[2] * c02,
                 r01 = M[0] * c01 + M[1] * c11 + M[2] * c12,
                 r02 = M[0] * c02 + M[1] * c12 + M[2] * c22;
    const double r10 = M[3] * c00 + M[4] * c01 + M[5] * c02,
                 r11 = M[3] * c01 + M[4] * c11 + M[5] * c12,
                 r12 = M[3] * c02 + M[4] * c12 + M[5] * c22;
    const double r20 = M[6] * c00 + M[7] * c01 + M[8] * c02,
                 r21 = M[6] * c01 + M[7] * c11 + M[8] * c12,
                 r22 = M[6] * c02 + M[7] * c12 + M[8] * c22;
    const double w00 = r00 * M[0] + r01 * M[1] + r02 * M[2],
                 w01 = r00 * M[3] + r01 * M[4] + r02 * M[5],
                 w02 = r00 * M[6] + r01 * M[7] + r02 * M[8],
                 w11 = r10 * M[3] + r11 * M[4] + r12 * M[5],
                 w12 = r10 * M[6] + r11 * M[7] + r12 * M[8],
                 w22 = r20 * M[6] + r21 * M[7] + r22 * M[8];
    const double ax = pm[3 * k], ay = pm[3 * k + 1], az = pm[3 * k + 2];  // n̄, model space
    const double mx = M[0] * ax + M[1] * ay + M[2] * az, my = M[3] * ax + M[4] * ay + M[5] * az,
                 mz = M[6] * ax + M[7] * ay + M[8] * az;
    const double il2 = 1 / (mx * mx + my * my + mz * mz);
    const double e0 = nx[k], e1 = ny[k], e2 = nz[k];
    // (I − e eᵀ) W (I − e eᵀ) / |M n̄|² = (W − e vᵀ − v eᵀ + (e·v) e eᵀ) / |M n̄|², v = W e.
    const double v0 = w00 * e0 + w01 * e1 + w02 * e2, v1 = w01 * e0 + w11 * e1 + w12 * e2,
                 v2 = w02 * e0 + w12 * e1 + w22 * e2;
    const double ev = e0 * v0 + e1 * v1 + e2 * v2;
    const double C00 = (w00 - 2 * e0 * v0 + ev * e0 * e0) * il2,
                 C01 = (w01 - e0 * v1 - v0 * e1 + ev * e0 * e1) * il2,
                 C02 = (w02 - e0 * v2 - v0 * e2 + ev * e0 * e2) * il2,
                 C11 = (w11 - 2 * e1 * v1 + ev * e1 * e1) * il2,
                 C12 = (w12 - e1 * v2 - v1 * e2 + ev * e1 * e2) * il2,
                 C22 = (w22 - 2 * e2 * v2 + ev * e2 * e2) * il2;
    const double var = 0.5 * ((C00 + C11) + C22);
    // 1 − σ², clamped to [0, 1] in a pass of its own (selects here keep GCC from vectorizing).
    const double one_minus = 1 - var;
    if constexpr (mode == 0) {
      const double L =
          len[k] == len[k] ? len[k] : std::clamp(one_minus, 0.0, 1.0);  // NaN: no map's
      const double ft = L / (L + s * (1 - L));
      shine[k] = ft * s, lobe[k] = (1 + ft * s) / (1 + s), diffuse[k] = L;
    } else if constexpr (mode == 1) {
      const double a2p = 2 * base + 8 * var;
      const double ex = 2 / a2p - 2, sp2 = ex > 0 ? ex : 0.0;
      shine[k] = sp2, lobe[k] = (sp2 + 2) * base, diffuse[k] = one_minus;
    } else {
      // A' = base I + (1 − base) e eᵀ + C has e as an eigenvector of eigenvalue 1, and on the
      // tangent plane it is A: A'⁻¹ − e eᵀ is A⁻¹ there, det A' = det A.
      const double g = 1 - base;
      const double a00 = base + g * e0 * e0 + C00, a01 = g * e0 * e1 + C01, a02 = g * e0 * e2 + C02,
                   a11 = base + g * e1 * e1 + C11, a12 = g * e1 * e2 + C12,
                   a22 = base + g * e2 * e2 + C22;
      const double i00 = a11 * a22 - a12 * a12, i01 = a02 * a12 - a01 * a22,
                   i02 = a01 * a12 - a02 * a11, i11 = a00 * a22 - a02 * a02,
                   i12 = a02 * a01 - a00 * a12, i22 = a00 * a11 - a01 * a01;
      const double det = a00 * i00 + a01 * i01 + a02 * i02;
      const double id = 1 / det;
      q0[k] = i00 * id - e0 * e0, q1[k] = i01 * id - e0 * e1, q2[k] = i02 * id - e0 * e2;
      q3[k] = i11 * id - e1 * e1, q4[k] = i12 * id - e1 * e2, q5[k] = i22 * id - e2 * e2;
      lobe[k] = base / std::sqrt(det), shine[k] = s, diffuse[k] = one_minus;
    }
  }
}

WRINKLE_CLONES void spread_kernel(int mode, WRINKLE_SPREAD_PARAMS) {
  if (mode == 0) return spread_body<0>(WRINKLE_SPREAD_ARGS);
  if (mode == 1) return spread_body<1>(WRINKLE_SPREAD_ARGS);
  spread_body<2>(WRINKLE_SPREAD_ARGS);
}
#undef WRINKLE_SPREAD_PARAMS
#undef WRINKLE_SPREAD_ARGS

}  // namespace

void spread_lobes(const double (&normal_matrix)[9], const Vec3* means,
                  const NormalSpreadArrays& spread, double shininess, bool toksvig,
                  bool anisotropic, double variance, Batch& b, double* diffuse) {
  b.varying = true;
  b.anisotropic = !toksvig && anisotropic;
  b.shine.resize(b.n), b.lobe.resize(b.n);
  for (auto& x : b.q) x.resize(b.n);  // written when anisotropic
  const auto& c = spread.cov;
  spread_kernel(toksvig       ? 0
                : anisotropic ? 2
                              : 1,
                normal_matrix, means->data(), c[0], c[1], c[2], c[3], c[4], c[5], spread.length,
                toksvig ? 1.0 : variance, shininess, b.n, b.nx.data(), b.ny.data(), b.nz.data(),
                b.shine.data(), b.lobe.data(), diffuse, b.q[0].data(), b.q[1].data(), b.q[2].data(),
                b.q[3].data(), b.q[4].data(), b.q[5].data());
  for (std::size_t k = 0; k < b.n; ++k) diffuse[k] = std::clamp(diffuse[k], 0.0, 1.0);
}

void transform(const double (&affine)[12], const double (&normal_matrix)[9], const Vec3* points,
               const Vec3* normals, bool two_sided, Batch& b) {
  transform_kernel(affine, normal_matrix, points->data(), normals->data(), two_sided, b.n,
                   b.px.data(), b.py.data(), b.pz.data(), b.nx.data(), b.ny.data(), b.nz.data(),
                   b.vx.data(), b.vy.data(), b.vz.data());
}

void ambient(double a, Batch& b) {
  for (std::size_t k = 0; k < b.n; ++k)
    b.cr[k] = a * b.kr[k], b.cg[k] = a * b.kg[k], b.cb[k] = a * b.kb[k];
}

void add_light(const Vec3& position, bool directional, const Vec3& color, Model model, double ks,
               double shininess, Batch& b, const double* weight) {
  const bool specular = ks > 0 && model != Model::lambert;
  if (!(specular && b.varying && b.anisotropic))  // (the anisotropic kernel computes n·L itself)
    light_kernel(position.x(), position.y(), position.z(), directional, model == Model::blinn_phong,
                 b.n, b.px.data(), b.py.data(), b.pz.data(), b.nx.data(), b.ny.data(), b.nz.data(),
                 b.vx.data(), b.vy.data(), b.vz.data(), b.t0.data(), b.t1.data());
  if (specular && b.varying) {
    // Per-pixel exponents: SLEEF's exp and log (simd::powr), then the lobe's scale.
    thread_local std::vector<double> x, e;
    x.resize(b.n), e.resize(b.n);
    if (b.anisotropic)
      anisotropic_kernel(position.x(), position.y(), position.z(), directional, b.n, b.px.data(),
                         b.py.data(), b.pz.data(), b.nx.data(), b.ny.data(), b.nz.data(),
                         b.vx.data(), b.vy.data(), b.vz.data(), b.q[0].data(), b.q[1].data(),
                         b.q[2].data(), b.q[3].data(), b.q[4].data(), b.q[5].data(), x.data(),
                         e.data(), b.t0.data());
    else
      x.assign(b.t1.begin(), b.t1.end()), e.assign(b.shine.begin(), b.shine.end());
    // The lobe's power as exp(e log x): its relative error (2 + 3.5 e |log x|) ulp is below
    // 1e-12 wherever the lobe exceeds e^-40, and pow's double-double log costs twice as much.
    simd::powr(x.data(), e.data(), b.t1.data(), b.n);
    lobe_kernel(b.n, x.data(), b.lobe.data(), b.t1.data());
  } else if (specular) {
    if (shininess >= 0 && shininess <= 1024 && shininess == std::floor(shininess)) {
      // A few ulp from std::pow, and vectorized: the integer exponents of every usual material.
      thread_local std::vector<double> r;
      r.resize(b.n);
      power_kernel(static_cast<unsigned>(shininess), b.n, b.t1.data(), r.data());
    } else {
      for (std::size_t k = 0; k < b.n; ++k) b.t1[k] = std::pow(b.t1[k], shininess);
    }
  }
  if (weight)
    accumulate_weighted_kernel(color.x(), color.y(), color.z(), specular ? ks : 0.0, b.n,
                               b.t0.data(), b.t1.data(), weight, b.kr.data(), b.kg.data(),
                               b.kb.data(), b.cr.data(), b.cg.data(), b.cb.data());
  else
    accumulate_kernel(color.x(), color.y(), color.z(), specular ? ks : 0.0, b.n, b.t0.data(),
                      b.t1.data(), b.kr.data(), b.kg.data(), b.kb.data(), b.cr.data(), b.cg.data(),
                      b.cb.data());
}

}  // namespace wrinkle::lighting
