// PLY: a header of elements and their properties, then the data in ASCII or
// binary (either byte order). One generic reader serves read_ply (any PLY
// with vertex x y z and a face list) and read_ply_model (tetratree's own
// family, with per-face node, source and case). The header is read and its
// counts checked against the file's size before the rest is read.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "tetratree/mesh/mesh.h"

namespace tetratree {

// Reads any PLY mesh (see mesh_io.h's read_mesh for the checks).
// Throws InputError naming the file and the problem.
Mesh read_ply(const std::string& path);

// Per-face integer properties of an output PLY (each empty or one per triangle).
struct FaceProperties {
  std::vector<std::uint32_t> node;    // leaf key (tree.h), written as uint
  std::vector<std::uint32_t> source;  // input triangle index, written as uint
  std::vector<std::int32_t> kase;     // case code (cases.h), written as int "case"
  std::vector<std::array<std::uint8_t, 3>> color;  // written as uchar red, green, blue (viewers show it)
  std::vector<std::int32_t> layer;    // depth layer seen from the apex (query/layers.h), int "layer"
};

// Per-vertex integer properties of an output PLY (each empty or one per
// vertex): where each vertex lies in the input (io/model_io.h).
struct VertexProperties {
  std::vector<std::uint8_t> support_kind;  // written as uchar
  std::vector<std::uint32_t> support_a, support_b;  // written as uint
};

// A PLY as tetratree writes it, read back: geometry, vertex and face
// properties, and the header comments (without the leading "comment ").
struct PlyModel {
  std::vector<Vec3> points;
  std::vector<Tri> triangles;
  VertexProperties vertices;
  FaceProperties faces;
  std::vector<std::string> comments;
};

// The bytes of a PLY: vertex x y z as double followed by the non-empty
// properties among support_kind, support_a, support_b; face vertex_indices
// (uchar count, uint indices) followed by the non-empty properties among
// node, source, case. `comments` become header comment lines (no newlines).
std::string ply_bytes(const std::vector<Vec3>& points, const std::vector<Tri>& triangles,
                      const FaceProperties& faces, const std::vector<std::string>& comments, bool binary = true,
                      const VertexProperties& vertices = {});
// Writes them atomically (output.h); throws OutputError, the target untouched then.
void write_ply(const std::string& path, const std::vector<Vec3>& points,
               const std::vector<Tri>& triangles, const FaceProperties& faces,
               const std::vector<std::string>& comments, bool binary = true,
               const VertexProperties& vertices = {});

// Reads a PLY written by write_ply (binary or ASCII; vertex x y z as float or
// double and optional support_kind, support_a, support_b; optional uint/int
// face properties node, source, case).
// Throws InputError on anything else.
PlyModel read_ply_model(const std::string& path);

}  // namespace tetratree
