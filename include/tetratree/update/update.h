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
// triangles of the sources near the edit), nothing runs over the whole model
// unless vertex numbers change or an array outgrows its capacity:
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
// copy of its kept part (what an interactive loop wants). An update that
// outgrows the capacity of the model's arrays reallocates them (O(model),
// timed as renumbering) with half as much again to spare; reserve_for_updates
// gives a model that room beforehand. On an exception
// the model is left as it was when the edits or the model are refused (the
// checks come first), unspecified otherwise.
void update_in_place(Model& model, const Mesh& old_mesh, const Edits& edits, UpdateStats* stats = nullptr,
                     Mesh* edited = nullptr);

// Reserves an eighth more (at least 1024 entries) in the model's vertex and
// triangle arrays, so that in-place updates adding that much do not
// reallocate them (a copied or freshly read model has no capacity to spare).
void reserve_for_updates(Model& model);

}  // namespace tetratree
