// Runs the engine over a mesh for one arithmetic path: adaptive tree
// construction, parallel split by triangle ranges, a deterministic merge
// (vertex numbers by first appearance, whatever the thread count), the
// T-junction pass for non-uniform trees, triangulation of the pieces, and
// output coordinates. Instantiated once per path (src/remesh_<path>.cpp).
#pragma once
#include <algorithm>
#include <atomic>
#include <chrono>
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

  // The phases in order, each timed in the stats: split, number_vertices,
  // exact_offsets (for T-junctions or exact output), t_junctions (adaptive
  // trees), triangulate, coordinates. (build_tree runs before, in remesh.)
  Model run(const Tree& given) {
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
    split(tree, w);
    st.seconds_split = since(t);

    t = clock::now();
    number_vertices(w);
    for (const auto& ch : w.chunks) {
      for (int k = 0; k < kCaseCodeCount; ++k) st.cases[k] += ch.cases[k];
      st.degenerate_input_triangles += ch.degenerate;
    }
    w.chunks.clear();
    st.seconds_number = since(t);

    t = clock::now();
    const bool need_exact = (o_.coordinates && o_.exact_coordinates) || !tree.is_uniform();
    if (need_exact) exact_offsets(w);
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
  // depth is below max_depth.
  Tree build_adaptive(const Vec3& apex) {
    const RootKind roots = o_.tree.roots;
    const std::size_t n_roots = root_cones(roots).size();
    Tree probe = Tree::uniform(roots, apex, kMaxDepth);
    ConeCache cache(roots, 1);
    std::vector<std::uint32_t> all(mesh_.triangles.size());
    for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<std::uint32_t>(i);
    // Roots are independent subtrees: built in parallel, one engine each.
    std::vector<std::vector<NodeKey>> internal_of(n_roots);
    parallel_for(std::max(1, o_.threads), n_roots, [&](std::size_t r) {
      typename Path::Rounding guard;
      (void)guard;
      Path path = make_();
      Engine<Path> engine(mesh_, probe, path, cache);
      std::function<void(NodeKey, const std::vector<std::uint32_t>&)> visit =
          [&](NodeKey key, const std::vector<std::uint32_t>& list) {
            std::vector<std::uint32_t> here;
            for (std::uint32_t t : list)
              if (engine.has_piece(t, key)) here.push_back(t);
            if (here.size() <= o_.tree.max_triangles || key_depth(key) >= o_.tree.max_depth) return;
            internal_of[r].push_back(key);
            for (int c = 0; c < 4; ++c) visit(child_key(key, c), here);
          };
      visit(root_key(static_cast<int>(r)), all);
    });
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
    std::vector<RVec3> exact_new;     // P − O exactly, when needed
  };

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
    auto worker = [&]() {
      if (!fingerprint_taken.exchange(true)) w.input = fingerprint(mesh_);
      const ConeCache& cache = ConeCache::shared(tree.roots(), std::min(tree.max_depth(), 6));
      typename Path::Rounding guard;
      (void)guard;
      Path path = make_();
      Engine<Path> engine(mesh_, tree, path, cache);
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

  // Vertex numbers by first appearance in chunk order, whatever the thread
  // count, computed in parallel: a vertex inside input triangle t is made
  // only by t, in t's chunk, where it is already unique; an edge vertex may
  // be made in several chunks, and its first occurrence owns it. Owners are
  // found per hash bucket (each bucket visits its occurrences in chunk
  // order), numbers by per-chunk counts of owned vertices and a prefix sum,
  // then the pieces are renumbered, each chunk at its offset.
  void number_vertices(Work& w) {
    const std::size_t nc = w.chunks.size();
    constexpr std::size_t kBuckets = 64;
    constexpr std::uint64_t kOwner = ~std::uint64_t(0);
    typename Path::KeyHash hash;
    // Edge-vertex occurrences of each chunk, by bucket.
    std::vector<std::array<std::vector<std::uint32_t>, kBuckets>> by_bucket(nc);
    std::vector<std::vector<std::uint64_t>> owner(nc);  // (chunk << 32 | index) of the owner, or kOwner
    parallel_for(w.threads, nc, [&](std::size_t c) {
      const auto& fresh = w.chunks[c].fresh;
      owner[c].assign(fresh.size(), kOwner);
      for (std::size_t i = 0; i < fresh.size(); ++i)
        if (fresh[i].sup.kind == Support::edge)
          by_bucket[c][hash(Path::key(fresh[i])) % kBuckets].push_back(static_cast<std::uint32_t>(i));
    });
    parallel_for(w.threads, kBuckets, [&](std::size_t b) {
      std::size_t n = 0;
      for (std::size_t c = 0; c < nc; ++c) n += by_bucket[c][b].size();
      std::unordered_map<typename Path::Key, std::uint64_t, typename Path::KeyHash> first;
      first.reserve(n / 2 + 1);  // most edge vertices are made twice
      for (std::size_t c = 0; c < nc; ++c)
        for (std::uint32_t i : by_bucket[c][b]) {
          const std::uint64_t here = static_cast<std::uint64_t>(c) << 32 | i;
          const auto it = first.emplace(Path::key(w.chunks[c].fresh[i]), here).first;
          if (it->second != here) owner[c][i] = it->second;
        }
    });
    // Per-chunk counts of owned vertices, prefix sum, numbers.
    std::vector<std::size_t> fresh_at(nc + 1, 0), piece_at(nc + 1, 0), ref_at(nc + 1, 0);
    for (std::size_t c = 0; c < nc; ++c) {
      fresh_at[c + 1] = fresh_at[c] + static_cast<std::size_t>(std::count(owner[c].begin(), owner[c].end(), kOwner));
      piece_at[c + 1] = piece_at[c] + w.chunks[c].pieces.size();
      ref_at[c + 1] = ref_at[c] + w.chunks[c].refs.size();
    }
    w.fresh.resize(fresh_at.back());
    std::vector<std::vector<std::uint32_t>> number(nc);
    parallel_for(w.threads, nc, [&](std::size_t c) {
      const auto& fresh = w.chunks[c].fresh;
      number[c].resize(fresh.size());
      std::size_t at = fresh_at[c];
      for (std::size_t i = 0; i < fresh.size(); ++i)
        if (owner[c][i] == kOwner) {
          number[c][i] = w.n_in + static_cast<std::uint32_t>(at);
          w.fresh[at++] = fresh[i];
        }
    });
    parallel_for(w.threads, nc, [&](std::size_t c) {
      for (std::size_t i = 0; i < owner[c].size(); ++i)
        if (owner[c][i] != kOwner) number[c][i] = number[owner[c][i] >> 32][owner[c][i] & 0xffffffffu];
    });
    w.pieces.resize(piece_at.back());
    w.refs.resize(ref_at.back());
    parallel_for(w.threads, nc, [&](std::size_t c) {
      Chunk<Path>& ch = w.chunks[c];
      std::size_t at = ref_at[c];
      for (std::size_t j = 0; j < ch.pieces.size(); ++j) {
        PieceRef p = ch.pieces[j];
        const std::uint32_t first = static_cast<std::uint32_t>(at);
        for (std::uint32_t k = 0; k < p.count; ++k) {
          const std::uint32_t r = ch.refs[p.first + k];
          w.refs[at++] = r < w.n_in ? r : number[c][r - w.n_in];
        }
        p.first = first;
        w.pieces[piece_at[c] + j] = p;
      }
      ch.pieces = {};
      ch.refs = {};
      ch.fresh = {};
    });
  }

  // P − O exactly for every new vertex (T-junction pass, exact output).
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
    const RVec3 apex_q = to_rational(tree.apex());
    const auto& pieces = w.pieces;
    UninitVector<std::size_t> offset(pieces.size() + 1);
    offset[0] = 0;
    for (std::size_t i = 0; i < pieces.size(); ++i) offset[i + 1] = offset[i] + pieces[i].count - 2;
    const std::size_t n = offset.back();
    side_by_side(w.threads, [&] { res.triangles.resize(n); }, [&] { res.node.resize(n); },
                 [&] { res.source.resize(n); }, [&] { res.kase.resize(n); });
    parallel_for(w.threads, pieces.size(), [&](std::size_t i) {
      const PieceRef& p = pieces[i];
      const std::uint32_t* v = w.refs.data() + p.first;
      const std::size_t at = offset[i];
      if (p.count == 3 || !p.flats) {
        for (std::uint32_t k = 1; k + 1 < p.count; ++k) res.triangles[at + k - 1] = {v[0], v[k], v[k + 1]};
      } else {
        std::vector<Tri> tris;
        triangulate_with_flats(std::vector<std::uint32_t>(v, v + p.count),
                               [&](std::uint32_t id) { return exact_point(w, apex_q, id); }, tris);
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

  // Non-uniform trees: a large leaf's piece gets the vertices that smaller
  // neighbours put on its boundary (their rays), so that no T-junction
  // remains. Exact coordinates decide which side a vertex lies on.
  void insert_t_junction_vertices(const Tree& tree, Work& w) {
    const std::uint32_t n_in = w.n_in;
    const int threads = w.threads;
    const auto& fresh = w.fresh;
    const auto& q = w.exact_new;
    auto& pieces = w.pieces;
    auto& refs = w.refs;
    // New vertices on each input edge, from every triangle.
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::vector<std::uint32_t>> on_edge;
    for (std::size_t i = 0; i < fresh.size(); ++i)
      if (fresh[i].sup.kind == Support::edge)
        on_edge[{fresh[i].sup.a, fresh[i].sup.b}].push_back(n_in + static_cast<std::uint32_t>(i));
    const RVec3 zero{Rational(0), Rational(0), Rational(0)};
    auto off = [&](std::uint32_t id) -> RVec3 {
      if (id < n_in) {
        const Vec3& p = mesh_.points[id];
        const Vec3& o = tree.apex();
        return {Rational(p[0]) - Rational(o[0]), Rational(p[1]) - Rational(o[1]), Rational(p[2]) - Rational(o[2])};
      }
      return q[id - n_in];
    };
    // Triangles are independent: each group of pieces (one input triangle)
    // is done in parallel into its own output, concatenated in order.
    std::vector<std::pair<std::size_t, std::size_t>> groups;
    for (std::size_t i = 0; i < pieces.size();) {
      std::size_t j = i;
      while (j < pieces.size() && pieces[j].tri == pieces[i].tri) ++j;
      groups.push_back({i, j});
      i = j;
    }
    std::vector<std::vector<PieceRef>> group_pieces(groups.size());
    std::vector<std::vector<std::uint32_t>> group_refs(groups.size());
    parallel_for(threads, groups.size(), [&](std::size_t g) {
      const std::size_t i = groups[g].first, j = groups[g].second;
      std::vector<PieceRef>& out_pieces = group_pieces[g];
      std::vector<std::uint32_t>& out_refs = group_refs[g];
      // Candidates: every new vertex of this triangle's pieces and edges.
      std::vector<std::uint32_t> cand;
      for (std::size_t k = i; k < j; ++k)
        for (std::uint32_t m = 0; m < pieces[k].count; ++m)
          if (refs[pieces[k].first + m] >= n_in) cand.push_back(refs[pieces[k].first + m]);
      const Tri& T = mesh_.triangles[pieces[i].tri];
      for (int e = 0; e < 3; ++e) {
        const std::uint32_t a = std::min(T[e], T[(e + 1) % 3]), b = std::max(T[e], T[(e + 1) % 3]);
        auto it = on_edge.find({a, b});
        if (it != on_edge.end()) cand.insert(cand.end(), it->second.begin(), it->second.end());
      }
      std::sort(cand.begin(), cand.end());
      cand.erase(std::unique(cand.begin(), cand.end()), cand.end());
      // The leaves around each candidate, by exact point location: a vertex
      // goes on the boundary of every piece of this triangle whose leaf holds it.
      std::unordered_map<NodeKey, std::size_t> piece_of;
      for (std::size_t k = i; k < j; ++k) piece_of[pieces[k].leaf] = k;
      std::vector<std::vector<std::vector<std::pair<Rational, std::uint32_t>>>> extra(j - i);
      std::vector<std::vector<RVec3>> piece_q(j - i);
      for (std::uint32_t c : cand) {
        const RVec3 x = off(c);
        for (NodeKey leaf : leaves_holding(tree, x)) {
          auto it = piece_of.find(leaf);
          if (it == piece_of.end()) continue;
          const std::size_t k = it->second - i;
          const PieceRef& p = pieces[it->second];
          const std::uint32_t* poly = refs.data() + p.first;
          if (std::find(poly, poly + p.count, c) != poly + p.count) continue;
          if (piece_q[k].empty()) {
            for (std::uint32_t m = 0; m < p.count; ++m) piece_q[k].push_back(off(poly[m]));
            extra[k].resize(p.count);
          }
          const auto& pq = piece_q[k];
          for (std::size_t s = 0; s < p.count; ++s) {
            const RVec3 &a = pq[s], &b = pq[(s + 1) % p.count];
            const RVec3 ab = vec::sub(b, a), ax = vec::sub(x, a), xb = vec::sub(b, x);
            if (!(vec::cross(ab, ax) == zero) || vec::dot(ax, xb) <= 0) continue;
            extra[k][s].push_back({vec::dot(ax, ab), c});
            break;
          }
        }
      }
      for (std::size_t k = i; k < j; ++k) {
        const PieceRef& p = pieces[k];
        std::vector<std::uint32_t> poly(refs.begin() + p.first, refs.begin() + p.first + p.count);
        auto& ex = extra[k - i];
        const bool any = !ex.empty();
        PieceRef np = p;
        np.first = static_cast<std::uint32_t>(out_refs.size());
        for (std::size_t s = 0; s < poly.size(); ++s) {
          out_refs.push_back(poly[s]);
          if (any) {
            std::sort(ex[s].begin(), ex[s].end(), [](const auto& x, const auto& y) { return x.first < y.first; });
            for (const auto& e : ex[s]) out_refs.push_back(e.second);
          }
        }
        np.count = static_cast<std::uint32_t>(out_refs.size()) - np.first;
        np.flats = np.count != p.count;
        out_pieces.push_back(np);
      }
    });
    pieces.clear();
    refs.clear();
    for (std::size_t g = 0; g < groups.size(); ++g) {
      const std::uint32_t base = static_cast<std::uint32_t>(refs.size());
      for (PieceRef p : group_pieces[g]) {
        p.first += base;
        pieces.push_back(p);
      }
      refs.insert(refs.end(), group_refs[g].begin(), group_refs[g].end());
    }
  }

  // Ear clipping of a convex polygon whose boundary may carry flat vertices:
  // an ear is a strict corner; with only three corners left, one next to a
  // flat vertex. Gives k − 2 non-degenerate triangles, T's orientation kept.
  template <class GetPoint>
  static void triangulate_with_flats(std::vector<std::uint32_t> poly, GetPoint&& at, std::vector<Tri>& out) {
    std::vector<RVec3> pts;
    for (std::uint32_t id : poly) pts.push_back(at(id));
    std::vector<std::size_t> idx(poly.size());
    for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = i;
    const RVec3 zero{Rational(0), Rational(0), Rational(0)};
    auto corner = [&](std::size_t k) {
      const std::size_t n = idx.size();
      const RVec3& a = pts[idx[(k + n - 1) % n]];
      const RVec3& b = pts[idx[k]];
      const RVec3& c = pts[idx[(k + 1) % n]];
      return !(vec::cross(vec::sub(b, a), vec::sub(c, b)) == zero);
    };
    while (idx.size() > 3) {
      const std::size_t n = idx.size();
      std::vector<bool> is_corner(n);
      int corners = 0;
      for (std::size_t k = 0; k < n; ++k) corners += (is_corner[k] = corner(k));
      std::size_t pick = n;
      for (std::size_t k = 0; k < n && pick == n; ++k) {
        if (!is_corner[k]) continue;
        if (corners >= 4 || !is_corner[(k + n - 1) % n] || !is_corner[(k + 1) % n]) pick = k;
      }
      TETRATREE_CHECK(pick < n, "no ear in a piece polygon");
      out.push_back({poly[idx[(pick + n - 1) % n]], poly[idx[pick]], poly[idx[(pick + 1) % n]]});
      idx.erase(idx.begin() + static_cast<std::ptrdiff_t>(pick));
    }
    out.push_back({poly[idx[0]], poly[idx[1]], poly[idx[2]]});
  }

  const Mesh& mesh_;
  const RemeshOptions& o_;
  MakePath make_;
};

}  // namespace tetratree::detail
