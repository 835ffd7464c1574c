#include "tetratree/update/update.h"

#include <algorithm>
#include <chrono>
#include <numeric>
#include <unordered_map>
#include <unordered_set>

#include "tetratree/error.h"
#include "tetratree/remesh/remesh.h"

namespace tetratree {

namespace {

using Clock = std::chrono::steady_clock;
double seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

constexpr std::uint32_t kNone = 0xffffffffu;

std::uint64_t edge_key(std::uint32_t a, std::uint32_t b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(a) << 32) | b;
}

// Which input triangles of the edited mesh are re-split (`resplit`) and which
// go through the engine (`engine`: resplit, plus in adaptive trees their edge
// neighbours, whose vertices the T-junction pass needs). Sorted, ascending.
struct Selection {
  std::vector<std::uint32_t> resplit, engine;
  std::vector<char> in_resplit;  // per triangle of the edited mesh
  std::vector<char> corner;      // per vertex: a corner of a re-split triangle
  std::size_t neighbours = 0;
};

// Faces (not yet marked) that share an edge in `edges`; `near` flags the
// vertices of those edges, to test only the triangles with two such corners.
std::vector<std::uint32_t> edge_neighbours(const Mesh& mesh, const std::vector<char>& marked,
                                           const std::unordered_set<std::uint64_t>& edges,
                                           const std::vector<char>& near) {
  std::vector<std::uint32_t> out;
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    if (marked[f]) continue;
    const Tri& t = mesh.triangles[f];
    if (near[t[0]] + near[t[1]] + near[t[2]] < 2) continue;
    for (int e = 0; e < 3; ++e)
      if (edges.count(edge_key(t[e], t[(e + 1) % 3]))) {
        out.push_back(static_cast<std::uint32_t>(f));
        break;
      }
  }
  return out;
}

// The edges (and their vertices) of the given triangles, in the edited mesh
// and, for triangles the old mesh had, in the old one too.
void collect_edges(const std::vector<std::uint32_t>& faces, const Mesh& mesh, const Mesh* old_mesh,
                   std::unordered_set<std::uint64_t>& edges, std::vector<char>& near) {
  auto add = [&](const Tri& t) {
    for (int e = 0; e < 3; ++e) {
      near[t[e]] = 1;
      if (t[e] != t[(e + 1) % 3]) edges.insert(edge_key(t[e], t[(e + 1) % 3]));
    }
  };
  for (std::uint32_t f : faces) {
    add(mesh.triangles[f]);
    if (old_mesh && f < old_mesh->triangles.size()) add(old_mesh->triangles[f]);
  }
}

Selection select(const Mesh& old_mesh, const Mesh& mesh, const Edits& edits, const Tree& tree, UpdateStats& st) {
  const std::size_t nv = mesh.points.size(), nf = mesh.triangles.size();
  std::vector<char> moved(nv, 0), touched(nf, 0);
  for (const Edit& e : edits.list) {
    switch (e.kind) {
      case Edit::Kind::move_vertex: moved[e.index] = 1; break;
      case Edit::Kind::add_vertex: break;
      case Edit::Kind::add_face: break;
      case Edit::Kind::remove_face: touched[e.index] = 1; break;
      case Edit::Kind::set_face: touched[e.index] = 1; break;
    }
  }
  for (std::size_t i = 0; i < old_mesh.points.size(); ++i) st.moved_vertices += moved[i];
  st.added_vertices = nv - old_mesh.points.size();
  st.added_triangles = nf - old_mesh.triangles.size();
  for (std::size_t f = 0; f < old_mesh.triangles.size(); ++f) {
    if (old_mesh.triangles[f] == mesh.triangles[f]) continue;
    if (is_removed(mesh.triangles[f]) && !is_removed(old_mesh.triangles[f])) ++st.removed_triangles;
    else ++st.changed_triangles;
  }
  for (std::size_t f = old_mesh.triangles.size(); f < nf; ++f) touched[f] = 1;
  Selection s;
  for (std::size_t f = 0; f < nf; ++f) {
    const Tri& t = mesh.triangles[f];
    if (touched[f] || moved[t[0]] || moved[t[1]] || moved[t[2]]) {
      touched[f] = 1;
      s.resplit.push_back(static_cast<std::uint32_t>(f));
    }
  }
  s.corner.assign(nv, 0);
  if (!tree.is_uniform()) {
    // T-junction neighbours: their pieces get vertices from the touched ones.
    std::unordered_set<std::uint64_t> edges;
    collect_edges(s.resplit, mesh, &old_mesh, edges, s.corner);
    const auto extra = edge_neighbours(mesh, touched, edges, s.corner);
    s.neighbours = extra.size();
    for (std::uint32_t f : extra) touched[f] = 1;
    s.resplit.insert(s.resplit.end(), extra.begin(), extra.end());
    std::sort(s.resplit.begin(), s.resplit.end());
    // Their own edge neighbours go through the engine for their vertices.
    std::unordered_set<std::uint64_t> edges2;
    std::fill(s.corner.begin(), s.corner.end(), 0);
    collect_edges(s.resplit, mesh, nullptr, edges2, s.corner);
    const auto ring = edge_neighbours(mesh, touched, edges2, s.corner);
    s.engine = s.resplit;
    s.engine.insert(s.engine.end(), ring.begin(), ring.end());
    std::sort(s.engine.begin(), s.engine.end());
  } else {
    for (std::uint32_t f : s.resplit)
      for (std::uint32_t v : mesh.triangles[f]) s.corner[v] = 1;
    s.engine = s.resplit;
  }
  s.in_resplit = std::move(touched);
  st.resplit_triangles = s.resplit.size();
  st.neighbour_triangles = s.neighbours;
  st.engine_triangles = s.engine.size();
  st.kept_triangles = nf - s.resplit.size();
  return s;
}

// The engine on the selected triangles, as a mesh of their own: their corners
// renumbered in increasing order (so every "a < b" of a support holds still),
// the triangles in increasing order (so pieces come in the rebuild's order).
struct SubRun {
  std::vector<std::uint32_t> vertex;  // sub vertex -> vertex of the edited mesh
  Model model;
};

SubRun run_engine(const Mesh& mesh, const std::vector<std::uint32_t>& faces, const Model& model) {
  SubRun r;
  if (faces.empty()) return r;
  for (std::uint32_t f : faces) r.vertex.insert(r.vertex.end(), mesh.triangles[f].begin(), mesh.triangles[f].end());
  std::sort(r.vertex.begin(), r.vertex.end());
  r.vertex.erase(std::unique(r.vertex.begin(), r.vertex.end()), r.vertex.end());
  Mesh sub;
  sub.points.reserve(r.vertex.size());
  for (std::uint32_t v : r.vertex) sub.points.push_back(mesh.points[v]);
  sub.triangles.reserve(faces.size());
  auto local = [&](std::uint32_t v) {
    return static_cast<std::uint32_t>(std::lower_bound(r.vertex.begin(), r.vertex.end(), v) - r.vertex.begin());
  };
  for (std::uint32_t f : faces) {
    const Tri& t = mesh.triangles[f];
    sub.triangles.push_back({local(t[0]), local(t[1]), local(t[2])});
  }
  sub.source_face.resize(faces.size());
  std::iota(sub.source_face.begin(), sub.source_face.end(), 0u);
  sub.file_faces = faces.size();
  RemeshOptions o;
  o.given_tree = model.tree;
  o.arithmetic = Arithmetic::filtered;
  o.coordinates = true;
  o.exact_coordinates = true;  // shared vertices are matched by exact position
  r.model = remesh(sub, o);
  return r;
}

// Old triangles in source order: the identity when they already are (as
// remesh and update make them).
std::vector<std::uint32_t> by_source(const Model& m) {
  if (std::is_sorted(m.source.begin(), m.source.end())) return {};
  std::vector<std::uint32_t> order(m.source.size());
  std::iota(order.begin(), order.end(), 0u);
  std::stable_sort(order.begin(), order.end(), [&](std::uint32_t x, std::uint32_t y) { return m.source[x] < m.source[y]; });
  return order;
}

}  // namespace

Model update(const Model& model, const Mesh& old_mesh, const Edits& edits, UpdateStats* stats_out, Mesh* edited) {
  const auto t0 = Clock::now();
  UpdateStats st;
  if (model.deformed) throw UsageError("cannot update a deformed model (update the undeformed one, then deform)");
  if (model.approximate) throw UsageError("cannot update an approximate model (read from a PLY): use the exact model");
  if (model.input_points != old_mesh.points.size() ||
      (!model.points.empty() && model.points.size() != model.vertex_count()) ||
      (!model.exact_points.empty() && model.exact_points.size() != model.vertex_count()))
    throw UsageError("the model has no definitions of its new vertices, or they do not match its points");
  for (const NewVertex& v : model.new_vertices)
    if (v.support.kind == VertexSupport::unknown)
      throw UsageError("the model does not record the supports of its new vertices (a version-1 .ttx or a PLY): remesh again");
  if (fingerprint(old_mesh) != model.input)
    throw InputError(edits.file, "the model was not made from the old mesh (its input fingerprint differs)");
  const auto t1 = Clock::now();
  Mesh mesh = apply(old_mesh, edits);
  const auto t2 = Clock::now();

  const Selection sel = select(old_mesh, mesh, edits, model.tree, st);
  const auto t3 = Clock::now();
  const SubRun sub = run_engine(mesh, sel.engine, model);
  const auto t4 = Clock::now();

  // --- splice: kept vertices (old order), then the engine's new ones --------
  const std::uint32_t nv_old = static_cast<std::uint32_t>(old_mesh.points.size());
  const std::uint32_t nv = static_cast<std::uint32_t>(mesh.points.size());
  const std::vector<std::uint32_t> order = by_source(model);
  const std::size_t n_tri_old = model.triangles.size();
  auto old_at = [&](std::size_t k) { return order.empty() ? k : order[k]; };
  // Old new vertices still used by a kept triangle, numbered in their order.
  std::vector<std::uint32_t> old_map(model.new_vertices.size(), kNone);
  for (std::size_t k = 0; k < n_tri_old; ++k) {
    if (sel.in_resplit[model.source[k]]) continue;
    for (std::uint32_t v : model.triangles[k])
      if (v >= nv_old) old_map[v - nv_old] = 0;
  }
  Model res;
  std::vector<std::uint32_t> kept_old;  // old new-vertex indices kept, in order
  for (std::size_t j = 0; j < old_map.size(); ++j)
    if (old_map[j] == 0) {
      old_map[j] = nv + static_cast<std::uint32_t>(kept_old.size());
      kept_old.push_back(static_cast<std::uint32_t>(j));
    }
  st.kept_new_vertices = kept_old.size();
  const Model& sm = sub.model;
  const std::uint32_t sub_in = static_cast<std::uint32_t>(sub.vertex.size());
  st.dropped_new_vertices = model.new_vertices.size() - kept_old.size();
  // The kept vertices the engine may make again: on an edge between two
  // corners of re-split triangles. A point where its edge crosses a tree
  // line through O lies on several tree planes, so it may be made with
  // another definition: it is matched by its edge and exact position.
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> shared;  // edge -> kept old new-vertex indices
  for (std::uint32_t j : kept_old) {
    const NewVertex& v = model.new_vertices[j];
    if (v.support.kind == VertexSupport::edge && sel.corner[v.support.a] && sel.corner[v.support.b])
      shared[edge_key(v.support.a, v.support.b)].push_back(j);
  }
  auto old_exact = [&](std::uint32_t j) {
    return model.exact_points.empty() ? exact_new_vertex(model, old_mesh, j) : model.exact_points[nv_old + j];
  };
  // First kept source using each old new vertex (triangles are in source
  // order), to keep the definition the rebuild would record: the first
  // triangle's.
  std::vector<std::uint32_t> first_kept(shared.empty() ? 0 : old_map.size(), kNone);
  if (!shared.empty())
    for (std::size_t k = 0; k < n_tri_old; ++k) {
      const std::size_t i = old_at(k);
      if (sel.in_resplit[model.source[i]]) continue;
      for (std::uint32_t v : model.triangles[i])
        if (v >= nv_old && first_kept[v - nv_old] == kNone) first_kept[v - nv_old] = model.source[i];
    }
  std::vector<std::uint32_t> first_sub(sm.new_vertices.size(), kNone);  // first re-split source using it
  for (std::size_t k = 0; k < sm.triangles.size(); ++k) {
    const std::uint32_t src = sel.engine[sm.source[k]];
    if (!sel.in_resplit[src]) continue;
    for (std::uint32_t v : sm.triangles[k])
      if (v >= sub_in && first_sub[v - sub_in] == kNone) first_sub[v - sub_in] = src;
  }
  std::vector<std::uint32_t> redefine;  // kept old vertices whose definition the engine's replaces
  std::vector<NewVertex> redefined;
  // The engine's new vertices used by re-split triangles, in its order.
  std::vector<std::uint32_t> sub_map(sm.new_vertices.size(), kNone);
  for (std::size_t k = 0; k < sm.triangles.size(); ++k) {
    if (!sel.in_resplit[sel.engine[sm.source[k]]]) continue;
    for (std::uint32_t v : sm.triangles[k])
      if (v >= sub_in) sub_map[v - sub_in] = 0;
  }
  std::vector<std::uint32_t> made;  // engine new-vertex indices appended, in order
  std::vector<NewVertex> made_def;
  for (std::size_t j = 0; j < sub_map.size(); ++j) {
    if (sub_map[j] == kNone) continue;
    NewVertex v = sm.new_vertices[j];
    if (v.support.kind == VertexSupport::edge) {
      v.support.a = sub.vertex[v.support.a];
      v.support.b = sub.vertex[v.support.b];
      auto it = shared.find(edge_key(v.support.a, v.support.b));
      if (it != shared.end()) {
        const RVec3& p = sm.exact_points[sub_in + j];
        bool found = false;
        for (std::uint32_t k : it->second)
          if (old_exact(k) == p) {
            sub_map[j] = old_map[k];
            if (!(model.new_vertices[k] == v) && first_sub[j] < first_kept[k]) {
              redefine.push_back(k);
              redefined.push_back(v);
            }
            found = true;
            break;
          }
        if (found) continue;
      }
    } else {
      v.support.a = sel.engine[v.support.a];
    }
    sub_map[j] = nv + static_cast<std::uint32_t>(kept_old.size() + made.size());
    made.push_back(static_cast<std::uint32_t>(j));
    made_def.push_back(v);
  }
  st.made_new_vertices = made.size();

  res.tree = model.tree;
  res.input_points = nv;
  res.new_vertices.reserve(kept_old.size() + made.size());
  for (std::uint32_t j : kept_old) res.new_vertices.push_back(model.new_vertices[j]);
  for (std::size_t k = 0; k < redefine.size(); ++k) res.new_vertices[old_map[redefine[k]] - nv] = redefined[k];
  res.new_vertices.insert(res.new_vertices.end(), made_def.begin(), made_def.end());
  if (!model.points.empty()) {
    res.points.reserve(res.vertex_count());
    res.points.insert(res.points.end(), mesh.points.begin(), mesh.points.end());
    for (std::uint32_t j : kept_old) res.points.push_back(model.points[nv_old + j]);
    for (std::uint32_t j : made) res.points.push_back(sm.points[sub_in + j]);
  }
  if (!model.exact_points.empty()) {
    res.exact_points.reserve(res.vertex_count());
    res.exact_points.insert(res.exact_points.end(), model.exact_points.begin(), model.exact_points.begin() + nv_old);
    for (std::uint32_t i = 0; i < nv; ++i) {
      if (i >= nv_old) res.exact_points.push_back(to_rational(mesh.points[i]));
      else if (mesh.points[i] != old_mesh.points[i]) res.exact_points[i] = to_rational(mesh.points[i]);
    }
    for (std::uint32_t j : kept_old) res.exact_points.push_back(model.exact_points[nv_old + j]);
    for (std::uint32_t j : made) res.exact_points.push_back(sm.exact_points[sub_in + j]);
  }

  // Triangles in source order: the kept ones renumbered, the re-split ones
  // from the engine spliced in where their source falls.
  const std::size_t reserve = n_tri_old + sm.triangles.size();
  res.triangles.reserve(reserve);
  res.node.reserve(reserve);
  res.source.reserve(reserve);
  res.kase.reserve(reserve);
  std::size_t next_sub = 0;
  auto emit_sub_before = [&](std::size_t limit) {  // engine triangles with source < limit
    for (; next_sub < sm.triangles.size(); ++next_sub) {
      const std::uint32_t src = sel.engine[sm.source[next_sub]];
      if (src >= limit) break;
      if (!sel.in_resplit[src]) continue;
      Tri t = sm.triangles[next_sub];
      for (auto& v : t) v = v < sub_in ? sub.vertex[v] : sub_map[v - sub_in];
      res.triangles.push_back(t);
      res.node.push_back(sm.node[next_sub]);
      res.source.push_back(src);
      res.kase.push_back(sm.kase[next_sub]);
      ++st.new_output_triangles;
    }
  };
  for (std::size_t k = 0; k < n_tri_old; ++k) {
    const std::size_t i = old_at(k);
    const std::uint32_t src = model.source[i];
    if (sel.in_resplit[src]) {
      ++st.dropped_output_triangles;
      continue;
    }
    emit_sub_before(src);
    Tri t = model.triangles[i];
    for (auto& v : t)
      if (v >= nv_old) v = old_map[v - nv_old];
    res.triangles.push_back(t);
    res.node.push_back(model.node[i]);
    res.source.push_back(src);
    res.kase.push_back(model.kase.empty() ? 0 : model.kase[i]);
    ++st.kept_output_triangles;
  }
  emit_sub_before(mesh.triangles.size());
  const auto t5 = Clock::now();

  res.input = fingerprint(mesh);
  const auto t6 = Clock::now();
  RemeshStats& rs = res.stats;
  rs.arithmetic = Arithmetic::filtered;
  rs.input_triangles = mesh.triangles.size();
  rs.input_points = nv;
  rs.final_triangles = res.triangles.size();
  rs.final_points = res.vertex_count();
  rs.nodes = model.tree.node_count();
  rs.leaves = model.tree.leaf_count();
  rs.depth = model.tree.max_depth();

  st.seconds_fingerprint = seconds(t0, t1) + seconds(t5, t6);
  st.seconds_apply = seconds(t1, t2);
  st.seconds_select = seconds(t2, t3);
  st.seconds_engine = seconds(t3, t4);
  st.seconds_splice = seconds(t4, t5);
  st.seconds_total = seconds(t0, t6);
  if (stats_out) *stats_out = st;
  if (edited) *edited = std::move(mesh);
  return res;
}

}  // namespace tetratree
