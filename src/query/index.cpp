#include "tetratree/query/index.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <optional>

#include "line_triangle.h"
#include "tetratree/deform/deform.h"
#include "tetratree/error.h"

namespace tetratree {

using namespace query_detail;

namespace {

// Per triangle (corner lists in model numbering) the interval terms relative to O.
std::vector<ApexTerms> apex_terms(const IndexData& D, const std::vector<Tri>& tris) {
  const IV3& o = D.apex_box;
  std::vector<ApexTerms> out(tris.size());
  for (std::size_t t = 0; t < tris.size(); ++t) {
    const Tri& tri = tris[t];
    const IV3 A = vec::sub(D.box[tri[0]], o), B = vec::sub(D.box[tri[1]], o), C = vec::sub(D.box[tri[2]], o);
    ApexTerms& T = out[t];
    T.n = vec::cross(vec::sub(B, A), vec::sub(C, A));
    T.k = vec::dot(T.n, A);
    T.m = {vec::cross(A, B), vec::cross(B, C), vec::cross(C, A)};
  }
  return out;
}

// The double terms: midpoints and radii of the intervals (upward rounding
// is on, so sup − mid and mid − inf are rounded up), k's sign exactly.
// An interval vector as doubles c with one radius R (FastTerms).
void fill_vec(const IV3& v, double* c, double& R) {
  const double u16 = 16 * std::ldexp(1.0, -53);
  double r = 0, cmax = 0;
  for (int i = 0; i < 3; ++i) {
    c[i] = 0.5 * (v[i].inf() + v[i].sup());
    r = std::max({r, v[i].sup() - c[i], c[i] - v[i].inf()});
    cmax = std::max(cmax, std::fabs(c[i]));
  }
  R = 1.01 * (r + u16 * cmax) + 1e-300;
}

std::vector<FastTerms> fast_terms(const IndexData& D, const std::vector<Tri>& tris, const std::vector<ApexTerms>& terms) {
  std::vector<FastTerms> out(tris.size());
  const double u16 = 16 * std::ldexp(1.0, -53);
  for (std::size_t t = 0; t < tris.size(); ++t) {
    const ApexTerms& T = terms[t];
    FastTerms& F = out[t];
    fill_vec(T.n, F.n, F.Rn);
    for (int i = 0; i < 3; ++i) fill_vec(T.m[i], F.m[i], F.Rm[i]);
    F.k = 0.5 * (T.k.inf() + T.k.sup());
    F.Rk = 1.01 * (std::max(T.k.sup() - F.k, F.k - T.k.inf()) + u16 * std::fabs(F.k)) + 1e-300;
    F.sk = sign_of(T.k);
    if (F.sk == kUnknown) {
      const Tri& tri = tris[t];
      const RVec3 A = rel_exact(D, tri[0], D.apex_exact), B = rel_exact(D, tri[1], D.apex_exact),
                  C = rel_exact(D, tri[2], D.apex_exact);
      F.sk = sign_of(vec::dot(vec::cross(vec::sub(B, A), vec::sub(C, A)), A));
    }
  }
  return out;
}

std::vector<FastTerms> in_leaf_order(const std::vector<FastTerms>& by_id, const std::vector<std::uint32_t>& ids) {
  std::vector<FastTerms> out(ids.size());
  for (std::size_t i = 0; i < ids.size(); ++i) out[i] = by_id[ids[i]];
  return out;
}

// The flat tree (IndexData::nodes), roots first, then children in groups of four.
void build_nodes(IndexData& D) {
  const Tree& tree = D.model->tree;
  const std::size_t R = tree.root_count();
  std::vector<NodeKey> keys;
  for (std::size_t r = 0; r < R; ++r) keys.push_back(root_key(static_cast<int>(r)));
  D.nodes.assign(R, 0);
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const NodeKey k = keys[i];
    if (tree.is_leaf(k)) {
      const auto it = D.leaf_id.find(k);
      D.nodes[i] = ((it == D.leaf_id.end() ? IndexData::kNoLeaf : it->second) << 1) | 1u;
      continue;
    }
    TETRATREE_CHECK(keys.size() < (1u << 30), "tree too large for the query index");
    D.nodes[i] = static_cast<std::uint32_t>(keys.size()) << 1;
    for (int c = 0; c < 4; ++c) {
      keys.push_back(child_key(k, c));
      D.nodes.push_back(0);
    }
  }
}

// The per-leaf grids (IndexData::grid_g): a leaf listing n sources gets
// g = ⌊√(8n)⌋ (at most 32; none below 4 sources). Shadow boxes on intervals:
// a vertex's leaf coordinates (α, β, γ) = forms · (v − O), normalised; a
// piece with a vertex whose α + β + γ is not certainly > 0 (O itself) covers
// the whole leaf.
void build_grids(IndexData& D, const std::vector<std::uint32_t>& src_id) {
  const Model& M = *D.model;
  const std::size_t L = D.leaf_key.size();
  D.grid_g.assign(L, 0);
  D.grid_first.assign(L, 0);
  D.cells.clear();
  constexpr double m = IndexData::kGridMargin;
  std::vector<std::array<double, 4>> box;  // per position of the leaf: a_lo, a_hi, b_lo, b_hi
  std::vector<std::vector<std::uint32_t>> cells;
  for (std::size_t leaf = 0; leaf < L; ++leaf) {
    const std::uint32_t b0 = D.src_begin[leaf], b1 = D.src_begin[leaf + 1], n = b1 - b0;
    if (n < 4) continue;
    const int g = std::min(32, static_cast<int>(std::sqrt(8.0 * n)));
    const Cone cone = M.tree.cone(D.leaf_key[leaf]);
    box.assign(n, {HUGE_VAL, -HUGE_VAL, HUGE_VAL, -HUGE_VAL});
    for (std::uint32_t i = D.leaf_begin[leaf]; i < D.leaf_begin[leaf + 1]; ++i) {
      const std::uint32_t sid = src_id[M.source[D.leaf_tris[i]]];
      const std::uint32_t p = static_cast<std::uint32_t>(std::lower_bound(D.src_ids.begin() + b0, D.src_ids.begin() + b1, sid) -
                                                         (D.src_ids.begin() + b0));
      std::array<double, 4>& bx = box[p];
      for (std::uint32_t v : M.triangles[D.leaf_tris[i]]) {
        const IV3 r = vec::sub(D.box[v], D.apex_box);
        const Coords<I> c = cone_coords<I>(cone, r);
        const I S = c[0] + c[1] + c[2];
        if (!(S.inf() > 0)) {
          bx = {-1, 2, -1, 2};
          break;
        }
        const I a = c[0] / S, b = c[1] / S;
        bx = {std::min(bx[0], a.inf()), std::max(bx[1], a.sup()), std::min(bx[2], b.inf()), std::max(bx[3], b.sup())};
      }
    }
    cells.assign(static_cast<std::size_t>(g * g), {});
    for (std::uint32_t p = 0; p < n; ++p) {
      const std::array<double, 4>& bx = box[p];
      for (int i = grid_cell(bx[0] - m, g); i <= grid_cell(bx[1] + m, g); ++i)
        for (int j = grid_cell(bx[2] - m, g); j <= grid_cell(bx[3] + m, g); ++j) cells[static_cast<std::size_t>(i * g + j)].push_back(b0 + p);
    }
    D.grid_g[leaf] = static_cast<std::uint8_t>(g);
    D.grid_first[leaf] = static_cast<std::uint32_t>(D.cells.size());
    for (const auto& c : cells) {
      const std::uint32_t b = static_cast<std::uint32_t>(D.cell_pos.size());
      D.cell_pos.insert(D.cell_pos.end(), c.begin(), c.end());
      D.cells.push_back({{HUGE_VAL, 0}, b, static_cast<std::uint32_t>(D.cell_pos.size())});
    }
  }
}

// The input triangles (IndexData::by_source): a source's corners are the
// input points among its pieces' vertices (new vertices are numbered after
// them, and a piece's vertices are its source's corners or new vertices on
// it, DESIGN §2), so exactly three; otherwise the model is left without.
void build_sources(IndexData& D) {
  const Model& M = *D.model;
  std::uint32_t nsrc = 0;
  for (std::uint32_t s : M.source) nsrc = std::max(nsrc, s + 1);
  constexpr std::uint32_t kNone = ~0u;
  std::vector<std::uint32_t> id(nsrc, kNone);
  std::vector<Tri> corners;
  std::vector<std::uint8_t> count;
  for (std::size_t t = 0; t < M.triangles.size(); ++t) {
    std::uint32_t& k = id[M.source[t]];
    if (k == kNone) {
      k = static_cast<std::uint32_t>(corners.size());
      corners.push_back({0, 0, 0});
      count.push_back(0);
    }
    for (std::uint32_t v : M.triangles[t]) {
      if (v >= M.input_points) continue;
      Tri& c = corners[k];
      if (std::find(c.begin(), c.begin() + count[k], v) != c.begin() + count[k]) continue;
      if (count[k] == 3) return;
      c[count[k]++] = v;
    }
  }
  for (std::uint8_t c : count)
    if (c != 3) return;
  for (std::size_t v = 0; v < M.input_points; ++v) {
    D.src_points.push_back({rational_to_double(M.exact_points[v][0]), rational_to_double(M.exact_points[v][1]),
                            rational_to_double(M.exact_points[v][2])});
    if (to_rational(D.src_points.back()) != M.exact_points[v]) {
      D.src_points.clear();
      return;
    }
  }
  D.src_corners = std::move(corners);
  D.src_of.resize(M.triangles.size());
  for (std::size_t t = 0; t < M.triangles.size(); ++t) D.src_of[t] = id[M.source[t]];
  D.src_begin.assign(D.leaf_key.size() + 1, 0);
  std::vector<std::uint32_t> ids;
  for (std::size_t leaf = 0; leaf < D.leaf_key.size(); ++leaf) {
    ids.clear();
    for (std::uint32_t i = D.leaf_begin[leaf]; i < D.leaf_begin[leaf + 1]; ++i) ids.push_back(id[M.source[D.leaf_tris[i]]]);
    std::sort(ids.begin(), ids.end());
    ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
    D.src_ids.insert(D.src_ids.end(), ids.begin(), ids.end());
    D.src_begin[leaf + 1] = static_cast<std::uint32_t>(D.src_ids.size());
  }
  D.src_terms = apex_terms(D, D.src_corners);
  D.src_fast = in_leaf_order(fast_terms(D, D.src_corners, D.src_terms), D.src_ids);
  // Per position (a source in a leaf): the least squared distance from O to
  // its plane, and the farthest of its pieces' vertices there.
  std::vector<std::array<double, 2>> pos_r2(D.src_ids.size(), {HUGE_VAL, 0});
  for (std::size_t leaf = 0; leaf < D.leaf_key.size(); ++leaf) {
    const std::uint32_t b0 = D.src_begin[leaf], b1 = D.src_begin[leaf + 1];
    for (std::uint32_t i = b0; i < b1; ++i) {
      const ApexTerms& T = D.src_terms[D.src_ids[i]];
      const I nn = vec::dot(T.n, T.n);
      pos_r2[i][0] = (nn.inf() > 0 ? (CGAL::square(T.k) / nn).inf() : 0.0) * (1 - 1e-10);
    }
    for (std::uint32_t j = D.leaf_begin[leaf]; j < D.leaf_begin[leaf + 1]; ++j) {
      const std::uint32_t sid = id[M.source[D.leaf_tris[j]]];
      const std::uint32_t i = static_cast<std::uint32_t>(std::lower_bound(D.src_ids.begin() + b0, D.src_ids.begin() + b1, sid) - D.src_ids.begin());
      for (std::uint32_t v : M.triangles[D.leaf_tris[j]]) {
        const IV3 r = vec::sub(D.box[v], D.apex_box);
        pos_r2[i][1] = std::max(pos_r2[i][1], vec::dot(r, r).sup() * (1 + 1e-10));
      }
    }
  }
  D.leaf_r2.assign(D.leaf_key.size(), {HUGE_VAL, 0});
  for (std::size_t leaf = 0; leaf < D.leaf_key.size(); ++leaf)
    for (std::uint32_t i = D.src_begin[leaf]; i < D.src_begin[leaf + 1]; ++i)
      D.leaf_r2[leaf] = {std::min(D.leaf_r2[leaf][0], pos_r2[i][0]), std::max(D.leaf_r2[leaf][1], pos_r2[i][1])};
  build_grids(D, id);
  D.cell_r2hi.resize(D.cell_pos.size());
  for (IndexData::Cell& c : D.cells) {
    const auto far = [&](std::uint32_t p) { return pos_r2[p][1]; };
    std::sort(D.cell_pos.begin() + c.begin, D.cell_pos.begin() + c.end,
              [&](std::uint32_t a, std::uint32_t b) { return far(a) > far(b) || (far(a) == far(b) && a < b); });
    for (std::uint32_t j = c.begin; j < c.end; ++j) {
      c.r2[0] = std::min(c.r2[0], pos_r2[D.cell_pos[j]][0]);
      c.r2[1] = std::max(c.r2[1], far(D.cell_pos[j]));
      const double x = far(D.cell_pos[j]);
      float f = x < static_cast<double>(FLT_MAX) ? static_cast<float>(x) : HUGE_VALF;
      if (static_cast<double>(f) < x) f = std::nextafter(f, HUGE_VALF);
      D.cell_r2hi[j] = f;
    }
  }
  D.by_source = true;
}

}  // namespace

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
  for (const RVec3& p : model.exact_points) {
    D.box.push_back(to_box(p));
    for (int k = 0; k < 3; ++k) {
      D.bbox[0][k] = std::min(D.bbox[0][k], D.box.back()[k].inf());
      D.bbox[1][k] = std::max(D.bbox[1][k], D.box.back()[k].sup());
    }
  }
  D.terms = apex_terms(D, model.triangles);
  D.fast = fast_terms(D, model.triangles, D.terms);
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
  D.leaf_box.assign(D.leaf_key.size(), {Vec3{HUGE_VAL, HUGE_VAL, HUGE_VAL}, Vec3{-HUGE_VAL, -HUGE_VAL, -HUGE_VAL}});
  for (std::size_t leaf = 0; leaf < D.leaf_key.size(); ++leaf)
    for (std::uint32_t i = D.leaf_begin[leaf]; i < D.leaf_begin[leaf + 1]; ++i)
      for (std::uint32_t v : model.triangles[D.leaf_tris[i]])
        for (int k = 0; k < 3; ++k) {
          D.leaf_box[leaf][0][k] = std::min(D.leaf_box[leaf][0][k], D.box[v][k].inf());
          D.leaf_box[leaf][1][k] = std::max(D.leaf_box[leaf][1][k], D.box[v][k].sup());
        }
  // The double terms in leaf order: a leaf's are contiguous in memory.
  D.fast = in_leaf_order(D.fast, D.leaf_tris);
  D.edges.resize(D.leaf_tris.size());
  for (std::size_t i = 0; i < D.leaf_tris.size(); ++i) {
    const Tri& t = model.triangles[D.leaf_tris[i]];
    EdgeTerms& G = D.edges[i];
    for (int k = 0; k < 3; ++k) {
      fill_vec(vec::sub(D.box[t[(k + 1) % 3]], D.box[t[k]]), G.E[k], G.RE[k]);
      G.ME[k] = std::max({std::fabs(G.E[k][0]), std::fabs(G.E[k][1]), std::fabs(G.E[k][2])});
      const double* m = D.fast[i].m[k];
      G.Mm[k] = std::max({std::fabs(m[0]), std::fabs(m[1]), std::fabs(m[2])});
    }
  }
  if (!frames) {
    build_nodes(D);
    // Node boxes, children after parents in `nodes`: fill from the back.
    D.node_box.assign(D.nodes.size(), {Vec3{HUGE_VAL, HUGE_VAL, HUGE_VAL}, Vec3{-HUGE_VAL, -HUGE_VAL, -HUGE_VAL}});
    for (std::size_t i = D.nodes.size(); i-- > 0;) {
      const std::uint32_t x = D.nodes[i];
      auto& b = D.node_box[i];
      if (x & 1) {
        if ((x >> 1) != IndexData::kNoLeaf) b = D.leaf_box[x >> 1];
        continue;
      }
      for (std::uint32_t c = 0; c < 4; ++c)
        for (int k = 0; k < 3; ++k) {
          b[0][k] = std::min(b[0][k], D.node_box[(x >> 1) + c][0][k]);
          b[1][k] = std::max(b[1][k], D.node_box[(x >> 1) + c][1][k]);
        }
    }
    if (!model.approximate) build_sources(D);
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
