#include "tetratree/remesh/cross_check.h"

#include <algorithm>
#include <map>
#include <sstream>

#include "tetratree/tree/locate.h"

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

  // Point location of every input vertex, in the exact model's tree.
  for (const Vec3& p : mesh.points) {
    auto e = leaf_locations(exact.tree, p);
    auto f = leaf_locations_fast(exact.tree, p, options.epsilon);
    int cls = 0;
    for (const auto& l : e) cls = std::max(cls, location_class(l.where.where));
    ++rep.points[cls];
    bool same = e.size() == f.size();
    for (std::size_t i = 0; same && i < e.size(); ++i)
      same = e[i].leaf == f[i].leaf && e[i].where.where == f[i].where.where && e[i].where.index == f[i].where.index;
    if (!same) ++rep.point_disagreements[cls];
  }

  // Pairs and their cases.
  const auto pe = pair_codes(exact), pf = pair_codes(fast);
  rep.pairs = pe.size();
  std::map<std::uint32_t, std::pair<std::size_t, std::size_t>> pieces;  // per triangle: exact, fast
  for (const auto& [k, code] : pe) {
    ++pieces[k.first].first;
    auto it = pf.find(k);
    if (it == pf.end()) ++rep.missing_in_fast;
    else if (it->second != code) ++rep.case_disagreements;
  }
  for (const auto& [k, code] : pf) {
    ++pieces[k.first].second;
    if (!pe.count(k)) ++rep.extra_in_fast;
  }
  for (const auto& [t, n] : pieces) rep.piece_count_disagreements += n.first != n.second;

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
    << missing_in_fast << " missing in fast, " << extra_in_fast << " extra in fast\n";
  s << "  input triangles with a different number of pieces: " << piece_count_disagreements << "\n";
  s << "  fast output, verified exactly:";
  for (const auto& c : fast_verify.checks) s << " " << c.name << "=" << c.failures;
  s << "\n  exact output, verified: " << (exact_verify.ok() ? "all properties hold" : "VIOLATIONS") << "\n";
  return s.str();
}


}  // namespace tetratree
