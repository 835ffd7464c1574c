#include "tetratree/update/update.h"

#include <algorithm>
#include <chrono>
#include <iterator>
#include <numeric>
#include <type_traits>
#include <unordered_map>
#include <unordered_set>

#include "tetratree/error.h"
#include "tetratree/remesh/remesh.h"

namespace tetratree {

namespace {

using Clock = std::chrono::steady_clock;
double seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

constexpr std::uint32_t kNone = 0xffffffffu;

// A hint to fetch the cache line at p (for passes over far-apart entries).
inline void prefetch(const void* p) { __builtin_prefetch(p); }
inline void prefetch_write(const void* p) { __builtin_prefetch(p, 1); }

std::uint64_t edge_key(std::uint32_t a, std::uint32_t b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(a) << 32) | b;
}

// Ascending, in linear time (least significant 11-bit digit first, as many
// digits as the largest entry has): the lists of vertices and triangles an
// update sorts run to 10^5 entries, where std::sort's n log n dominated.
void sort_indices(std::vector<std::uint32_t>& v) {
  if (v.size() < 2048) {
    std::sort(v.begin(), v.end());
    return;
  }
  const std::uint32_t top = *std::max_element(v.begin(), v.end());
  std::vector<std::uint32_t> tmp(v.size());
  for (unsigned shift = 0; shift < 32 && (top >> shift) != 0; shift += 11) {
    std::uint32_t at[2049] = {};
    for (std::uint32_t x : v) ++at[((x >> shift) & 2047u) + 1];
    for (int d = 0; d < 2048; ++d) at[d + 1] += at[d];
    for (std::uint32_t x : v) tmp[at[(x >> shift) & 2047u]++] = x;
    v.swap(tmp);
  }
}

}  // namespace

// Types the session keeps (UpdateSession::Index holds them).
namespace update_detail {

// Flags over [0, n), reset through the list of the entries set: clearing
// costs what was set, not n, so a session keeps them across updates.
class Flags {
 public:
  void grow(std::size_t n) {
    if (n > f_.size()) f_.resize(n, 0);
  }
  std::uint8_t operator[](std::size_t i) const { return f_[i]; }
  // The flags as an array (for scans: stays valid until the next grow()).
  const std::uint8_t* data() const { return f_.data(); }
  void set(std::uint32_t i, std::uint8_t v = 1) {  // v != 0
    if (!f_[i]) set_.push_back(i);
    f_[i] = v;
  }
  void clear() {
    for (std::uint32_t i : set_) f_[i] = 0;
    set_.clear();
  }
  const std::vector<std::uint32_t>& entries() const { return set_; }  // in the order set
  std::size_t bytes() const { return f_.capacity(); }

 private:
  std::vector<std::uint8_t> f_;
  std::vector<std::uint32_t> set_;
};

// The flags one update uses: per vertex of the edited mesh moved, a corner
// of a re-split triangle (new corners), near (old or new corners); per
// triangle re-split, and wanted (1: a re-split old source, whose output
// triangles are dropped; 2: a kept old source near the edit).
struct Scratch {
  Flags moved, corner, near, resplit, want;
  // Vertex -> its number in the engine's sub-mesh (kNone outside run_engine).
  std::vector<std::uint32_t> local;
  void grow(std::size_t nv, std::size_t nf) {
    for (Flags* f : {&moved, &corner, &near}) f->grow(nv);
    for (Flags* f : {&resplit, &want}) f->grow(nf);
    if (local.size() < nv) local.resize(nv, kNone);
  }
  void clear() {
    for (Flags* f : {&moved, &corner, &near, &resplit, &want}) f->clear();
  }
};

// Vertex -> incident triangles of the mesh: CSR built from the mesh, plus a
// small overflow for triangles added or given new corners since. An entry is
// stale when its triangle no longer has that corner: for_faces skips those.
// A triangle may be listed twice (callers dedupe).
class Adjacency {
 public:
  void build(const Mesh& mesh) {
    const std::size_t nv = mesh.points.size();
    start_.assign(nv + 1, 0);
    for (const Tri& t : mesh.triangles)
      for (int c = 0; c < 3; ++c)
        if (first_of(t, c)) ++start_[t[c] + 1];
    std::partial_sum(start_.begin(), start_.end(), start_.begin());
    faces_.resize(start_[nv]);
    std::vector<std::uint32_t> at(start_.begin(), start_.end() - 1);
    for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
      const Tri& t = mesh.triangles[f];
      for (int c = 0; c < 3; ++c)
        if (first_of(t, c)) faces_[at[t[c]]++] = static_cast<std::uint32_t>(f);
    }
    extra_.clear();
    extra_entries_ = 0;
  }
  // Triangle f got corners t (added, or changed from `before`): listed at its new corners.
  void add(std::uint32_t f, const Tri& t, const Tri* before = nullptr) {
    for (int c = 0; c < 3; ++c)
      if (first_of(t, c) && !(before && has(*before, t[c]))) {
        extra_[t[c]].push_back(f);
        ++extra_entries_;
      }
  }
  // Rebuilt from the mesh when the overflow grew past a quarter of the CSR
  // (O(mesh), amortised over as many added entries).
  void compact(const Mesh& mesh) {
    if (extra_entries_ > std::max<std::size_t>(4096, faces_.size() / 4)) build(mesh);
  }
  template <class F>
  void for_faces(std::uint32_t v, const Mesh& mesh, F&& f) const {
    if (v + 1 < start_.size())
      for (std::uint32_t i = start_[v]; i < start_[v + 1]; ++i)
        if (has(mesh.triangles[faces_[i]], v)) f(faces_[i]);
    if (extra_entries_ == 0) return;
    const auto it = extra_.find(v);
    if (it != extra_.end())
      for (std::uint32_t g : it->second)
        if (has(mesh.triangles[g], v)) f(g);
  }
  // for_faces of every vertex of `vs` in turn. The vertices lie far apart
  // in the mesh (a cache miss per CSR range and per triangle): their ranges
  // and triangles are fetched a few vertices ahead.
  template <class F>
  void for_faces_of(const std::vector<std::uint32_t>& vs, const Mesh& mesh, F&& f) const {
    const std::size_t n = vs.size(), nv = start_.size() - 1;
    for (std::size_t i = 0; i < n; ++i) {
      if (i + 16 < n && vs[i + 16] < nv) prefetch(&start_[vs[i + 16]]);
      if (i + 8 < n && vs[i + 8] < nv) prefetch(&faces_[start_[vs[i + 8]]]);
      if (i + 4 < n && vs[i + 4] < nv)
        for (std::uint32_t j = start_[vs[i + 4]]; j < start_[vs[i + 4] + 1]; ++j) prefetch(&mesh.triangles[faces_[j]]);
      for_faces(vs[i], mesh, f);
    }
  }
  std::size_t bytes() const { return 4 * (start_.capacity() + faces_.capacity() + extra_entries_); }
  static bool has(const Tri& t, std::uint32_t v) { return t[0] == v || t[1] == v || t[2] == v; }

 private:
  static bool first_of(const Tri& t, int c) {  // corner c is not a repeat of an earlier one
    return (c < 1 || t[c] != t[0]) && (c < 2 || t[c] != t[1]);
  }
  std::vector<std::uint32_t> start_, faces_;
  std::unordered_map<std::uint32_t, std::vector<std::uint32_t>> extra_;
  std::size_t extra_entries_ = 0;
};

// Source input triangle -> its output triangles: a singly linked list per
// source (head per source, next per output triangle, kNone ends it).
struct Pieces {
  std::vector<std::uint32_t> head, next;
  // With an eighth more room (as reserve_for_updates gives the model), so
  // that an update adding triangles does not reallocate them (O(model)).
  void build(const Model& m, std::size_t sources) {
    head.reserve(sources + std::max<std::size_t>(1024, sources / 8));
    next.reserve(m.source.size() + std::max<std::size_t>(1024, m.source.size() / 8));
    head.assign(sources, kNone);
    next.assign(m.source.size(), kNone);
    for (std::size_t k = m.source.size(); k-- > 0;) {
      next[k] = head[m.source[k]];
      head[m.source[k]] = static_cast<std::uint32_t>(k);
    }
  }
  std::size_t bytes() const { return 4 * (head.capacity() + next.capacity()); }
};

}  // namespace update_detail

using update_detail::Adjacency;
using update_detail::Flags;
using update_detail::Pieces;
using update_detail::Scratch;

namespace {

// What a batch of edits changes, read before it is applied: the old sizes,
// the vertices moved (move_vertex indices, ascending) and the old
// triangles an `r` or set_face edit changes, with their corners before
// (sorted by triangle, distinct).
struct Change {
  std::uint32_t nv_old = 0, nf_old = 0;
  std::vector<std::uint32_t> moved;
  std::vector<std::pair<std::uint32_t, Tri>> old_faces;
  const Tri& old_corners(std::uint32_t f, const Mesh& mesh) const {
    const auto it = std::lower_bound(old_faces.begin(), old_faces.end(), f,
                                     [](const std::pair<std::uint32_t, Tri>& x, std::uint32_t g) { return x.first < g; });
    return it != old_faces.end() && it->first == f ? it->second : mesh.triangles[f];
  }
};

Change change_of(const Mesh& old_mesh, const Edits& edits) {
  Change ch;
  ch.nv_old = static_cast<std::uint32_t>(old_mesh.points.size());
  ch.nf_old = static_cast<std::uint32_t>(old_mesh.triangles.size());
  for (const Edit& e : edits.list) {
    if (e.kind == Edit::Kind::move_vertex) ch.moved.push_back(e.index);
    if ((e.kind == Edit::Kind::remove_face || e.kind == Edit::Kind::set_face) && e.index < ch.nf_old)
      ch.old_faces.push_back({e.index, old_mesh.triangles[e.index]});
  }
  // Ascending: every pass over the moved vertices and what they touch then
  // runs through the mesh and model arrays in order (far fewer cache misses).
  sort_indices(ch.moved);
  std::stable_sort(ch.old_faces.begin(), ch.old_faces.end(),
                   [](const auto& x, const auto& y) { return x.first < y.first; });
  ch.old_faces.erase(std::unique(ch.old_faces.begin(), ch.old_faces.end(),
                                 [](const auto& x, const auto& y) { return x.first == y.first; }),
                     ch.old_faces.end());
  return ch;
}

// Which input triangles of the edited mesh are re-split (`resplit`) and which
// go through the engine (`engine`: resplit, plus in adaptive trees their edge
// neighbours, whose vertices the T-junction pass needs). Sorted, ascending.
// The scratch flags hold the re-split triangles and their (new) corners.
struct Selection {
  std::vector<std::uint32_t> resplit, engine;
  std::size_t neighbours = 0;
};

// Sorted, distinct.
template <class T>
void sort_unique(std::vector<T>& v) {
  if constexpr (std::is_same_v<T, std::uint32_t>) sort_indices(v);
  else std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
}

// The edges (and their vertices, flagged in `near`) of the given triangles,
// in the edited mesh and, with `ch`, in the old one too. Sorted, distinct.
std::vector<std::uint64_t> collect_edges(const std::vector<std::uint32_t>& faces, const Mesh& mesh, const Change* ch,
                                         Flags& near) {
  std::vector<std::uint64_t> edges;
  auto add = [&](const Tri& t) {
    for (int e = 0; e < 3; ++e) {
      near.set(t[e]);
      if (t[e] != t[(e + 1) % 3]) edges.push_back(edge_key(t[e], t[(e + 1) % 3]));
    }
  };
  for (std::uint32_t f : faces) {
    add(mesh.triangles[f]);
    if (ch && f < ch->nf_old) add(ch->old_corners(f, mesh));
  }
  sort_unique(edges);
  return edges;
}

// The triangles (not `marked`) sharing one of `edges`: a triangle with both
// ends of an edge as corners has that edge. Sorted, distinct. By a scan of
// every triangle (`near` flags the edges' vertices, to test only the
// triangles with two such corners), or through the adjacency.
std::vector<std::uint32_t> edge_neighbours(const Mesh& mesh, const Flags& marked, const std::vector<std::uint64_t>& edges,
                                           const Flags& near) {
  std::vector<std::uint32_t> out;
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    if (marked[f]) continue;
    const Tri& t = mesh.triangles[f];
    if (near[t[0]] + near[t[1]] + near[t[2]] < 2) continue;
    for (int e = 0; e < 3; ++e)
      if (std::binary_search(edges.begin(), edges.end(), edge_key(t[e], t[(e + 1) % 3]))) {
        out.push_back(static_cast<std::uint32_t>(f));
        break;
      }
  }
  return out;
}
std::vector<std::uint32_t> edge_neighbours(const Mesh& mesh, const Adjacency& adj, const Flags& marked,
                                           const std::vector<std::uint64_t>& edges) {
  std::vector<std::uint32_t> out;
  for (std::uint64_t e : edges) {
    const auto a = static_cast<std::uint32_t>(e >> 32), b = static_cast<std::uint32_t>(e);
    adj.for_faces(a, mesh, [&](std::uint32_t f) {
      if (!marked[f] && Adjacency::has(mesh.triangles[f], b)) out.push_back(f);
    });
  }
  sort_unique(out);
  return out;
}

// Flags the edits' triangles (removed, changed, added) and moved vertices;
// counts what the edits did.
void mark_edits(const Mesh& mesh, const Change& ch, Scratch& sc, UpdateStats& st) {
  const std::size_t nv = mesh.points.size(), nf = mesh.triangles.size();
  for (std::uint32_t v : ch.moved) sc.moved.set(v);
  for (std::uint32_t v : sc.moved.entries()) st.moved_vertices += v < ch.nv_old;
  st.added_vertices = nv - ch.nv_old;
  st.added_triangles = nf - ch.nf_old;
  for (const auto& [f, before] : ch.old_faces) {
    sc.resplit.set(f);
    if (before == mesh.triangles[f]) continue;
    if (is_removed(mesh.triangles[f]) && !is_removed(before)) ++st.removed_triangles;
    else ++st.changed_triangles;
  }
  for (std::size_t f = ch.nf_old; f < nf; ++f) sc.resplit.set(static_cast<std::uint32_t>(f));
}

// The selection once the re-split triangles are flagged and listed in
// s.resplit (sorted): their T-junction neighbours in adaptive trees, the
// engine's triangles, the corner flags. `neighbours(edges)` finds the
// unflagged triangles sharing one of the edges.
template <class Neighbours>
void finish_selection(const Mesh& mesh, const Change& ch, const Tree& tree, Scratch& sc, Selection& s,
                      Neighbours&& neighbours, UpdateStats& st) {
  if (!tree.is_uniform()) {
    // T-junction neighbours: their pieces get vertices from the touched ones.
    const auto extra = neighbours(collect_edges(s.resplit, mesh, &ch, sc.corner));
    s.neighbours = extra.size();
    for (std::uint32_t f : extra) sc.resplit.set(f);
    s.resplit.insert(s.resplit.end(), extra.begin(), extra.end());
    sort_indices(s.resplit);
    // Their own edge neighbours go through the engine for their vertices.
    sc.corner.clear();
    const auto ring = neighbours(collect_edges(s.resplit, mesh, nullptr, sc.corner));
    s.engine = s.resplit;
    s.engine.insert(s.engine.end(), ring.begin(), ring.end());
    sort_indices(s.engine);
  } else {
    for (std::size_t i = 0; i < s.resplit.size(); ++i) {  // far apart: fetched ahead
      if (i + 16 < s.resplit.size()) prefetch(&mesh.triangles[s.resplit[i + 16]]);
      for (std::uint32_t v : mesh.triangles[s.resplit[i]]) sc.corner.set(v);
    }
    s.engine = s.resplit;
  }
  st.resplit_triangles = s.resplit.size();
  st.neighbour_triangles = s.neighbours;
  st.engine_triangles = s.engine.size();
  st.kept_triangles = mesh.triangles.size() - s.resplit.size();
}

// The selection by scans of every triangle (the one-shot update).
Selection select_by_scan(const Mesh& mesh, const Change& ch, const Tree& tree, Scratch& sc, UpdateStats& st) {
  mark_edits(mesh, ch, sc, st);
  Selection s;
  const std::uint8_t *moved = sc.moved.data(), *resplit = sc.resplit.data();
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    const Tri& t = mesh.triangles[f];
    if (resplit[f] | moved[t[0]] | moved[t[1]] | moved[t[2]]) {  // no branch per test: most are 0
      sc.resplit.set(static_cast<std::uint32_t>(f));
      s.resplit.push_back(static_cast<std::uint32_t>(f));
    }
  }
  finish_selection(mesh, ch, tree, sc, s,
                   [&](const std::vector<std::uint64_t>& edges) { return edge_neighbours(mesh, sc.resplit, edges, sc.corner); },
                   st);
  return s;
}

// The same through the adjacency (the session): O(edit).
Selection select_by_adjacency(const Mesh& mesh, const Adjacency& adj, const Change& ch, const Tree& tree, Scratch& sc,
                              UpdateStats& st) {
  mark_edits(mesh, ch, sc, st);
  adj.for_faces_of(sc.moved.entries(), mesh, [&](std::uint32_t f) { sc.resplit.set(f); });
  Selection s;
  s.resplit = sc.resplit.entries();
  sort_indices(s.resplit);
  finish_selection(mesh, ch, tree, sc, s,
                   [&](const std::vector<std::uint64_t>& edges) { return edge_neighbours(mesh, adj, sc.resplit, edges); },
                   st);
  return s;
}

// Near vertices: the corners of the re-split triangles, old and new. Every
// dropped vertex and every vertex the engine makes lies on an edge between
// two of them or inside a re-split triangle, a vertex on input edge (a, b)
// is used only by triangles with both corners, and a kept triangle keeps
// its corners: only the kept triangles with two near corners may share a
// vertex with the re-split ones. Flags them (want 1: re-split old sources;
// want 2: kept ones near), by a scan of the old triangles or through the
// adjacency (a kept triangle has the same corners in both meshes).
void mark_near(const Mesh& mesh, const Change& ch, const Selection& sel, Scratch& sc, const Adjacency* adj) {
  // corner holds every re-split triangle's new corners; old ones differ
  // only for the triangles the edits removed or changed.
  for (std::uint32_t v : sc.corner.entries()) sc.near.set(v);
  for (const auto& [f, before] : ch.old_faces)
    for (std::uint32_t v : before) sc.near.set(v);
  for (std::uint32_t f : sel.resplit)
    if (f < ch.nf_old) sc.want.set(f, 1);
  const std::uint8_t *near = sc.near.data(), *want = sc.want.data();
  auto test = [&](std::uint32_t f) {
    const Tri& t = mesh.triangles[f];
    if (!want[f] && near[t[0]] + near[t[1]] + near[t[2]] >= 2 && f < ch.nf_old) sc.want.set(f, 2);
  };
  if (adj) {
    // The triangles of a moved vertex are all re-split: not visited.
    std::vector<std::uint32_t> probe;
    probe.reserve(sc.near.entries().size());
    for (std::uint32_t v : sc.near.entries())
      if (!sc.moved[v]) probe.push_back(v);
    adj->for_faces_of(probe, mesh, test);
  } else {
    for (std::uint32_t f = 0; f < ch.nf_old; ++f) test(f);
  }
}

// (source, output triangle) of the wanted sources, sorted: by one read of
// `source` (the output triangles are in no particular order: update.h), or
// through the session's lists.
std::vector<std::pair<std::uint32_t, std::uint32_t>> wanted_pieces(const Model& m, const Scratch& sc,
                                                                  const Pieces* pieces) {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> found;
  if (pieces) {  // the sources sorted, then each (short) list sorted
    std::vector<std::uint32_t> sources = sc.want.entries();
    sort_indices(sources);
    for (std::size_t i = 0; i < sources.size(); ++i) {  // far apart: heads and links fetched ahead
      if (i + 16 < sources.size()) prefetch(&pieces->head[sources[i + 16]]);
      if (i + 8 < sources.size() && pieces->head[sources[i + 8]] != kNone) prefetch(&pieces->next[pieces->head[sources[i + 8]]]);
      const std::uint32_t f = sources[i];
      const std::size_t lo = found.size();
      for (std::uint32_t k = pieces->head[f]; k != kNone; k = pieces->next[k]) found.push_back({f, k});
      std::sort(found.begin() + static_cast<std::ptrdiff_t>(lo), found.end());
    }
    return found;
  }
  const std::uint8_t* want = sc.want.data();
  const std::uint32_t* source = m.source.data();
  for (std::size_t k = 0, n = m.source.size(); k < n; ++k)
    if (want[source[k]]) found.push_back({source[k], static_cast<std::uint32_t>(k)});
  std::sort(found.begin(), found.end());
  return found;
}

// The engine on the selected triangles, as a mesh of their own: their corners
// renumbered in increasing order (so every "a < b" of a support holds still),
// the triangles in increasing order (so pieces come in the rebuild's order).
struct SubRun {
  std::vector<std::uint32_t> vertex;  // sub vertex -> vertex of the edited mesh
  Mesh mesh;
  Model model;
};

// `local` (kNone over the mesh's vertices) numbers the corners; left as it was.
SubRun run_engine(const Mesh& mesh, const std::vector<std::uint32_t>& faces, const Model& model,
                  std::vector<std::uint32_t>& local) {
  SubRun r;
  if (faces.empty()) return r;
  // The triangles and vertices lie far apart in the mesh: fetched ahead.
  for (std::size_t i = 0; i < faces.size(); ++i) {
    if (i + 16 < faces.size()) prefetch(&mesh.triangles[faces[i + 16]]);
    if (i + 8 < faces.size())
      for (std::uint32_t v : mesh.triangles[faces[i + 8]]) prefetch(&local[v]);
    for (std::uint32_t v : mesh.triangles[faces[i]])
      if (local[v] == kNone) {
        local[v] = 0;
        r.vertex.push_back(v);
      }
  }
  sort_indices(r.vertex);
  Mesh& sub = r.mesh;
  sub.points.resize(r.vertex.size());
  for (std::uint32_t i = 0; i < r.vertex.size(); ++i) {
    if (i + 8 < r.vertex.size()) prefetch(&mesh.points[r.vertex[i + 8]]);
    local[r.vertex[i]] = i;
    sub.points[i] = mesh.points[r.vertex[i]];
  }
  sub.triangles.resize(faces.size());
  for (std::size_t i = 0; i < faces.size(); ++i) {
    const Tri& t = mesh.triangles[faces[i]];
    sub.triangles[i] = {local[t[0]], local[t[1]], local[t[2]]};
  }
  for (std::uint32_t v : r.vertex) local[v] = kNone;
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
  o.fingerprint = false;  // the sub-mesh's model is spliced, not kept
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


// What the splice did to the output triangles (for the session's lists):
// every new triangle's place and source, and the triangles moved (from, to)
// into places left over.
struct Placement {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> put, moves;
};

// The splice: O(edit) work on the model, in place (plus the O(model)
// renumbering when vertex numbers change). `found` = wanted_pieces. With the
// session's adjacency and lists, the kept triangles using the last vertices
// moved into holes are found through those vertices' supports instead of a
// read of every triangle. Returns the seconds of O(model) renumbering.
double splice(Model& m, const Mesh& mesh, const Change& ch, const Selection& sel, const Scratch& sc, const SubRun& sub,
              const std::vector<std::pair<std::uint32_t, std::uint32_t>>& found, UpdateStats& st, Placement* placement,
              const Adjacency* adj = nullptr, const Pieces* pieces = nullptr) {
  const std::uint32_t nv_old = ch.nv_old;
  const std::uint32_t nv = static_cast<std::uint32_t>(mesh.points.size());
  const std::size_t n_tri_old = m.triangles.size();
  const std::uint32_t n_new_old = static_cast<std::uint32_t>(m.new_vertices.size());
  double seconds_renumber = 0;  // O(model) parts of the splice, timed apart
  const Flags& want = sc.want;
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
  for (std::size_t i = 0; i < found.size(); ++i) {
    if (i + 16 < found.size()) prefetch(&m.triangles[found[i + 16].second]);
    const auto [src, k] = found[i];
    for (std::uint32_t v : m.triangles[k])
      if (v >= nv_old) (want[src] == 1 ? cand : kept_near).push_back(v - nv_old);
  }
  sort_unique(cand);
  sort_unique(kept_near);
  std::vector<std::uint32_t> holes;  // dropped old new vertices, ascending
  std::set_difference(cand.begin(), cand.end(), kept_near.begin(), kept_near.end(), std::back_inserter(holes));
  st.dropped_new_vertices = holes.size();
  st.kept_new_vertices = n_new_old - holes.size();
  // The kept vertices the engine may make again: on an edge between two
  // corners of re-split triangles, matched by definition (the engine gives
  // a point one definition whatever the triangle making it).
  std::vector<std::pair<std::uint64_t, std::uint32_t>> shared;  // (edge, kept old new-vertex index), sorted
  for (std::size_t i = 0; i < kept_near.size(); ++i) {
    if (i + 16 < kept_near.size()) prefetch(&m.new_vertices[kept_near[i + 16]]);
    const std::uint32_t j = kept_near[i];
    const NewVertex& v = m.new_vertices[j];
    if (v.support.kind == VertexSupport::edge && sc.corner[v.support.a] && sc.corner[v.support.b])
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
    if (!sc.resplit[sel.engine[sm.source[k]]]) continue;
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
    if (have_exact && i + 4 < made.size() && slot[i + 4] < n_new_old)  // the rationals it replaces
      for (const Rational& x : m.exact_points[nv_old + slot[i + 4]]) prefetch(&x.mpq());
    m.new_vertices[slot[i]] = made_def[i];
    if (have_points) m.points[nv_old + slot[i]] = sm.points[sub_in + made[i]];
    if (have_exact) m.exact_points[nv_old + slot[i]] = sub_exact(made[i]);
  }
  if (n_new < n_new_old) {
    m.new_vertices.resize(n_new);
    if (have_points) m.points.resize(nv_old + n_new);
    if (have_exact) m.exact_points.resize(nv_old + n_new);
  }
  // The moved input vertices' coordinates: far apart in the model's arrays
  // (a cache miss per array, and one per rational replaced), so they are
  // fetched a few vertices ahead.
  const std::vector<std::uint32_t>& moved_in = sc.moved.entries();
  for (std::size_t i = 0; i < moved_in.size(); ++i) {
    if (have_exact) {
      if (i + 8 < moved_in.size() && moved_in[i + 8] < nv_old) prefetch(&m.exact_points[moved_in[i + 8]]);
      if (i + 4 < moved_in.size() && moved_in[i + 4] < nv_old)
        for (const Rational& x : m.exact_points[moved_in[i + 4]]) prefetch(&x.mpq());
    }
    if (have_points && i + 8 < moved_in.size() && moved_in[i + 8] < nv_old) prefetch(&m.points[moved_in[i + 8]]);
    const std::uint32_t v = moved_in[i];
    if (v >= nv_old) continue;
    if (have_points) m.points[v] = mesh.points[v];
    if (have_exact) m.exact_points[v] = to_rational(mesh.points[v]);
  }
  auto sub_final = [&](std::uint32_t v) {  // final number of an engine vertex
    if (v < sub_in) return sub.vertex[v];
    const std::uint32_t o = sub_old[v - sub_in];
    return o & kMadeBit ? nv + slot[o & ~kMadeBit] : final_old(o);
  };

  // Renumbering (O(model), only when numbers change): added input vertices
  // shift every new vertex number, moved last vertices change theirs. The
  // dropped triangles are skipped (they are overwritten below).
  if (nv == nv_old && !moved.empty() && adj && pieces) {
    // A vertex on input edge (a, b) is used only by the triangles of the
    // sources with both corners, a vertex inside triangle a only by a's own
    // (as for the near sources above). Visiting a triangle twice changes
    // nothing: every final number is below every moved old number.
    for (const auto& [from, to] : moved) {
      const std::uint32_t old_number = nv_old + from, number = nv + to;
      auto renumber = [&](std::uint32_t src) {
        if (src >= ch.nf_old || want[src] == 1) return;  // no old triangles, or dropped ones
        for (std::uint32_t k = pieces->head[src]; k != kNone; k = pieces->next[k])
          for (auto& v : m.triangles[k])
            if (v == old_number) v = number;
      };
      const VertexSupport& su = m.new_vertices[to].support;
      if (su.kind == VertexSupport::edge)
        adj->for_faces(su.a, mesh, [&](std::uint32_t f) {
          if (Adjacency::has(mesh.triangles[f], su.b)) renumber(f);
        });
      else
        renumber(su.a);
    }
  } else if (nv > nv_old || !moved.empty()) {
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
    if (placement) placement->put.push_back({static_cast<std::uint32_t>(at), src});
  };
  std::vector<std::uint32_t> open;                            // places left by re-split sources
  std::vector<std::pair<std::size_t, std::uint32_t>> extra;   // (engine triangle, source) without a place
  for (std::size_t r = 0, k = 0; r < sel.resplit.size(); ++r) {
    if (r + 4 < sel.resplit.size())  // the places a few sources ahead
      for (std::size_t at = dropped_at[r + 4].first; at < dropped_at[r + 4].second; ++at) {
        const std::uint32_t place = found[at].second;
        prefetch_write(&m.triangles[place]);
        prefetch_write(&m.node[place]);
        prefetch_write(&m.source[place]);
        prefetch_write(&m.kase[place]);
      }
    // The engine's triangles of this source, in order (ring sources skipped).
    while (k < sm.triangles.size() && sel.engine[sm.source[k]] < sel.resplit[r]) ++k;
    std::size_t at = dropped_at[r].first;
    for (; k < sm.triangles.size() && sel.engine[sm.source[k]] == sel.resplit[r]; ++k, ++st.new_output_triangles) {
      if (at < dropped_at[r].second) put(k, found[at++].second, sel.resplit[r]);
      else extra.push_back({k, sel.resplit[r]});
    }
    for (; at < dropped_at[r].second; ++at) open.push_back(found[at].second);
  }
  sort_indices(open);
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
      if (placement) placement->moves.push_back({from, to});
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
  m.input_points = nv;
  return seconds_renumber;
}

void finish_stats(UpdateStats& st, double renumber, Clock::time_point t0, Clock::time_point t1, Clock::time_point t2,
                  Clock::time_point t3, Clock::time_point t4, Clock::time_point t5) {
  st.seconds_apply = seconds(t0, t1);
  st.seconds_fingerprint = seconds(t1, t2);
  st.seconds_select = seconds(t2, t3);
  st.seconds_engine = seconds(t3, t4);
  st.seconds_splice = seconds(t4, t5) - renumber;
  st.seconds_renumber = renumber;
  st.seconds_total = seconds(t0, t5);
}

}  // namespace

void update_in_place(Model& m, const Mesh& old_mesh, const Edits& edits, UpdateStats* stats_out, Mesh* edited) {
  const auto t0 = Clock::now();
  UpdateStats st;
  check_updatable(m, old_mesh);
  const Change ch = change_of(old_mesh, edits);
  Mesh mesh = apply(old_mesh, edits);
  const auto t1 = Clock::now();
  // The old mesh checked, the edited one recorded (both hashed in one pass).
  const auto [old_print, new_print] = fingerprints(old_mesh, mesh);
  if (old_print != m.input)
    throw InputError(edits.file, "the model was not made from the old mesh (its input fingerprint differs)");
  const auto t2 = Clock::now();

  if (m.kase.size() != m.triangles.size()) m.kase.assign(m.triangles.size(), 0);
  Scratch sc;
  sc.grow(mesh.points.size(), mesh.triangles.size());
  const Selection sel = select_by_scan(mesh, ch, m.tree, sc, st);
  const auto t3 = Clock::now();
  const SubRun sub = run_engine(mesh, sel.engine, m, sc.local);
  const auto t4 = Clock::now();
  mark_near(mesh, ch, sel, sc, nullptr);
  const double renumber = splice(m, mesh, ch, sel, sc, sub, wanted_pieces(m, sc, nullptr), st, nullptr);
  m.input = new_print;
  const auto t5 = Clock::now();
  finish_stats(st, renumber, t0, t1, t2, t3, t4, t5);
  if (stats_out) *stats_out = st;
  if (edited) *edited = std::move(mesh);
}

// --- the session -------------------------------------------------------------

struct UpdateSession::Index {
  Adjacency adjacency;
  Pieces pieces;
  Scratch scratch;
};

UpdateSession::UpdateSession(Model model, Mesh mesh) : model_(std::move(model)), mesh_(std::move(mesh)) {
  check_updatable(model_, mesh_);
  if (fingerprint(mesh_) != model_.input)
    throw InputError("mesh", "the model was not made from this mesh (its input fingerprint differs)");
  if (model_.kase.size() != model_.triangles.size()) model_.kase.assign(model_.triangles.size(), 0);
  if (mesh_.source_face.size() != mesh_.triangles.size()) mesh_.source_face.resize(mesh_.triangles.size(), 0);
  index_ = std::make_unique<Index>();
  index_->adjacency.build(mesh_);
  index_->pieces.build(model_, mesh_.triangles.size());
  index_->scratch.grow(mesh_.points.size(), mesh_.triangles.size());
}

UpdateSession::~UpdateSession() = default;
UpdateSession::UpdateSession(UpdateSession&&) noexcept = default;
UpdateSession& UpdateSession::operator=(UpdateSession&&) noexcept = default;

const Model& UpdateSession::model() {
  if (stale_print_) {
    model_.input = fingerprint(mesh_);
    stale_print_ = false;
  }
  return model_;
}

Model UpdateSession::release() && {
  model();
  return std::move(model_);
}

std::size_t UpdateSession::index_bytes() const {
  const Scratch& sc = index_->scratch;
  return index_->adjacency.bytes() + index_->pieces.bytes() + sc.moved.bytes() + sc.corner.bytes() + sc.near.bytes() +
         sc.resplit.bytes() + sc.want.bytes() + 4 * sc.local.capacity();
}

void UpdateSession::update(const Edits& edits, UpdateStats* stats_out) {
  if (broken_) throw UsageError("an update of this session failed half-way: start a new session");
  const auto t0 = Clock::now();
  UpdateStats st;
  Change ch = change_of(mesh_, edits);
  apply_in_place(mesh_, edits);  // checks every edit first: on an error nothing changed
  broken_ = true;                // until the model matches the mesh again
  Model& m = model_;
  Index& ix = *index_;
  Scratch& sc = ix.scratch;
  const std::size_t nv = mesh_.points.size(), nf = mesh_.triangles.size();
  sc.grow(nv, nf);
  for (const auto& [f, before] : ch.old_faces)
    if (mesh_.triangles[f] != before) ix.adjacency.add(f, mesh_.triangles[f], &before);
  for (std::size_t f = ch.nf_old; f < nf; ++f) ix.adjacency.add(static_cast<std::uint32_t>(f), mesh_.triangles[f]);
  ix.adjacency.compact(mesh_);
  const auto t1 = Clock::now();

  const Selection sel = select_by_adjacency(mesh_, ix.adjacency, ch, m.tree, sc, st);
  const auto t3 = Clock::now();
  const SubRun sub = run_engine(mesh_, sel.engine, m, sc.local);
  const auto t4 = Clock::now();
  mark_near(mesh_, ch, sel, sc, &ix.adjacency);
  Placement placed;
  const double renumber = splice(m, mesh_, ch, sel, sc, sub, wanted_pieces(m, sc, &ix.pieces), st, &placed,
                                &ix.adjacency, &ix.pieces);

  // The source lists: a re-split source's list is its new triangles; a
  // triangle moved into a place left over takes its old node's place.
  Pieces& p = ix.pieces;
  if (p.head.size() < nf) p.head.resize(nf, kNone);
  if (p.next.size() < m.triangles.size()) p.next.resize(m.triangles.size(), kNone);
  for (std::uint32_t f : sel.resplit) p.head[f] = kNone;
  for (std::size_t i = 0; i < placed.put.size(); ++i) {
    if (i + 8 < placed.put.size()) prefetch_write(&p.next[placed.put[i + 8].first]);
    const auto [at, src] = placed.put[i];
    p.next[at] = p.head[src];
    p.head[src] = at;
  }
  for (const auto& [from, to] : placed.moves) {
    std::uint32_t* link = &p.head[m.source[to]];
    while (*link != from) {
      TETRATREE_CHECK(*link != kNone, "update session: a moved triangle is not in its source's list");
      link = &p.next[*link];
    }
    *link = to;
    p.next[to] = p.next[from];
  }
  p.next.resize(m.triangles.size());
  sc.clear();
  stale_print_ = stale_print_ || !edits.list.empty();
  broken_ = false;
  const auto t5 = Clock::now();
  finish_stats(st, renumber, t0, t1, t1, t3, t4, t5);
  if (stats_out) *stats_out = st;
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
