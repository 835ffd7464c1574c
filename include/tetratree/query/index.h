// The query index of an exact model (DESIGN §7): the model's triangles listed
// per leaf, and per triangle the interval enclosures of the quantities every
// query tests against lines through the apex O. Built once per model; every
// query (point in solid, rays, layers) reads it, none copies the model.
//
// Why per leaf: a triangle of leaf L lies in L's closed cone, so a point X of
// it other than O makes every O + t(X − O), t > 0, a point of L. Hence the
// segment O→P and the ray beyond P can only meet triangles of the leaves
// holding P, and a ray from anywhere only triangles of the leaves it passes.
//
// A deformed model (deform.h) is queried in its own space: O' is the apex and
// each leaf is the cone from O' spanned by its deformed corners, which still
// holds the leaf's (deformed) triangles, so the same argument holds. Interior
// nodes of a deformed tree are no cones: leaves are found by testing each
// leaf's cone (O(leaves) interval tests per query instead of a descent).
#pragma once
#include <cstdint>
#include <memory>
#include <vector>

#include "tetratree/model/model.h"

namespace tetratree {

namespace query_detail {
struct IndexData;
}

class QueryIndex {
 public:
  // Precondition: the model outlives the index. Throws UsageError unless
  // model.exact_points hold every vertex the triangles use (build_exact_points)
  // and model.node has one leaf per triangle.
  explicit QueryIndex(const Model& model);
  ~QueryIndex();
  QueryIndex(QueryIndex&&) noexcept;
  QueryIndex& operator=(QueryIndex&&) noexcept;

  const Model& model() const;
  // The triangles (model indices) of one leaf, in model order; empty for a
  // leaf with none (or a key that is not a leaf of the tree).
  std::vector<std::uint32_t> leaf_triangles(NodeKey leaf) const;

  const query_detail::IndexData& data() const { return *data_; }

 private:
  std::unique_ptr<query_detail::IndexData> data_;
};

}  // namespace tetratree
