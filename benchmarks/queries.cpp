// The query benchmark (scripts/benchmark.sh, section "queries"): exact point
// in solid and rays on tetratree's model against what users use today.
//
//   tetratree_query_bench MESH [--settings d3,d4,a32] [--points N] [--sample S]
//                         [--rays R] [--epeck N] [--threads T] [--reps K]
//
// Query points: N uniform random points in the bounding box (grown by 5%),
// plus limit points: mesh vertices, edge midpoints (rounded), points exactly
// on tree rays and faces (dyadic offsets from the apex), the apex, triangle
// centroids (rounded). Tools: tetratree (each tree setting: d<D> uniform depth
// D, a<N> adaptive with N triangles per leaf, max depth 8), CGAL
// Side_of_triangle_mesh on an AABB tree with Epick and (on the first --epeck
// points) Epeck. Rays: R random rays plus rays from the apex and through
// vertices; tetratree all hits and first hit, CGAL AABB_tree (Epick)
// all_intersections and first_intersection, Embree 3 rtcIntersect1 (first hit,
// float). Agreement: with an exact Epeck brute force on a sample (S points of
// each kind; all triangles tested), and between tools on every query.
// Each timing is the best of K repetitions (default 3: the machine is shared).
// Output: one "key: value" block per measurement (parsed by the script).
#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <CGAL/Surface_mesh.h>

#include <chrono>
#include <iomanip>
#include <iostream>
#include <random>
#include <set>
#include <sstream>

#include "../tests/query/brute_force.h"
#include "tetratree/io/mesh_io.h"
#include "tetratree/query/rays.h"
#include "tetratree/query/solid.h"
#include "tetratree/remesh/remesh.h"
#if __has_include(<embree3/rtcore.h>) && defined(TETRATREE_WITH_EMBREE)
#include <embree3/rtcore.h>
#define HAVE_EMBREE 1
#endif

using namespace tetratree;
using Clock = std::chrono::steady_clock;
static double secs(Clock::time_point a) { return std::chrono::duration<double>(Clock::now() - a).count(); }
static int g_reps = 3;
// The least time of g_reps runs of f.
template <class F>
static double best_of(F f) {
  double best = HUGE_VAL;
  for (int r = 0; r < g_reps; ++r) {
    const auto t0 = Clock::now();
    f();
    best = std::min(best, secs(t0));
  }
  return best;
}

template <class K>
struct CgalSolid {
  using Point = typename K::Point_3;
  using SM = CGAL::Surface_mesh<Point>;
  SM sm;
  std::unique_ptr<CGAL::Side_of_triangle_mesh<SM, K>> side;
  double build = 0;
  explicit CgalSolid(const Mesh& m) {
    const auto t0 = Clock::now();
    std::vector<typename SM::Vertex_index> v;
    for (const Vec3& p : m.points) v.push_back(sm.add_vertex(Point(p[0], p[1], p[2])));
    for (const Tri& t : m.triangles) sm.add_face(v[t[0]], v[t[1]], v[t[2]]);
    side = std::make_unique<CGAL::Side_of_triangle_mesh<SM, K>>(sm);
    (*side)(Point(m.points[0][0], m.points[0][1], m.points[0][2]));  // builds the AABB tree
    build = secs(t0);
  }
  Side operator()(const Vec3& p) const {
    const auto b = (*side)(Point(p[0], p[1], p[2]));
    return b == CGAL::ON_BOUNDED_SIDE ? Side::inside : b == CGAL::ON_BOUNDARY ? Side::on_surface : Side::outside;
  }
};

struct Args {
  std::string mesh, settings = "d3,d4,a32";
  std::size_t points = 1000000, sample = 300, rays = 100000, epeck = 100000;
  int threads = 1;
};

int main(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string s = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) throw std::runtime_error("missing value for " + s);
      return argv[++i];
    };
    if (s == "--settings") a.settings = next();
    else if (s == "--points") a.points = std::stoul(next());
    else if (s == "--sample") a.sample = std::stoul(next());
    else if (s == "--rays") a.rays = std::stoul(next());
    else if (s == "--epeck") a.epeck = std::stoul(next());
    else if (s == "--threads") a.threads = std::stoi(next());
    else if (s == "--reps") g_reps = std::max(1, std::stoi(next()));
    else a.mesh = s;
  }
  const Mesh mesh = read_mesh(a.mesh);
  const auto box = bounding_box(mesh);
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(-0.05, 1.05);
  // --- query points -----------------------------------------------------------
  std::vector<Vec3> pts;
  std::vector<std::string> kind;
  auto add = [&](const Vec3& p, const char* k) {
    pts.push_back(p);
    kind.push_back(k);
  };
  for (std::size_t i = 0; i < a.points; ++i) {
    Vec3 p;
    for (int k = 0; k < 3; ++k) p[k] = box[0][k] + u(rng) * (box[1][k] - box[0][k]);
    add(p, "random");
  }
  const std::size_t nlimit = std::max<std::size_t>(1000, a.points / 20);
  TreeOptions base;
  const Vec3 apex = compute_apex(mesh, base);
  const Tree probe = Tree::uniform(RootKind::cube, apex, 4);
  const auto leaves = probe.leaves();
  const double scale = std::max({box[1][0] - box[0][0], box[1][1] - box[0][1], box[1][2] - box[0][2]});
  for (std::size_t i = 0; i < nlimit; ++i) {
    const Tri& t = mesh.triangles[rng() % mesh.triangles.size()];
    const Vec3 &p = mesh.points[t[0]], &q = mesh.points[t[1]], &r = mesh.points[t[2]];
    add(p, "vertex");
    add({0.5 * (p[0] + q[0]), 0.5 * (p[1] + q[1]), 0.5 * (p[2] + q[2])}, "edge_midpoint");
    add({(p[0] + q[0] + r[0]) / 3, (p[1] + q[1] + r[1]) / 3, (p[2] + q[2] + r[2]) / 3}, "centroid");
    const Cone c = probe.cone(leaves[rng() % leaves.size()]);
    const double s = std::ldexp(scale, -static_cast<int>(1 + rng() % 4)) * static_cast<double>(1 + rng() % 7);
    const Vec3& ray = c.ray[rng() % 3];
    add({apex[0] + s * ray[0], apex[1] + s * ray[1], apex[2] + s * ray[2]}, "on_ray");
    add({apex[0] + s * (c.ray[0][0] + c.ray[1][0]), apex[1] + s * (c.ray[0][1] + c.ray[1][1]),
         apex[2] + s * (c.ray[0][2] + c.ray[1][2])},
        "on_face");
  }
  add(apex, "apex");
  std::cout << "mesh: " << a.mesh << "\ntriangles: " << mesh.triangles.size() << "\npoints_random: " << a.points
            << "\npoints_limit: " << pts.size() - a.points << "\n";
  // --- exact reference on a sample ----------------------------------------------
  std::vector<std::size_t> sample;
  {
    std::map<std::string, std::size_t> per;
    for (std::size_t i = 0; i < pts.size(); ++i)
      if (per[kind[i]]++ < a.sample) sample.push_back(i);
  }
  const auto tb = Clock::now();
  std::vector<Side> ref;
  {
    const test::BruteForce bf(mesh);
    for (std::size_t i : sample) ref.push_back(bf.side(to_rational(pts[i])));
  }
  std::cout << "brute_force_sample: " << sample.size() << "\nbrute_force_seconds: " << secs(tb) << "\n";
  auto report_agreement = [&](const std::string& tool, const std::vector<Side>& s, std::size_t n) {
    std::map<std::string, std::size_t> bad;
    std::size_t checked = 0, total_bad = 0;
    for (std::size_t j = 0; j < sample.size(); ++j) {
      if (sample[j] >= n) continue;
      ++checked;
      if (s[sample[j]] != ref[j]) ++bad[kind[sample[j]]], ++total_bad;
    }
    std::cout << "agreement " << tool << ": " << checked - total_bad << "/" << checked;
    for (const auto& [k, c] : bad) std::cout << " " << k << "=" << c;
    std::cout << "\n";
  };
  // --- CGAL Side_of_triangle_mesh -----------------------------------------------------
  std::vector<Side> epick(pts.size());
  {
    CgalSolid<CGAL::Epick> cg(mesh);
    const double sr = best_of([&] {
      for (std::size_t i = 0; i < a.points; ++i) epick[i] = cg(pts[i]);
    });
    const double sl = best_of([&] {
      for (std::size_t i = a.points; i < pts.size(); ++i) epick[i] = cg(pts[i]);
    });
    std::cout << "tool: cgal_side_epick\nbuild_seconds: " << cg.build << "\nquery_seconds: " << sr + sl
              << "\nqueries_per_second: " << pts.size() / (sr + sl) << "\nrandom_per_second: " << a.points / sr
              << "\nlimit_per_second: " << (pts.size() - a.points) / sl << "\n";
    report_agreement("cgal_side_epick", epick, pts.size());
  }
  if (a.epeck > 0) {
    CgalSolid<CGAL::Epeck> cg(mesh);
    std::vector<Side> ep(pts.size());
    // The first a.epeck random points and every limit point.
    std::vector<std::size_t> idx;
    for (std::size_t i = 0; i < pts.size(); ++i)
      if (i < a.epeck || i >= a.points) idx.push_back(i);
    const auto t0 = Clock::now();
    for (std::size_t i : idx) ep[i] = cg(pts[i]);
    const double s = secs(t0);
    std::cout << "tool: cgal_side_epeck\nbuild_seconds: " << cg.build << "\nqueries: " << idx.size() << "\nquery_seconds: " << s
              << "\nqueries_per_second: " << idx.size() / s << "\n";
    std::map<std::string, std::size_t> bad;
    std::size_t checked = 0, nb = 0;
    for (std::size_t j = 0; j < sample.size(); ++j)
      if (sample[j] < a.epeck || sample[j] >= a.points) {
        ++checked;
        if (ep[sample[j]] != ref[j]) ++bad[kind[sample[j]]], ++nb;
      }
    std::cout << "agreement cgal_side_epeck: " << checked - nb << "/" << checked;
    for (const auto& [k, c] : bad) std::cout << " " << k << "=" << c;
    std::cout << "\n";
  }
  // --- tetratree -------------------------------------------------------------------------
  std::vector<Side> ours;
  std::stringstream ss(a.settings);
  std::unique_ptr<Model> best_model;
  double best_rate = 0;
  for (std::string setting; std::getline(ss, setting, ',');) {
    RemeshOptions o;
    if (setting[0] == 'a') {
      o.tree.adaptive = true;
      o.tree.max_triangles = std::stoul(setting.substr(1));
      o.tree.max_depth = 8;
    } else {
      o.tree.depth = std::stoi(setting.substr(1));
    }
    o.threads = a.threads;
    const auto t0 = Clock::now();
    auto m = std::make_unique<Model>(remesh(mesh, o));
    const double t_remesh = secs(t0);
    const auto t1 = Clock::now();
    const QueryIndex index(*m);
    const SolidQuery solid(index);
    const double t_index = secs(t1);
    const std::vector<Vec3> rnd(pts.begin(), pts.begin() + static_cast<long>(a.points)),
        lim(pts.begin() + static_cast<long>(a.points), pts.end());
    const double sr = best_of([&] { ours = solid.sides(rnd, a.threads); });
    std::vector<Side> ol;
    const double sl = best_of([&] { ol = solid.sides(lim, a.threads); }), s = sr + sl;
    ours.insert(ours.end(), ol.begin(), ol.end());
    const SolidCounters c = solid.counters();
    std::cout << "tool: tetratree_" << setting << "\nmodel_triangles: " << m->triangles.size() << "\nleaves: " << m->tree.leaf_count()
              << "\nbuild_seconds: " << t_remesh + t_index << "\nremesh_seconds: " << t_remesh << "\nindex_seconds: " << t_index
              << "\nquery_seconds: " << s << "\nqueries_per_second: " << pts.size() / s << "\nrandom_per_second: "
              << a.points / sr << "\nlimit_per_second: " << lim.size() / sl << "\nthreads: " << a.threads
              << "\ndecided_outward: " << c.outward / g_reps << "\ndecided_inward: " << c.inward / g_reps
              << "\nfallback_rays: " << c.fallback / g_reps << "\nexact_triangle_tests: " << c.exact_tests / g_reps << "\n";
    report_agreement("tetratree_" + setting, ours, pts.size());
    std::size_t diff = 0;
    std::map<std::string, std::size_t> dk;
    for (std::size_t i = 0; i < pts.size(); ++i)
      if (ours[i] != epick[i]) ++diff, ++dk[kind[i]];
    std::cout << "differ_from_cgal_side_epick tetratree_" << setting << ": " << diff;
    for (const auto& [k, n] : dk) std::cout << " " << k << "=" << n;
    std::cout << "\n";
    if (pts.size() / s > best_rate) {
      best_rate = pts.size() / s;
      best_model = std::move(m);
    }
  }
  // --- rays --------------------------------------------------------------------------------
  if (a.rays == 0 || !best_model) return 0;
  std::vector<std::pair<Vec3, Vec3>> rays;
  std::normal_distribution<double> g(0, 1);
  for (std::size_t i = 0; i < a.rays; ++i) {
    Vec3 o;
    for (int k = 0; k < 3; ++k) o[k] = box[0][k] + u(rng) * (box[1][k] - box[0][k]);
    rays.push_back({o, {g(rng), g(rng), g(rng)}});
  }
  for (std::size_t i = 0; i < a.rays / 20; ++i) {
    const Cone c = probe.cone(leaves[rng() % leaves.size()]);
    rays.push_back({apex, c.ray[rng() % 3]});  // from the apex along a tree ray
    const Vec3& v = mesh.points[rng() % mesh.points.size()];
    rays.push_back({apex, {v[0] - apex[0], v[1] - apex[1], v[2] - apex[2]}});  // from the apex through a vertex
  }
  const QueryIndex index(*best_model);
  std::vector<std::vector<RayHit>> all(rays.size());
  double s = best_of([&] {
    for (std::size_t i = 0; i < rays.size(); ++i) all[i] = ray_hits(index, rays[i].first, rays[i].second);
  });
  auto t0 = Clock::now();
  std::size_t nh = 0;
  for (const auto& h : all) nh += h.size();
  // The random rays and the rays from the apex (along tree rays, through vertices) apart.
  const double s_random = best_of([&] {
    for (std::size_t i = 0; i < a.rays; ++i) (void)ray_hits(index, rays[i].first, rays[i].second);
  });
  const double s_apex = best_of([&] {
    for (std::size_t i = a.rays; i < rays.size(); ++i) (void)ray_hits(index, rays[i].first, rays[i].second);
  });
  std::cout << "tool: tetratree_rays_all\nrays: " << rays.size() << "\nhits: " << nh << "\nquery_seconds: " << s
            << "\nqueries_per_second: " << rays.size() / s << "\nrandom_per_second: " << a.rays / s_random
            << "\napex_per_second: " << (rays.size() - a.rays) / s_apex << "\n";
  s = best_of([&] {
    for (const auto& r : rays) (void)first_hit(index, r.first, r.second);
  });
  std::cout << "tool: tetratree_rays_first\nquery_seconds: " << s << "\nqueries_per_second: " << rays.size() / s << "\n";
  // Exact first-hit sources per ray (every source at the least t).
  auto first_sources = [&](const std::vector<RayHit>& h) {
    std::set<std::uint32_t> out;
    for (const RayHit& x : h)
      if (x.t == h.front().t) out.insert(x.source);
    return out;
  };
  // Brute-force check of ours on a sample of rays.
  {
    const test::BruteForce bf(mesh);
    std::size_t ok = 0, n = std::min<std::size_t>(rays.size(), a.sample);
    for (std::size_t i = 0; i < n; ++i) {
      const auto ref_hits = bf.ray_hits(to_rational(rays[i].first), to_rational(rays[i].second));
      std::set<std::uint32_t> rs;
      for (const auto& [tri, t] : ref_hits)
        if (t == ref_hits.front().second) rs.insert(tri);
      std::optional<Rational> our_t;
      if (!all[i].empty()) our_t = all[i].front().t;
      ok += (ref_hits.empty() && all[i].empty()) ||
            (!ref_hits.empty() && !all[i].empty() && ref_hits.front().second == *our_t && rs == first_sources(all[i]));
    }
    std::cout << "agreement tetratree_rays_first: " << ok << "/" << n << "\n";
  }
  {
    using K = CGAL::Epick;
    using SM = CGAL::Surface_mesh<K::Point_3>;
    using Prim = CGAL::AABB_face_graph_triangle_primitive<SM>;
    using Tr = CGAL::AABB_tree<CGAL::AABB_traits<K, Prim>>;
    SM sm;
    std::vector<SM::Vertex_index> v;
    const auto tb2 = Clock::now();
    for (const Vec3& p : mesh.points) v.push_back(sm.add_vertex(K::Point_3(p[0], p[1], p[2])));
    for (const Tri& t : mesh.triangles) sm.add_face(v[t[0]], v[t[1]], v[t[2]]);
    Tr tree(faces(sm).first, faces(sm).second, sm);
    tree.build();
    const double build = secs(tb2);
    std::size_t nall = 0;
    std::vector<std::set<std::uint32_t>> cg_all(rays.size());
    s = best_of([&] {
    nall = 0;
    for (std::size_t i = 0; i < rays.size(); ++i) {
      cg_all[i].clear();
      std::vector<Tr::Intersection_and_primitive_id<K::Ray_3>::Type> out;
      const K::Ray_3 r(K::Point_3(rays[i].first[0], rays[i].first[1], rays[i].first[2]),
                       K::Vector_3(rays[i].second[0], rays[i].second[1], rays[i].second[2]));
      tree.all_intersections(r, std::back_inserter(out));
      nall += out.size();
      for (const auto& x : out) cg_all[i].insert(static_cast<std::uint32_t>(x.second.idx()));
    }
    });
    std::size_t same_all = 0;
    for (std::size_t i = 0; i < rays.size(); ++i) {
      std::set<std::uint32_t> os;
      for (const RayHit& h : all[i]) os.insert(h.source);
      same_all += os == cg_all[i];
    }
    std::cout << "tool: cgal_aabb_rays_all\nbuild_seconds: " << build << "\nhits: " << nall << "\nquery_seconds: " << s
              << "\nqueries_per_second: " << rays.size() / s << "\nsame_hit_triangles_as_tetratree: " << same_all << "/"
              << rays.size() << "\n";
    std::vector<long> first_idx(rays.size(), -1);
    s = best_of([&] {
      for (std::size_t i = 0; i < rays.size(); ++i) {
        const K::Ray_3 r(K::Point_3(rays[i].first[0], rays[i].first[1], rays[i].first[2]),
                         K::Vector_3(rays[i].second[0], rays[i].second[1], rays[i].second[2]));
        const auto h = tree.first_intersection(r);
        first_idx[i] = h ? static_cast<long>(h->second.idx()) : -1;
      }
    });
    std::size_t same_first = 0;
    for (std::size_t i = 0; i < rays.size(); ++i) {
      const auto fs = all[i].empty() ? std::set<std::uint32_t>{} : first_sources(all[i]);
      same_first += first_idx[i] >= 0 ? fs.count(static_cast<std::uint32_t>(first_idx[i])) > 0 : fs.empty();
    }
    std::cout << "tool: cgal_aabb_rays_first\nquery_seconds: " << s << "\nqueries_per_second: " << rays.size() / s
              << "\nsame_first_hit_as_tetratree: " << same_first << "/" << rays.size() << "\n";
  }
#ifdef HAVE_EMBREE
  {
    const auto tb2 = Clock::now();
    RTCDevice dev = rtcNewDevice(nullptr);
    RTCScene scene = rtcNewScene(dev);
    RTCGeometry geom = rtcNewGeometry(dev, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* vb = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), mesh.points.size()));
    for (std::size_t i = 0; i < mesh.points.size(); ++i)
      for (int k = 0; k < 3; ++k) vb[3 * i + k] = static_cast<float>(mesh.points[i][k] - apex[k]);  // centred: fewer bits lost
    auto* ib = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), mesh.triangles.size()));
    for (std::size_t i = 0; i < mesh.triangles.size(); ++i)
      for (int k = 0; k < 3; ++k) ib[3 * i + k] = mesh.triangles[i][k];
    rtcCommitGeometry(geom);
    rtcAttachGeometry(scene, geom);
    rtcReleaseGeometry(geom);
    rtcCommitScene(scene);
    const double build = secs(tb2);
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    t0 = Clock::now();
    std::size_t same_first = 0;
    for (std::size_t i = 0; i < rays.size(); ++i) {
      RTCRayHit rh;
      rh.ray.org_x = static_cast<float>(rays[i].first[0] - apex[0]);
      rh.ray.org_y = static_cast<float>(rays[i].first[1] - apex[1]);
      rh.ray.org_z = static_cast<float>(rays[i].first[2] - apex[2]);
      rh.ray.dir_x = static_cast<float>(rays[i].second[0]);
      rh.ray.dir_y = static_cast<float>(rays[i].second[1]);
      rh.ray.dir_z = static_cast<float>(rays[i].second[2]);
      rh.ray.tnear = 0;
      rh.ray.tfar = std::numeric_limits<float>::infinity();
      rh.ray.mask = 0xFFFFFFFF;
      rh.ray.flags = 0;
      rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
      rtcIntersect1(scene, &ctx, &rh);
      const auto fs = all[i].empty() ? std::set<std::uint32_t>{} : first_sources(all[i]);
      same_first += rh.hit.geomID != RTC_INVALID_GEOMETRY_ID ? fs.count(rh.hit.primID) > 0 : fs.empty();
    }
    s = secs(t0);
    std::cout << "tool: embree_rays_first\nbuild_seconds: " << build << "\nquery_seconds: " << s
              << "\nqueries_per_second: " << rays.size() / s << "\nsame_first_hit_as_tetratree: " << same_first << "/"
              << rays.size() << "\n";
    rtcReleaseScene(scene);
    rtcReleaseDevice(dev);
  }
#endif
  return 0;
}
