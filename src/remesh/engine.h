// The remeshing algorithm, written once and instantiated for each arithmetic
// path (path_fast.h, path_exact.h, path_filtered.h). Private to src/.
//
// Per input triangle T: T is clipped against each root cone it meets, and
// each piece descends the tree, clipped by the split planes of every node it
// crosses. Pieces stay convex polygons until their leaf (DESIGN §2.5). A clip
// is Sutherland–Hodgman on signs supplied by the path; every polygon edge
// records whether it lies on an edge of T or inside T (and then on which
// plane), so each new vertex knows its support (input edge or triangle).
//
// The Path concept (see path_*.h):
//   using Point; using Key; using KeyHash;     vertex geometry and identity
//   using Rounding                             guard held while the path runs
//   static constexpr bool kApproximate         signs may be inconsistent (fast)
//   void begin_triangle(uint32_t t)            per-triangle state
//   bool degenerate(uint32_t t)                zero-area input triangle
//   Point input(uint32_t vertex)
//   void enter_root(Point&, const Cone&)       coordinates in a root cone
//   void descend(Point&, int child)            coordinates in a child cone
//   int sign(const Point&, const Test&)        -1, 0, +1
//   Point cut(x, y, sx, sy, test, ctx, support, along_plane)
//                                              the point of segment xy on test's plane
//   static constexpr bool kCutByDefinition     cut() depends on x and y only through
//                                              the support and along_plane, and on test
//                                              only through its plane (Engine's cut memo)
//   void reuse_cut(Point&, const Test&)        (then) a cut point made for test's
//                                              plane with the other sign, as cut()
//                                              would have made it for test
//   static Key key(const V&)                   identity of a new vertex
//   RVec3 exact_offset(const Point&)           P − O exactly (exact output)
//   int exact_sign(const Point&, const IVec3& g) sign of g·(P − O) for that
//                                              exact P, whatever the path
//   array<Interval_nt<false>, 3> offset_box(const Point&)
//                                              a box around that P − O
//                                              (round-upward mode)
//                                              (these two: T-junction pass)
//   Vec3 double_point(const Point&, uint64_t& fallbacks)
//                                              P in double (PLY output), the
//                                              nearest doubles to the exact point
//                                              (exact paths); counts GMP roundings
//   sign_evaluations(), exact_fallbacks()      filter counters
#pragma once
#include <algorithm>
#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <unordered_map>
#include <vector>

#include "tetratree/cases/cases.h"
#include "tetratree/tree/cone.h"
#include "tetratree/tree/cone_coords.h"
#include "tetratree/error.h"
#include "tetratree/mesh/mesh.h"
#include "tetratree/remesh/remesh.h"
#include "tetratree/tree/tree.h"

namespace tetratree::detail {

// Rounding-mode guard of paths that need none.
struct NoRounding {};

// Where a polygon vertex lies in T: an input vertex, inside an input edge
// (a < b are vertex indices), or inside input triangle a.
struct Support {
  enum Kind : std::uint8_t { vertex, edge, face } kind;
  std::uint32_t a, b;
  bool operator==(const Support& o) const { return kind == o.kind && a == o.a && b == o.b; }
};

// A sign test: the sign of g·(P − O) with g an exact integer form; `l` is the
// same linear function on the current cone coordinates (the paper's
// barycentric reuse), valid when `on_coords`.
struct Test {
  IVec3 g{0, 0, 0};
  std::array<int, 3> l{0, 0, 0};
  bool on_coords = false;
};

inline Test negated(const Test& t) {
  return {neg(t.g), {-t.l[0], -t.l[1], -t.l[2]}, t.on_coords};
}

// Context of a cut: the triangle and the planes active at this level (the
// current cone's faces and split planes, or the root planes), against which a
// new vertex's zero pattern is taken.
struct CutCtx {
  std::uint32_t tri = 0;
  const IVec3* active = nullptr;
  int n_active = 0;
};

// Edge of a polygon: on edge k of T (0..2; edge k joins T[k] and T[k+1]) or
// inside T on plane `plane` (tedge == -1).
struct EdgeSup {
  std::int8_t tedge;
  IVec3 plane;
};

template <class Path>
struct V {
  Support sup;
  typename Path::Point p;
  IVec3 dir;  // new vertices: the definition (model.h NewVertex::dir)
};

constexpr int kPolyCapacity = 24;

// A convex polygon of at most kPolyCapacity vertices, on the stack. Copies
// move only the n vertices in use (polygons are copied at every level, and
// construction and copying dominated the profile when whole arrays moved).
template <class Path>
struct Poly {
  std::array<V<Path>, kPolyCapacity> v;
  std::array<EdgeSup, kPolyCapacity> e;
  int n = 0;
  bool touch = false;  // degenerate: T only touches the cone (1 or 2 vertices)
  bool lost = false;   // lies in a face plane and lost the tie-break there
  Poly() {}
  Poly(const Poly& o) { *this = o; }
  Poly& operator=(const Poly& o) {
    if (this == &o) return *this;
    n = o.n;
    touch = o.touch;
    lost = o.lost;
    std::copy(o.v.begin(), o.v.begin() + o.n, v.begin());
    std::copy(o.e.begin(), o.e.begin() + o.n, e.begin());
    return *this;
  }
  void reset() {
    n = 0;
    touch = lost = false;
  }
  void push(const V<Path>& x, const EdgeSup& s) {
    TETRATREE_CHECK(n < kPolyCapacity, "polygon capacity exceeded");
    v[n] = x;
    e[n] = s;
    ++n;
  }
};

// Many polygons stored back to back (one vertex and edge array for all), with
// the triangle each came from and its touch/lost flags: what the adaptive
// tree construction carries from a node to its children, a few hundred bytes
// per piece instead of a whole Poly.
template <class Path>
class PolyList {
 public:
  std::size_t size() const { return tri_.size(); }
  std::size_t vertex_count() const { return v_.size(); }
  std::uint32_t tri(std::size_t i) const { return tri_[i]; }
  // Room for `pieces` polygons of `vertices` vertices in all (pushes then
  // copy each polygon once, instead of again at every growth).
  void reserve(std::size_t pieces, std::size_t vertices) {
    tri_.reserve(pieces);
    first_.reserve(pieces);
    flags_.reserve(pieces);
    v_.reserve(vertices);
    e_.reserve(vertices);
  }
  void push(std::uint32_t t, const Poly<Path>& p) {
    tri_.push_back(t);
    first_.push_back(static_cast<std::uint32_t>(v_.size()));
    flags_.push_back(static_cast<std::uint8_t>(p.touch | p.lost << 1));
    v_.insert(v_.end(), p.v.begin(), p.v.begin() + p.n);
    e_.insert(e_.end(), p.e.begin(), p.e.begin() + p.n);
  }
  // Polygon i's vertices in place (count(i) of them), and whether it has
  // positive area (Engine::counts).
  const V<Path>* vertices(std::size_t i) const { return v_.data() + first_[i]; }
  int count(std::size_t i) const {
    return static_cast<int>((i + 1 < first_.size() ? first_[i + 1] : v_.size()) - first_[i]);
  }
  bool counts(std::size_t i) const { return count(i) >= 3 && flags_[i] == 0; }
  void get(std::size_t i, Poly<Path>& p) const {
    const std::size_t lo = first_[i], hi = lo + static_cast<std::size_t>(count(i));
    TETRATREE_CHECK(hi - lo <= kPolyCapacity, "polygon capacity exceeded");
    std::copy(v_.begin() + static_cast<std::ptrdiff_t>(lo), v_.begin() + static_cast<std::ptrdiff_t>(hi), p.v.begin());
    std::copy(e_.begin() + static_cast<std::ptrdiff_t>(lo), e_.begin() + static_cast<std::ptrdiff_t>(hi), p.e.begin());
    p.n = static_cast<int>(hi - lo);
    p.touch = flags_[i] & 1;
    p.lost = flags_[i] >> 1;
  }

 private:
  std::vector<std::uint32_t> tri_, first_;
  std::vector<std::uint8_t> flags_;
  std::vector<V<Path>> v_;
  std::vector<EdgeSup> e_;
};

enum class ClipResult { whole, cut, touch, empty, lost };

// Where an input vertex lies (the split's vertex pre-pass, Engine::locate):
// its sign for every root plane j (bit j of neg or pos; neither: zero), and
// the deepest node whose open cone holds it by the very signs the descent
// takes there (the vertex's strict node; 0 when on a face of every root
// holding it). Cones are convex: a triangle whose three vertices have strict
// nodes below one node N lies in N's open cone, and its piece there is the
// whole triangle (see Engine::run_triangle).
struct VertexLoc {
  std::uint32_t neg, pos;
  NodeKey strict;
};

// The deepest node holding keys a and b (nodes of one root), 0 if none.
inline NodeKey common_node(NodeKey a, NodeKey b) {
  if (a == 0 || b == 0) return 0;
  int da = key_depth(a), db = key_depth(b);
  if (da > db) a >>= 2 * (da - db);
  else b >>= 2 * (db - da);
  while (a != b && a >= 64) a >>= 2, b >>= 2;  // keys below 64 are roots
  return a == b ? a : 0;
}

// One piece at its leaf, with its vertices (input vertex index or new-vertex
// local index, see Chunk) in T's orientation.
struct PieceRef {
  std::uint32_t tri;
  NodeKey leaf;
  Case code;
  std::uint32_t first, count;
  bool flats;  // carries flat vertices (T-junction pass): needs ear clipping
  // (no default initialisers: the driver's arrays of pieces are not zero-filled)
};

// A chunk's new vertices by key: open addressing on the key hashes (a slot:
// hash bits above, index in `fresh` + 1 below; 0 empty), keys compared
// through `fresh` itself, rebuilt at half load. Indices are first
// appearances, as `fresh` is in that order.
template <class Path>
class FreshIndex {
 public:
  // x's index in `fresh` (appended when its key is new); Vec: a vector of
  // V<Path> under any allocator.
  template <class Vec>
  std::uint32_t find_or_add(const V<Path>& x, Vec& fresh) {
    if (2 * (fresh.size() + 1) > slots_.size()) rebuild(fresh, std::max<std::size_t>(64, 4 * fresh.size()));
    const auto key = Path::key(x);
    const std::uint64_t h = typename Path::KeyHash{}(key);
    const std::uint64_t tag = h & ~std::uint64_t{0xFFFFFFFF};
    const std::size_t mask = slots_.size() - 1;
    for (std::size_t i = h & mask;; i = (i + 1) & mask) {
      const std::uint64_t s = slots_[i];
      if (s == 0) {
        const auto n = static_cast<std::uint32_t>(fresh.size());
        slots_[i] = tag | (n + 1);
        fresh.push_back(x);
        return n;
      }
      const auto at = static_cast<std::uint32_t>(s) - 1;
      if ((s & ~std::uint64_t{0xFFFFFFFF}) == tag && Path::key(fresh[at]) == key) return at;
    }
  }

  // Room for n more vertices in `fresh` without a rebuild.
  template <class Vec>
  void reserve(const Vec& fresh, std::size_t n) { rebuild(fresh, 2 * (fresh.size() + n + 1)); }

 private:
  template <class Vec>
  void rebuild(const Vec& fresh, std::size_t min_slots) {
    std::size_t n = 64;
    while (n < min_slots) n *= 2;
    slots_.assign(n, 0);
    const std::size_t mask = n - 1;
    for (std::size_t k = 0; k < fresh.size(); ++k) {
      const std::uint64_t h = typename Path::KeyHash{}(Path::key(fresh[k]));
      std::size_t i = h & mask;
      while (slots_[i] != 0) i = (i + 1) & mask;
      slots_[i] = (h & ~std::uint64_t{0xFFFFFFFF}) | (k + 1);
    }
  }
  std::vector<std::uint64_t> slots_;
};

// The output of a run over a range of triangles. Cache-line aligned: the
// threads fill neighbouring chunks of one array at once, and a line shared by
// two chunks' counters and vector ends would bounce between them at every piece.
template <class Path>
struct alignas(64) Chunk {
  std::vector<PieceRef> pieces;
  std::vector<std::uint32_t> refs;  // < n_input: input vertex; else n_input + local new index
  std::vector<V<Path>> fresh;       // new vertices in first-appearance order
  FreshIndex<Path> index;
  std::array<std::uint64_t, kCaseCodeCount> cases{};
  std::size_t degenerate = 0;
  std::size_t located = 0;  // triangles descended from their vertices' common strict node
};

// Cached cones of a uniform-indexed tree up to a depth (keys are dense per depth).
class ConeCache {
 public:
  struct Entry {
    Cone cone;
    std::array<IVec3, 3> split;
    bool ready = false;
  };
  ConeCache(RootKind roots, int depth) : depth_(depth) {
    entries_.resize(static_cast<std::size_t>(64) << (2 * (depth_ - 1)));
    for (std::size_t r = 0; r < root_cones(roots).size(); ++r) fill(root_key(static_cast<int>(r)), root_cones(roots)[r], 1);
  }
  const Entry* find(NodeKey k) const { return k < entries_.size() ? &entries_[k] : nullptr; }

  // One cache per root family and depth, built on first use and shared by
  // every later run in the process (read-only, so by any number of threads):
  // building the depth-6 one costs as much as splitting a few thousand
  // triangles, which is all an update's engine run does.
  static const ConeCache& shared(RootKind roots, int depth) {
    static std::mutex mutex;
    static std::map<std::pair<RootKind, int>, std::unique_ptr<const ConeCache>> caches;
    std::lock_guard<std::mutex> lock(mutex);
    auto& c = caches[{roots, depth}];
    if (!c) c = std::make_unique<const ConeCache>(roots, depth);
    return *c;
  }

 private:
  void fill(NodeKey k, const Cone& c, int d) {
    Entry& e = entries_[k];
    e.cone = c;
    e.split = split_forms(c);
    e.ready = true;
    if (d < depth_)
      for (int i = 0; i < 4; ++i) fill(child_key(k, i), child_cone(c, i), d + 1);
  }
  int depth_;
  std::vector<Entry> entries_;
};

template <class Path>
class Engine {
 public:
  Engine(const Mesh& mesh, const Tree& tree, Path& path, const ConeCache& cache)
      : mesh_(mesh), tree_(tree), path_(path), cache_(cache), roots_(root_cones(tree.roots())),
        planes_(root_planes(tree.roots())) {
    TETRATREE_CHECK(planes_.size() <= 32, "more root planes than a sign mask holds");
    // Each root face lies in a root plane: remember which and with which sign,
    // so the root prefilter evaluates each plane once per vertex.
    for (const Cone& r : roots_) {
      std::array<std::pair<int, int>, 3> m{};
      for (int i = 0; i < 3; ++i) {
        bool found = false;
        for (std::size_t j = 0; j < planes_.size() && !found; ++j) {
          if (r.plane[i] == planes_[j]) m[i] = {static_cast<int>(j), 1}, found = true;
          else if (r.plane[i] == neg(planes_[j])) m[i] = {static_cast<int>(j), -1}, found = true;
        }
        TETRATREE_CHECK(found, "root face not in a root plane");
      }
      face_plane_.push_back(m);
      RootMask rm{0, 0};
      for (const auto& [j, o] : m) (o > 0 ? rm.plus : rm.minus) |= 1u << j;
      root_mask_.push_back(rm);
    }
  }

  // Vertex locations (locate) for run_triangle, indexed by input vertex;
  // null: every triangle takes its signs itself.
  void use_locations(const VertexLoc* locs) { locs_ = locs; }

  // Input vertex v's location: its root-plane signs, then its descent from
  // the first root whose three faces it lies strictly inside, child by child
  // while its three split signs put it strictly inside one child (one
  // positive and two negative: that corner; three negative: the centre),
  // on the point and by the signs run_triangle's descent would use (the
  // fast path's cone coordinates entered and descended the same way).
  VertexLoc locate(std::uint32_t v, int max_depth = kMaxDepth) {
    VertexLoc loc{0, 0, 0};
    typename Path::Point p = path_.input(v);
    for (std::size_t j = 0; j < planes_.size(); ++j) {
      Test test;
      test.g = planes_[j];
      const int s = path_.sign(p, test);
      loc.neg |= static_cast<std::uint32_t>(s < 0) << j;
      loc.pos |= static_cast<std::uint32_t>(s > 0) << j;
    }
    std::size_t r = 0;
    while (r < roots_.size() && !inside_root(loc.neg, loc.pos, r)) ++r;
    if (r == roots_.size()) return loc;
    path_.enter_root(p, roots_[r]);
    loc.strict = walk(p, root_key(static_cast<int>(r)), nullptr, 0, r, max_depth);
    return loc;
  }

  // Continues input vertex v's location (from locate, stopped at the depth
  // limit it was given) down to max_depth: the point is entered and
  // descended to where the walk stopped, without signs, and the walk goes on
  // from there, so the result is locate(v, max_depth)'s.
  void deepen(std::uint32_t v, VertexLoc& loc, int max_depth) {
    const NodeKey at = loc.strict;
    const int r = key_root(at), d = key_depth(at);
    typename Path::Point p = path_.input(v);
    path_.enter_root(p, roots_[static_cast<std::size_t>(r)]);
    NodeKey key = root_key(r);
    const ConeCache::Entry* parent = nullptr;
    int from = 0;
    for (int level = 1; level < d; ++level) {
      const int c = static_cast<int>((at >> (2 * (d - level - 1))) & 3);
      parent = parent ? &child_entry(key, *parent, from) : &entry(key, roots_[static_cast<std::size_t>(r)]);
      path_.descend(p, c);
      from = c;
      key = child_key(key, c);
    }
    loc.strict = walk(p, key, parent, from, static_cast<std::size_t>(r), max_depth);
  }

 private:
  // locate's descent from node `key` of root r (entered and descended to it;
  // `parent` its parent's entry, null at the root, `from` which child it is),
  // child by child while the point lies strictly inside one child, to
  // max_depth at most; returns the node where it stops.
  NodeKey walk(typename Path::Point& p, NodeKey key, const ConeCache::Entry* parent, int from, std::size_t r,
               int max_depth) {
    // A node's entry is made only when its split signs are taken: not for
    // the node where the descent stops (in an adaptive build's probe, most
    // of those lie below the cache, at max_depth).
    while (!tree_.is_leaf(key) && key_depth(key) < max_depth) {
      const ConeCache::Entry* E = parent ? &child_entry(key, *parent, from) : &entry(key, roots_[r]);
      int pos = 0, neg = 0, c = 3;
      for (int j = 0; j < 3; ++j) {
        const int s = path_.sign(p, split_test(E->split, j));
        pos += s > 0;
        neg += s < 0;
        if (s > 0) c = j;
      }
      if (pos + neg < 3 || pos > 1) break;
      path_.descend(p, c);
      parent = E;
      from = c;
      key = child_key(key, c);
    }
    return key;
  }

 public:
  // Clips triangle t through the tree and appends its pieces to `out`.
  // With vertex locations: when the three vertices have a common strict
  // node N, the triangle lies in the open cone of N's root, which meets no
  // other root, and its piece at every node above N is the whole triangle
  // in exactly one child (its vertices' split signs rule the other children
  // out, as clip_to_child would), so its descent starts at N (at a leaf N
  // it is emitted whole with no polygon and no sign); otherwise a root whose
  // face has all three vertices on its negative side is skipped
  // (clip_to_root's prefilter, on the cached signs).
  void run_triangle(std::uint32_t t, Chunk<Path>& out) {
    out_ = &out;
    if (!locs_) {
      if (!prepare(t)) {
        ++out.degenerate;
        return;
      }
      for (std::size_t r = 0; r < roots_.size(); ++r) {
        Poly<Path> cur;
        if (!clip_to_root(static_cast<int>(r), cur)) continue;
        descend(cur, root_key(static_cast<int>(r)), roots_[r]);
      }
      return;
    }
    tri_ = t;
    begun_ = false;
    if (path_.degenerate(t)) {
      ++out.degenerate;
      return;
    }
    // Vertices strictly inside a root R (common node N in R): the triangle
    // lies in R's open cone, which meets no other root.
    if (const NodeKey common = located_node(t)) {
      ++out.located;
      descend_from(common);
      return;
    }
    bool prepared = false;
    for (std::size_t r = 0; r < roots_.size(); ++r) {
      if (skips_root(t, r)) continue;
      if (!prepared) setup(t), prepared = true;
      Poly<Path> cur;
      if (!clip_to_root(static_cast<int>(r), cur)) continue;
      descend(cur, root_key(static_cast<int>(r)), roots_[r]);
    }
  }

  // Adaptive tree construction (Driver::build_adaptive), one descent for
  // all triangles: each triangle's piece in a node is clipped once into the
  // node's children, as descend() does. A piece counts when it has positive
  // area (not merely touching, nor lost to the tie-break); touching and lost
  // pieces stay so in every descendant (they are carried only for the case
  // statistics of their leaves).
  //
  // Sets up triangle t (false when zero-area); then root_piece(r) is its
  // piece in root r (false when empty).
  bool begin_pieces(std::uint32_t t) { return prepare(t); }
  // The same for a triangle known to have positive area (path degenerate()).
  void begin_pieces_of_positive_area(std::uint32_t t) {
    tri_ = t;
    begun_ = false;
    setup(t);
  }
  bool root_piece(int r, Poly<Path>& out) { return clip_to_root(r, out); }

  // Triangle t for child_piece and emit_piece. The path's
  // per-triangle state (which only its cuts use) is set up at the first cut:
  // most pieces lie whole in one child and are never cut there.
  void begin(std::uint32_t t) {
    if (tri_ == t) return;
    tri_ = t;
    begun_ = false;
  }

  // The split signs of a piece's n vertices `v` in a node (its split
  // forms), s[j][k] for split j and vertex k, and whether each corner
  // child's piece is non-empty (present[c], c < 3) and counts (has[c]; the
  // piece counts when `counting`): what clip() would decide from the signs
  // alone (non-empty when some vertex is not on the negative side; counting
  // when the piece counts and some vertex is on the positive side, or all
  // lie in the plane and the tie-break is won). The centre child's piece
  // needs its clips (child_piece).
  using Signs = std::array<std::array<int, kPolyCapacity>, 3>;
  void split_signs(const V<Path>* v, int n, bool counting, const std::array<IVec3, 3>& split, Signs& s,
                   std::array<bool, 4>& present, std::array<bool, 4>& has) {
    for (int j = 0; j < 3; ++j) {
      const Test test = split_test(split, j);
      int pos = 0, neg = 0;
      for (int k = 0; k < n; ++k) {
        s[j][k] = path_.sign(v[k].p, test);
        pos += s[j][k] > 0;
        neg += s[j][k] < 0;
      }
      present[j] = neg < n;
      has[j] = counting && (pos > 0 || (neg == 0 && lex_positive(test.g)));
    }
  }
  // Child c's piece of `poly` (in node K), from split_signs' signs; false
  // when it is empty (for a corner: present[c] false).
  bool child_piece(const Poly<Path>& poly, const Cone& K, const std::array<IVec3, 3>& split, const Signs& s, int c,
                   Poly<Path>& out) {
    return clip_to_child(poly, K, split, c, &s, out);
  }
  // Triangle t's piece `poly` at leaf (key, cone L), recorded in `out` as
  // run_triangle would (with the edge vertices' definitions deferred, see
  // defer_edge_definitions).
  void emit_piece(std::uint32_t t, const Poly<Path>& poly, NodeKey leaf, const Cone& L, Chunk<Path>& out) {
    begin(t);
    out_ = &out;
    emit(poly, leaf, L);
  }

  // When set, cuts leave an edge vertex's definition (edge_definition) at
  // its cut plane: the tree it depends on is not known yet (the adaptive
  // construction descends a uniform probe). edge_definition_of gives it
  // later, in this engine's tree. Only for paths whose points know the tree
  // line they lie on (Path::line_of ignores its context: the filtered path).
  bool defer_edge_definitions = false;
  IVec3 edge_definition_of(const V<Path>& x) { return edge_definition(x.p, x.dir, CutCtx{}, x.sup); }

  static bool counts(const Poly<Path>& p) { return p.n >= 3 && !p.touch && !p.lost; }

  static Test face_test(const Cone& c, int i) {
    Test t;
    t.g = c.plane[i];
    t.l = {0, 0, 0};
    t.l[i] = 1;
    t.on_coords = true;
    return t;
  }

  // Sets up triangle t: its base polygon and the signs of its vertices for
  // every root plane. False for a zero-area triangle.
  bool prepare(std::uint32_t t) {
    tri_ = t;
    begun_ = false;
    if (path_.degenerate(t)) return false;
    setup(t);
    return true;
  }
  // prepare for a triangle of positive area (root-plane signs from the
  // vertex locations when there are some).
  void setup(std::uint32_t t) {
    path_.begin_triangle(t);
    begun_ = true;
    root_memo_.n = 0;
    const Tri& T = mesh_.triangles[t];
    base_.reset();
    for (int k = 0; k < 3; ++k) {
      V<Path> x{{Support::vertex, T[k], 0}, path_.input(T[k]), {0, 0, 0}};
      base_.push(x, EdgeSup{static_cast<std::int8_t>(k), {0, 0, 0}});
    }
    plane_signs_.resize(planes_.size());
    for (std::size_t j = 0; j < planes_.size(); ++j) {
      Test test;
      test.g = planes_[j];
      for (int k = 0; k < 3; ++k) {
        if (locs_) {
          const VertexLoc& l = locs_[T[k]];
          plane_signs_[j][k] = (l.pos >> j & 1) ? 1 : ((l.neg >> j & 1) ? -1 : 0);
        } else {
          plane_signs_[j][k] = path_.sign(base_.v[k].p, test);
        }
      }
    }
  }

  // With vertex locations: the deepest node holding triangle t's three
  // vertices strictly (0: none), and whether root r has them on the
  // negative side of one of its faces (then t does not meet it).
  NodeKey located_node(std::uint32_t t) const {
    const Tri& T = mesh_.triangles[t];
    return common_node(common_node(locs_[T[0]].strict, locs_[T[1]].strict), locs_[T[2]].strict);
  }
  bool skips_root(std::uint32_t t, std::size_t r) const {
    const Tri& T = mesh_.triangles[t];
    const VertexLoc &a = locs_[T[0]], &b = locs_[T[1]], &c = locs_[T[2]];
    return outside_root(a.neg & b.neg & c.neg, a.pos & b.pos & c.pos, r);
  }

  // Whether root r's three faces have a sign mask's points strictly inside
  // (outside_root: on the negative side of one face), from root-plane sign
  // masks (VertexLoc; bit j: plane j).
  bool inside_root(std::uint32_t neg, std::uint32_t pos, std::size_t r) const {
    const RootMask& m = root_mask_[r];
    return (pos & m.plus) == m.plus && (neg & m.minus) == m.minus;
  }
  bool outside_root(std::uint32_t neg, std::uint32_t pos, std::size_t r) const {
    const RootMask& m = root_mask_[r];
    return ((neg & m.plus) | (pos & m.minus)) != 0;
  }

  // Triangle tri_ (positive area) from node N, which holds it whole: at a
  // leaf, its piece is recorded whole (what emit and classify record for a
  // triangle with its three input vertices and no cut); else its polygon,
  // with coordinates entered and descended to N, descends from N.
  void descend_from(NodeKey N) {
    if (tree_.is_leaf(N)) {
      emit_whole(tri_, N, *out_);
      return;
    }
    Poly<Path> poly;
    Cone K;
    whole_piece(tri_, N, poly, K);
    descend(poly, N, K);
  }
  // Triangle t whole at leaf `leaf`: what emit and classify record for a
  // piece of three input vertices and no cut.
  static void emit_whole(std::uint32_t t, NodeKey leaf, Chunk<Path>& out, const Mesh& mesh) {
    const Tri& T = mesh.triangles[t];
    ++out.cases[static_cast<int>(Case::whole)];
    out.pieces.push_back({t, leaf, Case::whole, static_cast<std::uint32_t>(out.refs.size()), 3, false});
    out.refs.insert(out.refs.end(), T.begin(), T.end());
  }
  void emit_whole(std::uint32_t t, NodeKey leaf, Chunk<Path>& out) const { emit_whole(t, leaf, out, mesh_); }
  // Triangle t as its piece in node N (which holds it whole), coordinates
  // entered and descended to N, and N's cone.
  void whole_piece(std::uint32_t t, NodeKey N, Poly<Path>& poly, Cone& K) {
    const Tri& T = mesh_.triangles[t];
    const int depth = key_depth(N), r = key_root(N);
    poly.reset();
    for (int k = 0; k < 3; ++k) {
      V<Path> x{{Support::vertex, T[k], 0}, path_.input(T[k]), {0, 0, 0}};
      path_.enter_root(x.p, roots_[static_cast<std::size_t>(r)]);
      poly.push(x, EdgeSup{static_cast<std::int8_t>(k), {0, 0, 0}});
    }
    NodeKey key = root_key(r);
    K = roots_[static_cast<std::size_t>(r)];
    for (int d = 1; d < depth; ++d) {
      const int c = static_cast<int>((N >> (2 * (depth - 1 - d))) & 3);
      for (int k = 0; k < 3; ++k) path_.descend(poly.v[k].p, c);
      K = child_cone_of(key, entry(key, K).cone, c);
      key = child_key(key, c);
    }
  }

  // T ∩ root r (possibly a touch or a lost coplanar piece). False if empty.
  bool clip_to_root(int r, Poly<Path>& cur) {
    const Cone& R = roots_[static_cast<std::size_t>(r)];
    std::array<std::array<int, kPolyCapacity>, 3> fs;
    for (int i = 0; i < 3; ++i) {
      int pos = 0;
      for (int k = 0; k < 3; ++k) {
        fs[i][k] = plane_signs_[face_plane_[r][i].first][k] * face_plane_[r][i].second;
        pos += fs[i][k] >= 0;
      }
      if (pos == 0) return false;
    }
    cur = base_;
    for (int k = 0; k < 3; ++k) path_.enter_root(cur.v[k].p, R);
    // Every root clip of the triangle has the root planes as context: the
    // cuts on a face shared with a root clipped before are the memo's
    // (setup empties it).
    CutCtx ctx{tri_, planes_.data(), static_cast<int>(planes_.size())};
    if constexpr (Path::kCutByDefinition) memo_ = &root_memo_;
    bool first = true, empty = false;
    for (int i = 0; i < 3 && !empty; ++i) {
      Poly<Path> next;
      const ClipResult res = clip(cur, first ? fs[i].data() : nullptr, face_test(R, i), next, ctx);
      empty = res == ClipResult::empty;
      if (!empty && res != ClipResult::whole) {
        cur = next;
        first = false;
      }
    }
    memo_ = nullptr;
    return !empty;
  }

  // poly (in cone K, split forms `split`) ∩ child c, in the child's
  // coordinates. `s` holds the vertices' three split signs, if known.
  bool clip_to_child(const Poly<Path>& poly, const Cone& K, const std::array<IVec3, 3>& split_g, int c,
                     const std::array<std::array<int, kPolyCapacity>, 3>* s, Poly<Path>& out) {
    std::array<IVec3, 6> active = {K.plane[0], K.plane[1], K.plane[2], split_g[0], split_g[1], split_g[2]};
    CutCtx ctx{tri_, active.data(), 6};
    if (c < 3) {
      const ClipResult r = clip(poly, s ? (*s)[c].data() : nullptr, split_test(split_g, c), out, ctx);
      if (r == ClipResult::empty) return false;
      if (r == ClipResult::whole) out = poly;
    } else {
      // Clipped by the three negated splits in turn; while every clip so far
      // kept it whole, the piece is still `poly` and its signs are s's.
      const Poly<Path>* cur = &poly;
      for (int j = 0; j < 3; ++j) {
        std::array<int, kPolyCapacity> ns;
        const bool known = s && cur == &poly;
        if (known)
          for (int k = 0; k < poly.n; ++k) ns[k] = -(*s)[j][k];
        Poly<Path> next;
        const ClipResult r = clip(*cur, known ? ns.data() : nullptr, negated(split_test(split_g, j)), next, ctx);
        if (r == ClipResult::empty) return false;
        if (r != ClipResult::whole) {
          out = next;
          cur = &out;
        }
      }
      if (cur == &poly) out = poly;
    }
    for (int k = 0; k < out.n; ++k) path_.descend(out.v[k].p, c);
    return true;
  }

  static Test split_test(const std::array<IVec3, 3>& split_g, int j) {
    static const int ls[3][3] = {{1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}};
    Test t;
    t.g = split_g[j];
    t.l = {ls[j][0], ls[j][1], ls[j][2]};
    t.on_coords = true;
    return t;
  }

  // Clips `in` to {test >= 0}. `given` holds the vertices' signs if known.
  ClipResult clip(const Poly<Path>& in, const int* given, const Test& test, Poly<Path>& out,
                  const CutCtx& ctx) {
    std::array<int, kPolyCapacity> s;
    int pos = 0, neg = 0;
    for (int i = 0; i < in.n; ++i) {
      s[i] = given ? given[i] : path_.sign(in.v[i].p, test);
      pos += s[i] > 0;
      neg += s[i] < 0;
    }
    if (neg == 0) {
      if (pos > 0 || in.touch) return ClipResult::whole;
      // In the plane: DESIGN §2.6, the cone with the lexicographically
      // positive inward normal keeps it.
      if (lex_positive(test.g)) return ClipResult::whole;
      out = in;
      out.lost = true;
      return ClipResult::lost;
    }
    if (pos == 0) {
      // Touching at the zero vertices only, or nothing.
      out.reset();
      out.touch = true;
      out.lost = in.lost;
      // Start at a zero vertex whose successor is zero too (if any), so that
      // out.e[0] is the support of the touching segment.
      int first = -1;
      for (int i = 0; i < in.n && first < 0; ++i)
        if (s[i] == 0 && s[(i + 1) % in.n] == 0 && in.n > 1) first = i;
      for (int i = 0; i < in.n && first < 0; ++i)
        if (s[i] == 0) first = i;
      if (first < 0) return ClipResult::empty;
      for (int k = 0; k < in.n; ++k) {
        const int i = (first + k) % in.n;
        if (s[i] == 0) out.push(in.v[i], in.touch ? in.e[0] : in.e[first]);
      }
      TETRATREE_CHECK(out.n <= 2 || Path::kApproximate, "a convex polygon touches a plane in more than two vertices");
      return ClipResult::touch;
    }
    out.reset();
    out.lost = in.lost;
    out.touch = in.touch;
    if (in.touch) {
      // A point or a segment: keep its part on the positive side. Every
      // vertex of a touching segment carries the segment's support e[0].
      for (int i = 0; i < in.n; ++i)
        if (s[i] >= 0) out.push(in.v[i], in.e[0]);
      if (in.n == 2 && s[0] * s[1] < 0) {
        V<Path> x = make_cut(in.v[0], in.v[1], s[0], s[1], test, ctx, in.e[0]);
        out.push(x, in.e[0]);
      }
      return ClipResult::cut;
    }
    const EdgeSup closing{-1, test.g};
    for (int i = 0; i < in.n; ++i) {
      const int j = (i + 1) % in.n;
      if (s[i] >= 0) out.push(in.v[i], (s[i] > 0 || s[j] >= 0) ? in.e[i] : closing);
      if ((s[i] > 0 && s[j] < 0) || (s[i] < 0 && s[j] > 0)) {
        V<Path> x = make_cut(in.v[i], in.v[j], s[i], s[j], test, ctx, in.e[i]);
        out.push(x, s[i] > 0 ? closing : in.e[i]);
      }
    }
    // pos > 0 and neg > 0: at least one kept vertex and two crossings.
    return ClipResult::cut;
  }

  V<Path> make_cut(const V<Path>& x, const V<Path>& y, int sx, int sy, const Test& test,
                   const CutCtx& ctx, const EdgeSup& along) {
    if constexpr (Path::kCutByDefinition) {
      if (memo_) {
        for (int i = 0; i < memo_->n; ++i) {
          const auto& m = memo_->cut[static_cast<std::size_t>(i)];
          // (A cut inside T is on the line common to both planes: their
          // signs do not matter.)
          if (m.along.tedge != along.tedge || !same_line(m.along.plane, along.plane) || !same_line(m.g, test.g)) continue;
          V<Path> out = m.v;
          if (m.g != test.g) {
            path_.reuse_cut(out.p, test);
            if (out.sup.kind == Support::edge) out.dir = edge_point_definition(out.p, test.g, ctx, out.sup);
          }
          return out;
        }
      }
    }
    Support sup;
    if (along.tedge >= 0) {
      const Tri& T = mesh_.triangles[tri_];
      const std::uint32_t a = T[along.tedge], b = T[(along.tedge + 1) % 3];
      sup = {Support::edge, std::min(a, b), std::max(a, b)};
    } else {
      sup = {Support::face, tri_, 0};
    }
    if (!begun_) {
      path_.begin_triangle(tri_);
      begun_ = true;
    }
    V<Path> out{sup, path_.cut(x, y, sx, sy, test, ctx, sup, along.plane), {0, 0, 0}};
    // Definition: the cut plane for an edge point (one canonical plane when
    // the point lies on several, edge_definition); for a point inside T the
    // line through O common to the polygon edge's plane and the cut plane.
    out.dir = sup.kind == Support::edge ? edge_point_definition(out.p, test.g, ctx, sup)
                                        : canonical_direction(tetratree::cross(along.plane, test.g));
    if constexpr (Path::kCutByDefinition)
      if (memo_ && memo_->n < CutMemo::kCapacity) memo_->cut[static_cast<std::size_t>(memo_->n++)] = {along, test.g, out};
    return out;
  }

  // The cut memo: while open (one piece of one triangle clipped into the
  // children of one node, so one set of active planes), a path whose cut
  // points follow from their definition (Path::kCutByDefinition) makes each
  // point once, though the centre child's clips and a corner child's clip
  // both cut the polygon's edges by that corner's split plane (with opposite
  // signs). Opened for the clips of one piece at one node, closed before
  // anything else is clipped. (A triangle's clips to the roots, which share
  // faces, have a memo of their own: clip_to_root.)
  void open_cuts() {
    node_memo_.n = 0;
    memo_ = Path::kCutByDefinition ? &node_memo_ : nullptr;
  }
  void close_cuts() { memo_ = nullptr; }

  // An edge point's definition when cut on plane g: g itself while
  // definitions are deferred (defer_edge_definitions), else
  // edge_definition's.
  IVec3 edge_point_definition(const typename Path::Point& p, const IVec3& g, const CutCtx& ctx, const Support& sup) {
    return defer_edge_definitions ? g : edge_definition(p, g, ctx, sup);
  }

  static int128 dot128(const IVec3& a, const IVec3& b) {
    return static_cast<int128>(a[0]) * b[0] + static_cast<int128>(a[1]) * b[1] + static_cast<int128>(a[2]) * b[2];
  }

  // An edge point on a tree line through O (or at O itself) lies on several
  // tree planes, and which of them clips the edge first depends on the
  // triangle (so on the triangle order, and a rebuild and an update would
  // record different ones). Its definition is one of them, the same whatever
  // the triangle: the least lexicographically normalised normal among the
  // tree planes through that ray (the face planes through it of the leaves
  // holding it; at O the root planes) that do not contain the edge.
  IVec3 edge_definition(const typename Path::Point& p, const IVec3& g, const CutCtx& ctx, const Support& sup) {
    IVec3 ray;
    const int on = path_.line_of(p, g, ctx, ray);
    if (on == 0) return g;
    const std::vector<IVec3>& candidates = on == 2 ? planes_ : planes_through(ray);
    const typename Path::Point a = path_.input(sup.a);
    bool found = false;
    IVec3 best{0, 0, 0};
    for (const IVec3& f : candidates) {
      Test t;
      t.g = f;
      if (path_.sign(a, t) == 0) continue;  // holds a (and P): contains the edge
      const IVec3 n = lex_normalized(f);
      if (!found || n < best) best = n, found = true;
    }
    return found ? best : g;  // (none only with inconsistent signs: the fast path)
  }

  // The face planes (lexicographically normalised, sorted) through ray d of
  // every leaf whose closed cone holds d, found by integer signs from the
  // roots down; cached per ray.
  const std::vector<IVec3>& planes_through(const IVec3& d) {
    auto it = through_.find(d);
    if (it != through_.end()) return it->second;
    std::vector<IVec3> out;
    for (std::size_t r = 0; r < roots_.size(); ++r) collect_planes(root_key(static_cast<int>(r)), roots_[r], d, out);
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return through_.emplace(d, std::move(out)).first->second;
  }

  void collect_planes(NodeKey key, const Cone& K, const IVec3& d, std::vector<IVec3>& out) const {
    for (int i = 0; i < 3; ++i)
      if (dot128(K.plane[i], d) < 0) return;
    if (tree_.is_leaf(key)) {
      for (int i = 0; i < 3; ++i)
        if (dot128(K.plane[i], d) == 0) out.push_back(lex_normalized(K.plane[i]));
      return;
    }
    for (int c = 0; c < 4; ++c) collect_planes(child_key(key, c), child_cone_of(key, K, c), d, out);
  }

  // The cone and split forms of a node: from the shared cache, or (nodes
  // deeper than it, in adaptive trees) from this engine's own, filled on
  // first visit (elements of an unordered_map stay where they are).
  const ConeCache::Entry& entry(NodeKey key, const Cone& cone) {
    const ConeCache::Entry* e = cache_.find(key);
    if (e && e->ready) return *e;
    auto it = deep_.find(key);
    if (it == deep_.end()) {
      ConeCache::Entry x;
      x.cone = cone;
      x.split = split_forms(cone);
      x.ready = true;
      it = deep_.emplace(key, x).first;
    }
    return it->second;
  }

  // entry() of child c (key k) of a node (entry E), its cone made only if
  // neither cache has it.
  const ConeCache::Entry& child_entry(NodeKey k, const ConeCache::Entry& E, int c) {
    const ConeCache::Entry* e = cache_.find(k);
    if (e && e->ready) return *e;
    const auto it = deep_.find(k);
    return it != deep_.end() ? it->second : entry(k, child_cone(E.cone, c));
  }

  void descend(Poly<Path>& poly, NodeKey key, const Cone& cone_in) {
    const ConeCache::Entry& E = entry(key, cone_in);
    const Cone& K = E.cone;
    if (tree_.is_leaf(key)) {
      emit(poly, key, K);
      return;
    }
    std::array<std::array<int, kPolyCapacity>, 3> s;
    for (int j = 0; j < 3; ++j) {
      const Test t = split_test(E.split, j);
      for (int k = 0; k < poly.n; ++k) s[j][k] = path_.sign(poly.v[k].p, t);
    }
    // Signs that put every vertex strictly in one child (strictly positive
    // on its split and negative on the others', or negative on all three
    // for the centre): clip_to_child would keep the piece whole there and
    // find the other children empty, so it descends in place.
    if (const int c = sole_child(s, poly.n); c >= 0) {
      for (int k = 0; k < poly.n; ++k) path_.descend(poly.v[k].p, c);
      descend(poly, child_key(key, c), child_cone_of(key, K, c));
      return;
    }
    // The four children's pieces first (one cut memo), then their descents.
    std::array<Poly<Path>, 4> child;
    std::array<bool, 4> present;
    open_cuts();
    for (int c = 0; c < 4; ++c) present[c] = clip_to_child(poly, K, E.split, c, &s, child[c]);
    close_cuts();
    for (int c = 0; c < 4; ++c)
      if (present[c]) descend(child[c], child_key(key, c), child_cone_of(key, K, c));
  }
  // The child holding n vertices of split signs s strictly, −1 if none.
  static int sole_child(const std::array<std::array<int, kPolyCapacity>, 3>& s, int n) {
    int c = -1;
    for (int k = 0; k < n; ++k) {
      int pos = 0, neg = 0, at = 3;
      for (int j = 0; j < 3; ++j) {
        pos += s[j][k] > 0;
        neg += s[j][k] < 0;
        if (s[j][k] > 0) at = j;
      }
      if (pos + neg < 3 || pos > 1 || (c >= 0 && at != c)) return -1;
      c = at;
    }
    return c;
  }

  Cone child_cone_of(NodeKey key, const Cone& K, int c) const {
    const NodeKey k = child_key(key, c);
    const ConeCache::Entry* e = cache_.find(k);
    if (e && e->ready) return e->cone;
    const auto it = deep_.find(k);
    return it != deep_.end() ? it->second.cone : child_cone(K, c);
  }


  // A piece at its leaf: classify (DESIGN §3) and record it.
  void emit(const Poly<Path>& poly, NodeKey leaf, const Cone& L) {
    Chunk<Path>& out = *out_;
    if (poly.lost) {
      ++out.cases[static_cast<int>(Case::rejected_coplanar)];
      return;
    }
    if (poly.touch || poly.n < 3) {
      ++out.cases[static_cast<int>(Case::rejected_touch)];
      return;
    }
    const Case code = classify(poly, leaf, L);
    ++out.cases[static_cast<int>(code)];
    PieceRef piece{tri_, leaf, code, static_cast<std::uint32_t>(out.refs.size()),
                   static_cast<std::uint32_t>(poly.n), false};
    const std::uint32_t n_input = static_cast<std::uint32_t>(mesh_.points.size());
    for (int k = 0; k < poly.n; ++k) {
      const V<Path>& x = poly.v[k];
      if (x.sup.kind == Support::vertex) {
        out.refs.push_back(x.sup.a);
        continue;
      }
      out.refs.push_back(n_input + out.index.find_or_add(x, out.fresh));
    }
    out.pieces.push_back(piece);
  }

  Case classify(const Poly<Path>& poly, NodeKey leaf, const Cone& L) {
    int inputs = 0, n_in = 0, n_rays = 0;
    bool vertex_contact = false, edge_on_ray = false, apex = false;
    std::array<int, 3> zero_count{0, 0, 0};
    unsigned faces = 0;
    for (int k = 0; k < poly.n; ++k) {
      const V<Path>& x = poly.v[k];
      // An input vertex whose strict node lies in L is strictly inside L
      // (exact signs: the fast path's may differ by a rounding).
      if (!Path::kApproximate && locs_ && x.sup.kind == Support::vertex &&
          common_node(leaf, locs_[x.sup.a].strict) == leaf) {
        ++inputs;
        ++n_in;
        continue;
      }
      std::array<int, 3> sg;
      int zeros = 0;
      for (int i = 0; i < 3; ++i) {
        sg[i] = path_.sign(x.p, face_test(L, i));
        if (sg[i] == 0) ++zeros, ++zero_count[i];
      }
      if (zeros == 3) apex = true;
      switch (x.sup.kind) {
        case Support::vertex:
          ++inputs;
          if (zeros == 0) ++n_in;
          else vertex_contact = true;
          break;
        case Support::edge:
          if (zeros == 1) {
            for (int i = 0; i < 3; ++i)
              if (sg[i] == 0) faces |= 1u << i;
          } else if (zeros == 2) {
            edge_on_ray = true;
          }
          break;
        case Support::face:
          if (zeros == 2) ++n_rays;
          break;
      }
    }
    if (inputs == 3 && poly.n == 3) return Case::whole;
    for (int i = 0; i < 3; ++i)
      if (zero_count[i] == poly.n) return Case::coplanar;
    if (apex) return Case::through_apex;
    if (edge_on_ray) return Case::edge_on_ray;
    if (vertex_contact) return Case::vertex_on_boundary;
    CaseCounts counts;
    counts.n_in = n_in;
    counts.n_rays = n_rays;
    counts.n_faces = __builtin_popcount(faces);
    return generic_case(counts);
  }

  const Mesh& mesh_;
  const Tree& tree_;
  Path& path_;
  const ConeCache& cache_;
  const std::vector<Cone>& roots_;
  const std::vector<IVec3>& planes_;
  std::vector<std::array<std::pair<int, int>, 3>> face_plane_;
  // Per root, the sign-mask bits of the root planes its faces lie in, as
  // themselves (plus) or negated (minus).
  struct RootMask {
    std::uint32_t plus, minus;
  };
  std::vector<RootMask> root_mask_;
  Chunk<Path>* out_ = nullptr;
  const VertexLoc* locs_ = nullptr;
  std::uint32_t tri_ = 0;
  bool begun_ = false;  // path_.begin_triangle(tri_) done
  // Cut memos (open_cuts, clip_to_root): a polygon edge's support, the cut
  // plane (either sign) and the cut made for it; cuts beyond the capacity
  // are made each time. A piece's clips into four children make at most two
  // cuts each per plane, 12 in all; a triangle's root clips, two per face
  // of each root it meets.
  struct CutMemo {
    struct Cut {
      EdgeSup along;
      IVec3 g;
      V<Path> v;
    };
    static constexpr int kCapacity = 12;
    std::array<Cut, kCapacity> cut;
    int n = 0;
  };
  CutMemo node_memo_, root_memo_;
  CutMemo* memo_ = nullptr;  // the open one, if any
  Poly<Path> base_;
  std::vector<std::array<int, 3>> plane_signs_;
  std::map<IVec3, std::vector<IVec3>> through_;  // planes_through cache
  std::unordered_map<NodeKey, ConeCache::Entry> deep_;  // entry() beyond cache_
};

// Path::line_of for paths whose points do not know it: whether point p, cut
// on plane g, lies on a second plane of the context (then on the tree line
// through O common to both: 1, `ray` set to the direction from O towards p)
// or on three independent ones (O itself: 2); 0 otherwise. The filtered
// path's points carry it (their identity keys).
template <class Path>
int line_by_signs(Path& path, const typename Path::Point& p, const IVec3& g, const CutCtx& ctx, IVec3& ray) {
  auto sign = [&](const IVec3& h) {
    Test t;
    t.g = h;
    return path.sign(p, t);
  };
  for (int i = 0; i < ctx.n_active; ++i) {
    const IVec3& h = ctx.active[i];
    if (same_line(h, g) || sign(h) != 0) continue;
    const IVec3 d = canonical_direction(tetratree::cross(g, h));
    for (int j = 0; j < ctx.n_active; ++j) {
      const IVec3& k = ctx.active[j];
      const int128 kd = static_cast<int128>(k[0]) * d[0] + static_cast<int128>(k[1]) * d[1] + static_cast<int128>(k[2]) * d[2];
      if (kd != 0 && sign(k) == 0) return 2;
    }
    ray = sign(d) >= 0 ? d : neg(d);
    return 1;
  }
  return 0;
}

}  // namespace tetratree::detail
