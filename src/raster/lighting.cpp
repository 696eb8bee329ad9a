// Per-pixel lighting on SoA batches (src/raster/detail/lighting.hpp).
#include "detail/lighting.hpp"

#include <cmath>

#include "../core/detail/simd.hpp"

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

WRINKLE_CLONES void light_kernel(double lx, double ly, double lz, bool directional, bool blinn,
                                 std::size_t n, const double* __restrict px,
                                 const double* __restrict py, const double* __restrict pz,
                                 const double* __restrict nx, const double* __restrict ny,
                                 const double* __restrict nz, const double* __restrict vx,
                                 const double* __restrict vy, const double* __restrict vz,
                                 double* __restrict t0, double* __restrict t1) {
  for (std::size_t k = 0; k < n; ++k) {
    double Lx = lx, Ly = ly, Lz = lz;
    if (!directional) {
      Lx = lx - px[k], Ly = ly - py[k], Lz = lz - pz[k];
      const double il = 1.0 / std::sqrt((Lx * Lx + Ly * Ly) + Lz * Lz);
      Lx *= il, Ly *= il, Lz *= il;
    }
    const double nl = (nx[k] * Lx + ny[k] * Ly) + nz[k] * Lz;
    double x;
    if (blinn) {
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

}  // namespace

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
  light_kernel(position.x(), position.y(), position.z(), directional, model == Model::blinn_phong,
               b.n, b.px.data(), b.py.data(), b.pz.data(), b.nx.data(), b.ny.data(), b.nz.data(),
               b.vx.data(), b.vy.data(), b.vz.data(), b.t0.data(), b.t1.data());
  const bool specular = ks > 0 && model != Model::lambert;
  if (specular) {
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
