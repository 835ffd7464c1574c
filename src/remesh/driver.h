// Runs the engine over a mesh for one arithmetic path: adaptive tree
// construction, parallel split by triangle ranges, a deterministic merge
// (vertex numbers by first appearance, whatever the thread count), the
// T-junction pass for non-uniform trees, triangulation of the pieces, and
// output coordinates. Instantiated once per path (src/remesh_<path>.cpp).
#pragma once
#include <CGAL/Interval_nt.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <map>
#include <mutex>
#include <optional>
#include <thread>

#include "engine.h"
#include "parallel.h"
#include "uninitialized.h"
#include "tetratree/numbers/exact.h"
#include "tetratree/tree/locate.h"
#include "tetratree/numbers/vec.h"

namespace tetratree::detail {

template <class Path>
class Driver {
 public:
  using MakePath = std::function<Path()>;

  Driver(const Mesh& mesh, const RemeshOptions& o, MakePath make) : mesh_(mesh), o_(o), make_(std::move(make)) {}

  // What an adaptive construction records for run(): every triangle's
  // pieces at their leaves, one chunk per root (in the order met there;
  // vertex definitions deferred), and the counts the split would take.
  struct LeafPieces {
    std::vector<Chunk<Path>> by_root;
    std::size_t degenerate = 0;
    std::uint64_t evals = 0, fallbacks = 0;
  };

  // The phases in order, each timed in the stats: split, number_vertices,
  // exact_offsets (exact output only), t_junctions (adaptive trees),
  // triangulate, coordinates. (build_tree runs before, in remesh.)
  // With `pieces` (build_adaptive's, for this tree), the split is replaced
  // by adopting them (adopt).
  Model run(const Tree& given, LeafPieces* pieces = nullptr) {
    using clock = std::chrono::steady_clock;
    auto since = [](clock::time_point t) { return std::chrono::duration<double>(clock::now() - t).count(); };
    const auto t0 = clock::now();
    Model res;
    res.tree = given;
    const Tree& tree = res.tree;
    RemeshStats& st = res.stats;
    Work w;
    w.n_in = static_cast<std::uint32_t>(mesh_.points.size());
    w.threads = std::max(1, o_.threads);

    auto t = clock::now();
    if (pieces) adopt(tree, *pieces, w);
    else split(tree, w);
    st.seconds_split = since(t);

    t = clock::now();
    if (!pieces) number_vertices(w);
    for (const auto& ch : w.chunks) {
      for (int k = 0; k < kCaseCodeCount; ++k) st.cases[k] += ch.cases[k];
      st.degenerate_input_triangles += ch.degenerate;
      st.located_triangles += ch.located;
    }
    w.chunks.clear();
    st.seconds_number = since(t);

    t = clock::now();
    if (o_.coordinates && o_.exact_coordinates) exact_offsets(w);
    st.seconds_coordinates = since(t);

    t = clock::now();
    if (!tree.is_uniform()) insert_t_junction_vertices(tree, w);
    st.seconds_t_junctions = since(t);

    t = clock::now();
    triangulate(tree, w, res);
    st.seconds_triangulate = since(t);

    t = clock::now();
    coordinates(w, res);
    st.seconds_coordinates += since(t);
    st.seconds_assemble = st.seconds_number + st.seconds_t_junctions + st.seconds_triangulate;

    st.arithmetic = o_.arithmetic;
    st.threads = w.threads;
    st.input_triangles = mesh_.triangles.size();
    st.input_points = w.n_in;
    st.final_triangles = res.triangles.size();
    st.final_points = w.n_in + w.fresh.size();
    st.nodes = tree.node_count();
    st.leaves = tree.leaf_count();
    st.depth = tree.max_depth();
    st.pieces = w.pieces.size();
    st.sign_evaluations = w.evals;
    st.exact_fallbacks = w.fallbacks;
    st.seconds_total = since(t0);
    return res;
  }

  // Adaptive tree (DESIGN §1): subdivide a node while more than
  // max_triangles input triangles have a positive-area piece in it and its
  // depth is below max_depth. One descent: the triangles' pieces in a node
  // are clipped into its children (Engine::child_piece), once per node.
  // Without `keep`, corner pieces are built only for the children that are
  // subdivided in turn (most children are leaves) and pieces that do not
  // count are dropped; with it, every piece (touching and lost ones too,
  // for the case counts) is carried to its leaf and recorded there, which
  // is the split's work: run(tree, keep) then only numbers the vertices.
  Tree build_adaptive(const Vec3& apex, LeafPieces* keep = nullptr) {
    const RootKind roots = o_.tree.roots;
    const std::size_t n_roots = root_cones(roots).size();
    const Tree probe = Tree::uniform(roots, apex, kMaxDepth);
    // Cones cached to depth 4 at most, a level only when the input vertices
    // number at least four times its nodes: building a level costs more than the
    // few nodes a small mesh visits there (engines fill those on demand).
    int cache_depth = 1;
    while (cache_depth < std::min(o_.tree.max_depth, 4) &&
           (n_roots << (2 * cache_depth)) <= mesh_.points.size() / 4)
      ++cache_depth;
    const ConeCache& cache = ConeCache::shared(roots, cache_depth);
    std::atomic<std::uint64_t> evals{0}, fallbacks{0};
    // Every input vertex located down to the cache's depth (where nodes are
    // looked up, not made), and then one level deeper each time a node
    // holding it is subdivided (below): a triangle whose three
    // vertices lie strictly inside one node N is carried as its index
    // (`whole` lists) down to N, where it becomes a polygon (or to its
    // leaf, where it is recorded whole). located_to[v]: the depth v's walk
    // was given (it stopped there when its strict node is that deep).
    const bool located = o_.locate_vertices;
    UninitVector<VertexLoc> locs = locate_vertices(probe, cache, cache_depth, std::max(1, o_.threads), evals, fallbacks);
    std::vector<std::uint8_t> located_to(located ? mesh_.points.size() : 0, static_cast<std::uint8_t>(cache_depth));
    const VertexLoc* loc_data = located ? locs.data() : nullptr;
    // One pass over the triangles sorts them to the roots, by index: in
    // `whole_at_root` those whose vertices lie strictly in one node (the
    // triangle meets no other root, as in Engine::run_triangle), in
    // `meets_root` the others, for every root not ruled out by the vertices'
    // root-plane signs. Zero-area triangles go nowhere.
    std::vector<std::vector<std::uint32_t>> whole_at_root(n_roots), meets_root(n_roots);
    std::size_t degenerate = 0;
    with_engine(probe, cache, loc_data, true, evals, fallbacks, [&](Engine<Path>& engine, Path& path) {
      for (std::uint32_t t = 0; t < mesh_.triangles.size(); ++t) {
        if (path.degenerate(t)) {
          ++degenerate;
          continue;
        }
        if (const NodeKey common = located ? engine.located_node(t) : 0) {
          whole_at_root[static_cast<std::size_t>(key_root(common))].push_back(t);
          continue;
        }
        for (std::size_t r = 0; r < n_roots; ++r)
          if (!located || !engine.skips_root(t, r)) meets_root[r].push_back(t);
      }
    });
    if (keep) {
      keep->by_root.clear();
      keep->by_root.resize(n_roots);
      keep->degenerate = degenerate;
    }
    // Roots are independent subtrees: built in parallel, one engine each,
    // each clipping its own triangles into it first (so that only the roots
    // being built hold piece lists: their memory is reused root after root).
    std::vector<std::vector<NodeKey>> internal_of(n_roots);
    parallel_for(std::max(1, o_.threads), n_roots, [&](std::size_t r) {
      with_engine(probe, cache, loc_data, true, evals, fallbacks, [&](Engine<Path>& engine, Path&) {
        Chunk<Path>* out = keep ? &keep->by_root[r] : nullptr;
        // The pieces in root r of the triangles that may meet it, in
        // triangle order (those whole in r stay indices).
        PolyList<Path> at_root;
        std::size_t counting_at_root = whole_at_root[r].size();
        {
          Poly<Path> piece;
          for (std::uint32_t t : meets_root[r]) {
            engine.begin_pieces_of_positive_area(t);
            if (!engine.root_piece(static_cast<int>(r), piece)) continue;
            const bool counts = Engine<Path>::counts(piece);
            counting_at_root += counts;
            if (counts || keep) at_root.push(t, piece);
          }
          meets_root[r] = {};
        }
        // Scratch of a node's pieces' order, split signs and child flags, used
        // before its children are visited, so one set serves every node of the
        // root (grown, never zero-filled again).
        std::vector<typename Engine<Path>::Signs> signs;
        std::vector<std::array<bool, 4>> present, has;
        std::vector<std::size_t> order;
        // Node `key`: the pieces there (`here`) and the triangles whole there
        // (`whole`), each list by triangle index.
        std::function<void(NodeKey, const Cone&, PolyList<Path>&, std::vector<std::uint32_t>&, std::size_t)> visit =
            [&](NodeKey key, const Cone& K, PolyList<Path>& here, std::vector<std::uint32_t>& whole, std::size_t counting) {
              Poly<Path> piece, child;
              const int depth = key_depth(key);
              if (counting <= o_.tree.max_triangles || depth >= o_.tree.max_depth) {
                for (std::size_t i = 0; out && i < here.size(); ++i) {
                  here.get(i, piece);
                  engine.emit_piece(here.tri(i), piece, key, K, *out);
                }
                for (std::size_t i = 0; out && i < whole.size(); ++i) engine.emit_whole(whole[i], key, *out);
                return;
              }
              internal_of[r].push_back(key);
              // Whole triangles: into the child holding their vertices, or,
              // when this is the deepest node holding them, polygons merged
              // into `here` in triangle order (the order of a descent without
              // locations).
              std::array<std::vector<std::uint32_t>, 4> whole_below;
              std::vector<std::uint32_t> converted;
              for (std::uint32_t t : whole) {
                NodeKey common = engine.located_node(t);
                if (common == key) {
                  // Its vertices whose walk stopped at this depth go one level
                  // on (the vertices of a triangle whole in root r lie
                  // strictly inside r: only r's task reads or writes them).
                  bool deeper = false;
                  for (const std::uint32_t v : mesh_.triangles[t])
                    if (located_to[v] == depth && key_depth(locs[v].strict) == depth) {
                      engine.deepen(v, locs[v], depth + 1);
                      located_to[v] = static_cast<std::uint8_t>(depth + 1);
                      deeper = true;
                    }
                  if (deeper) common = engine.located_node(t);
                }
                if (common == key) converted.push_back(t);
                else whole_below[(common >> (2 * (key_depth(common) - depth - 1))) & 3].push_back(t);
              }
              whole = {};
              // The converted triangles' polygons, and the order of a descent
              // without locations: by triangle, `here`'s and theirs merged
              // (order[i] >= h: conv's order[i] − h), without copying `here`.
              PolyList<Path> conv;
              conv.reserve(converted.size(), 3 * converted.size());
              Cone ignored;
              for (std::uint32_t t : converted) engine.whole_piece(t, key, piece, ignored), conv.push(t, piece);
              const std::size_t h = here.size(), n = h + conv.size();
              if (order.size() < n) order.resize(n);
              for (std::size_t i = 0, j = 0, k = 0; k < n; ++k)
                order[k] = j == conv.size() || (i < h && here.tri(i) < conv.tri(j)) ? i++ : h + j++;
              auto list = [&](std::size_t k) -> const PolyList<Path>& { return order[k] < h ? here : conv; };
              auto at = [&](std::size_t k) { return order[k] < h ? order[k] : order[k] - h; };
              const std::array<IVec3, 3> split = split_forms(K);
              std::array<Cone, 4> kids;
              for (int c = 0; c < 4; ++c) kids[c] = child_cone(K, c);
              // The corner children's counts from the signs alone, so that
              // each piece's child pieces are then made together (sharing
              // cuts: Engine::open_cuts) and go where they belong: into the
              // lists of the children subdivided in turn, emitted at a leaf
              // when keeping every piece, or dropped. A centre piece is kept
              // when it counts (or, keeping every piece, when present).
              if (signs.size() < n) signs.resize(n), present.resize(n), has.resize(n);
              std::array<std::size_t, 4> count{};
              for (int c = 0; c < 4; ++c) count[c] = whole_below[c].size();
              std::array<std::size_t, 3> corner_pieces{}, corner_vertices{};
              for (std::size_t i = 0; i < n; ++i) {
                const PolyList<Path>& l = list(i);
                const int m = l.count(at(i));
                engine.split_signs(l.vertices(at(i)), m, l.counts(at(i)), split, signs[i], present[i], has[i]);
                for (int c = 0; c < 3; ++c) {
                  count[c] += has[i][c];
                  if (out ? present[i][c] : has[i][c]) ++corner_pieces[c], corner_vertices[c] += static_cast<std::size_t>(m) + 1;
                }
              }
              std::array<bool, 4> want;
              auto subdivided = [&](int c) {
                return count[c] > o_.tree.max_triangles && key_depth(key) + 1 < o_.tree.max_depth;
              };
              std::array<PolyList<Path>, 4> below;
              for (int c = 0; c < 3; ++c)
                if ((want[c] = subdivided(c))) below[c].reserve(corner_pieces[c], corner_vertices[c]);
              below[3].reserve(n, here.vertex_count() + conv.vertex_count() + 3 * n);  // a clip adds one vertex at most
              for (std::size_t i = 0; i < n; ++i) {
                const std::uint32_t t = list(i).tri(at(i));
                list(i).get(at(i), piece);
                engine.begin(t);
                engine.open_cuts();
                present[i][3] = engine.child_piece(piece, K, split, signs[i], 3, child);
                has[i][3] = present[i][3] && Engine<Path>::counts(child);
                count[3] += has[i][3];
                if (has[i][3] || (out && present[i][3])) below[3].push(t, child);
                for (int c = 0; c < 3; ++c) {
                  if (!(want[c] ? has[i][c] || (out && present[i][c]) : out && present[i][c])) continue;
                  engine.child_piece(piece, K, split, signs[i], c, child);
                  if (want[c]) below[c].push(t, child);
                  else engine.emit_piece(t, child, child_key(key, c), kids[c], *out);
                }
                engine.close_cuts();
              }
              want[3] = subdivided(3);
              here = {};
              conv = {};
              for (int c = 0; c < 4; ++c) visit(child_key(key, c), kids[c], below[c], whole_below[c], want[c] ? count[c] : 0);
            };
        visit(root_key(static_cast<int>(r)), root_cones(roots)[r], at_root, whole_at_root[r], counting_at_root);
        // The root's vertex index is done with: freed now, so that the next
        // root's reuses its memory (as the split frees each chunk's).
        if (out) out->index = {};
      });
    });
    if (keep) {
      keep->evals = evals;
      keep->fallbacks = fallbacks;
    }
    std::unordered_set<NodeKey> internal;
    for (const auto& list : internal_of) internal.insert(list.begin(), list.end());
    return Tree::from_internal(roots, apex, std::move(internal));
  }

 private:
  // The state passed from phase to phase. The large arrays are not
  // zero-filled (uninitialized.h): each phase's parallel loop writes them.
  struct Work {
    std::uint32_t n_in = 0;
    int threads = 1;
    Fingerprint input;                // of the mesh, taken during the split
    std::vector<Chunk<Path>> chunks;  // split: one per range of input triangles
    std::uint64_t evals = 0, fallbacks = 0;
    std::optional<Path> path;         // a split's path, kept for the later phases (const use)
    UninitVector<V<Path>> fresh;      // new vertices, by number − n_in
    UninitVector<PieceRef> pieces;    // refs: input vertex or n_in + new vertex number
    UninitVector<std::uint32_t> refs;
    std::vector<RVec3> exact_new;     // P − O exactly, for exact output
    // Pieces given T-junction vertices: (piece, bit k set when vertex k was
    // inserted, 0 when the piece has more than 64 vertices), by piece.
    std::vector<std::pair<std::size_t, std::uint64_t>> inserted_at;
  };

  using I = CGAL::Interval_nt<false>;
  using IBox = std::array<I, 3>;

  // P − O of the model's vertices (input, or n_in + new vertex number) for
  // the T-junction pass and ear clipping: an interval box (round-upward
  // mode), exact signs, and the exact offset on demand (w.exact_new when
  // built, else from the vertex's definition, cached here).
  class Offsets {
   public:
    Offsets(const Mesh& mesh, const Vec3& apex, const Work& w, Path& path)
        : mesh_(mesh), apex_(apex), w_(w), path_(path) {}
    IBox box(std::uint32_t id) const {
      if (id >= w_.n_in) return path_.offset_box(w_.fresh[id - w_.n_in].p);
      const Vec3& p = mesh_.points[id];
      return {I(p[0]) - I(apex_[0]), I(p[1]) - I(apex_[1]), I(p[2]) - I(apex_[2])};
    }
    // Sign of g·(P − O), exact, for a new vertex.
    int sign_new(std::uint32_t id, const IVec3& g) { return path_.exact_sign(w_.fresh[id - w_.n_in].p, g); }
    // Sign of g·(P − O), exact: on the vertex's box `b` when it decides, else
    // from the vertex's definition.
    int sign(std::uint32_t id, const IVec3& g, const IBox& b) {
      const auto s = CGAL::sign(vec::dot(b, g));
      if (CGAL::is_certain(s)) return static_cast<int>(CGAL::get_certain(s));
      return id >= w_.n_in ? sign_new(id, g) : path_.exact_sign(path_.input(id), g);
    }
    // (A reference into w.exact_new or the cache, valid while this lives.)
    const RVec3& exact(std::uint32_t id) {
      if (id >= w_.n_in && !w_.exact_new.empty()) return w_.exact_new[id - w_.n_in];
      auto it = cache_.find(id);
      if (it != cache_.end()) return it->second;
      if (id >= w_.n_in) return cache_.emplace(id, path_.exact_offset(w_.fresh[id - w_.n_in].p)).first->second;
      const Vec3& p = mesh_.points[id];
      return cache_.emplace(id, RVec3{Rational(p[0]) - Rational(apex_[0]), Rational(p[1]) - Rational(apex_[1]),
                                      Rational(p[2]) - Rational(apex_[2])}).first->second;
    }

   private:
    const Mesh& mesh_;
    Vec3 apex_;
    const Work& w_;
    Path& path_;
    std::unordered_map<std::uint32_t, RVec3> cache_;
  };

  static IBox to_box(const IVec3& g) {
    return {I(static_cast<double>(g[0])), I(static_cast<double>(g[1])), I(static_cast<double>(g[2]))};
  }

  // Whether some component of u × v is certainly non-zero.
  static bool certainly_not_parallel(const IBox& u, const IBox& v) {
    for (const I& x : vec::cross(u, v))
      if (x.inf() > 0 || x.sup() < 0) return true;
    return false;
  }

  // Every input vertex's location in `tree` (Engine::locate, down to
  // max_depth), in parallel by blocks of vertices, each block with its own
  // path and engine; their sign counts are added to evals and fallbacks.
  // Empty when RemeshOptions::locate_vertices is off.
  UninitVector<VertexLoc> locate_vertices(const Tree& tree, const ConeCache& cache, int max_depth, int threads,
                                          std::atomic<std::uint64_t>& evals, std::atomic<std::uint64_t>& fallbacks) const {
    const std::size_t nv = o_.locate_vertices ? mesh_.points.size() : 0;
    constexpr std::size_t kBlock = 2048;
    UninitVector<VertexLoc> locs(nv);
    parallel_for(threads, (nv + kBlock - 1) / kBlock, [&](std::size_t b) {
      with_engine(tree, cache, nullptr, false, evals, fallbacks, [&](Engine<Path>& engine, Path&) {
        for (std::size_t v = b * kBlock; v < std::min(nv, (b + 1) * kBlock); ++v)
          locs[v] = engine.locate(static_cast<std::uint32_t>(v), max_depth);
      });
    });
    return locs;
  }

  // f(engine, path): a fresh path, in its rounding mode, and an engine on
  // `tree` with vertex locations `locs` (null: none) and deferred edge
  // definitions when `defer`; the path's sign counts are then added to
  // evals and fallbacks.
  template <class F>
  void with_engine(const Tree& tree, const ConeCache& cache, const VertexLoc* locs, bool defer,
                   std::atomic<std::uint64_t>& evals, std::atomic<std::uint64_t>& fallbacks, F&& f) const {
    typename Path::Rounding guard;
    (void)guard;
    Path path = make_();
    Engine<Path> engine(mesh_, tree, path, cache);
    engine.defer_edge_definitions = defer;
    engine.use_locations(locs);
    f(engine, path);
    evals += path.sign_evaluations();
    fallbacks += path.exact_fallbacks();
  }

  // Split, in parallel over triangle ranges (chunks, taken in any order by
  // the threads; each chunk's output depends only on its triangles). Chunks
  // are small (64 per thread) so that the threads finish close together.
  // Before splitting, one thread hashes the input (the fingerprint: a serial
  // chain over its bytes) while the others start, the first of them building
  // the cone cache (once per process).
  void split(const Tree& tree, Work& w) {
    const std::size_t nt = mesh_.triangles.size();
    const std::size_t chunk_size = std::max<std::size_t>(256, nt / (static_cast<std::size_t>(w.threads) * 64) + 1);
    const std::size_t n_chunks = (nt + chunk_size - 1) / chunk_size;
    w.chunks.resize(n_chunks);
    std::atomic<std::size_t> next{0}, done{0};
    std::atomic<std::uint64_t> evals{0}, fallbacks{0};
    std::atomic<bool> fingerprint_taken{false};
    std::mutex mutex;  // progress, w.path
    const ConeCache& cache = ConeCache::shared(tree.roots(), std::min(tree.max_depth(), 6));
    // Every input vertex located before any triangle.
    const UninitVector<VertexLoc> locs = locate_vertices(tree, cache, kMaxDepth, w.threads, evals, fallbacks);
    auto worker = [&]() {
      if (o_.fingerprint && !fingerprint_taken.exchange(true)) w.input = fingerprint(mesh_);
      typename Path::Rounding guard;
      (void)guard;
      Path path = make_();
      Engine<Path> engine(mesh_, tree, path, cache);
      if (o_.locate_vertices) engine.use_locations(locs.data());
      for (std::size_t c; (c = next.fetch_add(1)) < n_chunks;) {
        const std::size_t lo = c * chunk_size, hi = std::min(nt, lo + chunk_size);
        for (std::size_t t = lo; t < hi; ++t) engine.run_triangle(static_cast<std::uint32_t>(t), w.chunks[c]);
        // The chunk's vertex index is done with: freed by the thread that made
        // it (a node map freed later by another thread serialises on its arena).
        w.chunks[c].index = {};
        const std::size_t d = ++done;
        if (o_.progress) {
          std::lock_guard<std::mutex> lock(mutex);
          o_.progress(static_cast<double>(d) / static_cast<double>(n_chunks));
        }
      }
      evals += path.sign_evaluations();
      fallbacks += path.exact_fallbacks();
      std::lock_guard<std::mutex> lock(mutex);
      if (!w.path) w.path.emplace(std::move(path));
    };
    run_threads(w.threads, worker);
    w.evals = evals;
    w.fallbacks = fallbacks;
  }

  // The split's output from an adaptive construction's leaf pieces: the
  // pieces by triangle, a triangle's by root and depth first (the order of
  // run_triangle: leaf keys aligned to the deepest level compare so), new
  // vertices numbered by first appearance in that order (what
  // number_vertices gives), each edge vertex's definition taken in the
  // final tree (Engine::edge_definition_of). Cases go to one chunk.
  void adopt(const Tree& tree, LeafPieces& lp, Work& w) {
    if (o_.fingerprint) w.input = fingerprint(mesh_);
    typename Path::Rounding guard;
    (void)guard;
    Path path = make_();
    Engine<Path> engine(mesh_, tree, path, ConeCache::shared(tree.roots(), 1));
    const std::size_t nt = mesh_.triangles.size(), nr = lp.by_root.size();
    struct Slot {
      NodeKey order;
      std::uint32_t root, index;
    };
    std::vector<std::size_t> at(nt + 1, 0);
    std::size_t n_refs = 0;
    for (const auto& ch : lp.by_root) {
      for (const PieceRef& p : ch.pieces) ++at[p.tri + 1];
      n_refs += ch.refs.size();
    }
    for (std::size_t t = 0; t < nt; ++t) at[t + 1] += at[t];
    std::vector<Slot> slots(at[nt]);
    {
      std::vector<std::size_t> next(at.begin(), at.end() - 1);
      for (std::uint32_t r = 0; r < nr; ++r)
        for (std::uint32_t j = 0; j < lp.by_root[r].pieces.size(); ++j) {
          const NodeKey leaf = lp.by_root[r].pieces[j].leaf;
          slots[next[lp.by_root[r].pieces[j].tri]++] = {leaf << (2 * (kMaxDepth - key_depth(leaf))), r, j};
        }
    }
    for (std::size_t t = 0; t < nt; ++t)
      std::sort(slots.begin() + static_cast<std::ptrdiff_t>(at[t]), slots.begin() + static_cast<std::ptrdiff_t>(at[t + 1]),
                [](const Slot& x, const Slot& y) { return x.order < y.order; });
    constexpr std::uint32_t kNone = ~std::uint32_t(0);
    std::vector<std::vector<std::uint32_t>> number(nr);
    std::size_t n_fresh = 0;
    for (std::uint32_t r = 0; r < nr; ++r) {
      number[r].assign(lp.by_root[r].fresh.size(), kNone);
      n_fresh += lp.by_root[r].fresh.size();
    }
    // New vertices by key (the same vertex is met in several roots).
    w.pieces.resize(slots.size());
    w.refs.resize(n_refs);
    w.fresh.clear();
    w.fresh.reserve(n_fresh);
    FreshIndex<Path> index;
    index.reserve(w.fresh, n_fresh);
    std::size_t ref_at = 0;
    for (std::size_t i = 0; i < slots.size(); ++i) {
      // Slots are in triangle order, the roots' pieces in descent order: each
      // piece and its refs are a cache miss, fetched ahead.
      if (i + 16 < slots.size()) {
        const Slot& a = slots[i + 16];
        __builtin_prefetch(&lp.by_root[a.root].pieces[a.index]);
        const Slot& b = slots[i + 8];
        const Chunk<Path>& cb = lp.by_root[b.root];
        __builtin_prefetch(cb.refs.data() + cb.pieces[b.index].first);
      }
      const Chunk<Path>& ch = lp.by_root[slots[i].root];
      PieceRef p = ch.pieces[slots[i].index];
      const std::uint32_t first = static_cast<std::uint32_t>(ref_at);
      for (std::uint32_t k = 0; k < p.count; ++k) {
        const std::uint32_t ref = ch.refs[p.first + k];
        if (ref < w.n_in) {
          w.refs[ref_at++] = ref;
          continue;
        }
        std::uint32_t& num = number[slots[i].root][ref - w.n_in];
        if (num == kNone) {
          const V<Path>& x = ch.fresh[ref - w.n_in];
          const std::size_t known = w.fresh.size();
          num = w.n_in + index.find_or_add(x, w.fresh);
          // (Keys do not depend on dir.)
          if (w.fresh.size() > known && x.sup.kind == Support::edge) w.fresh.back().dir = engine.edge_definition_of(x);
        }
        w.refs[ref_at++] = num;
      }
      p.first = first;
      w.pieces[i] = p;
    }
    w.chunks.assign(1, Chunk<Path>());
    for (const auto& ch : lp.by_root)
      for (int k = 0; k < kCaseCodeCount; ++k) w.chunks[0].cases[k] += ch.cases[k];
    w.chunks[0].degenerate = lp.degenerate;
    lp.by_root.clear();
    w.evals = lp.evals + path.sign_evaluations();
    w.fallbacks = lp.fallbacks + path.exact_fallbacks();
    w.path.emplace(std::move(path));
  }

  // Vertex numbers by first appearance in chunk order, whatever the thread
  // count, computed in parallel on flat arrays: a vertex inside input
  // triangle t is made only by t, in t's chunk, where it is already unique;
  // an edge vertex may be made in several chunks, and its first occurrence
  // owns it. Occurrences are numbered g = base[c] + i over the chunks; edge
  // vertices are placed by a counting sort into buckets (top bits of their
  // key hash), in g order, and each bucket finds its owners with an
  // open-addressing table (first occurrence kept). Numbers then come from
  // per-chunk counts of owned vertices and a prefix sum, and the pieces are
  // renumbered, each chunk at its offset.
  void number_vertices(Work& w) {
    const std::size_t nc = w.chunks.size();
    constexpr int kBucketBits = 6;
    constexpr std::size_t kBuckets = std::size_t(1) << kBucketBits;
    constexpr std::uint32_t kOwner = ~std::uint32_t(0);
    typename Path::KeyHash hash;
    std::vector<std::size_t> base(nc + 1, 0);
    for (std::size_t c = 0; c < nc; ++c) base[c + 1] = base[c] + w.chunks[c].fresh.size();
    const std::size_t n_occ = base[nc];
    TETRATREE_CHECK(n_occ < kOwner, "too many new vertices");
    UninitVector<std::uint32_t> owner(n_occ);  // g of the owner, or kOwner
    UninitVector<std::uint64_t> hashes(n_occ);  // edge vertices only
    std::vector<std::array<std::uint32_t, kBuckets>> in_bucket(nc);  // per chunk, then its first slot in `order`
    parallel_for(w.threads, nc, [&](std::size_t c) {
      const auto& fresh = w.chunks[c].fresh;
      in_bucket[c].fill(0);
      for (std::size_t i = 0, g = base[c]; i < fresh.size(); ++i, ++g) {
        owner[g] = kOwner;
        if (fresh[i].sup.kind != Support::edge) continue;
        std::uint64_t h = static_cast<std::uint64_t>(hash(Path::key(fresh[i])));
        h *= 0x9E3779B97F4A7C15ull;  // spread the bits: the top ones pick the bucket
        hashes[g] = h;
        ++in_bucket[c][h >> (64 - kBucketBits)];
      }
    });
    std::array<std::uint32_t, kBuckets + 1> bucket_at{};
    {
      std::uint32_t at = 0;
      for (std::size_t b = 0; b < kBuckets; ++b) {
        bucket_at[b] = at;
        for (std::size_t c = 0; c < nc; ++c) {
          const std::uint32_t n = in_bucket[c][b];
          in_bucket[c][b] = at;
          at += n;
        }
      }
      bucket_at[kBuckets] = at;
    }
    UninitVector<std::uint32_t> order(bucket_at[kBuckets]);  // edge occurrences (g), by bucket, in g order
    parallel_for(w.threads, nc, [&](std::size_t c) {
      const auto& fresh = w.chunks[c].fresh;
      for (std::size_t i = 0, g = base[c]; i < fresh.size(); ++i, ++g)
        if (fresh[i].sup.kind == Support::edge)
          order[in_bucket[c][hashes[g] >> (64 - kBucketBits)]++] = static_cast<std::uint32_t>(g);
    });
    auto vertex = [&](std::uint32_t g) -> const V<Path>& {
      const std::size_t c = static_cast<std::size_t>(std::upper_bound(base.begin(), base.end(), g) - base.begin()) - 1;
      return w.chunks[c].fresh[g - base[c]];
    };
    parallel_for(w.threads, kBuckets, [&](std::size_t b) {
      const std::uint32_t lo = bucket_at[b], n = bucket_at[b + 1] - lo;
      if (n == 0) return;
      std::size_t size = 16;
      while (size < 2 * static_cast<std::size_t>(n)) size *= 2;
      const std::size_t mask = size - 1;
      std::vector<std::uint32_t> table(size, kOwner);  // g of a first occurrence
      for (std::uint32_t k = lo; k < lo + n; ++k) {
        const std::uint32_t g = order[k];
        const std::uint64_t h = hashes[g];
        for (std::size_t slot = static_cast<std::size_t>(h) & mask;; slot = (slot + 1) & mask) {
          const std::uint32_t t = table[slot];
          if (t == kOwner) {
            table[slot] = g;
            break;
          }
          if (hashes[t] == h && Path::key(vertex(t)) == Path::key(vertex(g))) {
            owner[g] = t;
            break;
          }
        }
      }
    });
    // Per-chunk counts of owned vertices, prefix sum, numbers.
    std::vector<std::size_t> fresh_at(nc + 1, 0), piece_at(nc + 1, 0), ref_at(nc + 1, 0);
    for (std::size_t c = 0; c < nc; ++c) {
      fresh_at[c + 1] = fresh_at[c] + static_cast<std::size_t>(std::count(owner.begin() + static_cast<std::ptrdiff_t>(base[c]),
                                                                           owner.begin() + static_cast<std::ptrdiff_t>(base[c + 1]), kOwner));
      piece_at[c + 1] = piece_at[c] + w.chunks[c].pieces.size();
      ref_at[c + 1] = ref_at[c] + w.chunks[c].refs.size();
    }
    w.fresh.resize(fresh_at.back());
    UninitVector<std::uint32_t> number(n_occ);
    parallel_for(w.threads, nc, [&](std::size_t c) {
      const auto& fresh = w.chunks[c].fresh;
      std::size_t at = fresh_at[c];
      for (std::size_t i = 0, g = base[c]; i < fresh.size(); ++i, ++g)
        if (owner[g] == kOwner) {
          number[g] = w.n_in + static_cast<std::uint32_t>(at);
          w.fresh[at++] = fresh[i];
        }
    });
    parallel_for(w.threads, nc, [&](std::size_t c) {
      for (std::size_t g = base[c]; g < base[c + 1]; ++g)
        if (owner[g] != kOwner) number[g] = number[owner[g]];
    });
    w.pieces.resize(piece_at.back());
    w.refs.resize(ref_at.back());
    parallel_for(w.threads, nc, [&](std::size_t c) {
      Chunk<Path>& ch = w.chunks[c];
      const std::size_t g0 = base[c];
      std::size_t at = ref_at[c];
      for (std::size_t j = 0; j < ch.pieces.size(); ++j) {
        PieceRef p = ch.pieces[j];
        const std::uint32_t first = static_cast<std::uint32_t>(at);
        for (std::uint32_t k = 0; k < p.count; ++k) {
          const std::uint32_t r = ch.refs[p.first + k];
          w.refs[at++] = r < w.n_in ? r : number[g0 + r - w.n_in];
        }
        p.first = first;
        w.pieces[piece_at[c] + j] = p;
      }
      ch.pieces = {};
      ch.refs = {};
      ch.fresh = {};
    });
  }

  // P − O exactly for every new vertex (exact output).
  void exact_offsets(Work& w) {
    const Path& path = *w.path;
    w.exact_new.resize(w.fresh.size());
    parallel_for(w.threads, w.fresh.size(), [&](std::size_t i) { w.exact_new[i] = path.exact_offset(w.fresh[i].p); });
  }

  RVec3 exact_point(const Work& w, const RVec3& apex_q, std::uint32_t id) const {
    if (id < w.n_in) return to_rational(mesh_.points[id]);
    const RVec3& q = w.exact_new[id - w.n_in];
    return {q[0] + apex_q[0], q[1] + apex_q[1], q[2] + apex_q[2]};
  }

  // Each piece of k vertices becomes k − 2 triangles (a fan, or ear clipping
  // when the T-junction pass put flat vertices on it), with its leaf, source
  // and case; piece i's triangles start at offset[i], filled in parallel.
  void triangulate(const Tree& tree, const Work& w, Model& res) {
    const auto& pieces = w.pieces;
    UninitVector<std::size_t> offset(pieces.size() + 1);
    offset[0] = 0;
    for (std::size_t i = 0; i < pieces.size(); ++i) offset[i + 1] = offset[i] + pieces[i].count - 2;
    const std::size_t n = offset.back();
    side_by_side(w.threads, [&] { res.triangles.resize(n); }, [&] { res.node.resize(n); },
                 [&] { res.source.resize(n); }, [&] { res.kase.resize(n); });
    // Each thread's Offsets (made at its first piece with flat vertices)
    // keeps the exact offsets it computed: neighbouring pieces share vertices.
    parallel_for_paths_with<std::optional<Offsets>>(w.threads, pieces.size(), [&](Path& path, std::optional<Offsets>& off,
                                                                                 std::size_t i) {
      const PieceRef& p = pieces[i];
      const std::uint32_t* v = w.refs.data() + p.first;
      const std::size_t at = offset[i];
      if (p.count == 3 || !p.flats) {
        for (std::uint32_t k = 1; k + 1 < p.count; ++k) res.triangles[at + k - 1] = {v[0], v[k], v[k + 1]};
      } else {
        std::vector<Tri> tris;
        if (!off) off.emplace(mesh_, tree.apex(), w, path);
        const auto ins = std::lower_bound(w.inserted_at.begin(), w.inserted_at.end(), std::make_pair(i, std::uint64_t(0)));
        const std::uint64_t inserted = ins != w.inserted_at.end() && ins->first == i ? ins->second : 0;
        triangulate_with_flats(std::vector<std::uint32_t>(v, v + p.count), inserted, *off,
                               normal_axis(normal_box(mesh_.triangles[p.tri], *off)), tris);
        TETRATREE_CHECK(tris.size() == p.count - 2, "ear clipping did not give k - 2 triangles");
        std::copy(tris.begin(), tris.end(), res.triangles.begin() + static_cast<std::ptrdiff_t>(at));
      }
      for (std::size_t k = at; k < offset[i + 1]; ++k) {
        res.node[k] = p.leaf;
        res.source[k] = p.tri;
        res.kase[k] = static_cast<std::int32_t>(p.code);
      }
    });
  }

  // The model's vertex records, and, when asked, the output doubles (the
  // nearest doubles to the exact points, from the definitions) and the
  // exact points.
  void coordinates(const Work& w, Model& res) {
    const auto& fresh = w.fresh;
    const std::uint32_t n_in = w.n_in;
    res.input_points = n_in;
    res.input = w.input;
    const std::size_t n_points = o_.coordinates ? n_in + fresh.size() : 0;
    side_by_side(w.threads, [&] { res.new_vertices.resize(fresh.size()); }, [&] { res.points.resize(n_points); });
    parallel_for(w.threads, fresh.size(), [&](std::size_t i) {
      const auto& x = fresh[i];
      res.new_vertices[i] = {{x.sup.kind == Support::edge ? VertexSupport::edge : VertexSupport::face, x.sup.a, x.sup.b}, x.dir};
    });
    if (!o_.coordinates) return;
    const Path& path = *w.path;
    std::atomic<std::uint64_t> rounding_fallbacks{0};
    parallel_for(w.threads, n_points, [&](std::size_t i) {
      std::uint64_t f = 0;
      res.points[i] = i < n_in ? mesh_.points[i] : path.double_point(fresh[i - n_in].p, f);
      if (f) rounding_fallbacks += f;
    });
    res.stats.coordinate_fallbacks = rounding_fallbacks;
    if (o_.exact_coordinates) {
      const RVec3 apex_q = to_rational(res.tree.apex());
      res.exact_points.resize(n_in + fresh.size());
      parallel_for(w.threads, n_in + fresh.size(), [&](std::size_t i) {
        res.exact_points[i] = exact_point(w, apex_q, static_cast<std::uint32_t>(i));
      });
    }
  }

  // f(path, i) likewise, each thread with its own path, in round-upward
  // mode (the interval filters of Offsets); with a State, f(path, state, i),
  // each thread with its own state (scratch space kept from one i to the next).
  template <class State, class F>
  void parallel_for_paths_with(int threads, std::size_t n, F&& f) const {
    const std::size_t block = std::max<std::size_t>(1, std::min<std::size_t>(1024, n / (16 * static_cast<std::size_t>(threads)) + 1));
    std::atomic<std::size_t> next{0};
    run_threads(threads, [&]() {
      CGAL::Protect_FPU_rounding<true> upward;
      Path path = make_();
      State state{};
      for (std::size_t lo; (lo = next.fetch_add(block)) < n;)
        for (std::size_t i = lo, hi = std::min(n, lo + block); i < hi; ++i) f(path, state, i);
    });
  }
  template <class F>
  void parallel_for_paths(int threads, std::size_t n, F&& f) const {
    parallel_for_paths_with<char>(threads, n, [&](Path& path, char&, std::size_t i) { f(path, i); });
  }

  // Non-uniform trees: a large leaf's piece gets the vertices that smaller
  // neighbours put on its boundary (their rays), so that no T-junction
  // remains. A candidate (a new vertex of the triangle's pieces or edges)
  // goes on the boundary of every piece of the triangle whose leaf's closed
  // cone holds it (three exact signs: on interval boxes, else from the
  // vertex definition) and whose edge holds it strictly inside (decided on
  // the boxes where they show the candidate off the edge's line, exactly
  // otherwise). Same decisions as exact point location (walk_holding).
  void insert_t_junction_vertices(const Tree& tree, Work& w) {
    const std::uint32_t n_in = w.n_in;
    const auto& fresh = w.fresh;
    auto& pieces = w.pieces;
    auto& refs = w.refs;
    const LeafTable faces = leaf_faces(tree);
    // New vertices on each input edge (a, b), from every triangle, bucketed
    // by a: (b, vertex) at on_edge[edge_at[a] ..].
    std::vector<std::uint32_t> edge_at(n_in + 1, 0);
    for (const auto& x : fresh)
      if (x.sup.kind == Support::edge) ++edge_at[x.sup.a + 1];
    for (std::uint32_t a = 0; a < n_in; ++a) edge_at[a + 1] += edge_at[a];
    std::vector<std::array<std::uint32_t, 2>> on_edge(edge_at[n_in]);
    {
      std::vector<std::uint32_t> next(edge_at.begin(), edge_at.end() - 1);
      for (std::size_t i = 0; i < fresh.size(); ++i)
        if (fresh[i].sup.kind == Support::edge)
          on_edge[next[fresh[i].sup.a]++] = {fresh[i].sup.b, n_in + static_cast<std::uint32_t>(i)};
    }
    // Triangles are independent: each group of pieces (one input triangle)
    // is done in parallel; a group's insertions (piece, edge, order along
    // it, vertex) are kept only where there are some, and spliced in after.
    std::vector<std::pair<std::size_t, std::size_t>> groups;
    for (std::size_t i = 0; i < pieces.size();) {
      std::size_t j = i;
      while (j < pieces.size() && pieces[j].tri == pieces[i].tri) ++j;
      groups.push_back({i, j});
      i = j;
    }
    // An insertion on edge (a, b) of a piece, placed along coordinate d,
    // where a and b differ (increasing from a to b when `up`).
    struct Insertion {
      std::size_t piece, edge;
      std::uint32_t vertex;
      int d;
      bool up;
    };
    struct Scratch {
      std::vector<std::uint32_t> cand;
      std::vector<IBox> box;                     // the group's piece vertices' boxes
      std::vector<std::size_t> box_at;           // piece k − i's first box
      std::vector<std::array<double, 6>> bound;  // piece k − i's bounding box
      std::vector<const LeafFaces*> leaf;        // piece k − i's leaf
      std::optional<Offsets> off;                // the thread's (exact offsets kept: groups share vertices)
    };
    std::vector<std::vector<Insertion>> inserted(groups.size());
    parallel_for_paths_with<Scratch>(w.threads, groups.size(), [&](Path& path, Scratch& sc, std::size_t g) {
      const std::size_t i = groups[g].first, j = groups[g].second;
      // Only pieces in leaves with a finer neighbour can gain vertices
      // (exact paths: the fast path's pieces are not exactly T ∩ leaf).
      sc.leaf.clear();
      for (std::size_t k = i; k < j; ++k) sc.leaf.push_back(&faces.at(pieces[k].leaf));
      auto searched = [&](std::size_t k) { return Path::kApproximate || sc.leaf[k - i]->finer_neighbour; };
      bool any = false;
      for (std::size_t k = i; k < j && !any; ++k) any = searched(k);
      if (!any) return;
      // Candidates: every new vertex of this triangle's pieces and edges.
      std::vector<std::uint32_t>& cand = sc.cand;
      cand.clear();
      for (std::size_t k = i; k < j; ++k)
        for (std::uint32_t m = 0; m < pieces[k].count; ++m)
          if (refs[pieces[k].first + m] >= n_in) cand.push_back(refs[pieces[k].first + m]);
      const Tri& T = mesh_.triangles[pieces[i].tri];
      for (int e = 0; e < 3; ++e) {
        const std::uint32_t a = std::min(T[e], T[(e + 1) % 3]), b = std::max(T[e], T[(e + 1) % 3]);
        for (std::uint32_t k = edge_at[a]; k < edge_at[a + 1]; ++k)
          if (on_edge[k][0] == b) cand.push_back(on_edge[k][1]);
      }
      std::sort(cand.begin(), cand.end());
      cand.erase(std::unique(cand.begin(), cand.end()), cand.end());
      if (!sc.off) sc.off.emplace(mesh_, tree.apex(), w, path);
      Offsets& off = *sc.off;
      // Each piece's vertex boxes and their bounding box: a candidate held
      // by a piece's leaf lies in the piece (both lie in T, and the piece is
      // T ∩ the closed leaf), so a candidate box off that bounding box rules
      // the pair out (exact paths only: the fast path's pieces are not
      // exactly T ∩ leaf).
      sc.box.clear();
      sc.box_at.clear();
      sc.bound.clear();
      for (std::size_t k = i; k < j; ++k) {
        sc.box_at.push_back(sc.box.size());
        std::array<double, 6> bb = {HUGE_VAL, HUGE_VAL, HUGE_VAL, -HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
        for (std::uint32_t m = 0; searched(k) && m < pieces[k].count; ++m) {
          sc.box.push_back(off.box(refs[pieces[k].first + m]));
          for (int d = 0; d < 3; ++d) {
            bb[d] = std::min(bb[d], sc.box.back()[d].inf());
            bb[3 + d] = std::max(bb[3 + d], sc.box.back()[d].sup());
          }
        }
        sc.bound.push_back(bb);
      }
      // T's normal, for the collinearity shortcut below and the exact test.
      const IBox normal = normal_box(T, off);
      const int axis = normal_axis(normal);
      std::vector<Insertion>& out = inserted[g];
      for (std::uint32_t c : cand) {
        const IBox xb = off.box(c);
        for (std::size_t k = i; k < j; ++k) {
          if (!searched(k)) continue;
          const auto& bb = sc.bound[k - i];
          if (!Path::kApproximate && (xb[0].sup() < bb[0] || xb[1].sup() < bb[1] || xb[2].sup() < bb[2] ||
                                      xb[0].inf() > bb[3] || xb[1].inf() > bb[4] || xb[2].inf() > bb[5]))
            continue;
          const PieceRef& p = pieces[k];
          const std::uint32_t* poly = refs.data() + p.first;
          if (std::find(poly, poly + p.count, c) != poly + p.count) continue;
          const std::array<IVec3, 3>& f = sc.leaf[k - i]->plane;
          std::array<int, 3> sx;
          bool held = true;
          for (int q = 0; q < 3 && held; ++q) held = (sx[q] = off.sign(c, f[q], xb)) >= 0;
          if (!held) continue;
          // Leaf p.leaf holds c: on an edge of its piece, or inside it.
          const IBox* pb = sc.box.data() + sc.box_at[k - i];
          for (std::size_t s = 0; s < p.count; ++s) {
            const std::size_t s1 = (s + 1) % p.count;
            if (certainly_not_parallel(vec::sub(pb[s1], pb[s]), vec::sub(xb, pb[s]))) continue;
            // Collinear without rationals when c and both ends lie on a face
            // plane of the leaf that T's plane crosses (they all lie in T's
            // plane: on the line where the two meet); then c's place between
            // the ends from the boxes when they show it.
            int place = 0;  // 1: strictly inside, -1: not, 0: undecided
            int d = -1;
            bool up = false;
            if (!Path::kApproximate) {
              for (int q = 0; q < 3 && place == 0; ++q)
                if (sx[q] == 0 && certainly_not_parallel(normal, to_box(f[q])) &&
                    off.sign(poly[s], f[q], pb[s]) == 0 && off.sign(poly[s1], f[q], pb[s1]) == 0) {
                  for (int e = 0; e < 3 && d < 0; ++e)
                    if (pb[s][e].sup() < pb[s1][e].inf() || pb[s1][e].sup() < pb[s][e].inf()) d = e;
                  if (d < 0) break;
                  up = pb[s][d].sup() < pb[s1][d].inf();
                  const I lo = up ? pb[s][d] : pb[s1][d], hi = up ? pb[s1][d] : pb[s][d];
                  if (lo.sup() < xb[d].inf() && xb[d].sup() < hi.inf()) place = 1;
                  else if (xb[d].sup() <= lo.inf() || xb[d].inf() >= hi.sup()) place = -1;
                }
            }
            if (place < 0) continue;
            if (place == 0) {
              if (!strictly_inside(off.exact(poly[s]), off.exact(poly[s1]), off.exact(c), axis, d, up)) continue;
            }
            out.push_back({k, s, c, d, up});
            break;
          }
        }
      }
      // Along each edge from its first end: points inside a segment come in
      // the same order on every coordinate where its ends differ, so x's own
      // coordinate d orders x and y (on the boxes when they are apart).
      auto before = [&](const Insertion& x, const Insertion& y) {
        const int d = x.d;
        const I bx = off.box(x.vertex)[d], by = off.box(y.vertex)[d];
        if (bx.sup() < by.inf()) return x.up;
        if (by.sup() < bx.inf()) return !x.up;
        const Rational& ex = off.exact(x.vertex)[d];
        const Rational& ey = off.exact(y.vertex)[d];
        if (ex != ey) return x.up ? ex < ey : ey < ex;
        return x.vertex < y.vertex;  // (distinct vertices are apart: not reached)
      };
      std::sort(out.begin(), out.end(), [&](const Insertion& x, const Insertion& y) {
        if (x.piece != y.piece || x.edge != y.edge) return x.piece != y.piece ? x.piece < y.piece : x.edge < y.edge;
        return x.vertex != y.vertex && before(x, y);
      });
    });
    std::size_t n_inserted = 0;
    for (const auto& v : inserted) n_inserted += v.size();
    if (n_inserted == 0) return;
    // Splice: each piece's refs, an edge's insertions after its first vertex.
    UninitVector<std::uint32_t> spliced(refs.size() + n_inserted);
    std::size_t at = 0;
    for (std::size_t g = 0; g < groups.size(); ++g) {
      auto ins = inserted[g].begin();
      for (std::size_t k = groups[g].first; k < groups[g].second; ++k) {
        PieceRef& p = pieces[k];
        const std::uint32_t first = static_cast<std::uint32_t>(at);
        std::uint64_t mask = 0;
        for (std::size_t s = 0; s < p.count; ++s) {
          spliced[at++] = refs[p.first + s];
          for (; ins != inserted[g].end() && ins->piece == k && ins->edge == s; ++ins) {
            if (at - first < 64) mask |= std::uint64_t(1) << (at - first);
            spliced[at++] = ins->vertex;
          }
        }
        p.flats = at - first != p.count;
        if (p.flats) w.inserted_at.push_back({k, at - first <= 64 ? mask : 0});
        p.first = first;
        p.count = static_cast<std::uint32_t>(at - first);
      }
    }
    refs = std::move(spliced);
  }

  // T's normal on the vertex boxes.
  static IBox normal_box(const Tri& T, const Offsets& off) {
    return vec::cross(vec::sub(off.box(T[1]), off.box(T[0])), vec::sub(off.box(T[2]), off.box(T[0])));
  }
  // Exact paths: every piece vertex (and T-junction candidate) lies exactly
  // in T's plane; an axis on which T's normal (`n`, normal_box) is certainly
  // non-zero (−1: none, or an approximate path).
  static int normal_axis(const IBox& n) {
    int axis = -1;
    if (!Path::kApproximate)
      for (int d = 0; d < 3; ++d)
        if (n[d].inf() > 0 || n[d].sup() < 0) axis = d;
    return axis;
  }

  // Whether (b − a) × (x − a) = 0. With a, b, x exactly in a plane whose
  // normal has a non-zero component `axis` (>= 0), the cross product is
  // along that normal: its component `axis` alone decides whether it is zero.
  static bool collinear(const RVec3& a, const RVec3& b, const RVec3& x, int axis) {
    if (axis >= 0) {
      const int j = (axis + 1) % 3, k = (axis + 2) % 3;
      return (b[j] - a[j]) * (x[k] - a[k]) == (b[k] - a[k]) * (x[j] - a[j]);
    }
    const RVec3 zero{Rational(0), Rational(0), Rational(0)};
    return vec::cross(vec::sub(b, a), vec::sub(x, a)) == zero;
  }

  // Whether x lies strictly inside segment ab: (b − a) × (x − a) = 0 and x
  // strictly between a and b on the first coordinate d where they differ;
  // then d, and whether b_d > a_d (`up`: along ab, x_d grows when up and
  // falls otherwise; `axis`: see collinear).
  static bool strictly_inside(const RVec3& a, const RVec3& b, const RVec3& x, int axis, int& d, bool& up) {
    if (!collinear(a, b, x, axis)) return false;
    d = 0;
    while (d < 3 && a[d] == b[d]) ++d;
    if (d == 3) return false;
    up = a[d] < b[d];
    return up ? a[d] < x[d] && x[d] < b[d] : b[d] < x[d] && x[d] < a[d];
  }

  // Every leaf's inward face normals, and whether a node of its own depth
  // across one of its faces is subdivided (`finer_neighbour`). Same-depth
  // cones tile space conformingly (midpoint subdivision of a conforming
  // triangulation of the roots' bases), so a vertex can lie strictly inside
  // an edge of a leaf's piece without being one of its vertices only where
  // a finer leaf meets the leaf's face: only a leaf with a finer neighbour
  // gets T-junction vertices. A face is known by the two rays spanning it
  // (exact dyadic points on the roots' bases, the same in both cones that
  // share it; no other depth has that pair as an edge, edges halving at
  // every level), so one walk counts the subdivided nodes of each face.
  struct LeafFaces {
    std::array<IVec3, 3> plane;
    bool finer_neighbour = false;
  };
  // The leaves' faces by node key (open addressing: the T-junction pass
  // looks one up for every piece).
  class LeafTable {
   public:
    explicit LeafTable(std::size_t n) {
      std::size_t size = 16;
      while (size < 2 * n) size *= 2;
      slots_.assign(size, {0, 0});
      faces_.reserve(n);
    }
    void add(NodeKey k, const LeafFaces& f) {
      std::size_t i = slot(k);
      while (slots_[i].first != 0) i = (i + 1) & (slots_.size() - 1);
      slots_[i] = {k, static_cast<std::uint32_t>(faces_.size())};
      faces_.push_back(f);
    }
    const LeafFaces& at(NodeKey k) const {
      for (std::size_t i = slot(k);; i = (i + 1) & (slots_.size() - 1)) {
        if (slots_[i].first == k) return faces_[slots_[i].second];
        TETRATREE_CHECK(slots_[i].first != 0, "a piece's node is not a leaf");
      }
    }

   private:
    std::size_t slot(NodeKey k) const {
      const std::uint64_t h = static_cast<std::uint64_t>(k) * 0x9E3779B97F4A7C15ull;
      return static_cast<std::size_t>(h ^ (h >> 32)) & (slots_.size() - 1);
    }
    std::vector<std::pair<NodeKey, std::uint32_t>> slots_;  // (key, index in faces_); key 0: empty
    std::vector<LeafFaces> faces_;
  };
  static LeafTable leaf_faces(const Tree& tree) {
    using Edge = std::array<double, 6>;
    struct EdgeHash {
      std::size_t operator()(const Edge& e) const {
        std::size_t h = 0;
        for (double x : e) h = h * 0x9E3779B97F4A7C15ull + std::hash<double>()(x);
        return h;
      }
    };
    auto face_edge = [](const Cone& K, int i) {
      Vec3 a = K.ray[(i + 1) % 3], b = K.ray[(i + 2) % 3];
      for (int d = 0; d < 3; ++d) a[d] += 0.0, b[d] += 0.0;  // −0 as +0
      if (b < a) std::swap(a, b);
      return Edge{a[0], a[1], a[2], b[0], b[1], b[2]};
    };
    std::unordered_map<Edge, int, EdgeHash> subdivided;
    std::vector<std::pair<NodeKey, Cone>> leaves;
    std::function<void(NodeKey, const Cone&)> walk = [&](NodeKey key, const Cone& K) {
      if (tree.is_leaf(key)) {
        leaves.push_back({key, K});
        return;
      }
      for (int i = 0; i < 3; ++i) ++subdivided[face_edge(K, i)];
      for (int c = 0; c < 4; ++c) walk(child_key(key, c), child_cone(K, c));
    };
    const auto& roots = root_cones(tree.roots());
    for (std::size_t r = 0; r < roots.size(); ++r) walk(root_key(static_cast<int>(r)), roots[r]);
    LeafTable out(leaves.size());
    for (const auto& [key, K] : leaves) {
      LeafFaces f{K.plane, false};
      for (int i = 0; i < 3 && !f.finer_neighbour; ++i) f.finer_neighbour = subdivided.count(face_edge(K, i)) > 0;
      out.add(key, f);
    }
    return out;
  }

  // Ear clipping of a convex polygon whose boundary may carry flat vertices:
  // an ear is a strict corner; with only three corners left, one next to a
  // flat vertex. Gives k − 2 non-degenerate triangles, T's orientation kept.
  // A vertex is a corner when its two edges are not parallel: decided on the
  // interval boxes when they show it, exactly otherwise (`axis`: T's, see
  // normal_axis and collinear). Bit k of `inserted` marks vertex k as one the
  // T-junction pass put strictly inside an edge (proved exactly there): flat
  // until an ear next to it is clipped, with no test (0: none known).
  static void triangulate_with_flats(std::vector<std::uint32_t> poly, std::uint64_t inserted, Offsets& off, int axis,
                                     std::vector<Tri>& out) {
    std::vector<IBox> box;
    for (std::uint32_t id : poly) box.push_back(off.box(id));
    std::vector<std::size_t> idx(poly.size());
    for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = i;
    auto corner = [&](std::size_t k) {
      const std::size_t n = idx.size();
      const std::size_t a = idx[(k + n - 1) % n], b = idx[k], c = idx[(k + 1) % n];
      if (certainly_not_parallel(vec::sub(box[b], box[a]), vec::sub(box[c], box[b]))) return true;
      return !collinear(off.exact(poly[a]), off.exact(poly[b]), off.exact(poly[c]), axis);
    };
    // Whether each remaining vertex is a corner: decided once, then only for
    // the two neighbours of each clipped ear (the only ones whose edges change).
    std::vector<char> is_corner(idx.size());
    for (std::size_t k = 0; k < idx.size(); ++k) is_corner[k] = !(k < 64 && (inserted >> k & 1)) && corner(k);
    while (idx.size() > 3) {
      const std::size_t n = idx.size();
      const int corners = static_cast<int>(std::count(is_corner.begin(), is_corner.end(), 1));
      std::size_t pick = n;
      for (std::size_t k = 0; k < n && pick == n; ++k) {
        if (!is_corner[k]) continue;
        if (corners >= 4 || !is_corner[(k + n - 1) % n] || !is_corner[(k + 1) % n]) pick = k;
      }
      // Exact paths always have an ear (the piece is convex, with at least
      // three strict corners). The fast path's pieces are only near
      // T ∩ leaf and may repeat a vertex or be flat: there the first vertex
      // goes, as a fan would take it (its model is approximate anyway).
      TETRATREE_CHECK(pick < n || Path::kApproximate, "no ear in a piece polygon");
      if (pick == n) pick = 0;
      out.push_back({poly[idx[(pick + n - 1) % n]], poly[idx[pick]], poly[idx[(pick + 1) % n]]});
      idx.erase(idx.begin() + static_cast<std::ptrdiff_t>(pick));
      is_corner.erase(is_corner.begin() + static_cast<std::ptrdiff_t>(pick));
      const std::size_t m = idx.size(), before = (pick + m - 1) % m, after = pick % m;
      is_corner[before] = corner(before);
      is_corner[after] = corner(after);
    }
    out.push_back({poly[idx[0]], poly[idx[1]], poly[idx[2]]});
  }

  const Mesh& mesh_;
  const RemeshOptions& o_;
  MakePath make_;
};

}  // namespace tetratree::detail
