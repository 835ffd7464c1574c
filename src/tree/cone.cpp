#include "tetratree/tree/cone.h"

#include <cmath>
#include <cstdlib>
#include <numeric>

#include "tetratree/error.h"

namespace tetratree {

namespace {

// Divides the three forms by their common gcd (keeping their common scale)
// and fills the individually reduced planes.
void finish(Cone& k) {
  std::int64_t g = 0;
  for (const auto& f : k.form)
    for (auto x : f) g = std::gcd(g, std::llabs(x));
  if (g > 1)
    for (auto& f : k.form)
      for (auto& x : f) x /= g;
  for (int i = 0; i < 3; ++i) k.plane[i] = reduce(k.form[i]);
}

IVec3 to_ivec(const Vec3& v) {
  IVec3 r;
  for (int i = 0; i < 3; ++i) {
    r[i] = static_cast<std::int64_t>(v[i]);
    TETRATREE_CHECK(static_cast<double>(r[i]) == v[i], "root ray is not integral");
  }
  return r;
}

// Face forms of a cone from its rays: A = b×c, B = c×a, C = a×b. Only used
// for the roots (integral rays); children get theirs by the exact recurrence.
Cone make_root(const Vec3& a, const Vec3& b, const Vec3& c) {
  Cone k;
  k.ray = {a, b, c};
  const IVec3 ia = to_ivec(a), ib = to_ivec(b), ic = to_ivec(c);
  k.form = {cross(ib, ic), cross(ic, ia), cross(ia, ib)};
  finish(k);
  return k;
}

std::vector<Cone> make_cube_roots() {
  std::vector<Cone> roots;
  for (int axis = 0; axis < 3; ++axis) {
    for (int s : {+1, -1}) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      Vec3 centre{0, 0, 0};
      centre[axis] = s;
      const int around[4][2] = {{1, 1}, {-1, 1}, {-1, -1}, {1, -1}};
      Vec3 corner[4];
      for (int i = 0; i < 4; ++i) {
        corner[i][axis] = s;
        corner[i][u] = around[i][0];
        corner[i][v] = around[i][1];
      }
      for (int i = 0; i < 4; ++i) {
        const Vec3& k0 = corner[i];
        const Vec3& k1 = corner[(i + 1) % 4];
        if (exact_det(centre, k0, k1) > 0)
          roots.push_back(make_root(centre, k0, k1));
        else
          roots.push_back(make_root(centre, k1, k0));
      }
    }
  }
  return roots;
}

std::vector<Cone> make_octahedron_roots() {
  std::vector<Cone> roots;
  for (int bits = 0; bits < 8; ++bits) {
    const double sx = (bits & 1) ? -1 : 1, sy = (bits & 2) ? -1 : 1, sz = (bits & 4) ? -1 : 1;
    const Vec3 a{sx, 0, 0}, b{0, sy, 0}, c{0, 0, sz};
    roots.push_back(exact_det(a, b, c) > 0 ? make_root(a, b, c) : make_root(a, c, b));
  }
  return roots;
}

Vec3 mid(const Vec3& p, const Vec3& q) {
  return {0.5 * (p[0] + q[0]), 0.5 * (p[1] + q[1]), 0.5 * (p[2] + q[2])};
}

IVec3 twice(const IVec3& a) { return add(a, a); }

}  // namespace

const std::vector<Cone>& root_cones(RootKind kind) {
  static const std::vector<Cone> cube = make_cube_roots();
  static const std::vector<Cone> octa = make_octahedron_roots();
  return kind == RootKind::cube ? cube : octa;
}

const std::vector<IVec3>& root_planes(RootKind kind) {
  static const std::vector<IVec3> cube = {{1, -1, 0}, {1, 1, 0}, {0, 1, -1},
                                          {0, 1, 1},  {1, 0, -1}, {1, 0, 1}};
  static const std::vector<IVec3> octa = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  return kind == RootKind::cube ? cube : octa;
}

// Cone coordinates transform linearly from parent to child (DESIGN §1); the
// same linear maps applied to the forms give the child's forms, up to a
// positive factor that `reduce` removes.
Cone child_cone(const Cone& p, int i) {
  const Vec3 &a = p.ray[0], &b = p.ray[1], &c = p.ray[2];
  const IVec3 &A = p.form[0], &B = p.form[1], &C = p.form[2];
  Cone k;
  switch (i) {
    case 0:
      k.ray = {a, mid(a, b), mid(c, a)};
      k.form = {sub(sub(A, B), C), twice(B), twice(C)};
      break;
    case 1:
      k.ray = {mid(a, b), b, mid(b, c)};
      k.form = {twice(A), sub(sub(B, C), A), twice(C)};
      break;
    case 2:
      k.ray = {mid(c, a), mid(b, c), c};
      k.form = {twice(A), twice(B), sub(sub(C, A), B)};
      break;
    case 3:
      k.ray = {mid(b, c), mid(c, a), mid(a, b)};
      k.form = {sub(add(B, C), A), sub(add(C, A), B), sub(add(A, B), C)};
      break;
    default:
      throw InternalError("child index out of range");
  }
  finish(k);
  return k;
}

std::array<IVec3, 3> split_forms(const Cone& k) {
  const IVec3 &A = k.form[0], &B = k.form[1], &C = k.form[2];
  return {reduce(sub(sub(A, B), C)), reduce(sub(sub(B, C), A)), reduce(sub(sub(C, A), B))};
}

double exact_det(const Vec3& a, const Vec3& b, const Vec3& c) {
  // Ray directions are dyadic with few bits: each product and sum below is
  // exact in double for the depths tetratree allows. fma-free by build flags.
  const double d = a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
                   a[2] * (b[0] * c[1] - b[1] * c[0]);
  TETRATREE_CHECK(std::isfinite(d), "non-finite determinant");
  return d;
}

}  // namespace tetratree
