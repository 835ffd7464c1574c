#include "tetratree/render/raster.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "tetratree/error.h"
#include "tetratree/numbers/vec.h"

namespace tetratree {

namespace {

using vec::cross;
using vec::dot;
using vec::sub;

Vec3 unit(const Vec3& v) {
  const double n = std::sqrt(dot(v, v));
  return {v[0] / n, v[1] / n, v[2] / n};
}

constexpr double kMargin = 0.05;  // share of the picture left free on each side

}  // namespace

Vec3 Projector::scaled(const Vec3& p) const {
  return shift == 0 ? p : Vec3{std::ldexp(p[0], shift), std::ldexp(p[1], shift), std::ldexp(p[2], shift)};
}

std::array<double, 3> Projector::project(const Vec3& p0) const {
  const Vec3 p = scaled(p0);
  const double u = dot(p, right), v = dot(p, up), w = dot(p, eye);
  return {ox + (u - cx) * scale, oy - (v - cy) * scale, w};
}

Projector make_projector(const std::vector<Vec3>& points, const std::vector<Tri>& triangles,
                         const RenderOptions& o) {
  constexpr double kDeg = 3.14159265358979323846 / 180.0;
  const double az = o.azimuth * kDeg, el = o.elevation * kDeg;
  Projector pr;
  pr.eye = {std::cos(el) * std::sin(az), std::sin(el), std::cos(el) * std::cos(az)};
  // Right is horizontal (perpendicular to y and the eye); at the poles
  // (elevation ±90°) it follows the azimuth instead.
  pr.right = std::abs(std::cos(el)) > 1e-9 ? unit(cross(Vec3{0, 1, 0}, pr.eye)) : Vec3{std::cos(az), 0, -std::sin(az)};
  pr.up = cross(pr.eye, pr.right);
  // A mesh far from unit size (a cube of 1e-310, of 1e300) is drawn as its
  // copy scaled by a power of two, so that its spans and the scale that maps
  // them to pixels neither underflow nor overflow.
  double big = 0;
  for (const Tri& t : triangles)
    for (std::uint32_t v : t)
      for (double x : points[v]) big = std::max(big, std::abs(x));
  if (big > 0 && std::isfinite(big) && (big < 0x1p-500 || big > 0x1p500)) pr.shift = -std::ilogb(big);
  double lo[2] = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  double hi[2] = {-lo[0], -lo[1]};
  for (const Tri& t : triangles)
    for (std::uint32_t v : t) {
      const Vec3 p = pr.scaled(points[v]);
      const double u = dot(p, pr.right), w = dot(p, pr.up);
      lo[0] = std::min(lo[0], u), hi[0] = std::max(hi[0], u);
      lo[1] = std::min(lo[1], w), hi[1] = std::max(hi[1], w);
    }
  if (triangles.empty()) lo[0] = lo[1] = hi[0] = hi[1] = 0;
  const double span_u = std::max(hi[0] - lo[0], 1e-300), span_v = std::max(hi[1] - lo[1], 1e-300);
  pr.scale = (1 - 2 * kMargin) * std::min(o.width / span_u, o.height / span_v);
  pr.cx = 0.5 * (lo[0] + hi[0]);
  pr.cy = 0.5 * (lo[1] + hi[1]);
  pr.ox = 0.5 * o.width;
  pr.oy = 0.5 * o.height;
  return pr;
}

Rgb shade(const Projector& pr, const Vec3& a0, const Vec3& b0, const Vec3& c0, Rgb color) {
  const Vec3 a = pr.scaled(a0), b = pr.scaled(b0), c = pr.scaled(c0);
  const Vec3 n = cross(sub(b, a), sub(c, a));
  const double nn = std::sqrt(dot(n, n));
  const double light = 0.3 + 0.7 * (nn > 0 ? std::abs(dot(n, pr.eye)) / nn : 0.0);
  Rgb out;
  for (int k = 0; k < 3; ++k) out[k] = static_cast<std::uint8_t>(std::lround(color[k] * light));
  return out;
}

Rendering render(const std::vector<Vec3>& points, const std::vector<Tri>& triangles, const std::vector<Rgb>& colors,
                 const RenderOptions& o) {
  if (o.width < 1 || o.height < 1 || o.width > 16384 || o.height > 16384)
    throw UsageError("picture size must be 1..16384 pixels each way");
  TETRATREE_CHECK(colors.size() == triangles.size(), "render: one colour per triangle needed");
  const Projector pr = make_projector(points, triangles, o);
  Rendering out;
  out.image = Image(o.width, o.height, o.background);
  const std::size_t npix = static_cast<std::size_t>(o.width) * o.height;
  out.id.assign(npix, -1);
  std::vector<double> depth(npix, -std::numeric_limits<double>::infinity());
  std::vector<float> edge_dist(o.edges ? npix : 0, 0.0f);

  for (std::size_t t = 0; t < triangles.size(); ++t) {
    const Tri& tri = triangles[t];
    std::array<std::array<double, 3>, 3> q;
    for (int k = 0; k < 3; ++k) q[k] = pr.project(points[tri[k]]);
    // Signed doubled area in pixel space; the edge functions below are
    // normalised by it so that both orientations rasterise alike.
    const double area = (q[1][0] - q[0][0]) * (q[2][1] - q[0][1]) - (q[2][0] - q[0][0]) * (q[1][1] - q[0][1]);
    if (!(std::abs(area) > 0)) continue;
    const int x0 = std::max(0, static_cast<int>(std::floor(std::min({q[0][0], q[1][0], q[2][0]}))));
    const int x1 = std::min(o.width - 1, static_cast<int>(std::ceil(std::max({q[0][0], q[1][0], q[2][0]}))));
    const int y0 = std::max(0, static_cast<int>(std::floor(std::min({q[0][1], q[1][1], q[2][1]}))));
    const int y1 = std::min(o.height - 1, static_cast<int>(std::ceil(std::max({q[0][1], q[1][1], q[2][1]}))));
    if (x0 > x1 || y0 > y1) continue;
    // Edge k is opposite vertex k; its length converts a barycentric
    // coordinate into a distance in pixels (for --edges).
    double len[3];
    for (int k = 0; k < 3; ++k) {
      const auto& a = q[(k + 1) % 3];
      const auto& b = q[(k + 2) % 3];
      len[k] = std::hypot(b[0] - a[0], b[1] - a[1]);
    }
    const Rgb shaded = shade(pr, points[tri[0]], points[tri[1]], points[tri[2]], colors[t]);
    for (int y = y0; y <= y1; ++y) {
      const double py = y + 0.5;
      for (int x = x0; x <= x1; ++x) {
        const double px = x + 0.5;
        double w[3];
        for (int k = 0; k < 3; ++k) {
          const auto& a = q[(k + 1) % 3];
          const auto& b = q[(k + 2) % 3];
          w[k] = ((b[0] - a[0]) * (py - a[1]) - (px - a[0]) * (b[1] - a[1])) / area;
        }
        if (w[0] < 0 || w[1] < 0 || w[2] < 0) continue;
        const double z = w[0] * q[0][2] + w[1] * q[1][2] + w[2] * q[2][2];
        const std::size_t i = static_cast<std::size_t>(y) * o.width + x;
        if (!(z > depth[i])) continue;  // nearer only: ties keep the lower index
        depth[i] = z;
        out.id[i] = static_cast<std::int64_t>(t);
        out.image.set(x, y, shaded);
        if (o.edges) {
          double d = std::numeric_limits<double>::infinity();
          for (int k = 0; k < 3; ++k) d = std::min(d, w[k] * std::abs(area) / len[k]);
          edge_dist[i] = static_cast<float>(d);
        }
      }
    }
  }
  if (o.edges)
    for (std::size_t i = 0; i < npix; ++i)
      if (out.id[i] >= 0 && edge_dist[i] < 0.75f)
        for (int c = 0; c < 3; ++c) out.image.rgb[3 * i + c] = static_cast<std::uint8_t>(out.image.rgb[3 * i + c] / 3);
  return out;
}

}  // namespace tetratree
