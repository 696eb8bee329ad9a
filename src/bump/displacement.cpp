#include "wrinkle/bump/displacement.hpp"

#include <algorithm>
#include <stdexcept>

#include "wrinkle/core/error.hpp"

namespace wrinkle::bump {

void Displacement::eval_chunk(const double* u, const double* v, int n, BumpChunk& out) const {
  for (int i = 0; i < n; ++i) out.set(i, eval(u[i], v[i]));
}

DisplacementPtr Displacement::bound_to(const SurfacePtr&) const { return nullptr; }

bool Displacement::evaluates_on(const PackedMesh&) const { return false; }

void Displacement::eval_mesh_chunk(const MeshChunk&, BumpChunk&) const {
  throw Error("displacement '" + type() + "': no evaluation on mesh chunks");
}

DisplacementPtr bind(const DisplacementPtr& bump, const SurfacePtr& surface) {
  DisplacementPtr b = bump->bound_to(surface);
  return b ? b : bump;
}

void Displacement::eval_batch(std::span<const double> u, std::span<const double> v,
                              std::span<BumpSample> out) const {
  if (u.size() != v.size() || u.size() != out.size())
    throw ArgumentError("Displacement::eval_batch: u, v and out must have one size");
  BumpChunk chunk;
  for (std::size_t start = 0; start < u.size(); start += kChunk) {
    const int n = static_cast<int>(std::min<std::size_t>(kChunk, u.size() - start));
    eval_chunk(u.data() + start, v.data() + start, n, chunk);
    for (int i = 0; i < n; ++i) out[start + static_cast<std::size_t>(i)] = chunk.get(i);
  }
}

}  // namespace wrinkle::bump
