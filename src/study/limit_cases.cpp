#include "tetratree/study/limit_cases.h"

#include <cmath>
#include <functional>
#include <random>

#include "tetratree/error.h"

namespace tetratree {

namespace {

// Random cones of the tree down to a depth, and exact points on them.
class Builder {
 public:
  explicit Builder(const LimitCaseOptions& o) : o_(o), rng_(o.seed) {}

  Cone random_cone() {
    const auto& roots = root_cones(o_.roots);
    Cone c = roots[pick(roots.size())];
    const int d = 1 + static_cast<int>(pick(static_cast<std::size_t>(o_.depth)));
    for (int i = 1; i < d; ++i) c = child_cone(c, static_cast<int>(pick(4)));
    return c;
  }
  // A dyadic in (0, 4] with at most 6 fractional bits.
  double dyadic() { return static_cast<double>(1 + pick(256)) / 64.0; }
  Vec3 along(const Vec3& r, double s) const {
    return {o_.apex[0] + s * r[0], o_.apex[1] + s * r[1], o_.apex[2] + s * r[2]};
  }
  Vec3 on_ray(const Cone& c) { return along(c.ray[pick(3)], dyadic()); }
  Vec3 on_face(const Cone& c) { return on_face(c, static_cast<int>(pick(3))); }
  Vec3 on_face(const Cone& c, int i) {
    const Vec3 &a = c.ray[(i + 1) % 3], &b = c.ray[(i + 2) % 3];
    const double s = dyadic(), t = dyadic();
    return {o_.apex[0] + s * a[0] + t * b[0], o_.apex[1] + s * a[1] + t * b[1], o_.apex[2] + s * a[2] + t * b[2]};
  }
  Vec3 random_point() {
    std::uniform_real_distribution<double> u(-3.0, 3.0);
    return {o_.apex[0] + u(rng_), o_.apex[1] + u(rng_), o_.apex[2] + u(rng_)};
  }
  Vec3 ulps_off(Vec3 p, int k) {
    const int axis = static_cast<int>(pick(3));
    const double dir = pick(2) ? INFINITY : -INFINITY;
    for (int i = 0; i < k; ++i) p[axis] = std::nextafter(p[axis], dir);
    return p;
  }
  std::size_t pick(std::size_t n) { return std::uniform_int_distribution<std::size_t>(0, n - 1)(rng_); }

  void add(Mesh& m, const Vec3& a, const Vec3& b, const Vec3& c) {
    const auto i = static_cast<std::uint32_t>(m.points.size());
    m.points.push_back(a);
    m.points.push_back(b);
    m.points.push_back(c);
    m.triangles.push_back({i, i + 1, i + 2});
  }

  const LimitCaseOptions& o_;
  std::mt19937_64 rng_;
};

void finish(Mesh& m) {
  m.source_face.clear();
  for (std::size_t i = 0; i < m.triangles.size(); ++i) m.source_face.push_back(static_cast<std::uint32_t>(i));
  m.file_faces = m.triangles.size();
}

struct Family {
  const char* name;
  const char* detail;
  std::function<void(Builder&, Mesh&, std::size_t)> make;  // adds about n triangles
};

const std::vector<Family>& families() {
  static const std::vector<Family> f = {
      {"vertices_on_faces", "every vertex exactly on a cone face plane",
       [](Builder& b, Mesh& m, std::size_t n) {
         for (std::size_t i = 0; i < n; ++i) b.add(m, b.on_face(b.random_cone()), b.on_face(b.random_cone()), b.random_point());
       }},
      {"vertices_on_rays", "vertices exactly on cone rays",
       [](Builder& b, Mesh& m, std::size_t n) {
         for (std::size_t i = 0; i < n; ++i) b.add(m, b.on_ray(b.random_cone()), b.on_ray(b.random_cone()), b.random_point());
       }},
      {"vertices_at_apex", "triangles with a vertex at the apex",
       [](Builder& b, Mesh& m, std::size_t n) {
         for (std::size_t i = 0; i < n; ++i) {
           const Cone c = b.random_cone();
           b.add(m, b.o_.apex, i % 2 ? b.on_face(c) : b.random_point(), i % 3 ? b.on_ray(c) : b.random_point());
         }
       }},
      {"triangles_through_apex", "triangles containing the apex (inside or on an edge)",
       [](Builder& b, Mesh& m, std::size_t n) {
         const Vec3& o = b.o_.apex;
         for (std::size_t i = 0; i < n; ++i) {
           const Cone c1 = b.random_cone(), c2 = b.random_cone();
           const Vec3 p = i % 2 ? b.on_face(c1) : b.on_ray(c1), q = b.on_face(c2);
           // r = 3O − p − q puts O at the centroid; on an edge: r = 2O − p.
           const Vec3 r = i % 3 == 0 ? Vec3{2 * o[0] - p[0], 2 * o[1] - p[1], 2 * o[2] - p[2]}
                                     : Vec3{3 * o[0] - p[0] - q[0], 3 * o[1] - p[1] - q[1], 3 * o[2] - p[2] - q[2]};
           b.add(m, p, q, r);
         }
       }},
      {"edges_in_face_planes", "an edge lying in a cone face plane",
       [](Builder& b, Mesh& m, std::size_t n) {
         for (std::size_t i = 0; i < n; ++i) {
           const Cone c = b.random_cone();
           const int f = static_cast<int>(b.pick(3));
           b.add(m, b.on_face(c, f), b.on_face(c, f), b.random_point());
         }
       }},
      {"triangles_in_face_planes", "whole triangles lying in a cone face plane (tie-break)",
       [](Builder& b, Mesh& m, std::size_t n) {
         for (std::size_t i = 0; i < n; ++i) {
           const Cone c = b.random_cone();
           const int f = static_cast<int>(b.pick(3));
           const Vec3 p = b.on_face(c, f), q = b.on_face(c, f);
           // A third point in the same plane, on the far side of the apex.
           const Vec3& o = b.o_.apex;
           const Vec3 r{2 * o[0] - p[0] + (q[0] - o[0]) * 0.5, 2 * o[1] - p[1] + (q[1] - o[1]) * 0.5,
                        2 * o[2] - p[2] + (q[2] - o[2]) * 0.5};
           b.add(m, p, q, i % 2 ? r : b.on_face(c, f));
         }
       }},
      {"ulps_off_faces", "vertices a few ulps off cone face planes",
       [](Builder& b, Mesh& m, std::size_t n) {
         for (std::size_t i = 0; i < n; ++i)
           b.add(m, b.ulps_off(b.on_face(b.random_cone()), b.o_.ulps), b.ulps_off(b.on_face(b.random_cone()), b.o_.ulps),
                 b.random_point());
       }},
      {"ulps_off_rays", "vertices a few ulps off cone rays",
       [](Builder& b, Mesh& m, std::size_t n) {
         for (std::size_t i = 0; i < n; ++i)
           b.add(m, b.ulps_off(b.on_ray(b.random_cone()), b.o_.ulps), b.ulps_off(b.on_ray(b.random_cone()), b.o_.ulps),
                 b.random_point());
       }},
      {"far_from_origin", "vertices on faces and rays, everything shifted by 2^40",
       [](Builder& b, Mesh& m, std::size_t n) {
         for (std::size_t i = 0; i < n; ++i) {
           const Cone c = b.random_cone();
           b.add(m, b.on_face(c), b.on_ray(c), b.random_point());
         }
       }},
      {"slivers_across_faces", "ulp-wide slivers crossing a cone face",
       [](Builder& b, Mesh& m, std::size_t n) {
         for (std::size_t i = 0; i < n; ++i) {
           const Cone c = b.random_cone();
           const int f = static_cast<int>(b.pick(3));
           const Vec3 p = b.on_face(c, f), q = b.on_face(c, f);
           b.add(m, b.ulps_off(p, 1 + static_cast<int>(i % 3)), q, b.ulps_off(p, 1 + static_cast<int>(i % 2)));
         }
       }},
      {"closed_tetra_in_face_plane", "closed tetrahedra with a face in a cone face plane",
       [](Builder& b, Mesh& m, std::size_t n) {
         for (std::size_t i = 0; i < n / 4 + 1; ++i) {
           const Cone c = b.random_cone();
           const int f = static_cast<int>(b.pick(3));
           const Vec3 p = b.on_face(c, f), q = b.on_face(c, f), r = b.o_.apex, s = b.random_point();
           const auto k = static_cast<std::uint32_t>(m.points.size());
           m.points.insert(m.points.end(), {p, q, r, s});
           m.triangles.insert(m.triangles.end(), {{k, k + 1, k + 2}, {k, k + 3, k + 1}, {k + 1, k + 3, k + 2}, {k + 2, k + 3, k}});
         }
       }},
      {"closed_octahedron_on_rays", "closed octahedra with their vertices on cone rays",
       [](Builder& b, Mesh& m, std::size_t n) {
         for (std::size_t i = 0; i < n / 8 + 1; ++i) {
           const Cone c = b.random_cone();
           const double s = b.dyadic();
           const auto k = static_cast<std::uint32_t>(m.points.size());
           for (int j = 0; j < 3; ++j) {
             m.points.push_back(b.along(c.ray[j], s));
             m.points.push_back(b.along({-c.ray[j][0], -c.ray[j][1], -c.ray[j][2]}, s));
           }
           // Octahedron on the three axes a, b, c: +a=k, -a=k+1, +b=k+2, ...
           const std::uint32_t A = k, a = k + 1, B = k + 2, bb = k + 3, C = k + 4, cc = k + 5;
           const bool pos = exact_det(c.ray[0], c.ray[1], c.ray[2]) > 0;
           for (auto t : std::vector<Tri>{{A, B, C}, {a, C, B}, {A, C, bb}, {a, bb, C}, {A, cc, B}, {a, B, cc}, {A, bb, cc}, {a, cc, bb}})
             m.triangles.push_back(pos ? t : Tri{t[0], t[2], t[1]});
         }
       }},
  };
  return f;
}

}  // namespace

std::vector<std::string> limit_case_names() {
  std::vector<std::string> n;
  for (const auto& f : families()) n.push_back(f.name);
  return n;
}

LimitCase limit_case(const std::string& name, const LimitCaseOptions& options) {
  for (const auto& f : families()) {
    if (name != f.name) continue;
    LimitCaseOptions o = options;
    const bool far = name == "far_from_origin";
    if (far) o.apex = {o.apex[0] + 1099511627776.0, o.apex[1] + 1099511627776.0, o.apex[2] - 1099511627776.0};
    Builder b(o);
    LimitCase c;
    c.name = f.name;
    c.detail = f.detail;
    f.make(b, c.mesh, options.triangles);
    finish(c.mesh);
    c.tree.roots = o.roots;
    c.tree.apex_mode = ApexMode::point;
    c.tree.apex_point = o.apex;
    c.tree.depth = o.depth;
    return c;
  }
  throw UsageError("unknown limit-case family '" + name + "'");
}

std::vector<LimitCase> limit_cases(const LimitCaseOptions& options) {
  std::vector<LimitCase> out;
  for (const auto& n : limit_case_names()) out.push_back(limit_case(n, options));
  return out;
}

}  // namespace tetratree
