#include "tetratree/query/index.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "line_triangle.h"
#include "tetratree/deform/deform.h"
#include "tetratree/error.h"

namespace tetratree {

using namespace query_detail;

QueryIndex::QueryIndex(const Model& model) : data_(std::make_unique<IndexData>()) {
  bool exact = !model.exact_points.empty() && model.node.size() == model.triangles.size();
  for (const Tri& t : model.triangles)
    for (std::uint32_t v : t) exact = exact && v < model.exact_points.size();
  if (!exact) throw UsageError("queries need the model's exact coordinates (build_exact_points) and leaves");
  IndexData& D = *data_;
  D.model = &model;
  D.apex = model.tree.apex();
  D.apex_exact = to_rational(D.apex);
  std::optional<LeafFrames> frames;
  if (model.deformed) {
    frames = leaf_frames(model);
    D.deformed = true;
    D.apex_exact = frames->apex;
    for (int i = 0; i < 3; ++i) D.apex[i] = rational_to_double(D.apex_exact[i]);
    D.apex_double = to_rational(D.apex) == D.apex_exact;
  }
  D.apex_box = to_box(D.apex_exact);
  CGAL::Protect_FPU_rounding<true> guard;
  D.box.reserve(model.exact_points.size());
  for (const RVec3& p : model.exact_points) D.box.push_back(to_box(p));
  const IV3& o = D.apex_box;
  D.terms.resize(model.triangles.size());
  for (std::size_t t = 0; t < model.triangles.size(); ++t) {
    const Tri& tri = model.triangles[t];
    const IV3 A = vec::sub(D.box[tri[0]], o), B = vec::sub(D.box[tri[1]], o), C = vec::sub(D.box[tri[2]], o);
    ApexTerms& T = D.terms[t];
    T.n = vec::cross(vec::sub(B, A), vec::sub(C, A));
    T.k = vec::dot(T.n, A);
    T.m = {vec::cross(A, B), vec::cross(B, C), vec::cross(C, A)};
  }
  // The double terms: midpoints and radii of the intervals (upward rounding
  // is on, so sup − mid and mid − inf are rounded up), k's sign exactly.
  D.fast.resize(model.triangles.size());
  const double u16 = 16 * std::ldexp(1.0, -53);
  auto fill_vec = [&](const IV3& v, double* c, double& R) {
    double r = 0, cmax = 0;
    for (int i = 0; i < 3; ++i) {
      c[i] = 0.5 * (v[i].inf() + v[i].sup());
      r = std::max({r, v[i].sup() - c[i], c[i] - v[i].inf()});
      cmax = std::max(cmax, std::fabs(c[i]));
    }
    R = 1.01 * (r + u16 * cmax) + 1e-300;
  };
  for (std::size_t t = 0; t < model.triangles.size(); ++t) {
    const ApexTerms& T = D.terms[t];
    FastTerms& F = D.fast[t];
    fill_vec(T.n, F.n, F.Rn);
    for (int i = 0; i < 3; ++i) fill_vec(T.m[i], F.m[i], F.Rm[i]);
    F.k = 0.5 * (T.k.inf() + T.k.sup());
    F.Rk = 1.01 * (std::max(T.k.sup() - F.k, F.k - T.k.inf()) + u16 * std::fabs(F.k)) + 1e-300;
    F.sk = sign_of(T.k);
    if (F.sk == kUnknown) {
      const Tri& tri = model.triangles[t];
      const RVec3 A = rel_exact(D, tri[0], D.apex_exact), B = rel_exact(D, tri[1], D.apex_exact),
                  C = rel_exact(D, tri[2], D.apex_exact);
      F.sk = sign_of(vec::dot(vec::cross(vec::sub(B, A), vec::sub(C, A)), A));
    }
  }
  // Per-leaf lists (CSR), leaves numbered in the tree's depth-first order.
  for (NodeKey k : model.node)
    if (!D.leaf_id.count(k)) D.leaf_id.emplace(k, 0);
  model.tree.for_each_leaf([&](NodeKey k) {
    auto it = D.leaf_id.find(k);
    if (it == D.leaf_id.end()) return;
    it->second = static_cast<std::uint32_t>(D.leaf_key.size());
    D.leaf_key.push_back(k);
  });
  TETRATREE_CHECK(D.leaf_key.size() == D.leaf_id.size(), "a triangle's node is not a leaf of the model's tree");
  D.leaf_begin.assign(D.leaf_key.size() + 1, 0);
  std::vector<std::uint32_t> ids(model.node.size());
  for (std::size_t t = 0; t < model.node.size(); ++t) ++D.leaf_begin[(ids[t] = D.leaf_id.at(model.node[t])) + 1];
  for (std::size_t i = 1; i < D.leaf_begin.size(); ++i) D.leaf_begin[i] += D.leaf_begin[i - 1];
  D.leaf_tris.resize(model.node.size());
  std::vector<std::uint32_t> fill(D.leaf_begin.begin(), D.leaf_begin.end() - 1);
  for (std::size_t t = 0; t < ids.size(); ++t) D.leaf_tris[fill[ids[t]]++] = static_cast<std::uint32_t>(t);
  if (frames) {
    D.leaf_normals.resize(D.leaf_key.size());
    for (std::size_t i = 0; i < frames->leaves.size(); ++i) {
      const auto it = D.leaf_id.find(frames->leaves[i]);
      if (it == D.leaf_id.end()) continue;
      for (int k = 0; k < 3; ++k) D.leaf_normals[it->second][k] = to_box(frames->normals[i][k]);
    }
  }
  // The double terms in leaf order: a leaf's are contiguous in memory.
  {
    std::vector<FastTerms> by_leaf(D.leaf_tris.size());
    for (std::size_t i = 0; i < D.leaf_tris.size(); ++i) by_leaf[i] = D.fast[D.leaf_tris[i]];
    D.fast = std::move(by_leaf);
  }
  // Triangles holding O, exactly (their plane holds O: k = 0).
  const RVec3 zero{Rational(0), Rational(0), Rational(0)};
  for (std::size_t t = 0; t < model.triangles.size(); ++t) {
    const int sk = sign_of(D.terms[t].k);
    if (sk == 1 || sk == -1) continue;
    const Tri& tri = model.triangles[t];
    const RVec3 A = rel_exact(D, tri[0], D.apex_exact), B = rel_exact(D, tri[1], D.apex_exact),
                C = rel_exact(D, tri[2], D.apex_exact);
    if (vec::dot(vec::cross(vec::sub(B, A), vec::sub(C, A)), A) == 0 && in_coplanar_triangle(A, B, C, zero))
      D.apex_triangles.push_back(static_cast<std::uint32_t>(t));
  }
}

QueryIndex::~QueryIndex() = default;
QueryIndex::QueryIndex(QueryIndex&&) noexcept = default;
QueryIndex& QueryIndex::operator=(QueryIndex&&) noexcept = default;

const Model& QueryIndex::model() const { return *data_->model; }

std::vector<std::uint32_t> QueryIndex::leaf_triangles(NodeKey leaf) const {
  const auto it = data_->leaf_id.find(leaf);
  if (it == data_->leaf_id.end()) return {};
  return {data_->leaf_tris.begin() + data_->leaf_begin[it->second],
          data_->leaf_tris.begin() + data_->leaf_begin[it->second + 1]};
}

namespace query_detail {

namespace {
// The two axes kept when projecting along the dominant axis of n.
std::pair<int, int> kept_axes(const RVec3& n) {
  int ax = 0;
  for (int i = 1; i < 3; ++i)
    if (CGAL::abs(n[i]) > CGAL::abs(n[ax])) ax = i;
  return {(ax + 1) % 3, (ax + 2) % 3};
}
Rational cross2(const RVec3& u, const RVec3& v, std::pair<int, int> k) {
  return u[k.first] * v[k.second] - u[k.second] * v[k.first];
}
}  // namespace

bool in_coplanar_triangle(const RVec3& A, const RVec3& B, const RVec3& C, const RVec3& X) {
  const RVec3 n = vec::cross(vec::sub(B, A), vec::sub(C, A));
  const auto k = kept_axes(n);
  const std::array<const RVec3*, 3> v{&A, &B, &C};
  int pos = 0, neg = 0;
  for (int i = 0; i < 3; ++i) {
    const int s = sign_of(cross2(vec::sub(*v[(i + 1) % 3], *v[i]), vec::sub(X, *v[i]), k));
    pos += s > 0;
    neg += s < 0;
  }
  return !(pos > 0 && neg > 0);
}

ExactMeet exact_meet(const RVec3& A, const RVec3& B, const RVec3& C, const RVec3& d) {
  const LineValues<Rational> v = line_values(A, B, C, d);
  const Meet m = classify(v, v.nd - v.k);
  ExactMeet out;
  out.kind = m.kind;
  if (m.kind == Cross::none) return out;
  if (m.kind != Cross::coplanar) {
    out.t0 = out.t1 = v.k / v.nd;
    return out;
  }
  // The line lies in the plane: clip it by the three edges in 2D.
  const RVec3 n = vec::cross(vec::sub(B, A), vec::sub(C, A));
  const auto k = kept_axes(n);
  const std::array<const RVec3*, 3> p{&A, &B, &C};
  const int s = sign_of(cross2(vec::sub(B, A), vec::sub(C, A), k));
  std::optional<Rational> lo, hi;
  for (int i = 0; i < 3; ++i) {
    // Inside edge i: s·(t·α − β) >= 0, α = E × d, β = E × P_i (2D cross).
    const RVec3 E = vec::sub(*p[(i + 1) % 3], *p[i]);
    const Rational alpha = cross2(E, d, k), beta = cross2(E, *p[i], k);
    const int sa = s * sign_of(alpha);
    if (sa == 0) {
      if (s * sign_of(beta) > 0) return {Cross::none, {}, {}};
      continue;
    }
    const Rational t = beta / alpha;
    if (sa > 0 && (!lo || t > *lo)) lo = t;
    if (sa < 0 && (!hi || t < *hi)) hi = t;
  }
  TETRATREE_CHECK(lo && hi, "a line in a triangle's plane is not bounded by it");
  if (*lo > *hi) return {Cross::none, {}, {}};
  out.t0 = *lo;
  out.t1 = *hi;
  return out;
}

}  // namespace query_detail
}  // namespace tetratree
