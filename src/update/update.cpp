#include "tetratree/update/update.h"

#include <algorithm>
#include <chrono>
#include <iterator>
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
  // Only `r` and set_face edits change an old triangle (each counted once).
  std::vector<std::uint32_t> changed;
  for (const Edit& e : edits.list)
    if (e.kind == Edit::Kind::remove_face || e.kind == Edit::Kind::set_face) changed.push_back(e.index);
  std::sort(changed.begin(), changed.end());
  changed.erase(std::unique(changed.begin(), changed.end()), changed.end());
  for (std::uint32_t f : changed) {
    if (f >= old_mesh.triangles.size() || old_mesh.triangles[f] == mesh.triangles[f]) continue;
    if (is_removed(mesh.triangles[f]) && !is_removed(old_mesh.triangles[f])) ++st.removed_triangles;
    else ++st.changed_triangles;
  }
  for (std::size_t f = old_mesh.triangles.size(); f < nf; ++f) touched[f] = 1;
  Selection s;
  for (std::size_t f = 0; f < nf; ++f) {
    const Tri& t = mesh.triangles[f];
    if (touched[f] | moved[t[0]] | moved[t[1]] | moved[t[2]]) {  // no branch per test: most are 0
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
  Mesh mesh;
  Model model;
};

SubRun run_engine(const Mesh& mesh, const std::vector<std::uint32_t>& faces, const Model& model) {
  SubRun r;
  if (faces.empty()) return r;
  for (std::uint32_t f : faces) r.vertex.insert(r.vertex.end(), mesh.triangles[f].begin(), mesh.triangles[f].end());
  std::sort(r.vertex.begin(), r.vertex.end());
  r.vertex.erase(std::unique(r.vertex.begin(), r.vertex.end()), r.vertex.end());
  Mesh& sub = r.mesh;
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
  // Exact coordinates only where needed (exact_of): most of the engine's
  // vertices on kept edges are the kept ones, matched by definition. Adaptive
  // trees compute them anyway (T-junction pass).
  o.exact_coordinates = !model.tree.is_uniform();
  r.model = remesh(sub, o);
  return r;
}

// Growing past the capacity reallocates (O(model); Rational coordinates are
// copied), timed as renumbering; with half as much again reserved, later
// updates of the same model rarely do.
template <class V>
void grow(V& v, std::size_t n) {
  if (n > v.capacity()) v.reserve(n + n / 2);
  v.resize(n);
}

// An array of `size` entries shrinks to `n`: the places open[lo..) (ascending)
// are free. Those below n are filled with the last entries that are not free;
// returns the moves (from, to).
std::vector<std::pair<std::uint32_t, std::uint32_t>> fill_from_end(const std::vector<std::uint32_t>& open, std::size_t lo,
                                                                  std::size_t size, std::size_t n) {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> moves;
  std::size_t hi = open.size();
  auto from = static_cast<std::uint32_t>(size);
  while (lo < hi && open[lo] < n) {
    --from;
    if (open[hi - 1] == from) {
      --hi;  // the last entry is itself free
      continue;
    }
    moves.push_back({from, open[lo++]});
  }
  return moves;
}

void check_updatable(const Model& model, const Mesh& old_mesh) {
  if (model.deformed) throw UsageError("cannot update a deformed model (update the undeformed one, then deform)");
  if (model.approximate) throw UsageError("cannot update an approximate model (read from a PLY): use the exact model");
  if (model.input_points != old_mesh.points.size() ||
      (!model.points.empty() && model.points.size() != model.vertex_count()) ||
      (!model.exact_points.empty() && model.exact_points.size() != model.vertex_count()) ||
      model.node.size() != model.triangles.size() || model.source.size() != model.triangles.size() ||
      (!model.kase.empty() && model.kase.size() != model.triangles.size()))
    throw UsageError("the model has no definitions of its new vertices, or they do not match its points");
  for (const NewVertex& v : model.new_vertices)
    if (v.support.kind == VertexSupport::unknown)
      throw UsageError("the model does not record the supports of its new vertices (a version-1 .ttx or a PLY): remesh again");
}

}  // namespace

void update_in_place(Model& m, const Mesh& old_mesh, const Edits& edits, UpdateStats* stats_out, Mesh* edited) {
  const auto t0 = Clock::now();
  UpdateStats st;
  check_updatable(m, old_mesh);
  Mesh mesh = apply(old_mesh, edits);
  const auto t1 = Clock::now();
  // The old mesh checked, the edited one recorded (both hashed in one pass).
  const auto [old_print, new_print] = fingerprints(old_mesh, mesh);
  if (old_print != m.input)
    throw InputError(edits.file, "the model was not made from the old mesh (its input fingerprint differs)");
  const auto t2 = Clock::now();

  if (m.kase.size() != m.triangles.size()) m.kase.assign(m.triangles.size(), 0);
  const Selection sel = select(old_mesh, mesh, edits, m.tree, st);
  const auto t3 = Clock::now();
  const SubRun sub = run_engine(mesh, sel.engine, m);
  const auto t4 = Clock::now();

  // --- splice: O(edit) work on the model, in place -------------------------
  const std::uint32_t nv_old = static_cast<std::uint32_t>(old_mesh.points.size());
  const std::uint32_t nv = static_cast<std::uint32_t>(mesh.points.size());
  const std::size_t nf_old = old_mesh.triangles.size();
  const std::size_t n_tri_old = m.triangles.size();
  const std::uint32_t n_new_old = static_cast<std::uint32_t>(m.new_vertices.size());
  double seconds_renumber = 0;  // O(model) parts of the splice, timed apart
  // Near vertices: the corners of the re-split triangles, old and new. Every
  // dropped vertex and every vertex the engine makes lies on an edge between
  // two of them or inside a re-split triangle, a vertex on input edge (a, b)
  // is used only by triangles with both corners, and a kept triangle keeps
  // its corners: only the kept triangles with two near corners may share a
  // vertex with the re-split ones.
  std::vector<char> near = sel.corner;
  for (std::uint32_t f : sel.resplit)
    if (f < nf_old)
      for (std::uint32_t v : old_mesh.triangles[f]) near[v] = 1;
  // The old sources whose output triangles are needed (1: re-split, their
  // triangles are dropped; 2: kept near), found by one pass over `source`
  // (the output triangles are in no particular order: update.h).
  std::vector<char> want(nf_old, 0);
  for (std::uint32_t f : sel.resplit)
    if (f < nf_old) want[f] = 1;
  for (std::size_t f = 0; f < nf_old; ++f) {
    const Tri& t = old_mesh.triangles[f];
    if (!want[f] && near[t[0]] + near[t[1]] + near[t[2]] >= 2) want[f] = 2;
  }
  std::vector<std::pair<std::uint32_t, std::uint32_t>> found;  // (source, output triangle), sorted
  for (std::size_t k = 0; k < n_tri_old; ++k)
    if (want[m.source[k]]) found.push_back({m.source[k], static_cast<std::uint32_t>(k)});
  std::sort(found.begin(), found.end());
  // Per re-split source, its old triangles found[first, second), and the old
  // new vertices they use.
  std::vector<std::pair<std::size_t, std::size_t>> dropped_at(sel.resplit.size());
  std::vector<std::uint32_t> cand, kept_near;  // old new-vertex indices
  for (std::size_t r = 0, i = 0; r < sel.resplit.size(); ++r) {
    while (i < found.size() && found[i].first < sel.resplit[r]) ++i;
    const std::size_t lo = i;
    while (i < found.size() && found[i].first == sel.resplit[r]) ++i;
    dropped_at[r] = {lo, i};
    st.dropped_output_triangles += i - lo;
  }
  for (const auto& [src, k] : found)
    for (std::uint32_t v : m.triangles[k])
      if (v >= nv_old) (want[src] == 1 ? cand : kept_near).push_back(v - nv_old);
  for (auto* list : {&cand, &kept_near}) {
    std::sort(list->begin(), list->end());
    list->erase(std::unique(list->begin(), list->end()), list->end());
  }
  std::vector<std::uint32_t> holes;  // dropped old new vertices, ascending
  std::set_difference(cand.begin(), cand.end(), kept_near.begin(), kept_near.end(), std::back_inserter(holes));
  st.dropped_new_vertices = holes.size();
  st.kept_new_vertices = n_new_old - holes.size();
  // The kept vertices the engine may make again: on an edge between two
  // corners of re-split triangles, matched by definition (the engine gives
  // a point one definition whatever the triangle making it).
  std::vector<std::pair<std::uint64_t, std::uint32_t>> shared;  // (edge, kept old new-vertex index), sorted
  for (std::uint32_t j : kept_near) {
    const NewVertex& v = m.new_vertices[j];
    if (v.support.kind == VertexSupport::edge && sel.corner[v.support.a] && sel.corner[v.support.b])
      shared.push_back({edge_key(v.support.a, v.support.b), j});
  }
  std::sort(shared.begin(), shared.end());
  const Model& sm = sub.model;
  const std::uint32_t sub_in = static_cast<std::uint32_t>(sub.vertex.size());
  auto sub_exact = [&](std::uint32_t j) {  // the engine's new vertex j, exactly
    return sm.exact_points.empty() ? exact_new_vertex(sm, sub.mesh, j) : sm.exact_points[sub_in + j];
  };
  std::vector<char> used_sub(sm.new_vertices.size(), 0);  // used by a re-split triangle
  for (std::size_t k = 0; k < sm.triangles.size(); ++k) {
    if (!sel.in_resplit[sel.engine[sm.source[k]]]) continue;
    for (std::uint32_t v : sm.triangles[k])
      if (v >= sub_in) used_sub[v - sub_in] = 1;
  }
  // The engine's new vertices used by re-split triangles: an old kept vertex
  // (the same support and definition) or a made one.
  constexpr std::uint32_t kMadeBit = 0x80000000u;
  std::vector<std::uint32_t> sub_old(sm.new_vertices.size(), kNone);  // old index, or kMadeBit | made index
  std::vector<std::uint32_t> made;  // engine new-vertex indices, in order
  std::vector<NewVertex> made_def;
  for (std::size_t j = 0; j < sm.new_vertices.size(); ++j) {
    if (!used_sub[j]) continue;
    NewVertex v = sm.new_vertices[j];
    if (v.support.kind == VertexSupport::edge) {
      v.support.a = sub.vertex[v.support.a];
      v.support.b = sub.vertex[v.support.b];
      const std::uint64_t e = edge_key(v.support.a, v.support.b);
      for (auto it = std::lower_bound(shared.begin(), shared.end(), std::make_pair(e, 0u));
           it != shared.end() && it->first == e; ++it)
        if (m.new_vertices[it->second] == v) {
          sub_old[j] = it->second;
          break;
        }
      if (sub_old[j] != kNone) continue;
    } else {
      v.support.a = sel.engine[v.support.a];
    }
    sub_old[j] = kMadeBit | static_cast<std::uint32_t>(made.size());
    made.push_back(static_cast<std::uint32_t>(j));
    made_def.push_back(v);
  }
  st.made_new_vertices = made.size();

  // Slots of the new vertices (index − nv): made ones fill the dropped ones'
  // holes, then are appended; when fewer are made than dropped, the last
  // vertices move into the remaining holes (and the triangles using them are
  // renumbered).
  const std::size_t n_new = n_new_old - holes.size() + made.size();
  std::vector<std::uint32_t> slot(made.size());
  for (std::size_t i = 0; i < made.size(); ++i)
    slot[i] = i < holes.size() ? holes[i] : static_cast<std::uint32_t>(n_new_old + (i - holes.size()));
  std::unordered_map<std::uint32_t, std::uint32_t> moved;  // old index -> new, for the moved last vertices
  if (made.size() < holes.size())
    for (const auto& [from, to] : fill_from_end(holes, made.size(), n_new_old, n_new)) moved[from] = to;
  auto final_old = [&](std::uint32_t j) {  // final vertex number of old new vertex j
    if (j >= n_new && !moved.empty()) j = moved.at(j);
    return nv + j;
  };
  const bool have_points = !m.points.empty(), have_exact = !m.exact_points.empty();
  if (n_new > n_new_old) {
    const auto tg = Clock::now();
    grow(m.new_vertices, n_new);
    if (have_points) grow(m.points, nv_old + n_new);
    if (have_exact) grow(m.exact_points, nv_old + n_new);
    seconds_renumber += seconds(tg, Clock::now());
  }
  for (const auto& [from, to] : moved) {
    m.new_vertices[to] = m.new_vertices[from];
    if (have_points) m.points[nv_old + to] = m.points[nv_old + from];
    if (have_exact) m.exact_points[nv_old + to] = std::move(m.exact_points[nv_old + from]);
  }
  for (std::size_t i = 0; i < made.size(); ++i) {
    m.new_vertices[slot[i]] = made_def[i];
    if (have_points) m.points[nv_old + slot[i]] = sm.points[sub_in + made[i]];
    if (have_exact) m.exact_points[nv_old + slot[i]] = sub_exact(made[i]);
  }
  if (n_new < n_new_old) {
    m.new_vertices.resize(n_new);
    if (have_points) m.points.resize(nv_old + n_new);
    if (have_exact) m.exact_points.resize(nv_old + n_new);
  }
  for (const Edit& e : edits.list)
    if (e.kind == Edit::Kind::move_vertex && e.index < nv_old) {
      if (have_points) m.points[e.index] = mesh.points[e.index];
      if (have_exact) m.exact_points[e.index] = to_rational(mesh.points[e.index]);
    }
  auto sub_final = [&](std::uint32_t v) {  // final number of an engine vertex
    if (v < sub_in) return sub.vertex[v];
    const std::uint32_t o = sub_old[v - sub_in];
    return o & kMadeBit ? nv + slot[o & ~kMadeBit] : final_old(o);
  };

  // Renumbering (O(model), only when numbers change): added input vertices
  // shift every new vertex number, moved last vertices change theirs. The
  // dropped triangles are skipped (they are overwritten below).
  if (nv > nv_old || !moved.empty()) {
    const auto tr = Clock::now();
    if (nv > nv_old) {
      if (have_points) m.points.insert(m.points.begin() + nv_old, mesh.points.begin() + nv_old, mesh.points.end());
      if (have_exact) {
        std::vector<RVec3> added;
        for (std::uint32_t i = nv_old; i < nv; ++i) added.push_back(to_rational(mesh.points[i]));
        m.exact_points.insert(m.exact_points.begin() + nv_old, added.begin(), added.end());
      }
    }
    // Old numbers from `first` on change.
    const std::uint32_t first = nv > nv_old ? nv_old : static_cast<std::uint32_t>(nv_old + n_new);
    for (std::size_t k = 0; k < n_tri_old; ++k) {
      Tri& t = m.triangles[k];
      if (std::max({t[0], t[1], t[2]}) < first || want[m.source[k]] == 1) continue;
      for (auto& v : t)
        if (v >= nv_old) v = final_old(v - nv_old);
    }
    seconds_renumber += seconds(tr, Clock::now());
  }

  // The output triangles, filled in place: a re-split source's new triangles
  // take its old ones' places; the extra ones take the places other re-split
  // sources left (the lowest first), then are appended; places left over are
  // filled with the last triangles (as the vertices).
  auto put = [&](std::size_t k, std::size_t at, std::uint32_t src) {
    Tri t = sm.triangles[k];
    for (auto& v : t) v = sub_final(v);
    m.triangles[at] = t;
    m.node[at] = sm.node[k];
    m.source[at] = src;
    m.kase[at] = sm.kase[k];
  };
  std::vector<std::uint32_t> open;                            // places left by re-split sources
  std::vector<std::pair<std::size_t, std::uint32_t>> extra;   // (engine triangle, source) without a place
  for (std::size_t r = 0, k = 0; r < sel.resplit.size(); ++r) {
    // The engine's triangles of this source, in order (ring sources skipped).
    while (k < sm.triangles.size() && sel.engine[sm.source[k]] < sel.resplit[r]) ++k;
    std::size_t at = dropped_at[r].first;
    for (; k < sm.triangles.size() && sel.engine[sm.source[k]] == sel.resplit[r]; ++k, ++st.new_output_triangles) {
      if (at < dropped_at[r].second) put(k, found[at++].second, sel.resplit[r]);
      else extra.push_back({k, sel.resplit[r]});
    }
    for (; at < dropped_at[r].second; ++at) open.push_back(found[at].second);
  }
  std::sort(open.begin(), open.end());
  const std::size_t n_tri = n_tri_old - st.dropped_output_triangles + st.new_output_triangles;
  for (std::size_t i = 0; i < extra.size() && i < open.size(); ++i) put(extra[i].first, open[i], extra[i].second);
  if (extra.size() > open.size()) {
    const auto tg = Clock::now();
    grow(m.triangles, n_tri);
    grow(m.node, n_tri);
    grow(m.source, n_tri);
    grow(m.kase, n_tri);
    seconds_renumber += seconds(tg, Clock::now());
    for (std::size_t i = open.size(); i < extra.size(); ++i)
      put(extra[i].first, n_tri_old + (i - open.size()), extra[i].second);
  } else if (extra.size() < open.size()) {
    for (const auto& [from, to] : fill_from_end(open, extra.size(), n_tri_old, n_tri)) {
      m.triangles[to] = m.triangles[from];
      m.node[to] = m.node[from];
      m.source[to] = m.source[from];
      m.kase[to] = m.kase[from];
    }
    m.triangles.resize(n_tri);
    m.node.resize(n_tri);
    m.source.resize(n_tri);
    m.kase.resize(n_tri);
  }
  st.kept_output_triangles = n_tri - st.new_output_triangles;
  const auto t5 = Clock::now();

  m.input = new_print;
  m.input_points = nv;
  RemeshStats& rs = m.stats;
  rs = RemeshStats{};
  rs.arithmetic = Arithmetic::filtered;
  rs.input_triangles = mesh.triangles.size();
  rs.input_points = nv;
  rs.final_triangles = m.triangles.size();
  rs.final_points = m.vertex_count();
  rs.nodes = m.tree.node_count();
  rs.leaves = m.tree.leaf_count();
  rs.depth = m.tree.max_depth();

  st.seconds_apply = seconds(t0, t1);
  st.seconds_fingerprint = seconds(t1, t2);
  st.seconds_select = seconds(t2, t3);
  st.seconds_engine = seconds(t3, t4);
  st.seconds_splice = seconds(t4, t5) - seconds_renumber;
  st.seconds_renumber = seconds_renumber;
  st.seconds_total = seconds(t0, t5);
  if (stats_out) *stats_out = st;
  if (edited) *edited = std::move(mesh);
}

void reserve_for_updates(Model& m) {
  auto room = [](auto& v) { v.reserve(v.size() + std::max<std::size_t>(1024, v.size() / 8)); };
  room(m.new_vertices);
  if (!m.points.empty()) room(m.points);
  if (!m.exact_points.empty()) room(m.exact_points);
  room(m.triangles);
  room(m.node);
  room(m.source);
  room(m.kase);
}

Model update(const Model& model, const Mesh& old_mesh, const Edits& edits, UpdateStats* stats, Mesh* edited) {
  const auto t0 = Clock::now();
  check_updatable(model, old_mesh);  // before copying
  Model m = model;
  const double copy = seconds(t0, Clock::now());
  UpdateStats st;
  update_in_place(m, old_mesh, edits, &st, edited);
  st.seconds_copy = copy;
  st.seconds_total += copy;
  if (stats) *stats = st;
  return m;
}

}  // namespace tetratree
