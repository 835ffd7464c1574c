// Mesh input and output.
//
// Reading: OFF, OBJ, PLY and STL with strict parsers of our own (CGAL's
// polygon-soup readers are too lenient to report every bad input; mesh_io.cpp
// says where), then validated (see read_mesh). Writing: PLY (binary
// little-endian by default, ASCII on request) with per-face integer
// properties, OFF and OBJ for plain geometry. Every writer is atomic: it
// writes a temporary file beside the target and renames it at the end, so a
// failed run never leaves a partial file.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "tetratree/mesh/mesh.h"

namespace tetratree {

enum class MeshFormat { off, obj, ply, stl };

// Format from the file name's extension (case-insensitive).
// Throws InputError(path, "unknown mesh format '.ext' (expected ...)").
MeshFormat format_from_path(const std::string& path);

// Reads a mesh, keeping the file's vertex and face order (see mesh.h for the
// fanning of polygons). STL lists three corners per triangle: corners with
// equal coordinates become one vertex, numbered in order of first appearance.
// Throws InputError naming the file and the problem for:
// missing/unreadable file, a directory, an empty file, a truncated or
// unparsable file, an unknown format, NaN or infinite coordinates, face
// indices out of range, faces with fewer than three vertices, no faces.
Mesh read_mesh(const std::string& path);

// Per-face integer properties of an output PLY (each empty or one per triangle).
struct FaceProperties {
  std::vector<std::uint32_t> node;    // leaf key (tree.h), written as uint
  std::vector<std::uint32_t> source;  // input triangle index, written as uint
  std::vector<std::int32_t> kase;     // case code (cases.h), written as int "case"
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

// Writes a PLY: vertex x y z as double followed by the non-empty properties
// among support_kind, support_a, support_b; face vertex_indices (uchar count,
// uint indices) followed by the non-empty properties among node, source, case,
// layer.
// `comments` become header comment lines (they must not contain newlines).
// Throws OutputError on failure; the target is untouched then.
void write_ply(const std::string& path, const std::vector<Vec3>& points,
               const std::vector<Tri>& triangles, const FaceProperties& faces,
               const std::vector<std::string>& comments, bool binary = true,
               const VertexProperties& vertices = {});

// Reads a PLY written by write_ply (binary or ASCII; vertex x y z as float or
// double and optional support_kind, support_a, support_b; optional uint/int
// face properties node, source, case, layer).
// Throws InputError on anything else.
PlyModel read_ply_model(const std::string& path);

// Plain geometry writers (atomic, throw OutputError).
void write_off(const std::string& path, const std::vector<Vec3>& points,
               const std::vector<Tri>& triangles);
void write_obj(const std::string& path, const std::vector<Vec3>& points,
               const std::vector<Tri>& triangles);

// Writes by extension: .ply (binary, no properties), .off or .obj.
void write_mesh(const std::string& path, const std::vector<Vec3>& points,
                const std::vector<Tri>& triangles);

// Atomic output file: content goes to a temporary file beside `path`; commit()
// renames it onto `path`. Destroyed uncommitted, it removes the temporary.
class AtomicFile {
 public:
  explicit AtomicFile(std::string path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  const std::string& temp_path() const { return temp_; }
  void commit();  // throws OutputError

 private:
  std::string path_, temp_;
  bool committed_ = false;
};

// Writes text to a file atomically (AtomicFile); throws OutputError.
void write_text_file(const std::string& path, const std::string& text);

}  // namespace tetratree
