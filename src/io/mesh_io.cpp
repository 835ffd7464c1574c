// Mesh input and output by format (see mesh_io.h for the contract); the
// readers and writers of each format are in off.cpp, obj.cpp, ply.cpp, stl.cpp.
//
// Why our own parsers and not CGAL's soup readers (CGAL 5.5.1): those readers
// are built to be forgiving, and some of their forgiveness silently changes
// the mesh instead of failing, which "validate afterwards" cannot undo:
//  - read_OBJ skips to the next ' ' after each face index, so a face written
//    with tabs ("f 1\t2\t3") comes back as the one-vertex face [0]; its index
//    check is off by one (index n+1 of n vertices is accepted);
//  - read_STL merges corners in a std::map<Point,int>, whose ordering breaks
//    on NaN (a NaN corner may be merged into an unrelated vertex and vanish);
//  - read_PLY indexes the last element for a "property" line that precedes
//    any "element" (undefined behaviour), resizes a face list to whatever
//    count the file says (a corrupt uint count asks for gigabytes), and the
//    stream overload prints to std::cerr by default;
//  - in every text format a "nan" or "inf" coordinate is only a failed
//    `is >> double`, so the error cannot say which vertex is at fault.
// The formats are small, so each gets a strict parser of its own that reports the
// exact problem (line, vertex, face) and never prints anything (parse.cpp
// holds what they share). Numbers are
// converted with std::from_chars: correctly rounded (the same doubles CGAL's
// reader gets) and independent of the C locale.
#include "tetratree/io/mesh_io.h"

#include "model_common.h"

#include "parse.h"
#include "tetratree/error.h"

namespace tetratree {

MeshFormat format_from_path(const std::string& path) {
  const std::string ext = lower_extension(path);
  if (ext == ".off") return MeshFormat::off;
  if (ext == ".obj") return MeshFormat::obj;
  if (ext == ".ply") return MeshFormat::ply;
  if (ext == ".stl") return MeshFormat::stl;
  throw InputError(path, ext.empty() ? "unknown mesh format (no file extension; expected .off, .obj, .ply or .stl)"
                                     : "unknown mesh format " + io_detail::shown(ext) +
                                           " (expected .off, .obj, .ply or .stl)");
}

Mesh read_mesh(const std::string& path) {
  io_detail::check_input_path(path);  // missing, directory: before the extension
  switch (format_from_path(path)) {
    case MeshFormat::off: return read_off(path);
    case MeshFormat::obj: return read_obj(path);
    case MeshFormat::stl: return read_stl(path);
    case MeshFormat::ply: return read_ply(path);
  }
  throw InternalError("internal: read_mesh: unhandled MeshFormat");
}

void write_mesh(const std::string& path, const std::vector<Vec3>& points, const std::vector<Tri>& triangles) {
  const std::string ext = lower_extension(path);
  if (ext == ".ply") return write_ply(path, points, triangles, {}, {}, true);
  if (ext == ".off") return write_off(path, points, triangles);
  if (ext == ".obj") return write_obj(path, points, triangles);
  throw OutputError(path, "unknown output format " + io_detail::shown(ext) + " (expected .ply, .off or .obj)");
}

std::string read_text_file(const std::string& path) { return read_model_file(path); }

bool parse_decimal(std::string_view text, double& out) { return io_detail::parse_double(text, out); }

}  // namespace tetratree
