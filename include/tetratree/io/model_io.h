// Reading and writing a Model (model/model.h), by the file's extension:
//
//   .ttx  the exact model as text (version 2; version 1 is still read):
//
//     tetratree-model 2
//     roots cube|octahedron
//     apex X Y Z                  rationals: the double apex exactly
//     depth D                     uniform tree, or:
//     leaves N K1 ... KN          adaptive tree: its leaf keys (node_key.h)
//     input P T HASH              fingerprint of the input mesh: P points,
//                                 T triangles, 16 hex digits (model.h)
//     deformed_apex X Y Z         optional, with deformed_rays: a deformed tree
//     deformed_rays R             then R lines "IX IY IZ X Y Z": ray id
//                                 (dyadic, exact) and its deformed vector
//     input_points N              vertices [0, N) are the input's, as given
//     vertices M                  then M lines: "X Y Z" for the N input
//                                 vertices, then for each new vertex
//                                 "X Y Z e A B DX DY DZ" (on input edge A-B,
//                                 cut by the plane of normal D) or
//                                 "X Y Z f T DX DY DZ" (inside input
//                                 triangle T, on the line through O along D)
//     triangles F                 then F lines "A B C NODE SOURCE CASE"
//     end
//
//     A rational is "P" or "P/Q" in decimal, Q > 0 (lowest terms on write).
//     '#' starts a comment. Version 1 ("tetratree-exact 1") has no input,
//     deformed_* or support fields: its new vertices read with support kind
//     `unknown`.
//   .ttb  the same content in a compact little-endian binary form (exact
//         rationals as GMP limbs), for programs that chain commands.
//   .ply  doubles only: read back as an *approximate* model (model.h). Vertex
//         properties support_kind (uchar: 0 input, 1 edge, 2 face, 3 unknown),
//         support_a, support_b (uint); face properties node, source (uint),
//         case (int); header comments record the tree and the fingerprint.
//
// Every reader throws InputError naming the file (and the line, for text) on
// any problem: it checks counts against the file's size before reserving
// memory, and every number strictly. Writers are atomic (io/mesh_io.h) and
// throw OutputError; UsageError for a model that cannot be written in that
// format (no exact coordinates for .ttx/.ttb).
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "tetratree/model/model.h"

namespace tetratree {

enum class ModelFormat { ttx, ttb, ply };
// By extension (case-insensitive); throws UsageError for any other.
ModelFormat model_format_from_path(const std::string& path);
bool is_model_path(const std::string& path);  // .ttx, .ttb or .ply

struct ModelWriteOptions {
  bool ascii = false;                      // .ply: ASCII instead of binary little-endian
  std::vector<std::string> comments;       // .ply: extra header comments
  // .ply: per-face colours (uchar red green blue), one per triangle or none.
  std::vector<std::array<std::uint8_t, 3>> face_colors;
  std::vector<std::int32_t> layer;         // .ply: face property 'layer' (query/layers.h), if not empty
};

Model read_model(const std::string& path);
void write_model(const std::string& path, const Model& model, const ModelWriteOptions& options = {});

// The formats one by one, to a string and from bytes in memory (`name` is the
// file name used in error messages).
std::string ttx_text(const Model& model);
Model parse_ttx(const std::string& text, const std::string& name);
std::string ttb_bytes(const Model& model);
Model parse_ttb(const std::string& bytes, const std::string& name);

// Header comments recorded in a tetratree PLY so that it describes its tree
// and its input: "tetratree <Tree::describe()>", for adaptive trees
// "tetratree-leaves K1 K2 ...", and "tetratree-input P T HASH".
std::vector<std::string> model_comments(const Model& model);

}  // namespace tetratree
