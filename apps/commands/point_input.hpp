// apps/commands/point_input.hpp — the `wrinkle eval` input format, shared with its fuzz target.
#pragma once

#include <charconv>
#include <cmath>
#include <istream>
#include <string>
#include <vector>

#include "wrinkle/core/error.hpp"

namespace wrinkle::cli {

// One "u v" pair per line ("face u v" on subdivision and mesh surfaces); blank lines and lines
// starting with '#' are skipped.
struct InputPoints {
  std::vector<int> face;
  std::vector<double> u, v;
};

inline bool parse_face(const char*& p, const char* end, int& out) {
  while (p < end && (*p == ' ' || *p == '\t')) ++p;
  const auto r = std::from_chars(p, end, out);
  if (r.ec != std::errc() || out < 0) return false;
  p = r.ptr;
  return p == end || *p == ' ' || *p == '\t';
}

inline bool parse_double(const char*& p, const char* end, double& out) {
  while (p < end && (*p == ' ' || *p == '\t')) ++p;
  if (p == end) return false;
  const auto r = std::from_chars(p, end, out);
  if (r.ec != std::errc() || !std::isfinite(out)) return false;
  p = r.ptr;
  return true;
}

inline InputPoints read_points(std::istream& in, const std::string& name, bool with_face) {
  InputPoints pts;
  std::string line;
  long line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const auto first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;
    const char* p = line.data();
    const char* end = p + line.size();
    double u, v;
    int face = 0;
    const bool ok = (!with_face || parse_face(p, end, face)) && parse_double(p, end, u) &&
                    parse_double(p, end, v);
    while (ok && p < end && (*p == ' ' || *p == '\t')) ++p;
    if (!ok || p != end)
      throw Error(name + ":" + std::to_string(line_no) + ": expected " +
                  (with_face ? "a face index and two finite numbers \"face u v\""
                             : "two finite numbers \"u v\"") +
                  ", got \"" + line.substr(0, 80) + "\"");
    if (with_face) pts.face.push_back(face);
    pts.u.push_back(u);
    pts.v.push_back(v);
  }
  if (in.bad()) throw Error(name + ": read error");
  return pts;
}

}  // namespace wrinkle::cli
