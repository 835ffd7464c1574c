#include "tetratree/render/colors.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "tetratree/error.h"
#include "tetratree/numbers/ivec.h"

namespace tetratree {

ColorBy color_by_from_name(const std::string& name) {
  for (ColorBy c : {ColorBy::leaf, ColorBy::root, ColorBy::kase, ColorBy::source, ColorBy::layer, ColorBy::shared})
    if (name == color_by_name(c)) return c;
  throw UsageError("unknown colouring '" + name + "' (expected leaf, root, case, source, layer or shared)");
}

const char* color_by_name(ColorBy c) {
  switch (c) {
    case ColorBy::leaf: return "leaf";
    case ColorBy::root: return "root";
    case ColorBy::kase: return "case";
    case ColorBy::source: return "source";
    case ColorBy::layer: return "layer";
    case ColorBy::shared: return "shared";
  }
  return "?";
}

namespace {

// A ray scaled to integers: tree rays are dyadic with denominators at most
// 2^(kMaxDepth-1) and components in [-1, 1], so this is exact.
IVec3 scaled(const Vec3& r) {
  IVec3 out;
  for (int k = 0; k < 3; ++k) {
    const double s = std::ldexp(r[k], kMaxDepth);
    TETRATREE_CHECK(s == std::trunc(s) && std::abs(s) <= std::ldexp(1.0, kMaxDepth + 1), "leaf_adjacency: ray not dyadic");
    out[k] = static_cast<std::int64_t>(s);
  }
  return out;
}

// sign of (u × v) · n, exactly (components of u, v below 2^16, of n below 2^40).
int orient(const IVec3& u, const IVec3& v, const IVec3& n) {
  int128 s = 0;
  for (int k = 0; k < 3; ++k) {
    const int128 c = int128(u[(k + 1) % 3]) * v[(k + 2) % 3] - int128(u[(k + 2) % 3]) * v[(k + 1) % 3];
    s += c * n[k];
  }
  return (s > 0) - (s < 0);
}

struct Face {
  std::size_t leaf;
  IVec3 a, b;  // its sector, counter-clockwise about the group's normal
};

}  // namespace

std::vector<std::pair<std::size_t, std::size_t>> leaf_adjacency(const Tree& tree) {
  const std::vector<NodeKey> leaves = tree.leaves();
  std::map<IVec3, std::vector<Face>> by_plane;  // ordered: deterministic
  for (std::size_t i = 0; i < leaves.size(); ++i) {
    const Cone c = tree.cone(leaves[i]);
    for (int k = 0; k < 3; ++k) {
      const IVec3 n = lex_normalized(c.plane[k]);
      Face f{i, scaled(c.ray[(k + 1) % 3]), scaled(c.ray[(k + 2) % 3])};
      if (orient(f.a, f.b, n) < 0) std::swap(f.a, f.b);
      by_plane[n].push_back(f);
    }
  }
  std::set<std::pair<std::size_t, std::size_t>> pairs;
  for (const auto& [n, faces] : by_plane)
    for (std::size_t p = 0; p < faces.size(); ++p)
      for (std::size_t q = p + 1; q < faces.size(); ++q) {
        const Face& f = faces[p];
        const Face& g = faces[q];
        if (f.leaf == g.leaf) continue;
        // Two sectors narrower than a half-turn overlap in an open set iff
        // each starts before the other ends.
        if (orient(f.a, g.b, n) > 0 && orient(g.a, f.b, n) > 0)
          pairs.insert({std::min(f.leaf, g.leaf), std::max(f.leaf, g.leaf)});
      }
  return {pairs.begin(), pairs.end()};
}

std::unordered_map<NodeKey, std::size_t> leaf_coloring(const Tree& tree) {
  const std::vector<NodeKey> leaves = tree.leaves();
  std::vector<std::vector<std::size_t>> nbr(leaves.size());
  for (const auto& [i, j] : leaf_adjacency(tree)) nbr[i].push_back(j), nbr[j].push_back(i);
  constexpr std::size_t kPalette = 12;
  std::vector<std::size_t> color(leaves.size(), SIZE_MAX), used;
  for (std::size_t i = 0; i < leaves.size(); ++i) {
    std::vector<bool> taken(std::max(kPalette, nbr[i].size() + 1), false);
    for (std::size_t j : nbr[i])
      if (color[j] < taken.size()) taken[color[j]] = true;
    std::size_t best = SIZE_MAX;
    for (std::size_t c = 0; c < taken.size(); ++c) {
      if (taken[c]) continue;
      const std::size_t uses = c < used.size() ? used[c] : 0;
      const std::size_t best_uses = best < used.size() ? used[best] : 0;
      if (best == SIZE_MAX || uses < best_uses) best = c;
    }
    color[i] = best;
    if (used.size() <= best) used.resize(best + 1, 0);
    ++used[best];
  }
  std::unordered_map<NodeKey, std::size_t> out;
  for (std::size_t i = 0; i < leaves.size(); ++i) out[leaves[i]] = color[i];
  return out;
}

Rgb palette(std::size_t i) {
  static const Rgb fixed[12] = {{31, 119, 180},  {255, 127, 14},  {44, 160, 44},   {214, 39, 40},
                                {148, 103, 189}, {140, 86, 75},   {227, 119, 194}, {188, 189, 34},
                                {23, 190, 207},  {174, 199, 232}, {255, 187, 120}, {152, 223, 138}};
  if (i < 12) return fixed[i];
  // Beyond: hues spaced by the golden ratio, saturation 0.6, value 0.9.
  const double h = std::fmod(static_cast<double>(i) * 0.6180339887498949, 1.0) * 6.0;
  const double v = 0.9 * 255, s = 0.6;
  const int sector = static_cast<int>(h);
  const double f = h - sector, p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
  double r = v, g = t, b = p;
  switch (sector) {
    case 1: r = q, g = v, b = p; break;
    case 2: r = p, g = v, b = t; break;
    case 3: r = p, g = q, b = v; break;
    case 4: r = t, g = p, b = v; break;
    case 5: r = v, g = p, b = q; break;
    default: break;
  }
  return {static_cast<std::uint8_t>(std::lround(r)), static_cast<std::uint8_t>(std::lround(g)),
          static_cast<std::uint8_t>(std::lround(b))};
}

Rgb case_color(std::int32_t code) { return code <= 0 ? kUnsharedGrey : palette(static_cast<std::size_t>(code - 1)); }

std::vector<bool> shared_sources(std::size_t input_triangles, const std::vector<std::uint32_t>& source,
                                 const std::vector<NodeKey>& node) {
  TETRATREE_CHECK(source.size() == node.size(), "shared_sources: one source and node per triangle");
  constexpr NodeKey kNone = 0;  // no valid key is 0 (keys carry a sentinel bit)
  std::vector<NodeKey> first(input_triangles, kNone);
  std::vector<bool> shared(input_triangles, false);
  for (std::size_t t = 0; t < source.size(); ++t) {
    const std::uint32_t s = source[t];
    TETRATREE_CHECK(s < input_triangles, "shared_sources: source out of range");
    if (first[s] == kNone) first[s] = node[t];
    else if (first[s] != node[t]) shared[s] = true;
  }
  return shared;
}

std::vector<Rgb> face_colors(ColorBy by, const FaceColorInput& in) {
  TETRATREE_CHECK(in.node && in.tree, "face_colors: node and tree needed");
  const std::size_t n = in.node->size();
  auto need = [&](const void* v, const char* what) {
    if (!v) throw UsageError(std::string("colouring by ") + color_by_name(by) + " needs " + what);
  };
  std::vector<Rgb> out(n);
  switch (by) {
    case ColorBy::leaf: {
      const auto col = leaf_coloring(*in.tree);
      for (std::size_t t = 0; t < n; ++t) {
        const auto it = col.find((*in.node)[t]);
        TETRATREE_CHECK(it != col.end(), "face_colors: a triangle's node is not a leaf of the tree");
        out[t] = palette(it->second);
      }
      break;
    }
    case ColorBy::root: {
      const auto col = leaf_coloring(Tree::uniform(in.tree->roots(), in.tree->apex(), 1));
      for (std::size_t t = 0; t < n; ++t) out[t] = palette(col.at(root_key(key_root((*in.node)[t]))));
      break;
    }
    case ColorBy::kase:
      need(in.kase, "the case codes");
      for (std::size_t t = 0; t < n; ++t) out[t] = case_color((*in.kase)[t]);
      break;
    case ColorBy::source:
      need(in.source, "the source triangles");
      for (std::size_t t = 0; t < n; ++t) {
        // A fixed integer hash, so that neighbouring sources rarely match.
        std::uint64_t h = (*in.source)[t] * 0x9E3779B97F4A7C15ull;
        h ^= h >> 29;
        out[t] = palette(h % 12);
      }
      break;
    case ColorBy::layer:
      need(in.layer, "the depth layers");
      for (std::size_t t = 0; t < n; ++t) out[t] = palette(static_cast<std::size_t>(std::max(0, (*in.layer)[t])));
      break;
    case ColorBy::shared: {
      need(in.source, "the source triangles");
      const std::uint32_t inputs = in.source->empty() ? 0 : *std::max_element(in.source->begin(), in.source->end()) + 1;
      const std::vector<bool> shared = shared_sources(inputs, *in.source, *in.node);
      for (std::size_t t = 0; t < n; ++t) out[t] = shared[(*in.source)[t]] ? kSharedGreen : kUnsharedGrey;
      break;
    }
  }
  return out;
}

}  // namespace tetratree
