// A canonical form of a model, to compare an updated model with a rebuild.
//
// Canonical order: new vertices sorted by their support (kind, a, b), then
// by their definition vector (support and definition fix the point), input
// vertices as given; triangles sorted by (source, leaf, corners after that
// renumbering), each triangle's corners left in their order (orientation and
// first corner are part of the model).
#pragma once
#include <string>

#include "tetratree/model/model.h"

namespace tetratree {

// The same model in canonical order (points, exact_points, new_vertices,
// triangles, node, source, kase permuted consistently; stats left as given).
Model canonicalize(const Model& model);

// "" when a and b are the same model up to canonical order: same tree (roots,
// apex, leaves), input fingerprint, input points count, new vertices (same
// supports and definitions: the engine gives a vertex on several tree planes
// one canonical plane), coordinates (double and exact, where both have
// them), triangles with leaf, source and case. Otherwise a description of the
// first difference. Stats are not compared.
std::string same_model(const Model& a, const Model& b);

}  // namespace tetratree
