// A headless z-buffer rasterizer with flat shading: what a person sees of a
// triangle mesh from a direction, with no display and no GPU.
//
// View: orthographic, the mesh fitted to the picture with a margin. The
// viewer sits at azimuth A and elevation E (degrees) around the y axis (y is
// up, as in most OFF/OBJ files): direction from the mesh to the eye
// (cos E sin A, sin E, cos E cos A); A = E = 0 looks down -z.
// Shading: each triangle gets its colour times (0.3 + 0.7 |n·v|), n its unit
// normal and v the view direction (two-sided: meshes need not be oriented).
// Pixel (x, y) samples the point at its centre; a triangle covers it when the
// centre is inside or on its projected edges. The nearest triangle wins; on an
// exact depth tie the lower triangle index wins, so the picture does not
// depend on anything but the input. Zero-area projections are skipped.
#pragma once
#include <cstdint>
#include <vector>

#include "tetratree/mesh/mesh.h"
#include "tetratree/render/image.h"

namespace tetratree {

struct RenderOptions {
  int width = 800, height = 600;
  double azimuth = 30, elevation = 20;  // degrees
  bool edges = false;                   // darken pixels within 0.75 px of a triangle's edge
  Rgb background{255, 255, 255};
};

struct Rendering {
  Image image;
  // Triangle drawn at each pixel (row-major, as image), -1 for background.
  std::vector<std::int64_t> id;
  std::int64_t id_at(int x, int y) const { return id[static_cast<std::size_t>(y) * image.width + x]; }
};

// Where a point lands in the picture (pixel coordinates, x right, y down;
// pixel (i, j) covers [i, i+1) x [j, j+1)) and its depth (larger = nearer).
struct Projector {
  Vec3 right, up, eye;  // orthonormal: eye points at the viewer
  double scale = 1, cx = 0, cy = 0, ox = 0, oy = 0;
  int shift = 0;  // points are first scaled by 2^shift (meshes beyond 2^±500 in size)
  Vec3 scaled(const Vec3& p) const;
  std::array<double, 3> project(const Vec3& p) const;
};
// The projection render() uses for these points (the used ones) and options.
Projector make_projector(const std::vector<Vec3>& points, const std::vector<Tri>& triangles,
                         const RenderOptions& options);

// The flat-shaded colour of triangle (a, b, c) drawn with colour `c` (what
// render() puts on its pixels, before --edges darkening).
Rgb shade(const Projector& pr, const Vec3& a, const Vec3& b, const Vec3& c, Rgb color);

// Draws `triangles` over `points` with one colour per triangle.
// Preconditions: colors.size() == triangles.size(), width and height in
// 1..16384 (UsageError otherwise), indices into points.
Rendering render(const std::vector<Vec3>& points, const std::vector<Tri>& triangles,
                 const std::vector<Rgb>& colors, const RenderOptions& options);

}  // namespace tetratree
