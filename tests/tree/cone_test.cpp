// Tests of cone.h and cone_coords.h: the two root families, the face forms and
// planes of every node down to depth 5, the child recurrence, and the tiling of
// a cone by its four children, decided with exact rational signs.
#include "tetratree/tree/cone.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <numeric>
#include <random>
#include <set>
#include <vector>

#include "tetratree/tree/cone_coords.h"
#include "tetratree/error.h"
#include "tetratree/numbers/exact.h"
#include "tetratree/tree/location.h"

namespace tetratree {
namespace {

const RootKind kKinds[] = {RootKind::cube, RootKind::octahedron};

const char* kind_name(RootKind k) { return k == RootKind::cube ? "cube" : "octahedron"; }

// ---------------------------------------------------------------------------
// Exact helpers, independent of the library's own arithmetic.

Rational dot(const IVec3& f, const RVec3& q) {
  return Rational(static_cast<long>(f[0])) * q[0] + Rational(static_cast<long>(f[1])) * q[1] +
         Rational(static_cast<long>(f[2])) * q[2];
}
Rational dot(const IVec3& f, const Vec3& q) { return dot(f, to_rational(q)); }

Rational det(const RVec3& a, const RVec3& b, const RVec3& c) {
  return a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
         a[2] * (b[0] * c[1] - b[1] * c[0]);
}

RVec3 combo(const std::vector<std::pair<Rational, Vec3>>& terms) {
  RVec3 r{Rational(0), Rational(0), Rational(0)};
  for (const auto& [w, v] : terms) {
    const RVec3 rv = to_rational(v);
    for (int k = 0; k < 3; ++k) r[k] += w * rv[k];
  }
  return r;
}

Vec3 midpoint(const Vec3& p, const Vec3& q) {
  // Exact: the rays are dyadic with few bits (checked below with rationals).
  return {(p[0] + q[0]) / 2, (p[1] + q[1]) / 2, (p[2] + q[2]) / 2};
}

std::int64_t gcd3(const IVec3& v) {
  return std::gcd(std::gcd(std::llabs(v[0]), std::llabs(v[1])), std::llabs(v[2]));
}

// `v` divided by its gcd with the sign making the first non-zero component positive.
IVec3 own_canonical(IVec3 v) {
  const std::int64_t g = gcd3(v);
  if (g > 0)
    for (auto& x : v) x /= g;
  for (auto x : v) {
    if (x == 0) continue;
    if (x < 0)
      for (auto& y : v) y = -y;
    break;
  }
  return v;
}

// True iff `big` = k * `small` for an integer k > 0.
bool positive_integer_multiple(const IVec3& big, const IVec3& small) {
  std::int64_t k = 0;
  for (int i = 0; i < 3; ++i) {
    if (small[i] == 0) {
      if (big[i] != 0) return false;
      continue;
    }
    if (big[i] % small[i] != 0) return false;
    const std::int64_t ki = big[i] / small[i];
    if (k == 0) k = ki;
    if (ki != k) return false;
  }
  return k > 0;
}

// Signs of the cone's three plane forms at q, and the location they give.
std::array<int, 3> plane_signs(const Cone& k, const RVec3& q) {
  return {CGAL::sign(dot(k.plane[0], q)), CGAL::sign(dot(k.plane[1], q)), CGAL::sign(dot(k.plane[2], q))};
}
bool holds(const Cone& k, const RVec3& q) { return location_from_signs(plane_signs(k, q)).where != Location::outside; }

// The children holding q in their closed cones (as a set of indices).
std::set<int> holders(const Cone& parent, const RVec3& q) {
  std::set<int> s;
  for (int i = 0; i < 4; ++i)
    if (holds(child_cone(parent, i), q)) s.insert(i);
  return s;
}

// Calls f(cone, depth, label) for every node down to max_depth (root = 1).
void for_each_node(RootKind kind, int max_depth, const std::function<void(const Cone&, int, const std::string&)>& f) {
  std::function<void(const Cone&, int, const std::string&)> walk = [&](const Cone& k, int d, const std::string& l) {
    f(k, d, l);
    if (d == max_depth) return;
    for (int i = 0; i < 4; ++i) walk(child_cone(k, i), d + 1, l + "." + std::to_string(i));
  };
  const auto& roots = root_cones(kind);
  for (std::size_t r = 0; r < roots.size(); ++r) walk(roots[r], 1, "r" + std::to_string(r));
}

// ---------------------------------------------------------------------------
// Roots.

TEST(Cone, RootCounts) {
  EXPECT_EQ(root_cones(RootKind::cube).size(), 24u);
  EXPECT_EQ(root_cones(RootKind::octahedron).size(), 8u);
}

TEST(Cone, CubeRootsAreFaceMajorAroundCubeFaces) {
  // Roots 4f..4f+3 belong to cube face f (+x, -x, +y, -y, +z, -z): one ray is
  // that face's centre, the two others are corners of that face, and the four
  // cones of a face use its four corner edges once each.
  const auto& roots = root_cones(RootKind::cube);
  for (int f = 0; f < 6; ++f) {
    const int axis = f / 2;
    const double s = (f % 2 == 0) ? 1.0 : -1.0;
    Vec3 centre{0, 0, 0};
    centre[axis] = s;
    std::set<std::set<std::array<double, 3>>> edges;
    for (int j = 0; j < 4; ++j) {
      SCOPED_TRACE("root " + std::to_string(4 * f + j));
      const Cone& k = roots[4 * f + j];
      int centres = 0;
      std::set<std::array<double, 3>> corners;
      for (const Vec3& r : k.ray) {
        if (r == centre) {
          ++centres;
          continue;
        }
        EXPECT_EQ(r[axis], s);
        for (int u = 0; u < 3; ++u) EXPECT_EQ(std::abs(r[u]), 1.0);
        corners.insert(r);
      }
      EXPECT_EQ(centres, 1);
      EXPECT_EQ(corners.size(), 2u);
      // The two corners are adjacent (one cube edge: they differ in one coordinate).
      if (corners.size() == 2) {
        const Vec3 p = *corners.begin(), q = *corners.rbegin();
        int differ = 0;
        for (int u = 0; u < 3; ++u) differ += (p[u] != q[u]);
        EXPECT_EQ(differ, 1);
      }
      edges.insert(corners);
    }
    EXPECT_EQ(edges.size(), 4u) << "face " << f;
  }
}

TEST(Cone, OctahedronRootsFollowOctantBits) {
  // Root r is the octant whose sign bits (x: bit 0, y: bit 1, z: bit 2; set =
  // negative) are r, with its rays along the three signed axes.
  const auto& roots = root_cones(RootKind::octahedron);
  for (int r = 0; r < 8; ++r) {
    SCOPED_TRACE(r);
    std::set<std::array<double, 3>> rays(roots[r].ray.begin(), roots[r].ray.end());
    std::set<std::array<double, 3>> expect;
    for (int axis = 0; axis < 3; ++axis) {
      Vec3 v{0, 0, 0};
      v[axis] = (r >> axis & 1) ? -1.0 : 1.0;
      expect.insert(v);
    }
    EXPECT_EQ(rays, expect);
  }
}

TEST(Cone, DeterminantPositiveForEveryNodeToDepth5) {
  for (RootKind kind : kKinds) {
    SCOPED_TRACE(kind_name(kind));
    std::size_t nodes = 0;
    for_each_node(kind, 5, [&](const Cone& k, int, const std::string& label) {
      ++nodes;
      const double d = exact_det(k.ray[0], k.ray[1], k.ray[2]);
      const Rational exact = det(to_rational(k.ray[0]), to_rational(k.ray[1]), to_rational(k.ray[2]));
      if (!(d > 0) || Rational(d) != exact) ADD_FAILURE() << label << ": det " << d << " exact " << exact;
    });
    EXPECT_EQ(nodes, root_cones(kind).size() * (1 + 4 + 16 + 64 + 256));
  }
}

TEST(Cone, FormsAreDualToRaysForEveryNodeToDepth5) {
  for (RootKind kind : kKinds) {
    SCOPED_TRACE(kind_name(kind));
    for_each_node(kind, 5, [&](const Cone& k, int, const std::string& label) {
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
          const int s = CGAL::sign(dot(k.form[i], k.ray[j]));
          if (s != (i == j ? 1 : 0)) ADD_FAILURE() << label << ": sign(form[" << i << "].ray[" << j << "]) = " << s;
          const int sp = CGAL::sign(dot(k.plane[i], k.ray[j]));
          if (sp != (i == j ? 1 : 0)) ADD_FAILURE() << label << ": sign(plane[" << i << "].ray[" << j << "]) = " << sp;
        }
    });
  }
}

TEST(Cone, PlaneIsFormReducedForEveryNodeToDepth5) {
  for (RootKind kind : kKinds) {
    SCOPED_TRACE(kind_name(kind));
    for_each_node(kind, 5, [&](const Cone& k, int, const std::string& label) {
      for (int i = 0; i < 3; ++i) {
        if (gcd3(k.plane[i]) != 1) ADD_FAILURE() << label << ": plane " << i << " not reduced";
        if (!positive_integer_multiple(k.form[i], k.plane[i]))
          ADD_FAILURE() << label << ": form " << i << " is not a positive multiple of plane " << i;
        if (reduce(k.form[i]) != k.plane[i]) ADD_FAILURE() << label << ": plane " << i << " != reduce(form)";
      }
    });
  }
}

TEST(Cone, FormsShareOneScaleForEveryNodeToDepth5) {
  // A·a == B·b == C·c: the child recurrence needs that common scale.
  for (RootKind kind : kKinds) {
    SCOPED_TRACE(kind_name(kind));
    for_each_node(kind, 5, [&](const Cone& k, int, const std::string& label) {
      const Rational s0 = dot(k.form[0], k.ray[0]), s1 = dot(k.form[1], k.ray[1]), s2 = dot(k.form[2], k.ray[2]);
      if (s0 != s1 || s1 != s2) ADD_FAILURE() << label << ": scales " << s0 << " " << s1 << " " << s2;
    });
  }
}

TEST(Cone, FormsAreCoordinateFunctionals) {
  // form[i]·q / form[i]·ray[i] is the i-th cone coordinate: q = Σ coord_i ray_i.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-3, 3);
  for (RootKind kind : kKinds) {
    SCOPED_TRACE(kind_name(kind));
    for_each_node(kind, 3, [&](const Cone& k, int, const std::string& label) {
      const RVec3 q = to_rational(Vec3{u(rng), u(rng), u(rng)});
      std::vector<std::pair<Rational, Vec3>> terms;
      for (int i = 0; i < 3; ++i) {
        const Rational scale = dot(k.form[i], k.ray[i]);
        if (scale == 0) {
          ADD_FAILURE() << label << ": form " << i << " vanishes on ray " << i;
          return;
        }
        terms.push_back({dot(k.form[i], q) / scale, k.ray[i]});
      }
      if (combo(terms) != q) ADD_FAILURE() << label << ": forms do not give the cone coordinates";
    });
  }
}

TEST(Cone, CubeRootPlanesAreTheSixDiagonalPlanes) {
  const std::set<IVec3> expect = {{1, -1, 0}, {1, 1, 0}, {0, 1, -1}, {0, 1, 1}, {1, 0, -1}, {1, 0, 1}};
  std::set<IVec3> got;
  for (const IVec3& p : root_planes(RootKind::cube)) got.insert(own_canonical(p));
  EXPECT_EQ(root_planes(RootKind::cube).size(), 6u);
  EXPECT_EQ(got, expect);
}

TEST(Cone, OctahedronRootPlanesAreTheCoordinatePlanes) {
  const std::set<IVec3> expect = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  std::set<IVec3> got;
  for (const IVec3& p : root_planes(RootKind::octahedron)) got.insert(own_canonical(p));
  EXPECT_EQ(root_planes(RootKind::octahedron).size(), 3u);
  EXPECT_EQ(got, expect);
}

TEST(Cone, EveryRootFaceLiesInARootPlane) {
  for (RootKind kind : kKinds) {
    SCOPED_TRACE(kind_name(kind));
    std::set<IVec3> planes;
    for (const IVec3& p : root_planes(kind)) planes.insert(own_canonical(p));
    std::set<IVec3> used;
    const auto& roots = root_cones(kind);
    for (std::size_t r = 0; r < roots.size(); ++r)
      for (int i = 0; i < 3; ++i) {
        const IVec3 c = own_canonical(roots[r].plane[i]);
        EXPECT_TRUE(planes.count(c)) << "root " << r << " face " << i << " plane " << c[0] << "," << c[1] << ","
                                     << c[2];
        used.insert(c);
      }
    EXPECT_EQ(used, planes) << "every root plane bounds some root";
  }
}

TEST(Cone, RootsTileSpace) {
  // A generic point lies strictly inside exactly one root; no point is in none.
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  for (RootKind kind : kKinds) {
    SCOPED_TRACE(kind_name(kind));
    const auto& roots = root_cones(kind);
    for (int n = 0; n < 2000; ++n) {
      const RVec3 q = to_rational(Vec3{u(rng), u(rng), u(rng)});
      int closed = 0, inside = 0;
      for (const Cone& k : roots) {
        const ConeLocation l = location_from_signs(plane_signs(k, q));
        closed += (l.where != Location::outside);
        inside += (l.where == Location::inside);
      }
      ASSERT_EQ(closed, 1) << "point " << n;
      ASSERT_EQ(inside, 1) << "point " << n;
    }
  }
}

// ---------------------------------------------------------------------------
// Children.

TEST(Cone, ChildRaysAreTheBaseMidpoints) {
  for (RootKind kind : kKinds) {
    SCOPED_TRACE(kind_name(kind));
    for_each_node(kind, 4, [&](const Cone& p, int, const std::string& label) {
      const Vec3 &a = p.ray[0], &b = p.ray[1], &c = p.ray[2];
      const Vec3 mab = midpoint(a, b), mbc = midpoint(b, c), mca = midpoint(c, a);
      const std::array<std::array<Vec3, 3>, 4> expect = {
          {{a, mab, mca}, {mab, b, mbc}, {mca, mbc, c}, {mbc, mca, mab}}};
      for (int i = 0; i < 4; ++i) {
        const Cone k = child_cone(p, i);
        for (int j = 0; j < 3; ++j)
          if (to_rational(k.ray[j]) != to_rational(expect[i][j]))
            ADD_FAILURE() << label << " child " << i << " ray " << j;
      }
    });
  }
  EXPECT_THROW(child_cone(root_cones(RootKind::cube)[0], 4), InternalError);
  EXPECT_THROW(child_cone(root_cones(RootKind::cube)[0], -1), InternalError);
}

// Random exact points inside the parent (random positive cone coordinates,
// combined exactly): each is in exactly one child's closed cone, strictly
// inside it, and in the one that split_values select.
TEST(Cone, ChildrenTileParentAtRandomInteriorPoints) {
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> u(1e-3, 1.0);
  for (RootKind kind : kKinds) {
    SCOPED_TRACE(kind_name(kind));
    for_each_node(kind, 3, [&](const Cone& p, int, const std::string& label) {
      for (int n = 0; n < 20; ++n) {
        const RVec3 q = combo({{Rational(u(rng)), p.ray[0]}, {Rational(u(rng)), p.ray[1]}, {Rational(u(rng)), p.ray[2]}});
        ASSERT_EQ(location_from_signs(plane_signs(p, q)).where, Location::inside) << label;
        int closed = 0, inside = 0, which = -1;
        for (int i = 0; i < 4; ++i) {
          const ConeLocation l = location_from_signs(plane_signs(child_cone(p, i), q));
          closed += (l.where != Location::outside);
          if (l.where == Location::inside) ++inside, which = i;
        }
        ASSERT_EQ(closed, 1) << label << " point " << n;
        ASSERT_EQ(inside, 1) << label << " point " << n;
        // The split values pick the same child.
        const auto s = split_values(cone_coords<Rational>(p, q));
        int picked = 3;
        for (int i = 0; i < 3; ++i)
          if (CGAL::sign(s[i]) > 0) picked = i;
        ASSERT_EQ(picked, which) << label << " point " << n;
      }
    });
  }
}

TEST(Cone, PointsOutsideParentAreInNoChild) {
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> u(1e-3, 1.0);
  for (RootKind kind : kKinds) {
    SCOPED_TRACE(kind_name(kind));
    for_each_node(kind, 3, [&](const Cone& p, int, const std::string& label) {
      for (int j = 0; j < 3; ++j) {
        // Negative coordinate j, the others positive.
        std::vector<std::pair<Rational, Vec3>> t;
        for (int i = 0; i < 3; ++i) t.push_back({Rational(i == j ? -u(rng) : u(rng)), p.ray[i]});
        const RVec3 q = combo(t);
        if (!holders(p, q).empty()) ADD_FAILURE() << label << ": a child holds a point outside the parent";
      }
    });
  }
}

// Points built exactly on every child boundary are held by exactly the
// children that share it.
TEST(Cone, ChildBoundariesAreHeldByExactlyTheChildrenSharingThem) {
  using S = std::set<int>;
  const Rational h(1, 2);
  for (RootKind kind : kKinds) {
    SCOPED_TRACE(kind_name(kind));
    for_each_node(kind, 3, [&](const Cone& p, int, const std::string& label) {
      const Vec3 &a = p.ray[0], &b = p.ray[1], &c = p.ray[2];
      const Vec3 mab = midpoint(a, b), mbc = midpoint(b, c), mca = midpoint(c, a);
      struct Case {
        const char* what;
        RVec3 q;
        S expect;
        Location in_each;  // the point's location in each holder
      };
      const Rational s(1), t(3), s2(2), t2(7);
      const std::vector<Case> cases = {
          // Internal faces: two children each.
          {"face m_ab-m_ca", combo({{s, mab}, {t, mca}}), S{0, 3}, Location::on_face},
          {"face m_ab-m_ca'", combo({{s2, mab}, {t2, mca}}), S{0, 3}, Location::on_face},
          {"face m_ab-m_bc", combo({{s, mab}, {t, mbc}}), S{1, 3}, Location::on_face},
          {"face m_ab-m_bc'", combo({{t2, mab}, {s2, mbc}}), S{1, 3}, Location::on_face},
          {"face m_bc-m_ca", combo({{s, mbc}, {t, mca}}), S{2, 3}, Location::on_face},
          {"face m_bc-m_ca'", combo({{t2, mbc}, {s2, mca}}), S{2, 3}, Location::on_face},
          // Midpoint rays: two corner children and the centre child.
          {"ray m_ab", to_rational(mab), S{0, 1, 3}, Location::on_ray},
          {"ray m_bc", to_rational(mbc), S{1, 2, 3}, Location::on_ray},
          {"ray m_ca", to_rational(mca), S{0, 2, 3}, Location::on_ray},
          {"ray 5*m_ab", combo({{Rational(5), mab}}), S{0, 1, 3}, Location::on_ray},
          // The parent's rays: only the corner child.
          {"ray a", to_rational(a), S{0}, Location::on_ray},
          {"ray b", to_rational(b), S{1}, Location::on_ray},
          {"ray c", to_rational(c), S{2}, Location::on_ray},
          // The parent's faces, between a ray and a midpoint: one child.
          {"parent face a-m_ab", combo({{s, a}, {t, mab}}), S{0}, Location::on_face},
          {"parent face m_ab-b", combo({{s, mab}, {t, b}}), S{1}, Location::on_face},
          {"parent face b-m_bc", combo({{s, b}, {t, mbc}}), S{1}, Location::on_face},
          {"parent face m_bc-c", combo({{s, mbc}, {t, c}}), S{2}, Location::on_face},
          {"parent face c-m_ca", combo({{s, c}, {t, mca}}), S{2}, Location::on_face},
          {"parent face m_ca-a", combo({{s, mca}, {t, a}}), S{0}, Location::on_face},
          // Strictly inside one child.
          {"centre", combo({{s, a}, {s, b}, {s, c}}), S{3}, Location::inside},
          {"near a", combo({{Rational(4), a}, {s, b}, {s, c}}), S{0}, Location::inside},
          {"near b", combo({{s, a}, {Rational(4), b}, {s, c}}), S{1}, Location::inside},
          {"near c", combo({{s, a}, {s, b}, {Rational(4), c}}), S{2}, Location::inside},
          // The apex: all four.
          {"apex", RVec3{Rational(0), Rational(0), Rational(0)}, S{0, 1, 2, 3}, Location::apex},
          // Just outside the parent across face γ = 0: none.
          {"outside", combo({{s, a}, {s, b}, {-h * h, c}}), S{}, Location::outside},
      };
      for (const Case& k : cases) {
        const S got = holders(p, k.q);
        if (got != k.expect) {
          std::string g;
          for (int i : got) g += std::to_string(i) + " ";
          ADD_FAILURE() << label << " " << k.what << ": held by { " << g << "}";
          continue;
        }
        for (int i : got) {
          const ConeLocation l = location_from_signs(plane_signs(child_cone(p, i), k.q));
          if (l.where != k.in_each) ADD_FAILURE() << label << " " << k.what << ": in child " << i << " " << to_string(l);
        }
      }
    });
  }
}

// child_coords(cone_coords(parent, q), i) equals the child's own forms at q,
// up to one positive factor per (parent, child) that does not depend on q.
TEST(Cone, ChildCoordsAgreeWithChildFormsUpToPositiveFactor) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-2, 2);
  for (RootKind kind : kKinds) {
    SCOPED_TRACE(kind_name(kind));
    for_each_node(kind, 4, [&](const Cone& p, int, const std::string& label) {
      for (int i = 0; i < 4; ++i) {
        const Cone k = child_cone(p, i);
        Rational factor(0);
        for (int n = 0; n < 3; ++n) {
          const std::array<Rational, 3> q = to_rational(Vec3{u(rng), u(rng), u(rng)});
          const Coords<Rational> via_parent = child_coords(cone_coords<Rational>(p, q), i);
          const Coords<Rational> direct = cone_coords<Rational>(k, q);
          for (int j = 0; j < 3; ++j) {
            ASSERT_NE(direct[j], 0) << label;  // generic q
            const Rational f = via_parent[j] / direct[j];
            if (factor == 0) factor = f;
            if (f != factor || !(f > 0)) {
              ADD_FAILURE() << label << " child " << i << " coordinate " << j << ": factor " << f << " vs " << factor;
              return;
            }
          }
        }
      }
    });
  }
}

// split_values(c)[i] is child i's coordinate i (its internal face), and minus
// the centre child's coordinate i, both up to a positive factor; split_forms
// are those same planes, reduced.
TEST(Cone, SplitValuesAreTheInternalFaceForms) {
  std::mt19937_64 rng(6);
  std::uniform_real_distribution<double> u(-2, 2);
  for (RootKind kind : kKinds) {
    SCOPED_TRACE(kind_name(kind));
    for_each_node(kind, 4, [&](const Cone& p, int, const std::string& label) {
      const auto sf = split_forms(p);
      const Cone centre = child_cone(p, 3);
      for (int i = 0; i < 3; ++i) {
        const Cone k = child_cone(p, i);
        if (sf[i] != k.plane[i]) ADD_FAILURE() << label << ": split_forms[" << i << "] != child " << i << " plane";
        if (sf[i] != reduce(neg(centre.plane[i])))
          ADD_FAILURE() << label << ": split_forms[" << i << "] != -centre plane " << i;
      }
      const std::array<Rational, 3> q = to_rational(Vec3{u(rng), u(rng), u(rng)});
      const auto s = split_values(cone_coords<Rational>(p, q));
      for (int i = 0; i < 3; ++i) {
        const Rational own = dot(child_cone(p, i).form[i], q), cen = dot(centre.form[i], q);
        ASSERT_NE(own, 0) << label;
        if (CGAL::sign(s[i]) * CGAL::sign(own) <= 0) ADD_FAILURE() << label << ": split value " << i << " vs child form";
        if (CGAL::sign(s[i]) * CGAL::sign(cen) >= 0) ADD_FAILURE() << label << ": split value " << i << " vs centre form";
        if (CGAL::sign(dot(sf[i], q)) != CGAL::sign(s[i])) ADD_FAILURE() << label << ": split form sign " << i;
      }
    });
  }
}

// cone_coords on a ray of the cone: only that coordinate is non-zero, positive.
TEST(Cone, ConeCoordsOfRaysAreUnitPatterns) {
  for (RootKind kind : kKinds) {
    SCOPED_TRACE(kind_name(kind));
    for_each_node(kind, 3, [&](const Cone& k, int, const std::string& label) {
      for (int j = 0; j < 3; ++j) {
        const Coords<Rational> c = cone_coords<Rational>(k, to_rational(k.ray[j]));
        const Coords<double> cd = cone_coords<double>(k, k.ray[j]);
        for (int i = 0; i < 3; ++i) {
          if (CGAL::sign(c[i]) != (i == j ? 1 : 0)) ADD_FAILURE() << label << " ray " << j << " coord " << i;
          if (Rational(cd[i]) != c[i]) ADD_FAILURE() << label << " double coords inexact on ray " << j;
        }
      }
    });
  }
}

// ---------------------------------------------------------------------------
// Integer helpers.

TEST(Cone, IntegerHelpers) {
  EXPECT_EQ(reduce({4, -6, 8}), (IVec3{2, -3, 4}));
  EXPECT_EQ(reduce({0, 0, 0}), (IVec3{0, 0, 0}));
  EXPECT_EQ(reduce({0, -5, 0}), (IVec3{0, -1, 0}));
  EXPECT_EQ(canonical_direction({0, -4, 6}), (IVec3{0, 2, -3}));
  EXPECT_EQ(canonical_direction({3, -3, 0}), (IVec3{1, -1, 0}));
  EXPECT_TRUE(lex_positive({0, 0, 1}));
  EXPECT_FALSE(lex_positive({0, -1, 5}));
  EXPECT_FALSE(lex_positive({0, 0, 0}));
  EXPECT_EQ(cross({1, 0, 0}, {0, 1, 0}), (IVec3{0, 0, 1}));
  EXPECT_EQ(cross({1, 2, 3}, {4, 5, 6}), (IVec3{-3, 6, -3}));
  const std::int64_t big = std::int64_t(1) << 40;
  EXPECT_THROW(cross({big, 0, 0}, {0, big, 0}), InternalError);
  EXPECT_EQ(add({1, 2, 3}, {4, 5, 6}), (IVec3{5, 7, 9}));
  EXPECT_EQ(sub({1, 2, 3}, {4, 5, 6}), (IVec3{-3, -3, -3}));
  EXPECT_EQ(neg({1, -2, 0}), (IVec3{-1, 2, 0}));
  EXPECT_EQ(exact_det({1, 0, 0}, {0, 1, 0}, {0, 0, 1}), 1.0);
  EXPECT_EQ(exact_det({0, 1, 0}, {1, 0, 0}, {0, 0, 1}), -1.0);
}

}  // namespace
}  // namespace tetratree
