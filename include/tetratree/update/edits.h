// Mesh edits (issue 11): what an update applies to the input mesh.
//
// An edit file has one edit per line ('#' starts a comment, blank lines are
// skipped), applied in order:
//   v I X Y Z   move vertex I to (X, Y, Z)
//   a X Y Z     add a vertex (numbered after the last one)
//   f I J K     add a triangle (numbered after the last one)
//   r F         remove triangle F
// Coordinates are decimals read as the double nearest to them, exactly as the
// mesh readers read vertices (parse_decimal in io/mesh_io.h), since a mesh
// holds doubles; they must be finite.
//
// Removed triangles keep their number, so that every other triangle keeps its
// index and the model's provenance (`source`) stays valid: a removed triangle
// stays in Mesh::triangles as a *tombstone*, (a, a, a) with a its first corner.
// A tombstone has zero area, so remeshing and verifying drop it like any other
// zero-area input triangle, and a mesh file written with its tombstones
// (faces "3 a a a") describes the edited mesh exactly: `remesh --tree` of it
// is the model that `update` makes. A triangle whose three corners are one
// vertex counts as removed (`r` on it is an error; `f I I I` is refused).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "tetratree/mesh/mesh.h"

namespace tetratree {

struct Edit {
  enum class Kind : std::uint8_t {
    move_vertex,  // index, point
    add_vertex,   // point
    add_face,     // corners
    remove_face,  // index
    set_face,     // index, corners (from a whole new mesh whose face differs)
  };
  Kind kind = Kind::move_vertex;
  std::uint32_t index = 0;
  Vec3 point{0, 0, 0};
  Tri corners{0, 0, 0};
  std::size_t line = 0;  // 1-based line in `Edits::file`, 0 when not from a file
};

struct Edits {
  std::string file;  // named in error messages
  std::vector<Edit> list;
};

// True for a removed triangle's tombstone (three equal corners).
inline bool is_removed(const Tri& t) { return t[0] == t[1] && t[1] == t[2]; }

// Parses an edit file's text; `file` names it in errors. Syntax only (unknown
// command, wrong token count, bad number, non-finite coordinate, negative
// index): throws InputError "FILE: line N: problem".
Edits parse_edits(const std::string& text, const std::string& file);
Edits read_edits(const std::string& path);  // reads and parses a file

// The edits that turn `old_mesh` into `new_mesh` (same vertex and triangle
// counts, triangles matched by position): a move for every vertex whose
// coordinates differ, a set_face for every triangle whose corners differ.
// Throws InputError naming `new_file` when the counts differ.
Edits diff_meshes(const Mesh& old_mesh, const Mesh& new_mesh, const std::string& new_file);

// The edited mesh. Checks every edit against the mesh as edited so far:
// vertex and triangle indices in range, a removed triangle removed only once,
// an added triangle with corners not all equal. Throws InputError
// "FILE: line N: problem" (nothing is changed in `mesh`).
Mesh apply(const Mesh& mesh, const Edits& edits);

// The same on `mesh` itself, in O(edits) (plus the arrays' growth): the same
// checks and errors; on an error every change made so far is undone, so that
// `mesh` is left as it was.
void apply_in_place(Mesh& mesh, const Edits& edits);

}  // namespace tetratree
