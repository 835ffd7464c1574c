// Mesh input and output, all formats (one header per format: off.h, obj.h,
// ply.h, stl.h; safe output files: output.h).
//
// Reading: OFF, OBJ, PLY and STL with strict parsers of our own (CGAL's
// polygon-soup readers are too lenient to report every bad input; parse.cpp
// says where), then validated (see read_mesh). Each reader reads the file's
// header first and checks what it announces against the file's size before
// reading the rest at once. Writing: PLY (binary little-endian by default,
// ASCII on request) with per-face integer properties, OFF and OBJ for plain
// geometry. Every writer is atomic (output.h): a failed run never leaves a
// partial file.
#pragma once
#include <string>
#include <string_view>
#include <vector>

#include "tetratree/io/obj.h"
#include "tetratree/io/off.h"
#include "tetratree/io/output.h"
#include "tetratree/io/ply.h"
#include "tetratree/io/stl.h"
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
// unparsable file (a header announcing more than the file can hold fails
// before the rest is read), an unknown format, NaN or infinite coordinates,
// face indices out of range, faces with fewer than three vertices, no faces.
Mesh read_mesh(const std::string& path);

// Writes by extension: .ply (binary, no properties), .off or .obj.
void write_mesh(const std::string& path, const std::vector<Vec3>& points,
                const std::vector<Tri>& triangles);

// The whole content of a text file (throws InputError: missing, a directory,
// unreadable, empty).
std::string read_text_file(const std::string& path);

// A decimal number as the mesh readers read coordinates: the nearest double
// (correctly rounded, locale-independent, a leading '+' allowed; "nan"/"inf"
// accepted, beyond the double range saturated). False if `text` is not a number.
bool parse_decimal(std::string_view text, double& out);

}  // namespace tetratree
