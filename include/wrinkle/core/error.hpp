// wrinkle/core/error.hpp — exceptions thrown at user-input boundaries.
//
// Internal invariants are assertions; "no result" is std::optional or a flag; user input
// that is wrong (a spec, a file, a size) throws one of these, with a message that names
// the field and the offending value. Nothing in wrinkle exits or aborts on user input, and
// nothing it throws on user input is outside this family:
//   Error                    the base (also: a file that cannot be written, an unbound bump)
//   ├─ ArgumentError         an argument outside its domain    (Python: ValueError)
//   │  └─ IndexError         an index outside its range        (Python: IndexError)
//   ├─ SpecError             a spec field, with its JSON path  (Python: ValueError)
//   ├─ MeshError             a control mesh (surface/mesh_io)  (Python: ValueError)
//   └─ ImageError            an image file (texture/image)     (Python: ValueError)
#pragma once

#include <stdexcept>
#include <string>

namespace wrinkle {
inline namespace core {

/// Base class of every exception wrinkle throws on bad input.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// An argument outside its domain: a size, a count, a name, a non-finite parameter, a
/// degenerate camera given directly (not through a spec).
class ArgumentError : public Error {
 public:
  using Error::Error;
};

/// An index outside its range: a face of a surface, a texel.
class IndexError : public ArgumentError {
 public:
  using ArgumentError::ArgumentError;
};

/// A malformed surface/displacement spec. `field()` is the JSON path of the bad field,
/// e.g. "surface.minor_radius" or "bump.terms[1].amplitude".
class SpecError : public Error {
 public:
  SpecError(std::string field, std::string detail)
      : Error(field + ": " + detail), field_(std::move(field)), detail_(std::move(detail)) {}
  /// JSON path of the offending field.
  const std::string& field() const { return field_; }
  /// What is wrong with it, without the path.
  const std::string& detail() const { return detail_; }

 private:
  std::string field_, detail_;
};

}  // namespace core
}  // namespace wrinkle
