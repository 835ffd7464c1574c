// Colours for the pictures and viewer files: per leaf, root, case, source,
// depth layer, and the paper's "shared" triangles (Figure 5).
//
// Leaf colours: leaves that share a face (a part of positive area of a cone
// face) get different colours. The leaf adjacency is computed exactly from the
// tree's rays (dyadic, scaled to integers): two leaf faces are shared when
// they lie in one plane through O and their angular sectors overlap. The
// colouring is greedy in the tree's depth-first leaf order, each leaf taking,
// among the palette entries its coloured neighbours do not use, the one used
// least so far (ties: lowest index): deterministic for a given tree.
#pragma once
#include <cstdint>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "tetratree/render/image.h"
#include "tetratree/tree/tree.h"

namespace tetratree {

enum class ColorBy { leaf, root, kase, source, layer, shared };
ColorBy color_by_from_name(const std::string& name);  // "leaf", "root", "case", ...; throws UsageError
const char* color_by_name(ColorBy c);

// Pairs (i, j), i < j, of indices into tree.leaves() whose cones share part of
// a face. Cost O(leaves · faces in the same plane).
std::vector<std::pair<std::size_t, std::size_t>> leaf_adjacency(const Tree& tree);

// Palette index of every leaf (the greedy colouring above).
std::unordered_map<NodeKey, std::size_t> leaf_coloring(const Tree& tree);

// Entry i of the fixed palette (12 distinct hues; beyond, generated hues).
Rgb palette(std::size_t i);

// The "shared" colour (green, as in the paper) and the colour of the others.
constexpr Rgb kSharedGreen{40, 170, 60};
constexpr Rgb kUnsharedGrey{200, 200, 200};

// The colour of a case code (cases.h): grey for 0 (whole), palette(code − 1)
// otherwise; `render --color case` and the case plot of `table` use it.
Rgb case_color(std::int32_t code);

// Which input triangles are shared: their pieces lie in more than one leaf.
// `source` and `node` per output triangle; result has `input_triangles` entries.
std::vector<bool> shared_sources(std::size_t input_triangles, const std::vector<std::uint32_t>& source,
                                 const std::vector<NodeKey>& node);

// One colour per output triangle of a model. `layer` (per triangle) is used by
// ColorBy::layer and must then be given (UsageError otherwise). `source` is
// needed by source and shared, `kase` by kase.
struct FaceColorInput {
  const Tree* tree = nullptr;
  const std::vector<NodeKey>* node = nullptr;
  const std::vector<std::uint32_t>* source = nullptr;
  const std::vector<std::int32_t>* kase = nullptr;
  const std::vector<std::int32_t>* layer = nullptr;
};
std::vector<Rgb> face_colors(ColorBy by, const FaceColorInput& in);

}  // namespace tetratree
