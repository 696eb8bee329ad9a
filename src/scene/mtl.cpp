// Wavefront MTL material libraries (scene/mtl.hpp).
#include "wrinkle/scene/mtl.hpp"

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "wrinkle/core/limits.hpp"

namespace wrinkle::scene {

namespace {

struct MtlParser {
  std::string file;
  long line_no = 0;

  [[noreturn]] void fail(const std::string& what) const {
    throw MtlError(file + ":" + std::to_string(line_no) + ": " + what);
  }

  double number(std::istringstream& s, const std::string& what) const {
    std::string w;
    if (!(s >> w)) fail(what + " needs a number");
    char* end = nullptr;
    const double x = std::strtod(w.c_str(), &end);
    if (end == w.c_str() || *end != '\0' || !std::isfinite(x))
      fail(what + ": '" + w + "' is not a finite number");
    return x;
  }

  Vec3 color(std::istringstream& s, const std::string& key) const {
    Vec3 c;
    c.x() = number(s, key);
    std::string rest;
    // "Kd r" means gray r; "Kd spectral …" and "Kd xyz …" are refused.
    std::streampos at = s.tellg();
    if (s >> rest) {
      s.seekg(at);
      c.y() = number(s, key), c.z() = number(s, key);
    } else {
      c.y() = c.z() = c.x();
    }
    if ((c.array() < 0).any()) fail(key + " must not be negative");
    return c;
  }

  // A texture statement's options, then its file name (the rest of the line: names may hold
  // spaces).
  MtlTexture texture(std::istringstream& s, const std::string& key, bool bump) const {
    MtlTexture t;
    std::string w;
    while (s >> w) {
      if (w.size() > 1 && w[0] == '-' && !std::isdigit(static_cast<unsigned char>(w[1]))) {
        // Up to three numbers follow -o and -s (u [v [w]]): read while they parse.
        const auto triple = [&](double fallback) {
          Vec3 x = Vec3::Constant(fallback);
          x.x() = number(s, key + " " + w);
          for (int k = 1; k < 3; ++k) {
            const std::streampos at = s.tellg();
            std::string n;
            if (!(s >> n)) break;
            char* end = nullptr;
            const double v = std::strtod(n.c_str(), &end);
            if (end == n.c_str() || *end != '\0') {
              s.seekg(at);
              break;
            }
            if (!std::isfinite(v)) fail(key + " " + w + ": '" + n + "' is not finite");
            x[k] = v;
          }
          return x;
        };
        if (w == "-o") {
          const Vec3 o = triple(0);
          t.transform.b = Vec2(o.x(), o.y());
        } else if (w == "-s") {
          const Vec3 sc = triple(1);
          t.transform.A = Vec2(sc.x(), sc.y()).asDiagonal();
        } else if (w == "-bm") {
          if (!bump) fail("-bm is an option of bump maps, not of " + key);
          t.bump_multiplier = number(s, key + " -bm");
        } else if (w == "-clamp") {
          std::string v;
          if (!(s >> v) || (v != "on" && v != "off")) fail(key + " -clamp needs on or off");
          t.clamp = v == "on";
        } else if (w == "-blendu" || w == "-blendv" || w == "-cc") {
          std::string v;
          if (!(s >> v)) fail(key + " " + w + " needs on or off");
        } else if (w == "-mm") {
          number(s, key + " -mm"), number(s, key + " -mm");
        } else if (w == "-t") {
          triple(0);
        } else if (w == "-texres") {
          number(s, key + " -texres");
        } else if (w == "-imfchan") {
          std::string v;
          if (!(s >> v)) fail(key + " -imfchan needs a channel");
          if (v != "r" && v != "l") fail(key + " -imfchan " + v + " is not supported (r or l)");
        } else {
          fail(key + ": unknown option '" + w + "'");
        }
        continue;
      }
      std::string rest;
      std::getline(s, rest);
      t.file = w + rest;
      while (!t.file.empty() &&
             (t.file.back() == ' ' || t.file.back() == '\r' || t.file.back() == '\t'))
        t.file.pop_back();
      return t;
    }
    fail(key + " needs a file name");
  }

  std::vector<MtlMaterial> parse(std::istream& in) {
    std::vector<MtlMaterial> out;
    std::string line;
    while (std::getline(in, line)) {
      ++line_no;
      if (!line.empty() && line.back() == '\r') line.pop_back();
      std::istringstream s(line);
      std::string key;
      if (!(s >> key) || key[0] == '#') continue;
      if (key == "newmtl") {
        MtlMaterial m;
        if (!(s >> m.name)) fail("newmtl needs a name");
        m.line = line_no;
        out.push_back(m);
        continue;
      }
      if (out.empty()) fail("'" + key + "' before any newmtl");
      MtlMaterial& m = out.back();
      if (key == "Kd") {
        m.Kd = color(s, key);
      } else if (key == "Ks") {
        m.Ks = color(s, key);
      } else if (key == "Ns") {
        m.Ns = number(s, key);
        if (!(m.Ns >= 0 && m.Ns <= 1e6)) fail("Ns must be from 0 to 1e6");
      } else if (key == "d" || key == "Tr") {
        const double x = number(s, key);
        if (!(x >= 0 && x <= 1)) fail(key + " must be from 0 to 1");
        m.d = key == "d" ? x : 1 - x;
      } else if (key == "map_Kd") {
        m.map_Kd = texture(s, key, false);
      } else if (key == "bump" || key == "map_Bump" || key == "map_bump") {
        m.bump = texture(s, key, true);
      } else if (key == "norm") {
        m.norm = texture(s, key, false);
      } else {
        m.unsupported.push_back(key);
      }
    }
    if (in.bad()) throw MtlError(file + ": read error");
    return out;
  }
};

}  // namespace

std::vector<MtlMaterial> read_mtl(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw MtlError(path + ": cannot open");
  std::error_code ec;
  const auto bytes = std::filesystem::file_size(path, ec);
  if (!ec) {
    try {
      check_memory(static_cast<std::size_t>(bytes) * 4,
                   path + ": an MTL file of " + std::to_string(bytes) + " bytes");
    } catch (const Error& e) {
      throw MtlError(e.what());
    }
  }
  MtlParser p{path};
  return p.parse(in);
}

}  // namespace wrinkle::scene
