// examples/gallery.hpp — the little every gallery example shares: arguments, saving an image
// with its caption, composing panels, and checks.
//
// Every example takes   [--size N] [--out DIR] [--check]
// renders at N pixels (its main panel's height), writes DIR/NN_name.png and DIR/NN_name.json
// (title, caption, numbers — scripts/demo builds out/gallery/index.html from them), prints its
// checks, and with --check exits 1 if one fails (the suite runs every example that way).
#pragma once

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "wrinkle/wrinkle.hpp"

namespace gallery {

using namespace wrinkle;

struct Args {
  int size = 384;
  std::string out = "out/gallery";
  bool check = false;
};

inline Args parse(int argc, char** argv, int default_size = 384) {
  Args a;
  a.size = default_size;
  for (int i = 1; i < argc; ++i) {
    const std::string s = argv[i];
    if (s == "--size" && i + 1 < argc) {
      a.size = std::stoi(argv[++i]);
      if (a.size < 16 || a.size > 4096) throw std::invalid_argument("--size must be 16 … 4096");
    } else if (s == "--out" && i + 1 < argc) {
      a.out = argv[++i];
    } else if (s == "--check") {
      a.check = true;
    } else {
      throw std::invalid_argument("unknown argument '" + s +
                                  "' (use --size N, --out DIR, --check)");
    }
  }
  std::filesystem::create_directories(a.out);
  return a;
}

/// What the gallery renders with: as a display shows it, 4x MSAA into an sRGB framebuffer
/// (shading linear, stores encoded by GL's formula).
inline RenderSettings display_settings() {
  RenderSettings s;
  s.samples = 4;
  s.framebuffer_srgb = true;
  return s;
}

/// A checklist: each check prints PASS/FAIL with its numbers.
class Checks {
 public:
  void operator()(bool ok, const std::string& what) {
    std::printf("  %s  %s\n", ok ? "PASS" : "FAIL", what.c_str());
    failed_ += !ok;
  }
  int exit_code(const Args& a) const { return a.check && failed_ ? 1 : 0; }

 private:
  int failed_ = 0;
};

inline std::string fmt(const char* f, double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, x);
  return buf;
}

inline std::string json_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\';
    if (c == '\n') {
      o += "\\n";
      continue;
    }
    o += c;
  }
  return o;
}

/// Writes DIR/name.png and DIR/name.json {"title", "caption", "numbers": {k: v}}.
inline void save(const Args& a, const std::string& name, const Image& img, const std::string& title,
                 const std::string& caption,
                 const std::vector<std::pair<std::string, std::string>>& numbers) {
  write_png(a.out + "/" + name + ".png", img, 8);
  std::ostringstream j;
  j << "{\"title\": \"" << json_escape(title) << "\", \"caption\": \"" << json_escape(caption)
    << "\", \"numbers\": {";
  for (std::size_t k = 0; k < numbers.size(); ++k)
    j << (k ? ", " : "") << "\"" << json_escape(numbers[k].first) << "\": \""
      << json_escape(numbers[k].second) << "\"";
  j << "}}\n";
  write_file(a.out + "/" + name + ".json", j.str());  // atomically, as every wrinkle output
  std::printf("wrote %s/%s.png (%d x %d)\n", a.out.c_str(), name.c_str(), img.width(),
              img.height());
}

/// Panels side by side on a dark background with a gap (all converted to RGBA).
inline Image hstack(const std::vector<Image>& panels, int gap = 4) {
  int W = 0, H = 0;
  for (const Image& p : panels) W += p.width(), H = std::max(H, p.height());
  W += gap * static_cast<int>(panels.size() - 1);
  Image out(W, H, 4);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      out.at(x, y, 0) = out.at(x, y, 1) = 0.05f, out.at(x, y, 2) = 0.06f;
      out.at(x, y, 3) = 1;
    }
  int x0 = 0;
  for (const Image& p : panels) {
    const int y0 = (H - p.height()) / 2;
    for (int y = 0; y < p.height(); ++y)
      for (int x = 0; x < p.width(); ++x) {
        const Eigen::Vector4d c = p.texel(x, y);
        for (int k = 0; k < 4; ++k)
          out.at(x0 + x, y0 + y, k) = static_cast<float>(k == 3 ? 1.0 : c[k]);
      }
    x0 += p.width() + gap;
  }
  return out;
}

/// A perceptual-ish color ramp (dark blue → cyan → yellow → red) for t in [0, 1].
inline Vec3 heat(double t) {
  t = std::clamp(t, 0.0, 1.0);
  const Vec3 stops[5] = {
      {0.05, 0.05, 0.3}, {0.1, 0.4, 0.9}, {0.2, 0.85, 0.8}, {0.95, 0.9, 0.2}, {0.85, 0.1, 0.1}};
  const double s = t * 4;
  const int i = std::min(3, static_cast<int>(s));
  return stops[i] + (s - i) * (stops[i + 1] - stops[i]);
}

/// A vertical color bar of the ramp, `w` × `h`, bottom = 0, top = 1.
inline Image color_bar(int w, int h) {
  Image img(w, h, 4);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const Vec3 c = heat((y + 0.5) / h);
      for (int k = 0; k < 3; ++k) img.at(x, y, k) = static_cast<float>(c[k]);
      img.at(x, y, 3) = 1;
    }
  return img;
}

/// Mean of channels 0–2 over the pixels where `mask(x, y)` holds.
inline double mean_brightness(const Image& img,
                              const std::function<bool(int, int)>& mask = nullptr) {
  double s = 0;
  long n = 0;
  for (int y = 0; y < img.height(); ++y)
    for (int x = 0; x < img.width(); ++x) {
      if (mask && !mask(x, y)) continue;
      s += (img.at(x, y, 0) + img.at(x, y, 1) + img.at(x, y, 2)) / 3.0;
      ++n;
    }
  return n ? s / static_cast<double>(n) : 0;
}

/// |a − b| per channel, scaled by `gain`, alpha 1.
inline Image difference(const Image& a, const Image& b, double gain = 1) {
  Image d(a.width(), a.height(), 4);
  for (int y = 0; y < a.height(); ++y)
    for (int x = 0; x < a.width(); ++x) {
      for (int k = 0; k < 3; ++k)
        d.at(x, y, k) =
            static_cast<float>(std::min(1.0, gain * std::abs(a.at(x, y, k) - b.at(x, y, k))));
      d.at(x, y, 3) = 1;
    }
  return d;
}

inline double max_abs_difference(const Image& a, const Image& b) {
  double m = 0;
  for (int y = 0; y < a.height(); ++y)
    for (int x = 0; x < a.width(); ++x)
      for (int k = 0; k < 3; ++k)
        m = std::max(m, static_cast<double>(std::abs(a.at(x, y, k) - b.at(x, y, k))));
  return m;
}

/// Milliseconds taken by f().
template <class F>
double time_ms(F&& f) {
  const auto t0 = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

/// A procedural lat-long sky, generated (no downloads): blue zenith to pale horizon, a warm sun,
/// a checkered ground (so that reflections show direction and the poles' pinching).
inline Image sky_lat_long(int w, int h, const Vec3& sun = Vec3(0.5, -0.3, 0.6)) {
  Image img(w, h, 4);
  const Vec3 s = sun.normalized();
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      const Vec3 d = lat_long_direction((i + 0.5) / w, (j + 0.5) / h);
      Vec3 c;
      if (d.z() >= 0) {
        c = Vec3(0.75, 0.82, 0.9) + d.z() * (Vec3(0.2, 0.35, 0.75) - Vec3(0.75, 0.82, 0.9));
        c += 2.0 * std::pow(std::max(0.0, d.dot(s)), 400) * Vec3(1, 0.85, 0.6);
      } else {
        const double u = std::atan2(d.y(), d.x()) / kTwoPi * 16, v = std::acos(-d.z()) / kPi * 16;
        const bool odd =
            (static_cast<int>(std::floor(u)) + static_cast<int>(std::floor(v))) % 2 != 0;
        c = odd ? Vec3(0.55, 0.45, 0.3) : Vec3(0.25, 0.2, 0.15);
      }
      for (int k = 0; k < 3; ++k) img.at(i, j, k) = static_cast<float>(std::min(1.0, c[k]));
      img.at(i, j, 3) = 1;
    }
  return img;
}

/// The direction (world) from the eye through pixel (x, y) of a W × H view.
inline Vec3 pixel_ray(const Mat4& view, const Mat4& projection, int x, int y, int W, int H) {
  const Mat4 inv = (projection * view).inverse();
  const Vec4 a = inv * Vec4(2 * (x + 0.5) / W - 1, 2 * (y + 0.5) / H - 1, -1, 1);
  const Vec4 b = inv * Vec4(2 * (x + 0.5) / W - 1, 2 * (y + 0.5) / H - 1, 1, 1);
  return (b.head<3>() / b.w() - a.head<3>() / a.w()).normalized();
}

/// A flat quad (a plane face over [0, 1]²) mapped by `model`.
inline RenderObject quad(const Mat4& model, const Vec3& albedo) {
  RenderObject o;
  o.surface = make_surface_set(R"({"type":"plane"})");
  o.model = model;
  o.material.albedo = albedo;
  o.resolution = 1;
  return o;
}

inline Mat4 scale(double s) { return Eigen::Affine3d(Eigen::Scaling(s)).matrix(); }
inline Mat4 scale(const Vec3& s) { return Eigen::Affine3d(Eigen::Scaling(s)).matrix(); }

}  // namespace gallery
