// OFF (ASCII): keyword [ST][C][N]OFF, counts "V F [E]", one vertex per line
// (x y z first; normals, colours, texture coordinates after are ignored), one
// face per line ("k i1 .. ik", a colour after is ignored). '#' starts a comment.
// The counts are binding: fewer records is a truncated file, more is an error.
#pragma once
#include <string>
#include <vector>

#include "tetratree/mesh/mesh.h"

namespace tetratree {

// Reads an OFF file (see mesh_io.h's read_mesh for the checks; the counts are
// checked against the file's size before the rest of the file is read).
// Throws InputError naming the file and the problem.
Mesh read_off(const std::string& path);

// The text of an OFF file of the geometry (17 significant digits).
std::string off_text(const std::vector<Vec3>& points, const std::vector<Tri>& triangles);
// Writes it atomically (output.h); throws OutputError.
void write_off(const std::string& path, const std::vector<Vec3>& points, const std::vector<Tri>& triangles);

}  // namespace tetratree
