// A model as VTK XML PolyData (.vtp), what ParaView and VTK read with their
// own reader (vtkXMLPolyDataReader): VTK's PLY reader drops the per-face
// properties of our PLY, this format keeps them.
//
// Content (ASCII, one <Piece>): the points as Float64 (the model's double
// coordinates: a viewer output, not an exact one), one triangle per output
// triangle, and
//   cell data:  node (UInt32 leaf key, node_key.h), root (Int32 root index),
//               source (UInt32 input triangle), case (Int32 case code),
//               layer (Int32 depth layer; only when given);
//   point data: support_kind, support_a, support_b coded as the model PLY's
//               vertex properties (io/model_io.h): kind 0 input vertex (a =
//               its index, b = 0), 1 on input edge (a, b), 2 inside input
//               triangle a (b = 0), 3 unknown (a version-1 model file).
// Point data are written when the model has its new vertices' supports
// (new_vertices, as remesh makes it); a model read back from a PLY has not.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "tetratree/model/model.h"

namespace tetratree {

// Atomic (AtomicFile); throws OutputError on I/O failure. Preconditions: the
// model has coordinates; `layer`, if given, has one value per triangle.
void write_vtp(const std::string& path, const Model& model, const std::vector<std::int32_t>* layer = nullptr);

}  // namespace tetratree
