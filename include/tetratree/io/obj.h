// OBJ: "v x y z [w]" and "f v1 v2 v3 ..." where each corner is v, v/vt, v//vn
// or v/vt/vn; indices count from 1, negative ones from the last vertex read.
// Every other statement (vt, vn, g, o, s, usemtl, l...) carries nothing we use.
#pragma once
#include <string>
#include <vector>

#include "tetratree/mesh/mesh.h"

namespace tetratree {

// Reads an OBJ file (see mesh_io.h's read_mesh for the checks).
// Throws InputError naming the file and the problem.
Mesh read_obj(const std::string& path);

// The text of an OBJ file of the geometry (17 significant digits).
std::string obj_text(const std::vector<Vec3>& points, const std::vector<Tri>& triangles);
// Writes it atomically (output.h); throws OutputError.
void write_obj(const std::string& path, const std::vector<Vec3>& points, const std::vector<Tri>& triangles);

}  // namespace tetratree
