// STL, binary or ASCII. STL has no shared vertices: each triangle lists its
// three corners. Corners with equal coordinates become one vertex, numbered in
// order of first appearance (as CGAL's reader does), so that the mesh keeps its
// connectivity. Non-finite corners are rejected before merging.
#pragma once
#include <string>

#include "tetratree/mesh/mesh.h"

namespace tetratree {

// Reads an STL file; a binary file's triangle count is checked against the
// file's size before the rest is read. Throws InputError naming the file.
Mesh read_stl(const std::string& path);

}  // namespace tetratree
