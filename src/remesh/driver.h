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
#include <thread>

#include "engine.h"
#include "tetratree/numbers/exact.h"
#include "tetratree/tree/locate.h"
#include "tetratree/numbers/vec.h"

namespace tetratree::detail {

template <class Path>
class Driver {
 public:
  using MakePath = std::function<Path()>;

  Driver(const Mesh& mesh, const RemeshOptions& o, MakePath make) : mesh_(mesh), o_(o), make_(std::move(make)) {}

  Model run(const Tree& given) {
    using clock = std::chrono::steady_clock;
    const auto t0 = clock::now();
    Model res;
    res.tree = given;
    const Tree& tree = res.tree;
    const Vec3 apex = tree.apex();
    ConeCache cache(tree.roots(), std::min(tree.max_depth(), 6));

    // Split, in parallel over triangle ranges.
    const std::size_t nt = mesh_.triangles.size();
    const int threads = std::max(1, o_.threads);
    const std::size_t chunk_size = std::max<std::size_t>(256, nt / (static_cast<std::size_t>(threads) * 16) + 1);
    const std::size_t n_chunks = (nt + chunk_size - 1) / chunk_size;
    std::vector<Chunk<Path>> chunks(n_chunks);
    std::atomic<std::size_t> next{0}, done{0};
    std::atomic<std::uint64_t> evals{0}, fallbacks{0};
    std::mutex progress_mutex;
    auto worker = [&]() {
      typename Path::Rounding guard;
      (void)guard;
      Path path = make_();
      Engine<Path> engine(mesh_, tree, path, cache);
      for (std::size_t c; (c = next.fetch_add(1)) < n_chunks;) {
        const std::size_t lo = c * chunk_size, hi = std::min(nt, lo + chunk_size);
        for (std::size_t t = lo; t < hi; ++t) engine.run_triangle(static_cast<std::uint32_t>(t), chunks[c]);
        const std::size_t d = ++done;
        if (o_.progress) {
          std::lock_guard<std::mutex> lock(progress_mutex);
          o_.progress(static_cast<double>(d) / static_cast<double>(n_chunks));
        }
      }
      evals += path.sign_evaluations();
      fallbacks += path.exact_fallbacks();
    };
    run_threads(threads, worker);
    const auto t1 = clock::now();

    // Merge in chunk order: vertex numbers by first appearance.
    const std::uint32_t n_in = static_cast<std::uint32_t>(mesh_.points.size());
    std::unordered_map<typename Path::Key, std::uint32_t, typename Path::KeyHash> global;
    std::vector<V<Path>> fresh;
    std::vector<PieceRef> pieces;
    std::vector<std::uint32_t> refs;
    RemeshStats& st = res.stats;
    // Vertex numbers, serially in chunk order (this is what makes the output
    // independent of the thread count) ...
    std::size_t fresh_total = 0, edge_total = 0;
    for (const auto& ch : chunks) {
      fresh_total += ch.fresh.size();
      for (const auto& x : ch.fresh) edge_total += x.sup.kind == Support::edge;
    }
    fresh.reserve(fresh_total);
    global.reserve(edge_total / 2 + 1);  // most edge vertices are made twice
    std::vector<std::vector<std::uint32_t>> local(chunks.size());
    std::vector<std::size_t> piece_at(chunks.size() + 1, 0), ref_at(chunks.size() + 1, 0);
    for (std::size_t c = 0; c < chunks.size(); ++c) {
      Chunk<Path>& ch = chunks[c];
      local[c].resize(ch.fresh.size());
      for (std::size_t i = 0; i < ch.fresh.size(); ++i) {
        // A vertex inside input triangle t is made only by t, in t's chunk,
        // where it is already unique: only edge vertices (shared by the
        // triangles of an edge, maybe in other chunks) need the global map.
        if (ch.fresh[i].sup.kind == Support::face) {
          local[c][i] = n_in + static_cast<std::uint32_t>(fresh.size());
          fresh.push_back(ch.fresh[i]);
          continue;
        }
        auto key = Path::key(ch.fresh[i]);
        auto it = global.find(key);
        if (it == global.end()) {
          it = global.emplace(std::move(key), n_in + static_cast<std::uint32_t>(fresh.size())).first;
          fresh.push_back(ch.fresh[i]);
        }
        local[c][i] = it->second;
      }
      piece_at[c + 1] = piece_at[c] + ch.pieces.size();
      ref_at[c + 1] = ref_at[c] + ch.refs.size();
      for (int k = 0; k < kCaseCodeCount; ++k) st.cases[k] += ch.cases[k];
      st.degenerate_input_triangles += ch.degenerate;
    }
    // ... then the pieces renumbered in parallel, each chunk at its offset.
    pieces.resize(piece_at.back());
    refs.resize(ref_at.back());
    parallel_for(threads, chunks.size(), [&](std::size_t c) {
      Chunk<Path>& ch = chunks[c];
      std::size_t at = ref_at[c];
      for (std::size_t j = 0; j < ch.pieces.size(); ++j) {
        PieceRef p = ch.pieces[j];
        const std::uint32_t first = static_cast<std::uint32_t>(at);
        for (std::uint32_t k = 0; k < p.count; ++k) {
          const std::uint32_t r = ch.refs[p.first + k];
          refs[at++] = r < n_in ? r : local[c][r - n_in];
        }
        p.first = first;
        pieces[piece_at[c] + j] = p;
      }
      ch = Chunk<Path>();
    });

    // Coordinates (exact ones are needed by the T-junction pass too).
    Path coord_path = make_();
    const bool need_exact = (o_.coordinates && o_.exact_coordinates) || !tree.is_uniform();
    std::vector<RVec3> exact_new;
    if (need_exact) {
      exact_new.resize(fresh.size());
      parallel_for(threads, fresh.size(), [&](std::size_t i) { exact_new[i] = coord_path.exact_offset(fresh[i].p); });
    }
    if (!tree.is_uniform()) insert_t_junction_vertices(tree, n_in, threads, fresh, exact_new, pieces, refs);

    // Triangulate each piece: k − 2 triangles.
    const auto t2 = clock::now();
    const RVec3 apex_q = to_rational(apex);
    auto exact_point = [&](std::uint32_t id) -> RVec3 {
      if (id < n_in) return to_rational(mesh_.points[id]);
      const RVec3& q = exact_new[id - n_in];
      return {q[0] + apex_q[0], q[1] + apex_q[1], q[2] + apex_q[2]};
    };
    // Piece i's k − 2 triangles start at offset[i]: filled in parallel.
    std::vector<std::size_t> offset(pieces.size() + 1, 0);
    for (std::size_t i = 0; i < pieces.size(); ++i) offset[i + 1] = offset[i] + pieces[i].count - 2;
    res.triangles.resize(offset.back());
    res.node.resize(offset.back());
    res.source.resize(offset.back());
    res.kase.resize(offset.back());
    parallel_for(threads, pieces.size(), [&](std::size_t i) {
      const PieceRef& p = pieces[i];
      const std::uint32_t* v = refs.data() + p.first;
      const std::size_t at = offset[i];
      if (p.count == 3 || !p.flats) {
        for (std::uint32_t k = 1; k + 1 < p.count; ++k) res.triangles[at + k - 1] = {v[0], v[k], v[k + 1]};
      } else {
        std::vector<Tri> tris;
        triangulate_with_flats(std::vector<std::uint32_t>(v, v + p.count), exact_point, tris);
        TETRATREE_CHECK(tris.size() == p.count - 2, "ear clipping did not give k - 2 triangles");
        std::copy(tris.begin(), tris.end(), res.triangles.begin() + static_cast<std::ptrdiff_t>(at));
      }
      for (std::size_t k = at; k < offset[i + 1]; ++k) {
        res.node[k] = p.leaf;
        res.source[k] = p.tri;
        res.kase[k] = static_cast<std::int32_t>(p.code);
      }
    });
    res.input_points = n_in;
    res.input = fingerprint(mesh_);
    res.new_vertices.reserve(fresh.size());
    for (const auto& x : fresh)
      res.new_vertices.push_back({{x.sup.kind == Support::edge ? VertexSupport::edge : VertexSupport::face, x.sup.a, x.sup.b}, x.dir});

    if (o_.coordinates) {
      res.points = mesh_.points;
      res.points.resize(n_in + fresh.size());
      std::atomic<std::uint64_t> rounding_fallbacks{0};
      parallel_for(threads, fresh.size(), [&](std::size_t i) {
        std::uint64_t f = 0;
        res.points[n_in + i] = coord_path.double_point(fresh[i].p, f);
        if (f) rounding_fallbacks += f;
      });
      st.coordinate_fallbacks = rounding_fallbacks;
      if (o_.exact_coordinates) {
        res.exact_points.resize(n_in + fresh.size());
        for (std::uint32_t i = 0; i < n_in; ++i) res.exact_points[i] = to_rational(mesh_.points[i]);
        for (std::size_t i = 0; i < fresh.size(); ++i) res.exact_points[n_in + i] = exact_point(n_in + static_cast<std::uint32_t>(i));
      }
    }
    const auto t3 = clock::now();

    st.arithmetic = o_.arithmetic;
    st.threads = threads;
    st.input_triangles = nt;
    st.input_points = n_in;
    st.final_triangles = res.triangles.size();
    st.final_points = n_in + fresh.size();
    st.nodes = tree.node_count();
    st.leaves = tree.leaf_count();
    st.depth = tree.max_depth();
    st.pieces = pieces.size();
    st.sign_evaluations = evals;
    st.exact_fallbacks = fallbacks;
    st.seconds_split = std::chrono::duration<double>(t1 - t0).count();
    st.seconds_assemble = std::chrono::duration<double>(t2 - t1).count();
    st.seconds_coordinates = std::chrono::duration<double>(t3 - t2).count();
    st.seconds_total = std::chrono::duration<double>(t3 - t0).count();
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

  template <class F>
  static void run_threads(int threads, F&& f) {
    if (threads <= 1) {
      f();
      return;
    }
    std::vector<std::thread> pool;
    std::exception_ptr error;
    std::mutex m;
    for (int i = 0; i < threads; ++i)
      pool.emplace_back([&]() {
        try {
          f();
        } catch (...) {
          std::lock_guard<std::mutex> lock(m);
          if (!error) error = std::current_exception();
        }
      });
    for (auto& t : pool) t.join();
    if (error) std::rethrow_exception(error);
  }

  template <class F>
  // f(i) for i in [0, n), in blocks handed out to the threads.
  static void parallel_for(int threads, std::size_t n, F&& f) {
    const std::size_t block = std::max<std::size_t>(1, std::min<std::size_t>(1024, n / (16 * static_cast<std::size_t>(threads)) + 1));
    std::atomic<std::size_t> next{0};
    run_threads(threads, [&]() {
      for (std::size_t lo; (lo = next.fetch_add(block)) < n;)
        for (std::size_t i = lo, hi = std::min(n, lo + block); i < hi; ++i) f(i);
    });
  }

  // Non-uniform trees: a large leaf's piece gets the vertices that smaller
  // neighbours put on its boundary (their rays), so that no T-junction
  // remains. Exact coordinates decide which side a vertex lies on.
  void insert_t_junction_vertices(const Tree& tree, std::uint32_t n_in, int threads, const std::vector<V<Path>>& fresh,
                                  const std::vector<RVec3>& q, std::vector<PieceRef>& pieces,
                                  std::vector<std::uint32_t>& refs) {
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
