// glTF 2.0 import over tinygltf: the file is parsed by tinygltf, every number we read is
// checked here first (tinygltf trusts accessor counts, offsets and strides).
#include "wrinkle/scene/gltf.hpp"

#include <cmath>
#include <cstring>
#include <filesystem>
#include <functional>
#include <optional>
#include <set>
#include <span>
#include <string>

#include <tiny_gltf.h>

#include "../core/detail/path.hpp"
#include "wrinkle/core/limits.hpp"

namespace wrinkle::scene {
namespace {

struct Reader {
  const tinygltf::Model& model;
  std::string file;

  [[noreturn]] void fail(const std::string& where, const std::string& what) const {
    throw GltfError(file + ": " + where + ": " + what);
  }

  static const char* type_name(int t) {
    switch (t) {
      case TINYGLTF_TYPE_SCALAR:
        return "SCALAR";
      case TINYGLTF_TYPE_VEC2:
        return "VEC2";
      case TINYGLTF_TYPE_VEC3:
        return "VEC3";
      case TINYGLTF_TYPE_VEC4:
        return "VEC4";
      default:
        return "a matrix";
    }
  }

  // Accessor `index`, checked against its buffer view and buffer: its element count, then
  // fn(i, x) for each element i with its components x[0 … 3] as doubles (normalized integers
  // mapped to [0, 1] or [−1, 1]).
  template <class Fn>
  std::size_t read(int index, const std::string& where, int type, bool allow_normalized,
                   bool allow_integers, Fn fn) const {
    if (index < 0 || static_cast<std::size_t>(index) >= model.accessors.size())
      fail(where, "accessor " + std::to_string(index) + " does not exist (the file has " +
                      std::to_string(model.accessors.size()) + ")");
    const tinygltf::Accessor& a = model.accessors[static_cast<std::size_t>(index)];
    const std::string at = where + " (accessors[" + std::to_string(index) + "])";
    if (a.type != type)
      fail(at, std::string("is ") + type_name(a.type) + ", not " + type_name(type));
    if (a.sparse.isSparse) fail(at, "sparse accessors are not supported");
    const int comps = type == TINYGLTF_TYPE_SCALAR ? 1 : type;
    int size = 0;
    switch (a.componentType) {
      case TINYGLTF_COMPONENT_TYPE_FLOAT:
        size = 4;
        break;
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      case TINYGLTF_COMPONENT_TYPE_BYTE:
        size = 1;
        break;
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      case TINYGLTF_COMPONENT_TYPE_SHORT:
        size = 2;
        break;
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
        size = 4;
        break;
      default:
        fail(at, "component type " + std::to_string(a.componentType) + " is not allowed");
    }
    const bool is_float = a.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT;
    if (!is_float && !(allow_integers || (allow_normalized && a.normalized)))
      fail(at, "component type " + std::to_string(a.componentType) +
                   (allow_normalized ? " must be float or normalized" : " must be float"));
    const std::size_t count = a.count;
    // What the caller will keep per element (a Vec3 or so, and its share of the triangles).
    check_memory(count * 64, file + ": " + at);
    if (a.bufferView < 0) {  // no data: zeros, as the spec says
      const double zero[4] = {0, 0, 0, 0};
      for (std::size_t i = 0; i < count; ++i) fn(i, zero);
      return count;
    }
    if (static_cast<std::size_t>(a.bufferView) >= model.bufferViews.size())
      fail(at, "buffer view " + std::to_string(a.bufferView) + " does not exist");
    const tinygltf::BufferView& view = model.bufferViews[static_cast<std::size_t>(a.bufferView)];
    if (view.buffer < 0 || static_cast<std::size_t>(view.buffer) >= model.buffers.size())
      fail(at, "buffer view " + std::to_string(a.bufferView) + " names buffer " +
                   std::to_string(view.buffer) + ", which does not exist");
    const std::vector<unsigned char>& data =
        model.buffers[static_cast<std::size_t>(view.buffer)].data;
    const std::size_t element = static_cast<std::size_t>(size * comps);
    const std::size_t stride = view.byteStride ? view.byteStride : element;
    if (stride < element)
      fail(at, "byte stride " + std::to_string(stride) + " is shorter than an element (" +
                   std::to_string(element) + " bytes)");
    if (view.byteOffset > data.size() || view.byteLength > data.size() - view.byteOffset)
      fail(at, "buffer view " + std::to_string(a.bufferView) + " (" +
                   std::to_string(view.byteLength) + " bytes at " +
                   std::to_string(view.byteOffset) + ") runs past its buffer of " +
                   std::to_string(data.size()) + " bytes");
    // byteOffset + (count − 1) stride + element ≤ byteLength, without overflow.
    const std::size_t avail = a.byteOffset <= view.byteLength ? view.byteLength - a.byteOffset : 0;
    if (count > 0 && (a.byteOffset > view.byteLength || avail < element ||
                      (count - 1) > (avail - element) / stride))
      fail(at, std::to_string(count) + " elements of " + std::to_string(element) +
                   " bytes, stride " + std::to_string(stride) + ", from byte " +
                   std::to_string(a.byteOffset) + " run past buffer view " +
                   std::to_string(a.bufferView) + " (" + std::to_string(view.byteLength) +
                   " bytes)");
    const unsigned char* base = data.data() + view.byteOffset + a.byteOffset;
    double x4[4] = {0, 0, 0, 0};
    for (std::size_t i = 0; i < count; ++i) {
      for (int c = 0; c < comps; ++c) {
        const unsigned char* p = base + i * stride + static_cast<std::size_t>(c * size);
        double x = 0;
        switch (a.componentType) {
          case TINYGLTF_COMPONENT_TYPE_FLOAT: {
            float f;
            std::memcpy(&f, p, 4);
            x = f;
            break;
          }
          case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
            x = a.normalized ? *p / 255.0 : *p;
            break;
          case TINYGLTF_COMPONENT_TYPE_BYTE: {
            const auto s = static_cast<signed char>(*p);
            x = a.normalized ? std::max(s / 127.0, -1.0) : s;
            break;
          }
          case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
            std::uint16_t s;
            std::memcpy(&s, p, 2);
            x = a.normalized ? s / 65535.0 : s;
            break;
          }
          case TINYGLTF_COMPONENT_TYPE_SHORT: {
            std::int16_t s;
            std::memcpy(&s, p, 2);
            x = a.normalized ? std::max(s / 32767.0, -1.0) : s;
            break;
          }
          default: {
            std::uint32_t s;
            std::memcpy(&s, p, 4);
            x = s;
          }
        }
        if (!std::isfinite(x)) fail(at, "element " + std::to_string(i) + " is not finite");
        x4[c] = x;
      }
      fn(i, static_cast<const double*>(x4));
    }
    return count;
  }

  Eigen::Matrix4d local(const tinygltf::Node& n, const std::string& where) const {
    Eigen::Matrix4d M = Eigen::Matrix4d::Identity();
    if (!n.matrix.empty()) {
      if (n.matrix.size() != 16) fail(where + ".matrix", "needs 16 numbers");
      for (int k = 0; k < 16; ++k) M(k % 4, k / 4) = n.matrix[static_cast<std::size_t>(k)];
    } else {
      Eigen::Affine3d T = Eigen::Affine3d::Identity();
      if (!n.translation.empty()) {
        if (n.translation.size() != 3) fail(where + ".translation", "needs 3 numbers");
        T.translate(Vec3(n.translation[0], n.translation[1], n.translation[2]));
      }
      if (!n.rotation.empty()) {
        if (n.rotation.size() != 4) fail(where + ".rotation", "needs 4 numbers (x, y, z, w)");
        const Eigen::Quaterniond q(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]);
        if (!(q.norm() > 0)) fail(where + ".rotation", "is not a unit quaternion");
        T.rotate(q.normalized());
      }
      if (!n.scale.empty()) {
        if (n.scale.size() != 3) fail(where + ".scale", "needs 3 numbers");
        T.scale(Vec3(n.scale[0], n.scale[1], n.scale[2]));
      }
      M = T.matrix();
    }
    if (!M.allFinite()) fail(where, "its transform is not finite");
    return M;
  }

  void primitive(const tinygltf::Primitive& pr, const Eigen::Matrix4d& M, const std::string& where,
                 GltfAsset& out) const {
    if (pr.mode != TINYGLTF_MODE_TRIANGLES && pr.mode != TINYGLTF_MODE_TRIANGLE_STRIP &&
        pr.mode != TINYGLTF_MODE_TRIANGLE_FAN && pr.mode != -1)
      return;  // points and lines have no surface
    const auto attribute = [&](const char* name) {
      const auto it = pr.attributes.find(name);
      return it == pr.attributes.end() ? -1 : it->second;
    };
    const std::string at = where + ".attributes.";
    if (attribute("POSITION") < 0) fail(where + ".attributes", "has no POSITION");
    GltfPrimitive g;
    g.where = where;
    g.material = pr.material;
    const Eigen::Matrix3d A = M.topLeftCorner<3, 3>();
    const Vec3 shift = M.topRightCorner<3, 1>();
    const Eigen::Matrix3d Nm = A.inverse().transpose();
    if (!Nm.allFinite()) fail(where, "the node's transform is singular");
    const int position = attribute("POSITION");
    if (position >= 0 && static_cast<std::size_t>(position) < model.accessors.size())
      g.mesh.positions.reserve(model.accessors[static_cast<std::size_t>(position)].count);
    const std::size_t nv = read(position, at + "POSITION", TINYGLTF_TYPE_VEC3, false, false,
                                [&](std::size_t, const double* x) {
                                  g.mesh.positions.push_back(A * Vec3(x[0], x[1], x[2]) + shift);
                                });
    // An attribute of one element per vertex, each given to `keep`.
    const auto per_vertex = [&](const char* name, int type, auto keep) {
      const int k = attribute(name);
      if (k < 0) return false;
      if (static_cast<std::size_t>(k) < model.accessors.size() &&
          model.accessors[static_cast<std::size_t>(k)].count != nv)
        fail(at + name, std::to_string(model.accessors[static_cast<std::size_t>(k)].count) +
                            " elements for " + std::to_string(nv) + " positions");
      read(k, at + name, type, true, false, keep);
      return true;
    };
    g.mesh.normals.reserve(attribute("NORMAL") >= 0 ? nv : 0);
    per_vertex("NORMAL", TINYGLTF_TYPE_VEC3, [&](std::size_t i, const double* x) {
      const Vec3 n = Nm * Vec3(x[0], x[1], x[2]);
      if (!(n.squaredNorm() > 0)) fail(at + "NORMAL", "normal " + std::to_string(i) + " is zero");
      g.mesh.normals.push_back(n.normalized());
    });
    g.mesh.uvs.reserve(attribute("TEXCOORD_0") >= 0 ? nv : 0);
    per_vertex("TEXCOORD_0", TINYGLTF_TYPE_VEC2,
               [&](std::size_t, const double* x) { g.mesh.uvs.emplace_back(x[0], 1 - x[1]); });
    const bool mirrored = A.determinant() < 0;
    per_vertex("TANGENT", TINYGLTF_TYPE_VEC4, [&](std::size_t i, const double* x) {
      const Vec3 t = A * Vec3(x[0], x[1], x[2]);
      if (!(t.squaredNorm() > 0) || (x[3] != 1 && x[3] != -1))
        fail(at + "TANGENT",
             "tangent " + std::to_string(i) + " is zero or its w is not ±1 (the bitangent sign)");
      const Vec3 u = t.normalized();
      // A mirroring transform reverses N × T against the transformed bitangent: w flips.
      g.tangents.emplace_back(u.x(), u.y(), u.z(), mirrored ? -x[3] : x[3]);
    });
    std::vector<std::size_t> index;
    if (pr.indices >= 0) {
      if (static_cast<std::size_t>(pr.indices) < model.accessors.size())
        index.reserve(model.accessors[static_cast<std::size_t>(pr.indices)].count);
      read(pr.indices, where + ".indices", TINYGLTF_TYPE_SCALAR, false, true,
           [&](std::size_t k, const double* x) {
             if (!(x[0] < static_cast<double>(nv)))
               fail(where + ".indices", "index " + std::to_string(k) + " = " +
                                            std::to_string(static_cast<long long>(x[0])) +
                                            " is not a vertex (" + std::to_string(nv) +
                                            " of them)");
             index.push_back(static_cast<std::size_t>(x[0]));
           });
    } else {
      index.resize(nv);
      for (std::size_t i = 0; i < nv; ++i) index[i] = i;
    }
    g.mesh.triangles.reserve(index.size() / 3);
    const bool flip = A.determinant() < 0;
    const auto add = [&](std::size_t a, std::size_t b, std::size_t c) {
      if (flip) std::swap(b, c);
      g.mesh.triangles.push_back({static_cast<int>(a), static_cast<int>(b), static_cast<int>(c)});
    };
    if (pr.mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
      for (std::size_t k = 0; k + 2 < index.size(); ++k)
        k % 2 ? add(index[k + 1], index[k], index[k + 2])
              : add(index[k], index[k + 1], index[k + 2]);
    } else if (pr.mode == TINYGLTF_MODE_TRIANGLE_FAN) {
      for (std::size_t k = 1; k + 1 < index.size(); ++k) add(index[0], index[k], index[k + 1]);
    } else {
      if (index.size() % 3)
        fail(pr.indices >= 0 ? where + ".indices" : at + "POSITION",
             std::to_string(index.size()) + " corners is not a whole number of triangles");
      for (std::size_t k = 0; k + 2 < index.size(); k += 3)
        add(index[k], index[k + 1], index[k + 2]);
    }
    out.primitives.push_back(std::move(g));
  }
};

// --- images, materials, cameras, lights ------------------------------------------------------

// The width and height a JPEG declares (its first start-of-frame marker), or {0, 0}.
std::pair<std::size_t, std::size_t> jpeg_size(const unsigned char* p, std::size_t n) {
  std::size_t i = 2;  // after FF D8
  while (i + 9 < n) {
    if (p[i] != 0xFF) return {0, 0};
    const unsigned char m = p[i + 1];
    const std::size_t len = static_cast<std::size_t>(p[i + 2]) << 8 | p[i + 3];
    if (m >= 0xC0 && m <= 0xCF && m != 0xC4 && m != 0xC8 && m != 0xCC)
      return {static_cast<std::size_t>(p[i + 7]) << 8 | p[i + 8],
              static_cast<std::size_t>(p[i + 5]) << 8 | p[i + 6]};
    i += 2 + len;
  }
  return {0, 0};
}

struct ImageSink {
  std::string file;
  bool decode = false;
  std::vector<std::optional<Image>> images;
  std::vector<std::string> errors;  // why image k was not decoded
};

// tinygltf's image callback: decodes PNG with wrinkle's reader and JPEG with tinygltf's
// stb_image (after checking its declared size against the budget); keeps errors for later
// (an image no material uses may stay unreadable).
bool decode_image(tinygltf::Image* image, const int index, std::string*, std::string*, int, int,
                  const unsigned char* bytes, int size, void* user) {
  auto& sink = *static_cast<ImageSink*>(user);
  if (!sink.decode || index < 0) return true;
  const auto k = static_cast<std::size_t>(index);
  if (sink.images.size() <= k) sink.images.resize(k + 1), sink.errors.resize(k + 1);
  const std::string name = sink.file + ": images[" + std::to_string(index) + "]";
  const auto n = static_cast<std::size_t>(std::max(size, 0));
  try {
    if (n >= 8 && bytes[0] == 0x89 && bytes[1] == 'P' && bytes[2] == 'N' && bytes[3] == 'G') {
      sink.images[k] = decode_png(std::span<const unsigned char>(bytes, n), name);
    } else if (n >= 4 && bytes[0] == 0xFF && bytes[1] == 0xD8) {
      const auto [w, h] = jpeg_size(bytes, n);
      if (w == 0 || h == 0) throw ImageError(name + ": not a valid JPEG (no frame header)");
      if (w > static_cast<std::size_t>(kMaxImageSide) ||
          h > static_cast<std::size_t>(kMaxImageSide))
        throw ImageError(name + ": " + std::to_string(w) + " x " + std::to_string(h) +
                         " texels exceeds " + std::to_string(kMaxImageSide) + " a side");
      check_memory(w * h * 24, name + ": a JPEG of " + std::to_string(w) + " x " +
                                   std::to_string(h) + " texels");
      std::string err, warn;
      tinygltf::Image raw;
      if (!tinygltf::LoadImageData(&raw, index, &err, &warn, 0, 0, bytes, size, nullptr) ||
          raw.width <= 0 || raw.height <= 0 || raw.bits != 8 || raw.component < 1 ||
          raw.component > 4 ||
          raw.image.size() != static_cast<std::size_t>(raw.width) *
                                  static_cast<std::size_t>(raw.height) *
                                  static_cast<std::size_t>(raw.component))
        throw ImageError(name + ": not a valid JPEG" + (err.empty() ? "" : " (" + err + ")"));
      Image img(raw.width, raw.height, raw.component);
      for (int y = 0; y < raw.height; ++y)
        for (int x = 0; x < raw.width; ++x)
          for (int c = 0; c < raw.component; ++c)
            img.at(x, raw.height - 1 - y, c) =  // rows run top to bottom in the file
                static_cast<float>(
                    raw.image[(static_cast<std::size_t>(y) * raw.width + x) * raw.component + c] /
                    255.0);
      sink.images[k] = std::move(img);
    } else {
      throw ImageError(name + ": neither PNG nor JPEG (the formats glTF allows)");
    }
  } catch (const Error& e) {
    sink.errors[k] = e.what();
  }
  (void)image;
  return true;
}

struct Extras {
  const Reader& r;

  static double number(const tinygltf::Value& v, double fallback) {
    return v.IsNumber() ? v.GetNumberAsDouble() : fallback;
  }

  // {"index", "texCoord", "extensions": {"KHR_texture_transform": …}} at `where`.
  template <class Info>
  GltfTexture texture(const Info& info, const std::string& where) const {
    const tinygltf::Model& m = r.model;
    if (info.index < 0 || static_cast<std::size_t>(info.index) >= m.textures.size())
      r.fail(where + ".index", "texture " + std::to_string(info.index) + " does not exist");
    const tinygltf::Texture& t = m.textures[static_cast<std::size_t>(info.index)];
    GltfTexture out;
    out.image = t.source;
    if (t.source < 0 || static_cast<std::size_t>(t.source) >= m.images.size())
      r.fail("textures[" + std::to_string(info.index) + "].source",
             "image " + std::to_string(t.source) + " does not exist");
    if (t.sampler >= 0) {
      if (static_cast<std::size_t>(t.sampler) >= m.samplers.size())
        r.fail("textures[" + std::to_string(info.index) + "].sampler",
               "sampler " + std::to_string(t.sampler) + " does not exist");
      const tinygltf::Sampler& s = m.samplers[static_cast<std::size_t>(t.sampler)];
      const auto wrap = [](int w) {
        return w == TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE     ? Wrap::clamp_to_edge
               : w == TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT ? Wrap::mirrored_repeat
                                                            : Wrap::repeat;
      };
      out.sampler.wrap_s = wrap(s.wrapS), out.sampler.wrap_t = wrap(s.wrapT);
      out.sampler.filter = s.minFilter == TINYGLTF_TEXTURE_FILTER_NEAREST  ? Filter::nearest
                           : s.minFilter == TINYGLTF_TEXTURE_FILTER_LINEAR ? Filter::bilinear
                                                                           : Filter::trilinear;
    }
    int tex_coord = info.texCoord;
    const auto ext = info.extensions.find("KHR_texture_transform");
    if (ext != info.extensions.end()) {
      const tinygltf::Value& x = ext->second;
      const std::string at = where + ".extensions.KHR_texture_transform";
      Vec2 offset(0, 0), scale(1, 1);
      const auto pair = [&](const char* key, Vec2& v) {
        if (!x.Has(key)) return;
        const tinygltf::Value& a = x.Get(key);
        if (!a.IsArray() || a.ArrayLen() != 2 || !a.Get(0).IsNumber() || !a.Get(1).IsNumber())
          r.fail(at + "." + key, "expected an array of 2 numbers");
        v = Vec2(a.Get(0).GetNumberAsDouble(), a.Get(1).GetNumberAsDouble());
        if (!v.allFinite()) r.fail(at + "." + key, "is not finite");
      };
      pair("offset", offset);
      pair("scale", scale);
      const double rot = number(x.Get("rotation"), 0);
      if (!std::isfinite(rot)) r.fail(at + ".rotation", "is not finite");
      if (x.Has("texCoord")) tex_coord = static_cast<int>(number(x.Get("texCoord"), 0));
      // glTF: uv' = offset + R S uv, R = [[cos, sin], [−sin, cos]] (the extension's example:
      // offset [0, 1], rotation π/2, scale ½ picks the lower-left quadrant). In wrinkle's
      // (s, t) = (u, 1 − v) = D uv + e, D = diag(1, −1), e = (0, 1), the map is
      // st' = (D M D) st + D (M e + offset) + e with M = R S.
      const double c = std::cos(rot), s = std::sin(rot);
      Eigen::Matrix2d M;
      M << c * scale.x(), s * scale.y(), -s * scale.x(), c * scale.y();
      const Eigen::Matrix2d D = Vec2(1, -1).asDiagonal();
      const Vec2 e(0, 1);
      out.transform.A = D * M * D;
      out.transform.b = D * (M * e + offset) + e;
    }
    if (tex_coord != 0)
      r.fail(where + ".texCoord", "TEXCOORD_" + std::to_string(tex_coord) +
                                      " is not supported (wrinkle reads TEXCOORD_0 only)");
    return out;
  }

  GltfMaterial material(std::size_t k) const {
    const tinygltf::Material& m = r.model.materials[k];
    GltfMaterial out;
    out.name = m.name;
    out.where = "materials[" + std::to_string(k) + "]";
    const std::string pbr = out.where + ".pbrMetallicRoughness";
    const auto& p = m.pbrMetallicRoughness;
    if (p.baseColorFactor.size() != 4) r.fail(pbr + ".baseColorFactor", "needs 4 numbers");
    out.base_color = Vec4(p.baseColorFactor[0], p.baseColorFactor[1], p.baseColorFactor[2],
                          p.baseColorFactor[3]);
    if (!out.base_color.allFinite() || (out.base_color.array() < 0).any() ||
        (out.base_color.array() > 1).any())
      r.fail(pbr + ".baseColorFactor", "must be 4 numbers from 0 to 1");
    out.metallic = p.metallicFactor, out.roughness = p.roughnessFactor;
    if (!(out.metallic >= 0 && out.metallic <= 1))
      r.fail(pbr + ".metallicFactor", "must be from 0 to 1");
    if (!(out.roughness >= 0 && out.roughness <= 1))
      r.fail(pbr + ".roughnessFactor", "must be from 0 to 1");
    if (p.baseColorTexture.index >= 0)
      out.base_color_texture = texture(p.baseColorTexture, pbr + ".baseColorTexture");
    if (m.normalTexture.index >= 0) {
      out.normal_texture = texture(m.normalTexture, out.where + ".normalTexture");
      out.normal_scale = m.normalTexture.scale;
      if (!std::isfinite(out.normal_scale))
        r.fail(out.where + ".normalTexture.scale", "is not finite");
    }
    out.blend = m.alphaMode == "BLEND";
    if (m.alphaMode == "MASK") out.unsupported.push_back("alphaMode MASK (drawn opaque)");
    if (p.metallicRoughnessTexture.index >= 0)
      out.unsupported.push_back(
          "pbrMetallicRoughness.metallicRoughnessTexture (the factors are used)");
    if (m.occlusionTexture.index >= 0) out.unsupported.push_back("occlusionTexture");
    if (m.emissiveTexture.index >= 0) out.unsupported.push_back("emissiveTexture");
    if (m.emissiveFactor.size() == 3 &&
        (m.emissiveFactor[0] != 0 || m.emissiveFactor[1] != 0 || m.emissiveFactor[2] != 0))
      out.unsupported.push_back("emissiveFactor");
    for (const auto& [name, value] : m.extensions) {
      (void)value;
      out.unsupported.push_back("extensions." + name);
    }
    return out;
  }

  // The camera and light instances of node `n` (global transform M).
  void node(const tinygltf::Node& n, const Eigen::Matrix4d& M, const std::string& where,
            GltfAsset& out) const {
    const tinygltf::Model& m = r.model;
    // Rigid part of the node's frame: cameras and lights ignore scale.
    const auto rigid = [&](const std::string& at) {
      Eigen::Matrix4d R = M;
      for (int c = 0; c < 3; ++c) {
        const double len = R.block<3, 1>(0, c).norm();
        if (!(len > 0)) r.fail(at, "the node's transform is singular");
        R.block<3, 1>(0, c) /= len;
      }
      return R;
    };
    if (n.camera >= 0) {
      const std::string at = "cameras[" + std::to_string(n.camera) + "]";
      if (static_cast<std::size_t>(n.camera) >= m.cameras.size())
        r.fail(where + ".camera", "camera " + std::to_string(n.camera) + " does not exist");
      const tinygltf::Camera& c = m.cameras[static_cast<std::size_t>(n.camera)];
      if (c.type != "perspective")
        r.fail(at + ".type", "'" + c.type + "' cameras are not supported (only perspective)");
      GltfCamera cam;
      cam.where = where + " " + at;
      cam.camera_to_world = rigid(where);
      const auto& p = c.perspective;
      if (!(p.yfov > 0 && p.yfov < kPi))
        r.fail(at + ".perspective.yfov", "must be between 0 and π radians");
      if (!(p.znear > 0)) r.fail(at + ".perspective.znear", "must be positive");
      if (!(p.zfar == 0 || p.zfar > p.znear))
        r.fail(at + ".perspective.zfar", "must be greater than znear");
      if (!(p.aspectRatio >= 0 && std::isfinite(p.aspectRatio)))
        r.fail(at + ".perspective.aspectRatio", "must be positive");
      cam.yfov_degrees = p.yfov * 180 / kPi;
      cam.znear = p.znear, cam.zfar = p.zfar, cam.aspect = p.aspectRatio;
      out.cameras.push_back(cam);
    }
    const auto ext = n.extensions.find("KHR_lights_punctual");
    if (ext != n.extensions.end() && ext->second.Has("light")) {
      const tinygltf::Value& li = ext->second.Get("light");
      const std::string at0 = where + ".extensions.KHR_lights_punctual.light";
      if (!li.IsInt() || li.Get<int>() < 0 ||
          static_cast<std::size_t>(li.Get<int>()) >= m.lights.size())
        r.fail(at0, "names no light of extensions.KHR_lights_punctual.lights");
      const auto k = static_cast<std::size_t>(li.Get<int>());
      const tinygltf::Light& l = m.lights[k];
      const std::string at = "extensions.KHR_lights_punctual.lights[" + std::to_string(k) + "]";
      GltfLight g;
      g.where = where + " " + at;
      g.type = l.type == "directional" ? GltfLight::Type::directional
               : l.type == "spot"      ? GltfLight::Type::spot
               : l.type == "point"
                   ? GltfLight::Type::point
                   : (r.fail(at + ".type", "'" + l.type + "' is not directional, point or spot"),
                      GltfLight::Type::point);
      if (!l.color.empty()) {
        if (l.color.size() != 3) r.fail(at + ".color", "needs 3 numbers");
        g.color = Vec3(l.color[0], l.color[1], l.color[2]);
      }
      g.intensity = l.intensity;
      if (!g.color.allFinite() || (g.color.array() < 0).any())
        r.fail(at + ".color", "must be 3 non-negative numbers");
      if (!(g.intensity >= 0 && std::isfinite(g.intensity)))
        r.fail(at + ".intensity", "must be a non-negative number");
      const Eigen::Matrix4d R = rigid(where);
      g.position = R.block<3, 1>(0, 3);
      g.direction = -R.block<3, 1>(0, 2);
      out.lights.push_back(g);
    }
  }
};

}  // namespace

GltfAsset read_gltf(const std::string& path, const GltfReadOptions& options) {
  const std::string ext = detail::lower_extension(path);
  if (ext != "gltf" && ext != "glb")
    throw GltfError(path + ": not a glTF file (expected .gltf or .glb)");
  std::error_code ec;
  const auto bytes = std::filesystem::file_size(path, ec);
  if (ec) throw GltfError(path + ": cannot open (" + ec.message() + ")");
  // tinygltf holds the file, its decoded buffers and the parsed JSON at once.
  try {
    check_memory(static_cast<std::size_t>(bytes) * 8,
                 path + ": a glTF file of " + std::to_string(bytes) + " bytes");
  } catch (const Error& e) {
    throw GltfError(e.what());
  }
  tinygltf::TinyGLTF loader;
  ImageSink sink;
  sink.file = path;
  sink.decode = options.images;
  loader.SetImageLoader(decode_image, &sink);
  tinygltf::Model model;
  std::string err, warn;
  bool ok = false;
  try {  // tinygltf reports by its return value, but its JSON library may throw
    ok = ext == "glb" ? loader.LoadBinaryFromFile(&model, &err, &warn, path)
                      : loader.LoadASCIIFromFile(&model, &err, &warn, path);
  } catch (const std::exception& e) {
    throw GltfError(path + ": " + e.what());
  }
  if (!ok) {
    while (!err.empty() && (err.back() == '\n' || err.back() == ' ')) err.pop_back();
    throw GltfError(path + ": " + (err.empty() ? "cannot read" : err));
  }
  const Reader r{model, path};
  const Extras x{r};
  GltfAsset out;
  for (std::size_t k = 0; k < model.materials.size(); ++k) out.materials.push_back(x.material(k));
  std::vector<int> roots;
  const int scene = model.defaultScene >= 0 ? model.defaultScene : model.scenes.empty() ? -1 : 0;
  if (scene >= 0) {
    if (static_cast<std::size_t>(scene) >= model.scenes.size())
      r.fail("scene", "scene " + std::to_string(scene) + " does not exist");
    roots = model.scenes[static_cast<std::size_t>(scene)].nodes;
  } else {  // no scenes: every node that is nobody's child
    std::vector<char> child(model.nodes.size());
    for (const tinygltf::Node& n : model.nodes)
      for (const int c : n.children)
        if (c >= 0 && static_cast<std::size_t>(c) < child.size())
          child[static_cast<std::size_t>(c)] = 1;
    for (std::size_t i = 0; i < model.nodes.size(); ++i)
      if (!child[i]) roots.push_back(static_cast<int>(i));
  }
  std::set<int> on_path;
  const std::function<void(int, const Eigen::Matrix4d&)> visit =
      [&](int i, const Eigen::Matrix4d& parent) {
        const std::string where = "nodes[" + std::to_string(i) + "]";
        if (i < 0 || static_cast<std::size_t>(i) >= model.nodes.size())
          r.fail(where,
                 "does not exist (the file has " + std::to_string(model.nodes.size()) + " nodes)");
        if (!on_path.insert(i).second)
          r.fail(where, "is its own ancestor (a cycle in the node tree)");
        const tinygltf::Node& n = model.nodes[static_cast<std::size_t>(i)];
        const Eigen::Matrix4d M = parent * r.local(n, where);
        x.node(n, M, where, out);
        if (n.mesh >= 0) {
          if (static_cast<std::size_t>(n.mesh) >= model.meshes.size())
            r.fail(where + ".mesh", "mesh " + std::to_string(n.mesh) + " does not exist");
          const tinygltf::Mesh& mesh = model.meshes[static_cast<std::size_t>(n.mesh)];
          for (std::size_t p = 0; p < mesh.primitives.size(); ++p)
            r.primitive(
                mesh.primitives[p], M,
                "meshes[" + std::to_string(n.mesh) + "].primitives[" + std::to_string(p) + "]",
                out);
        }
        for (const int c : n.children) visit(c, M);
        on_path.erase(i);
      };
  for (const int i : roots) visit(i, Eigen::Matrix4d::Identity());
  if (out.primitives.empty()) throw GltfError(path + ": the scene has no triangles");
  for (const GltfPrimitive& p : out.primitives)
    if (p.material >= static_cast<int>(out.materials.size()))
      r.fail(p.where + ".material", "material " + std::to_string(p.material) + " does not exist");
  if (options.images) {  // every image a material uses must have been read
    sink.images.resize(model.images.size());
    sink.errors.resize(model.images.size());
    for (const GltfMaterial& m : out.materials)
      for (const auto* t : {&m.base_color_texture, &m.normal_texture}) {
        if (!*t) continue;
        const auto k = static_cast<std::size_t>((*t)->image);
        if (sink.images[k]) continue;
        const tinygltf::Image& im = model.images[k];
        if (!sink.errors[k].empty()) throw GltfError(sink.errors[k]);
        throw GltfError(path + ": images[" + std::to_string(k) + "]" +
                        (im.uri.empty() ? "" : " ('" + im.uri + "')") +
                        ": cannot be read (used by " + m.where + ")");
      }
    for (auto& im : sink.images) out.images.push_back(im ? std::move(*im) : Image());
  }
  return out;
}

namespace {
// The file's per-vertex tangents as per-corner ones, for `triangles` (the primitive's own).
void add_corner_tangents(const std::vector<std::array<int, 3>>& triangles,
                         const std::vector<Eigen::Vector4d>& tangents, TriangleMesh& m) {
  for (const auto& t : triangles)
    for (const int v : t) m.corner_tangents.push_back(tangents[static_cast<std::size_t>(v)]);
}
}  // namespace

TriangleMesh primitive_mesh(GltfPrimitive&& p) {
  TriangleMesh m = std::move(p.mesh);
  if (!p.tangents.empty() && !m.normals.empty()) add_corner_tangents(m.triangles, p.tangents, m);
  return m;
}

TriangleMesh merge_primitives(GltfAsset&& asset) {
  if (asset.primitives.size() == 1) return primitive_mesh(std::move(asset.primitives[0]));
  return merge_primitives(static_cast<const GltfAsset&>(asset));
}

TriangleMesh merge_primitives(const GltfAsset& asset) {
  TriangleMesh m;
  bool normals = true, uvs = true, tangents = true;
  for (const GltfPrimitive& p : asset.primitives)
    normals &= !p.mesh.normals.empty(), uvs &= !p.mesh.uvs.empty(), tangents &= !p.tangents.empty();
  for (const GltfPrimitive& p : asset.primitives) {
    const int base = static_cast<int>(m.positions.size());
    m.positions.insert(m.positions.end(), p.mesh.positions.begin(), p.mesh.positions.end());
    if (normals) m.normals.insert(m.normals.end(), p.mesh.normals.begin(), p.mesh.normals.end());
    if (uvs) m.uvs.insert(m.uvs.end(), p.mesh.uvs.begin(), p.mesh.uvs.end());
    for (const auto& t : p.mesh.triangles)
      m.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
    if (tangents && normals) add_corner_tangents(p.mesh.triangles, p.tangents, m);
  }
  return m;
}

}  // namespace wrinkle::scene
