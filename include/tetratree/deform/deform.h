// Deforming the tree, and the exact model follows (DESIGN §7).
//
// A deformed tree gives the apex a new point O' and every ray a new exact
// vector. A point P of leaf (a, b, c) goes to
//   P' = O' + [a' b' c'] [a b c]^-1 (P − O),
// linear on the leaf; leaves sharing a face or a ray agree there, so the
// deformed model is conforming without any re-splitting. In an adaptive tree
// only the *free* rays are given: a ray hanging strictly inside the edge (p, q)
// of a larger leaf is derived as the midpoint of the images of that edge's
// halves' ends, i.e. linearly along the edge, so T-junction vertices stay on
// the larger leaf's face.
//
// Validity: every deformed leaf has det(a', b', c') > 0 and the star of
// leaves around every ray turns exactly once around the deformed ray
// (one-to-one on directions). deform() refuses anything else with an
// InputError("deformation", ...) naming the first leaf or ray that fails.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "tetratree/deform/deformation.h"
#include "tetratree/model/model.h"
#include "tetratree/tree/location.h"
#include "tetratree/verify/verify.h"

namespace tetratree {

// The rays of a tree: every corner of a leaf, by id (its standard vector).
struct TreeRays {
  std::vector<Vec3> ids;                       // sorted
  std::vector<bool> hanging;                   // derived from a larger leaf's edge
  std::vector<std::array<std::uint32_t, 2>> from;  // hanging: image = (image[from0] + image[from1]) / 2
  std::vector<NodeKey> leaves;                 // depth-first
  std::vector<Cone> cones;                     // the leaves' original cones
  std::vector<std::pair<NodeKey, std::uint32_t>> leaf_order;  // (key, leaf index), sorted
  std::vector<std::array<std::uint32_t, 3>> leaf_rays;  // per leaf: its rays a, b, c
  std::vector<std::array<std::uint32_t, 2>> wedges;     // the star of every ray, CSR:
  std::vector<std::uint32_t> wedge_start;               // ray r's wedges (u, v), det(r, u, v) > 0
  // Index of a ray id, or -1.
  long find(const Vec3& id) const;
  long leaf_index(NodeKey leaf) const;  // -1 if not a leaf
};
TreeRays tree_rays(const Tree& tree);

// A ray file: one line per ray "IX IY IZ  VX VY VZ" (the id, then the new
// vector; commas or blanks; '#' comments), as `tetratree rays` lists them.
// Throws InputError(path, "line N: ...") for a malformed line, a non-finite
// number, a zero vector, an id that is no ray of `rays`, a hanging ray (it is
// derived) or an id given twice.
std::vector<std::pair<Vec3, RVec3>> read_ray_file(const std::string& path, const TreeRays& rays);

// The tree's current state: the deformed tree, or the standard one (apex O,
// ray vectors = ids) for a model never deformed. Rays in TreeRays order.
struct RayState {
  RVec3 apex;
  std::vector<RVec3> rays;
};
RayState current_state(const Model& model, const TreeRays& rays);
DeformedTree to_deformed_tree(const TreeRays& rays, const RayState& state);

// Applies a deformation to a state: affine maps move the apex and every ray;
// ray files replace chosen free rays (unknown or hanging ids are refused);
// fields move the free rays. Hanging rays are then derived, and the result is
// checked (det > 0 on every leaf, winding once around every ray). Throws
// InputError("deformation", ...) naming the first leaf or ray that fails.
RayState apply(const Deformation& d, const TreeRays& rays, const RayState& state);
// The validity check alone (same errors).
void check_valid(const TreeRays& rays, const RayState& state);

struct DeformOptions {
  bool exact = true;  // exact_points (and doubles from them); false: doubles only
  int threads = 1;
};

// A model prepared for deformation: every vertex's leaf (that of the first
// triangle using it) and double-double approximations of its cone coordinates
// there (with error bounds), for the fast correctly rounded double output.
// Prepared once per model (O(V) double-double work and one 128-bit rounding of
// each new vertex coordinate); each deformation then costs O(rays) exact work
// plus O(V) double-double work for the points, and O(V) exact work for
// exact_points.
class Deformer {
 public:
  // Throws InputError("model", ...) if the model's fingerprint does not
  // match `input`, UsageError if a deformed model has no exact points.
  Deformer(const Model& model, const Mesh& input);
  const TreeRays& rays() const { return rays_; }
  const RayState& state() const { return state_; }
  // Exact images of every vertex under `target` (the state of a deformed tree).
  std::vector<RVec3> exact_points(const RayState& target, int threads = 1) const;
  // Their correct roundings to double, computed in double-double with an error
  // bound and redone exactly only where the bound cannot decide the rounding.
  std::vector<Vec3> double_points(const RayState& target, std::size_t* exact_fallbacks = nullptr,
                                  int threads = 1) const;
  // The deformed model: the input model with `deformed`, exact_points and points replaced.
  Model model(const RayState& target, const DeformOptions& options = {}) const;

 private:
  RVec3 exact_coords(std::size_t v) const;  // (α, β, γ) of vertex v in its original leaf
  RVec3 exact_image(const RayState& t, std::size_t v) const;

  const Model& model_;
  TreeRays rays_;
  RayState state_;
  std::vector<RVec3> own_;                  // the original points when not model_.exact_points
  const std::vector<RVec3>* original_;      // original (undeformed) exact points
  std::vector<std::uint32_t> vertex_leaf_;  // index into rays_.leaves
  // Per vertex: (hi, lo) of α, β, γ, then a bound on each one's magnitude
  // terms (Σ|form|·(|P| + |O|) / λ) that scales its approximation error.
  std::vector<std::array<double, 9>> dd_;
};

// deform = Deformer(model, input) → apply → model(). Throws as above.
Model deform(const Model& model, const Mesh& input, const Deformation& d, const DeformOptions& options = {});

// The original (undeformed) exact point of every vertex of a deformed model:
// each pulled back through the inverse map of the leaf of the first triangle
// using it. Throws UsageError without exact points.
std::vector<RVec3> pull_back(const Model& model, const TreeRays& rays);

// Proves a deformed model: the deformed tree is valid; every vertex pulled
// back through the inverse map of *every* leaf holding it gives one point;
// the pulled-back model satisfies DESIGN §2 properties 1–6 against the input
// and the original tree (verify_model); every deformed triangle lies in its
// deformed leaf's closed cone and has positive area. Check names as in
// verify.h plus deformed_tree, leaf_agreement, deformed_in_cone,
// deformed_non_degenerate. A model never deformed is verified as is.
VerifyReport verify_deformed(const Model& model, const Mesh& input, const VerifyOptions& options = {});

// The leaves of a tree in its current state (deformed, or the standard one),
// as the queries use them: the apex O' and, per leaf (TreeRays order), the
// normals n0 = b'×c', n1 = c'×a', n2 = a'×b' of its deformed corners, so that
// x = P − O' lies in the closed deformed leaf iff every x·n_k >= 0 (x·n_k/det
// are its cone coordinates there, det > 0 in a valid state).
struct LeafFrames {
  RVec3 apex;
  std::vector<NodeKey> leaves;
  std::vector<std::array<RVec3, 3>> normals;
};
LeafFrames leaf_frames(const Model& model);

// Where points of a deformed model's space were before the deformation: each
// pulled back through the inverse map of a deformed leaf holding it (leaves
// sharing it agree). The identity for a model never deformed.
std::vector<RVec3> pull_back_points(const Model& model, const std::vector<RVec3>& points);

// Exact point location in a deformed tree: every leaf whose closed deformed
// cone holds p, with the location there. An interior node is the union of its
// children, not a cone: the descent tests each child's cone spanned by its
// deformed corners, and when that guess finds no leaf holding p strictly
// inside, every leaf is tested (so the answer is exact whatever the guess).
struct DeformedLocation {
  NodeKey leaf;
  ConeLocation where;
};
// One answer per point (the tree's rays are gathered once for all of them).
std::vector<std::vector<DeformedLocation>> locate_deformed(const Model& model, const std::vector<RVec3>& points);

}  // namespace tetratree
