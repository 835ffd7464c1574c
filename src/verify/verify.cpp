#include "tetratree/verify/verify.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>
#include <unordered_map>
#include <unordered_set>

#include "tetratree/cases/cases.h"
#include "tetratree/mesh/topology.h"
#include "tetratree/numbers/vec.h"

namespace tetratree {

bool VerifyReport::ok() const {
  for (const auto& c : checks)
    if (c.failures) return false;
  return true;
}

std::size_t VerifyReport::failures(const std::string& check) const {
  for (const auto& c : checks)
    if (c.name == check) return c.failures;
  return 0;
}

std::string VerifyReport::text() const {
  std::ostringstream s;
  s << "verified " << triangles << " triangles, " << vertices << " vertices"
    << (from_doubles ? " (double coordinates, read exactly)" : " (exact coordinates)") << "\n";
  for (const auto& c : checks) {
    s << (c.failures ? "FAIL " : "ok   ") << c.name;
    if (c.failures) s << ": " << c.failures << " violation(s)";
    s << "\n";
    for (const auto& e : c.examples) s << "       " << e << "\n";
  }
  if (from_doubles)
    s << "rounding: " << rounded_outside_triangles << " triangle(s) leave their cone, max distance "
      << max_outside_distance << "\n";
  s << (ok() ? "all properties hold" : "some properties do not hold") << "\n";
  return s.str();
}

namespace {

using R = Rational;
using vec::cross;
using vec::dot;
using vec::is_zero;
using vec::sub;

std::uint64_t ekey(std::uint32_t a, std::uint32_t b) { return (static_cast<std::uint64_t>(a) << 32) | b; }
std::uint64_t ukey(std::uint32_t a, std::uint32_t b) { return a < b ? ekey(a, b) : ekey(b, a); }

class Checker {
 public:
  Checker(VerifyReport& r, const std::string& name) : c_(&r.checks.emplace_back()) { c_->name = name; }
  template <class... A>
  void fail(const A&... parts) {
    if (c_->failures++ < 5) {
      std::ostringstream s;
      (s << ... << parts);
      c_->examples.push_back(s.str());
    }
  }
  std::size_t failures() const { return c_->failures; }

 private:
  VerifyCheck* c_;
};

// An input triangle projected on its dominant plane: exact 2D orientations
// with the sign of the triangle's own orientation.
struct Frame {
  int u = 0, v = 1;
  int sign = 0;  // orientation of the triangle in (u, v)
  RVec3 a, b, c, n;
  R orient(const RVec3& p, const RVec3& q, const RVec3& r) const {
    return (q[u] - p[u]) * (r[v] - p[v]) - (q[v] - p[v]) * (r[u] - p[u]);
  }
};

Frame make_frame(const RVec3& a, const RVec3& b, const RVec3& c) {
  Frame f;
  f.a = a, f.b = b, f.c = c;
  f.n = cross(sub(b, a), sub(c, a));
  int k = 0;
  for (int i = 1; i < 3; ++i)
    if (CGAL::abs(f.n[i]) > CGAL::abs(f.n[k])) k = i;
  f.u = (k + 1) % 3;
  f.v = (k + 2) % 3;
  f.sign = CGAL::sign(f.orient(a, b, c));
  return f;
}

}  // namespace

VerifyReport verify_model(const ModelView& m, const Tree& tree, const Mesh& in, bool from_doubles) {
  VerifyReport rep;
  rep.from_doubles = from_doubles;
  const auto& P = *m.points;
  const auto& F = *m.triangles;
  rep.triangles = F.size();
  rep.vertices = P.size();
  const std::size_t n_in = in.points.size();
  const RVec3 O = to_rational(tree.apex());

  // --- structure -----------------------------------------------------------
  Checker structure(rep, "structure");
  bool fatal = false;
  if (m.node->size() != F.size() || m.source->size() != F.size() || (m.kase && m.kase->size() != F.size())) {
    structure.fail("per-face properties do not match the triangle count");
    fatal = true;
  }
  if (P.size() < n_in) {
    structure.fail("the model has ", P.size(), " vertices, fewer than the input's ", n_in);
    fatal = true;
  } else {
    for (std::size_t i = 0; i < n_in; ++i)
      if (!(P[i] == to_rational(in.points[i]))) structure.fail("input vertex ", i, " was moved");
  }
  std::vector<char> in_degenerate(in.triangles.size(), 0);
  std::vector<RVec3> IP(n_in);
  for (std::size_t i = 0; i < n_in; ++i) IP[i] = to_rational(in.points[i]);
  for (std::size_t t = 0; t < in.triangles.size(); ++t) {
    const Tri& T = in.triangles[t];
    in_degenerate[t] = zero_area(in.points[T[0]], in.points[T[1]], in.points[T[2]]);
  }
  for (std::size_t f = 0; f < F.size() && !fatal; ++f) {
    const Tri& t = F[f];
    if (t[0] >= P.size() || t[1] >= P.size() || t[2] >= P.size()) {
      structure.fail("triangle ", f, " has a vertex index out of range");
      fatal = true;
      break;
    }
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) structure.fail("triangle ", f, " repeats a vertex");
    if ((*m.source)[f] >= in.triangles.size()) {
      structure.fail("triangle ", f, " has source ", (*m.source)[f], " out of range");
      fatal = true;
      break;
    }
    if (in_degenerate[(*m.source)[f]]) structure.fail("triangle ", f, " comes from a zero-area input triangle");
    if (!tree.is_leaf((*m.node)[f])) {
      structure.fail("triangle ", f, " is assigned to node ", (*m.node)[f], ", not a leaf of the tree");
      fatal = true;
      break;
    }
    if (m.kase && !is_case_code((*m.kase)[f])) structure.fail("triangle ", f, " has an unknown case code ", (*m.kase)[f]);
  }
  if (fatal) {
    for (const char* name : {"in_cone", "tiling", "non_degenerate", "conforming", "minimal", "tie_break"}) {
      Checker c(rep, name);
      c.fail("not checked: the model's structure is broken");
    }
    return rep;
  }

  std::unordered_map<NodeKey, Cone> cones;
  auto cone_of = [&](NodeKey k) -> const Cone& {
    auto it = cones.find(k);
    if (it == cones.end()) it = cones.emplace(k, tree.cone(k)).first;
    return it->second;
  };
  std::vector<RVec3> Q(P.size());  // P − O
  for (std::size_t i = 0; i < P.size(); ++i) Q[i] = sub(P[i], O);

  // --- (1) in cone --------------------------------------------------------
  {
    Checker c(rep, "in_cone");
    std::set<std::pair<std::uint32_t, NodeKey>> checked, outside;
    for (std::size_t f = 0; f < F.size(); ++f) {
      const NodeKey leaf = (*m.node)[f];
      const Cone& L = cone_of(leaf);
      bool out = false;
      for (int k = 0; k < 3; ++k) {
        // Each (vertex, leaf) pair is checked once.
        if (!checked.insert({F[f][k], leaf}).second) {
          out = out || outside.count({F[f][k], leaf});
          continue;
        }
        for (int i = 0; i < 3; ++i) {
          const R d = dot(Q[F[f][k]], L.plane[i]);
          if (CGAL::sign(d) < 0) {
            out = true;
            const IVec3& g = L.plane[i];
            const double len = std::sqrt(static_cast<double>(g[0]) * g[0] + static_cast<double>(g[1]) * g[1] +
                                         static_cast<double>(g[2]) * g[2]);
            rep.max_outside_distance = std::max(rep.max_outside_distance, -CGAL::to_double(d) / len);
            outside.insert({F[f][k], leaf});
          }
        }
      }
      if (out) {
        ++rep.rounded_outside_triangles;
        c.fail("triangle ", f, " leaves the cone of leaf ", key_to_string((*m.node)[f]));
      }
    }
  }

  // --- (3) non-degenerate -------------------------------------------------
  {
    Checker c(rep, "non_degenerate");
    for (std::size_t f = 0; f < F.size(); ++f)
      if (is_zero(cross(sub(P[F[f][1]], P[F[f][0]]), sub(P[F[f][2]], P[F[f][0]]))))
        c.fail("triangle ", f, " (", F[f][0], ", ", F[f][1], ", ", F[f][2], ") has zero area");
  }

  // --- (2) tiling, per input triangle -------------------------------------
  std::vector<std::vector<std::uint32_t>> by_source(in.triangles.size());
  for (std::uint32_t f = 0; f < F.size(); ++f) by_source[(*m.source)[f]].push_back(f);
  std::unordered_map<std::uint64_t, std::uint32_t> input_edge_valence;
  for (std::size_t t = 0; t < in.triangles.size(); ++t)
    if (!in_degenerate[t])
      for (int k = 0; k < 3; ++k) ++input_edge_valence[ukey(in.triangles[t][k], in.triangles[t][(k + 1) % 3])];
  std::unordered_map<std::uint64_t, std::uint32_t> expected_valence;  // output edges on input edges
  std::vector<Frame> frames(in.triangles.size());
  {
    Checker c(rep, "tiling");
    for (std::size_t s = 0; s < in.triangles.size(); ++s) {
      if (in_degenerate[s]) continue;
      const Tri& T = in.triangles[s];
      const Frame fr = make_frame(IP[T[0]], IP[T[1]], IP[T[2]]);
      frames[s] = fr;
      const auto& faces = by_source[s];
      if (faces.empty()) {
        c.fail("input triangle ", s, " has no output triangle (a gap)");
        continue;
      }
      const RVec3* corner[3] = {&fr.a, &fr.b, &fr.c};
      bool outside = false;
      R area(0);
      std::unordered_map<std::uint64_t, int> directed;
      std::unordered_set<std::uint32_t> seen;
      for (std::uint32_t f : faces) {
        for (int k = 0; k < 3; ++k) {
          ++directed[ekey(F[f][k], F[f][(k + 1) % 3])];
          const std::uint32_t v = F[f][k];
          if (v == T[0] || v == T[1] || v == T[2] || !seen.insert(v).second) continue;
          const RVec3& p = P[v];
          if (CGAL::sign(dot(fr.n, sub(p, fr.a))) != 0) outside = true;
          for (int e = 0; e < 3; ++e)
            if (CGAL::sign(fr.orient(*corner[e], *corner[(e + 1) % 3], p)) == -fr.sign) outside = true;
        }
        const R o = fr.orient(P[F[f][0]], P[F[f][1]], P[F[f][2]]);
        if (CGAL::sign(o) != fr.sign) c.fail("triangle ", f, " is flipped with respect to input triangle ", s);
        area += o;
      }
      if (outside) c.fail("a triangle of input triangle ", s, " leaves it (off its plane or outside its edges)");
      if (area != fr.orient(fr.a, fr.b, fr.c))
        c.fail("the triangles of input triangle ", s, " do not sum to its area (gap or overlap)");
      for (const auto& [key, count] : directed) {
        const std::uint32_t a = static_cast<std::uint32_t>(key >> 32), b = static_cast<std::uint32_t>(key);
        if (count > 1) c.fail("edge ", a, "-", b, " is used twice in input triangle ", s, " (overlap)");
        if (directed.count(ekey(b, a))) continue;
        // Unmatched: must lie on an edge of T.
        int on = -1;
        for (int e = 0; e < 3 && on < 0; ++e)
          if (CGAL::sign(fr.orient(*corner[e], *corner[(e + 1) % 3], P[a])) == 0 &&
              CGAL::sign(fr.orient(*corner[e], *corner[(e + 1) % 3], P[b])) == 0)
            on = e;
        if (on < 0) {
          c.fail("edge ", a, "-", b, " inside input triangle ", s, " has no twin (a T-junction or a gap)");
        } else {
          expected_valence[ukey(a, b)] = input_edge_valence[ukey(T[on], T[(on + 1) % 3])];
        }
      }
    }
  }

  // --- (4) conforming -----------------------------------------------------
  {
    Checker c(rep, "conforming");
    std::vector<std::vector<std::uint32_t>> used_by(P.size());  // sources using each vertex
    for (std::uint32_t f = 0; f < F.size(); ++f)
      for (int k = 0; k < 3; ++k) used_by[F[f][k]].push_back((*m.source)[f]);
    std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> triangles_of_edge;
    for (std::uint32_t t = 0; t < in.triangles.size(); ++t)
      if (!in_degenerate[t])
        for (int k = 0; k < 3; ++k) triangles_of_edge[ukey(in.triangles[t][k], in.triangles[t][(k + 1) % 3])].push_back(t);
    // Support of each new vertex, and duplicates within a support.
    std::map<std::pair<std::uint64_t, int>, std::vector<std::uint32_t>> by_support;
    for (std::uint32_t v = static_cast<std::uint32_t>(n_in); v < P.size(); ++v) {
      auto& users = used_by[v];
      std::sort(users.begin(), users.end());
      users.erase(std::unique(users.begin(), users.end()), users.end());
      if (users.empty()) {
        c.fail("new vertex ", v, " is used by no triangle");
        continue;
      }
      const std::uint32_t s = users[0];
      const Tri& T = in.triangles[s];
      const Frame& fr = frames[s];
      const RVec3* corner[3] = {&fr.a, &fr.b, &fr.c};
      int zeros = 0, edge = -1;
      for (int e = 0; e < 3; ++e)
        if (CGAL::sign(fr.orient(*corner[e], *corner[(e + 1) % 3], P[v])) == 0) ++zeros, edge = e;
      if (zeros >= 2) {
        c.fail("new vertex ", v, " coincides with a vertex of input triangle ", s);
        continue;
      }
      if (zeros == 0) {
        if (users.size() != 1) c.fail("new vertex ", v, " inside input triangle ", s, " is used by other input triangles");
        by_support[{s, 0}].push_back(v);
        continue;
      }
      const std::uint64_t ek = ukey(T[edge], T[(edge + 1) % 3]);
      by_support[{ek, 1}].push_back(v);
      const auto& around = triangles_of_edge[ek];
      for (std::uint32_t u : users)
        if (std::find(around.begin(), around.end(), u) == around.end())
          c.fail("new vertex ", v, " on input edge ", T[edge], "-", T[(edge + 1) % 3], " is used by input triangle ", u,
                 " which does not have that edge");
      for (std::uint32_t t : around)
        if (!std::binary_search(users.begin(), users.end(), t))
          c.fail("new vertex ", v, " on input edge ", T[edge], "-", T[(edge + 1) % 3], " is missing from input triangle ", t,
                 " (a T-junction across the edge)");
    }
    for (auto& [sup, list] : by_support) {
      std::sort(list.begin(), list.end(), [&](std::uint32_t a, std::uint32_t b) { return P[a] < P[b]; });
      for (std::size_t i = 1; i < list.size(); ++i)
        if (P[list[i]] == P[list[i - 1]]) c.fail("new vertices ", list[i - 1], " and ", list[i], " coincide (duplicate)");
    }
    // Output edge valence.
    std::unordered_map<std::uint64_t, std::uint32_t> valence;
    for (const Tri& t : F)
      for (int k = 0; k < 3; ++k) ++valence[ukey(t[k], t[(k + 1) % 3])];
    for (const auto& [key, count] : valence) {
      auto it = expected_valence.find(key);
      const std::uint32_t want = it == expected_valence.end() ? 2u : it->second;
      if (count != want)
        c.fail("output edge ", key >> 32, "-", static_cast<std::uint32_t>(key), " has ", count, " triangle(s), expected ", want);
    }
    // Topology against the input without its zero-area triangles.
    std::vector<Tri> kept;
    for (std::size_t t = 0; t < in.triangles.size(); ++t)
      if (!in_degenerate[t]) kept.push_back(in.triangles[t]);
    std::vector<Vec3> approx(P.size());
    for (std::size_t i = 0; i < P.size(); ++i) approx[i] = {CGAL::to_double(P[i][0]), CGAL::to_double(P[i][1]), CGAL::to_double(P[i][2])};
    const Topology a = topology(in.points, kept), b = topology(approx, F);
    if (a.euler != b.euler) c.fail("Euler characteristic changed: ", a.euler, " -> ", b.euler);
    if (a.boundary_loops != b.boundary_loops) c.fail("boundary loops changed: ", a.boundary_loops, " -> ", b.boundary_loops);
    if (a.components != b.components) c.fail("components changed: ", a.components, " -> ", b.components);
    if (a.manifold() != b.manifold()) c.fail("manifoldness changed");
    if (a.oriented() != b.oriented()) c.fail("orientation consistency changed");
  }

  // --- (5) minimal and (6) tie-break, per (input triangle, leaf) piece ------
  {
    Checker minimal(rep, "minimal");
    Checker tie(rep, "tie_break");
    std::map<std::pair<std::uint32_t, NodeKey>, std::vector<std::uint32_t>> groups;
    for (std::uint32_t f = 0; f < F.size(); ++f) groups[{(*m.source)[f], (*m.node)[f]}].push_back(f);
    std::vector<char> corner_somewhere(P.size(), 0);
    for (const auto& [gk, faces] : groups) {
      const auto [s, leaf] = gk;
      std::unordered_map<std::uint64_t, int> directed;
      std::unordered_set<std::uint32_t> verts;
      for (std::uint32_t f : faces)
        for (int k = 0; k < 3; ++k) {
          ++directed[ekey(F[f][k], F[f][(k + 1) % 3])];
          verts.insert(F[f][k]);
        }
      std::unordered_map<std::uint32_t, std::uint32_t> next;
      bool branching = false;
      for (const auto& [key, count] : directed) {
        const std::uint32_t a = static_cast<std::uint32_t>(key >> 32), b = static_cast<std::uint32_t>(key);
        if (directed.count(ekey(b, a))) continue;
        if (next.count(a)) branching = true;
        next[a] = b;
      }
      // One boundary cycle through every vertex of the piece.
      std::size_t len = 0;
      bool cycle = !next.empty() && !branching;
      if (cycle) {
        std::uint32_t x = next.begin()->first;
        const std::uint32_t start = x;
        do {
          auto it = next.find(x);
          if (it == next.end()) {
            cycle = false;
            break;
          }
          x = it->second;
          ++len;
        } while (x != start && len <= next.size());
        cycle = cycle && x == start && len == next.size();
      }
      if (!cycle || len != verts.size()) {
        minimal.fail("piece (input triangle ", s, ", leaf ", key_to_string(leaf), ") is not one polygon with all its vertices on its boundary");
      } else if (faces.size() != len - 2) {
        minimal.fail("piece (input triangle ", s, ", leaf ", key_to_string(leaf), ") has ", len, " vertices but ", faces.size(),
                     " triangles (expected ", len - 2, ")");
      }
      if (cycle) {
        for (const auto& [a, b] : next) {
          const std::uint32_t c2 = next.count(b) ? next.at(b) : b;
          if (!is_zero(cross(sub(P[b], P[a]), sub(P[c2], P[b])))) corner_somewhere[b] = 1;
        }
      }
      if (m.kase) {
        const Tri& T = in.triangles[s];
        const bool whole = faces.size() == 1 && verts.count(T[0]) && verts.count(T[1]) && verts.count(T[2]);
        const int code = (*m.kase)[faces[0]];
        for (std::uint32_t f : faces)
          if ((*m.kase)[f] != code) minimal.fail("piece (input triangle ", s, ", leaf ", key_to_string(leaf), ") mixes case codes");
        if (whole != (code == static_cast<int>(Case::whole)))
          minimal.fail("piece (input triangle ", s, ", leaf ", key_to_string(leaf), ") has case ", code,
                       whole ? " but is the whole input triangle" : " (whole) but is not the whole input triangle");
      }
      const Cone& L = cone_of(leaf);
      for (int i = 0; i < 3; ++i) {
        bool in_plane = true;
        for (std::uint32_t v : verts)
          if (CGAL::sign(dot(Q[v], L.plane[i])) != 0) {
            in_plane = false;
            break;
          }
        if (in_plane && !lex_positive(L.plane[i]))
          tie.fail("piece (input triangle ", s, ", leaf ", key_to_string(leaf), ") lies in a face plane of its leaf but the inward normal (",
                   L.plane[i][0], ", ", L.plane[i][1], ", ", L.plane[i][2], ") is not lexicographically positive");
      }
    }
    for (std::size_t v = n_in; v < P.size(); ++v)
      if (!corner_somewhere[v]) minimal.fail("new vertex ", v, " is a corner of no piece (a Steiner point)");
  }
  return rep;
}

VerifyReport verify(const Model& model, const Mesh& input) {
  Model m = model;
  if (m.exact_points.size() != m.vertex_count()) build_exact_points(m, input);
  ModelView v{&m.exact_points, &m.triangles, &m.node, &m.source, &m.kase};
  return verify_model(v, m.tree, input, m.approximate);
}

}  // namespace tetratree
