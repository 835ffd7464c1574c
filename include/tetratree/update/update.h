// Incremental update of an exact model after a mesh edit (DESIGN §7,
// issue 11): only the input triangles the edit touches are re-split.
//
// The tree stays fixed: the model's apex and leaves. An adaptive tree is
// neither refined nor coarsened by an update, even when the edit changes how
// many triangles its leaves hold; rebuild for that.
//
// What is re-split ("touched" input triangles, in the edited mesh's numbering):
//   - every triangle with a corner moved by a `v` edit;
//   - every added, removed or changed triangle;
//   - in adaptive trees also every triangle sharing an edge with one of those
//     (old or new corners): its T-junction vertices, which its neighbours put
//     on its piece boundaries, may have changed.
// They are remeshed by the engine, in the model's tree, as a sub-mesh of their
// own (plus, in adaptive trees, their edge neighbours, so that the T-junction
// pass sees every vertex on their edges). Every other triangle of the model,
// and every new vertex a kept triangle uses (support and definition), is kept
// as it is: only renumbered where numbers or places change.
//
// Result = rebuild: the model equals `remesh(apply(old_mesh, edits))` with
// `RemeshOptions::given_tree = model.tree` (CLI: `remesh --tree MODEL`):
// the same input fingerprint, vertices (coordinates, supports, definitions)
// and triangles (corners, leaf, source, case), up to order: compare with
// same_model (canonical.h states the canonical order). The update fills the
// model in place: apart from one read of `source` (which finds the output
// triangles of the sources near the edit; an UpdateSession finds them
// through its lists instead), nothing runs over the whole model unless
// vertex numbers change or an array outgrows its capacity:
//   - output triangles: a re-split source's new triangles (in the engine's
//     order) take the places of its old ones; the extra ones take the places
//     other re-split sources left (lowest first), then are appended; places
//     still left are filled with the last triangles. So the triangles of a
//     source need not be contiguous, and the order is the rebuild's (by
//     source) only until the first update that changes a count of pieces;
//   - new vertices: the kept ones in their old places, the dropped ones'
//     places taken by new ones (in the engine's order), the rest appended;
//     when fewer are made than dropped, the last ones fill the remaining
//     places (and the triangles using them are renumbered).
// Input vertices added by the edit shift every new vertex number (renumbered).
//
// Preconditions: `model` is an exact model (filtered or exact arithmetic, not
// deformed) of `old_mesh`. Its `stats` describe the counts of the result; the
// case distribution and timings are zeroed (an update does not recount the
// pairs of the triangles it keeps).
#pragma once
#include <cstddef>
#include <memory>

#include "tetratree/model/model.h"
#include "tetratree/update/edits.h"

namespace tetratree {

struct UpdateStats {
  std::size_t moved_vertices = 0, added_vertices = 0;
  std::size_t added_triangles = 0, removed_triangles = 0, changed_triangles = 0;
  // Input triangles: re-split (touched, incl. T-junction neighbours), of which
  // T-junction neighbours; run through the engine (re-split + their edge
  // neighbours in adaptive trees); kept.
  std::size_t resplit_triangles = 0, neighbour_triangles = 0, engine_triangles = 0, kept_triangles = 0;
  // Output triangles and new vertices: kept from the model, made by the engine, dropped.
  std::size_t kept_output_triangles = 0, new_output_triangles = 0, dropped_output_triangles = 0;
  std::size_t kept_new_vertices = 0, made_new_vertices = 0, dropped_new_vertices = 0;
  // Seconds: applying the edits; finding the touched triangles; the engine on
  // them; splicing (matching the engine's vertices with the kept ones, filling
  // the dropped ones' places, filling the triangles in place: O(edit), plus
  // one read of `source`); renumbering (O(model), only when numbers change or
  // arrays outgrow their capacity: added input vertices shift every new
  // vertex, fewer vertices made than dropped move the last ones, reallocating
  // a grown array); the input fingerprints (old mesh check and edited mesh,
  // O(mesh)); copying the model (the copying form of update() only); all.
  double seconds_apply = 0, seconds_select = 0, seconds_engine = 0, seconds_splice = 0, seconds_renumber = 0,
         seconds_fingerprint = 0, seconds_copy = 0, seconds_total = 0;
};

// The model of the edited mesh. `old_mesh` must be the model's input: its
// fingerprint is checked against model.input (InputError "EDITS: the model was
// not made from this mesh" otherwise, naming edits.file). Edits are checked by
// apply() (InputError naming the file and line). If `edited` is not null, the
// edited mesh is stored there. Throws UsageError on a deformed or approximate
// model or one without its new vertex definitions.
Model update(const Model& model, const Mesh& old_mesh, const Edits& edits, UpdateStats* stats = nullptr,
             Mesh* edited = nullptr);

// The same in place: `model` becomes the model of the edited mesh, without a
// copy of its kept part. One-shot: it runs over the whole mesh and model
// (copy of the mesh, both fingerprints, scans to find the touched triangles
// and their output triangles); a loop of updates wants UpdateSession below. An update that
// outgrows the capacity of the model's arrays reallocates them (O(model),
// timed as renumbering) with half as much again to spare; reserve_for_updates
// gives a model that room beforehand. On an exception
// the model is left as it was when the edits or the model are refused (the
// checks come first), unspecified otherwise.
void update_in_place(Model& model, const Mesh& old_mesh, const Edits& edits, UpdateStats* stats = nullptr,
                     Mesh* edited = nullptr);

// A persistent update session (the interactive loop): it owns the model and
// its mesh and keeps what makes an update local, so that an update costs
// O(edit), not O(mesh):
//   - vertex -> incident triangles (CSR of the mesh it was given, plus an
//     overflow for triangles added or changed since, rebuilt when it outgrows
//     a quarter of the CSR);
//   - input triangle (source) -> its output triangles (a linked list: a head
//     per source and a link per output triangle, kept up to date by the
//     splice);
//   - flag arrays over the vertices and triangles, cleared through the list
//     of the entries set (nothing of the mesh's size is allocated or cleared
//     per update);
// and it edits its mesh in place (apply_in_place: every edit is checked
// first, and on an error nothing changes).
//
// Cost: construction O(mesh + model) (it hashes the mesh once to check it
// against model.input, builds the adjacency and the lists). update(): the
// edit's triangles and their neighbourhood only (the engine on the re-split
// triangles, the splice), except the O(model) renumbering (added input
// vertices shift every new vertex number; fewer vertices made than dropped
// renumber the triangles using the moved last ones; an array outgrowing its
// capacity). The edited mesh's fingerprint is NOT computed per update: it is
// deferred to model(), which hashes the mesh (O(mesh), once after any number
// of updates) to bring model.input up to date. mesh() and update() never hash.
// Memory on top of the model and mesh: 4 bytes per triangle corner and per
// vertex (adjacency), 4 per input triangle and per output triangle (lists),
// 3 bytes per vertex and 2 per triangle (flags), 4 per vertex (the engine
// sub-mesh's numbering); index_bytes() reports it.
//
// Results are update_in_place's: after every update, model() is the model
// update_in_place would make (same places), equal to the rebuild of mesh()
// in the model's tree up to order (same_model).
class UpdateSession {
 public:
  // Takes the model and the mesh it was made from. Throws InputError
  // "mesh: the model was not made from this mesh ..." when the fingerprints
  // differ, UsageError as update() for a model that cannot be updated.
  UpdateSession(Model model, Mesh mesh);
  ~UpdateSession();
  UpdateSession(UpdateSession&&) noexcept;
  UpdateSession& operator=(UpdateSession&&) noexcept;

  // Applies the edits to the mesh and updates the model (the stats' seconds:
  // apply includes the adjacency's update; fingerprint is 0). A refused edit
  // (InputError "FILE: line N: problem", as apply()) leaves the session as it
  // was; any other exception leaves it unusable (update() then throws
  // UsageError).
  void update(const Edits& edits, UpdateStats* stats = nullptr);

  const Mesh& mesh() const { return mesh_; }
  // The model of mesh(); hashes the mesh first if it changed since the last
  // call (O(mesh)), so that model().input is its fingerprint.
  const Model& model();
  // The model, moved out (brought up to date as model() does); the session
  // is then spent.
  Model release() &&;
  // Bytes of the adjacency, lists and flags kept (capacities).
  std::size_t index_bytes() const;

 private:
  struct Index;
  Model model_;
  Mesh mesh_;
  std::unique_ptr<Index> index_;
  bool stale_print_ = false;  // model_.input is not mesh_'s fingerprint yet
  bool broken_ = false;
};

// Reserves an eighth more (at least 1024 entries) in the model's vertex and
// triangle arrays, so that in-place updates adding that much do not
// reallocate them (a copied or freshly read model has no capacity to spare).
void reserve_for_updates(Model& model);

}  // namespace tetratree
