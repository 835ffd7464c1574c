// `tetratree render`: a picture of a model or of a mesh's model (remeshed
// first with the tree options), and the paper's Figure 5 (--before-after).
#include <sstream>

#include "commands.h"
#include "tetratree/query/layers.h"
#include "model_input.h"
#include "tetratree/error.h"
#include "tetratree/io/mesh_io.h"
#include "tetratree/render/colors.h"
#include "tetratree/render/image.h"
#include "tetratree/render/raster.h"

namespace tetratree::cli {

namespace {

void parse_view(const std::string& text, RenderOptions& o) {
  char comma = 0;
  std::istringstream s(text);
  std::string rest;
  if (!(s >> o.azimuth >> comma >> o.elevation) || comma != ',' || (s >> rest) || !std::isfinite(o.azimuth) ||
      !std::isfinite(o.elevation))
    throw UsageError("bad --view '" + text + "' (expected AZIMUTH,ELEVATION in degrees, e.g. 30,20)");
}

void parse_size(const std::string& text, RenderOptions& o) {
  char x = 0;
  std::istringstream s(text);
  std::string rest;
  if (!(s >> o.width >> x >> o.height) || (x != 'x' && x != 'X') || (s >> rest) || o.width < 1 || o.height < 1 ||
      o.width > 16384 || o.height > 16384)
    throw UsageError("bad --size '" + text + "' (expected WxH, each 1..16384, e.g. 800x600)");
}

}  // namespace

int run_render(const RenderArgs& a) {
  check_output_path(a.output, {".png"}, "picture");
  if (a.output.empty()) throw UsageError("render needs -o PICTURE.png");
  RenderOptions ro;
  parse_view(a.view, ro);
  parse_size(a.size, ro);
  ro.edges = a.edges;
  const ColorBy by = color_by_from_name(a.color);

  LoadedModel m = load_model_or_mesh(a.input, a.mesh_input, a.tree, a.arith, a.before_after);
  // A blank picture would pass for a drawing: refused, nothing written.
  if (m.model.triangles.empty()) throw InputError(a.input, "nothing to draw: the model has no triangles");
  std::vector<std::int32_t> layers;
  if (by == ColorBy::layer) {
    // Layers are exact: they need the model's exact points (from a .ttx/.ttb,
    // or built from the definitions when a mesh was remeshed here).
    if (m.model.exact_points.size() != m.model.vertex_count() && m.input) build_exact_points(m.model, *m.input);
    layers = triangle_layers(m.model);
  }
  FaceColorInput fc{&m.model.tree, &m.model.node, &m.model.source, &m.model.kase, &layers};
  const Rendering after = render(m.model.points, m.model.triangles, face_colors(by, fc), ro);
  if (!a.before_after) {
    write_png(a.output, after.image);
    return 0;
  }
  // Figure 5: the input with its shared triangles in green, beside the model.
  const Mesh& in = *m.input;
  const std::vector<bool> shared = shared_sources(in.triangles.size(), m.model.source, m.model.node);
  std::vector<Rgb> colors(in.triangles.size());
  for (std::size_t t = 0; t < colors.size(); ++t) colors[t] = shared[t] ? kSharedGreen : kUnsharedGrey;
  const Rendering before = render(in.points, in.triangles, colors, ro);
  write_png(a.output, beside(before.image, after.image, ro.background));
  return 0;
}

}  // namespace tetratree::cli
