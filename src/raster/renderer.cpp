#include "wrinkle/raster/renderer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "wrinkle/bump/procedural.hpp"
#include "wrinkle/raster/rasterizer.hpp"
#include "wrinkle/scene/tessellate.hpp"

namespace wrinkle {

Image render(const std::vector<RenderObject>& objects, const Mat4& view, const Mat4& projection,
             const std::vector<Light>& lights, const RenderSettings& st) {
  const int W = st.width, H = st.height;
  if (W < 1 || H < 1 || W > 16384 || H > 16384) throw std::invalid_argument("render: width and height must be 1 … 16384");
  const std::size_t npix = static_cast<std::size_t>(W) * static_cast<std::size_t>(H);
  std::vector<double> depth(npix, std::numeric_limits<double>::infinity());
  std::vector<int> object(npix, -1), triangle(npix, -1);
  std::vector<Vec3> bary(npix);

  // Pass 1: visibility.
  std::vector<Tessellation> meshes;
  for (std::size_t oi = 0; oi < objects.size(); ++oi) {
    const RenderObject& ob = objects[oi];
    TessellateOptions to;
    to.resolution = ob.resolution;
    to.resolution_v = ob.resolution_v;
    meshes.push_back(tessellate(ob.surface, to));
    const Tessellation& t = meshes.back();
    const Mat4 mvp = projection * view * ob.model;
    std::vector<Vec4> clip(t.mesh.positions.size());
    for (std::size_t k = 0; k < clip.size(); ++k) clip[k] = mvp * t.mesh.positions[k].homogeneous();
    const RasterOptions ro{W, H, st.cull_back};
    for (std::size_t ti = 0; ti < t.mesh.triangles.size(); ++ti) {
      const auto& tri = t.mesh.triangles[ti];
      const Vec4 c[3] = {clip[static_cast<std::size_t>(tri[0])], clip[static_cast<std::size_t>(tri[1])],
                         clip[static_cast<std::size_t>(tri[2])]};
      rasterize_triangle(c, ro, [&](const Fragment& f) {
        const std::size_t p = static_cast<std::size_t>(f.y) * static_cast<std::size_t>(W) + static_cast<std::size_t>(f.x);
        if (!(f.depth < depth[p])) return;  // LESS
        depth[p] = f.depth, object[p] = static_cast<int>(oi), triangle[p] = static_cast<int>(ti), bary[p] = f.bary;
      });
    }
  }

  // Pass 2: shading, batched per object.
  Image img(W, H, 4);
  for (std::size_t p = 0; p < npix; ++p)
    for (int c = 0; c < 4; ++c) img.data()[4 * p + static_cast<std::size_t>(c)] = static_cast<float>(st.clear[c]);
  const DisplacementPtr flat = std::make_shared<Constant>(0.0);
  for (std::size_t oi = 0; oi < objects.size(); ++oi) {
    const RenderObject& ob = objects[oi];
    const Tessellation& t = meshes[oi];
    std::vector<std::size_t> pixels;
    std::vector<int> faces;
    std::vector<double> u, v;
    for (std::size_t p = 0; p < npix; ++p) {
      if (object[p] != static_cast<int>(oi)) continue;
      const auto& tri = t.mesh.triangles[static_cast<std::size_t>(triangle[p])];
      Vec2 q = Vec2::Zero();
      for (int k = 0; k < 3; ++k) q += bary[p][k] * t.parameter[static_cast<std::size_t>(tri[static_cast<std::size_t>(k)])];
      pixels.push_back(p);
      faces.push_back(t.face[static_cast<std::size_t>(tri[0])]);
      u.push_back(q.x());
      v.push_back(q.y());
    }
    if (pixels.empty()) continue;
    const bool bumped = ob.bump && ob.material.bump_method != NormalMethod::none;
    std::vector<Vec3> points(pixels.size()), normals(pixels.size());
    displace_batch(ob.surface, flat, faces, u, v, NormalMethod::none, points, {});
    displace_batch(ob.surface, bumped ? ob.bump : flat, faces, u, v, bumped ? ob.material.bump_method : NormalMethod::none,
                   {}, normals);
    const Mat4 mv = view * ob.model;
    const Eigen::Matrix3d normal_matrix = mv.block<3, 3>(0, 0).inverse().transpose();
    const Material& m = ob.material;
    for (std::size_t k = 0; k < pixels.size(); ++k) {
      const Vec3 P = (mv * points[k].homogeneous()).head<3>();
      Vec3 n = (normal_matrix * normals[k]).normalized();
      const Vec3 V = (-P).normalized();
      if (!st.cull_back && n.dot(V) < 0) n = -n;  // two-sided lighting for back faces
      Vec3 colour = st.ambient * m.albedo;
      for (const Light& l : lights) {
        const Vec3 L = l.directional ? l.position.normalized() : Vec3((l.position - P).normalized());
        const double nl = n.dot(L);
        if (nl <= 0) continue;
        const Vec3 Hv = (L + V).normalized();
        const double spec = m.specular > 0 ? std::pow(std::max(n.dot(Hv), 0.0), m.shininess) * m.specular : 0.0;
        colour += l.colour.cwiseProduct(nl * m.albedo + Vec3::Constant(spec));
      }
      float* px = img.data() + 4 * pixels[k];
      for (int c = 0; c < 3; ++c) px[c] = static_cast<float>(std::clamp(colour[c], 0.0, 1.0));
      px[3] = 1.0f;
    }
  }
  return img;
}

}  // namespace wrinkle
