// Internal: file-name helpers shared by the readers and writers.
#pragma once

#include <cctype>
#include <string>

namespace wrinkle::detail {

/// The extension after the last '.', lower-cased ("" if none).
inline std::string lower_extension(const std::string& path) {
  const auto dot = path.find_last_of('.');
  std::string e = dot == std::string::npos ? "" : path.substr(dot + 1);
  for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

}  // namespace wrinkle::detail
