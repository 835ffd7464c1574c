#include "tetratree/remesh/cross_check.h"

#include <algorithm>
#include <map>
#include <sstream>

#include "tetratree/tree/locate.h"
#include "tetratree/verify/verify.h"

namespace tetratree {

const char* const kLocationClassNames[4] = {"inside", "face", "ray", "apex"};

int location_class(Location l) {
  switch (l) {
    case Location::on_face: return 1;
    case Location::on_ray: return 2;
    case Location::apex: return 3;
    default: return 0;
  }
}

std::size_t CrossCheckReport::total_point_disagreements() const {
  std::size_t n = 0;
  for (auto x : point_disagreements) n += x;
  return n;
}

namespace {

std::map<std::pair<std::uint32_t, NodeKey>, std::int32_t> pair_codes(const Model& r) {
  std::map<std::pair<std::uint32_t, NodeKey>, std::int32_t> m;
  for (std::size_t i = 0; i < r.triangles.size(); ++i) m[{r.source[i], r.node[i]}] = r.kase[i];
  return m;
}

}  // namespace

CrossCheckReport cross_check(const Mesh& mesh, const RemeshOptions& options) {
  CrossCheckReport rep;
  RemeshOptions o = options;
  o.coordinates = true;
  o.exact_coordinates = true;
  o.arithmetic = Arithmetic::filtered;
  const Model exact = remesh(mesh, o);
  o.arithmetic = Arithmetic::fast;
  const Model fast = remesh(mesh, o);
  rep.exact_stats = exact.stats;
  rep.fast_stats = fast.stats;
  rep.exact_triangles = exact.stats.final_triangles;
  rep.exact_points = exact.stats.final_points;
  rep.fast_triangles = fast.stats.final_triangles;
  rep.fast_points = fast.stats.final_points;

  // Point location of every input vertex, in the exact model's tree: CGAL's
  // exact kernel (verify.h oracle) against the fast classifier.
  const auto oracle = oracle_locations(exact.tree, mesh.points);
  for (std::size_t v = 0; v < mesh.points.size(); ++v) {
    const auto& e = oracle[v];
    const auto f = leaf_locations_fast(exact.tree, mesh.points[v], options.epsilon);
    int cls = 0;
    for (const auto& l : e) cls = std::max(cls, location_class(l.second.where));
    ++rep.points[cls];
    bool same = e.size() == f.size();
    for (std::size_t i = 0; same && i < e.size(); ++i)
      same = e[i].first == f[i].leaf && e[i].second.where == f[i].where.where && e[i].second.index == f[i].where.index;
    if (!same) ++rep.point_disagreements[cls];
  }

  // (triangle, leaf) pairs and their cases: the oracle's against the fast
  // model's (and, as a check of the engine, the exact model's).
  std::map<std::pair<std::uint32_t, NodeKey>, std::int32_t> po;
  const auto oracle_pieces = oracle_pairs(exact.tree, mesh);
  for (std::uint32_t t = 0; t < oracle_pieces.size(); ++t)
    for (const OraclePair& p : oracle_pieces[t]) po[{t, p.leaf}] = static_cast<std::int32_t>(p.code);
  const auto pe = pair_codes(exact), pf = pair_codes(fast);
  rep.pairs = po.size();
  std::map<std::uint32_t, std::pair<std::size_t, std::size_t>> pieces;  // per triangle: oracle, fast
  for (const auto& [k, code] : po) {
    ++pieces[k.first].first;
    auto it = pf.find(k);
    if (it == pf.end()) ++rep.missing_in_fast;
    else if (it->second != code) ++rep.case_disagreements;
  }
  for (const auto& [k, code] : pf) {
    ++pieces[k.first].second;
    if (!po.count(k)) ++rep.extra_in_fast;
  }
  for (const auto& [t, n] : pieces) rep.piece_count_disagreements += n.first != n.second;
  for (const auto& [k, code] : po) {
    auto it = pe.find(k);
    rep.exact_pair_disagreements += it == pe.end() || it->second != code;
  }
  for (const auto& [k, code] : pe) rep.exact_pair_disagreements += !po.count(k);

  VerifyOptions vo;
  vo.threads = options.threads;
  rep.fast_verify = verify(fast, mesh, vo);  // its rounded points, read exactly
  rep.exact_verify = verify(exact, mesh, vo);
  return rep;
}

std::string CrossCheckReport::text() const {
  std::ostringstream s;
  s << "cross-check: fast vs exact\n";
  s << "  exact model: " << exact_triangles << " triangles / " << exact_points << " points; fast: " << fast_triangles
    << " triangles / " << fast_points << " points\n";
  s << "  point location (input vertices):";
  for (int c = 0; c < 4; ++c) s << " " << kLocationClassNames[c] << " " << point_disagreements[c] << "/" << points[c];
  s << " wrong\n";
  s << "  (triangle, leaf) pairs: " << pairs << " exact; " << case_disagreements << " with another case, "
    << missing_in_fast << " missing in fast, " << extra_in_fast << " extra in fast (reference: CGAL's exact kernel)\n";
  s << "  exact model's pairs and cases vs the reference: " << exact_pair_disagreements << " disagreement(s)\n";
  s << "  input triangles with a different number of pieces: " << piece_count_disagreements << "\n";
  s << "  fast output, verified exactly:";
  for (const auto& c : fast_verify.checks) s << " " << c.name << "=" << c.failures;
  s << "\n  exact output, verified: " << (exact_verify.ok() ? "all properties hold" : "VIOLATIONS") << "\n";
  return s.str();
}


}  // namespace tetratree
