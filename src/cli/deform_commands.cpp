// `tetratree deform` and `tetratree rays` (README "Deformation").
#include <chrono>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "commands.h"
#include "tetratree/io/output.h"
#include "stats_json.h"
#include "tetratree/deform/deform.h"
#include "tetratree/error.h"
#include "tetratree/io/mesh_io.h"
#include "tetratree/io/model_io.h"

namespace tetratree::cli {

namespace {

double since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

std::vector<std::string> split_commas(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  for (std::string w; std::getline(in, w, ',');) out.push_back(w);
  return out;
}

// "AXIS,REST..." with AXIS "x|y|z" or three numbers: the axis and the rest.
std::pair<RVec3, std::vector<std::string>> axis_and_rest(const std::string& text, const std::string& option) {
  auto w = split_commas(text);
  if (!w.empty() && (w[0] == "x" || w[0] == "y" || w[0] == "z" || w[0] == "X" || w[0] == "Y" || w[0] == "Z"))
    return {parse_axis(w[0], option), std::vector<std::string>(w.begin() + 1, w.end())};
  if (w.size() < 3) throw UsageError(option + ": bad value '" + text + "' (expected x|y|z or AX,AY,AZ first)");
  return {parse_axis(w[0] + "," + w[1] + "," + w[2], option), std::vector<std::string>(w.begin() + 3, w.end())};
}

double parse_double(const std::string& s, const std::string& option) {
  Rational r;
  if (!exact_from_string(s, r)) throw UsageError(option + ": bad number '" + s + "'");
  return rational_to_double(r);
}

Deformation affine_of(const AffineMap& a, const std::string& name) {
  Deformation d;
  d.kind = Deformation::Kind::affine;
  d.affine = a;
  d.name = name;
  return d;
}

// The deformations of the command line, in the order they are applied:
// matrix, scale, rotate, translate (one affine map), then the ray file, then
// twist, bend, taper, bulge.
std::vector<Deformation> deformations(const DeformArgs& a, const RVec3& apex, const TreeRays& rays, std::string& report) {
  std::vector<Deformation> out;
  AffineMap m;
  bool any_affine = false;
  std::vector<std::string> parts;
  if (!a.matrix.empty()) {
    m = read_matrix_file(a.matrix);
    any_affine = true;
    parts.push_back("matrix " + a.matrix);
  }
  if (!a.scale.empty()) {
    const auto w = split_commas(a.scale);
    RVec3 s;
    if (w.size() == 1) s = parse_exact_vector(a.scale + "," + a.scale + "," + a.scale, "--scale");
    else s = parse_exact_vector(a.scale, "--scale");
    m = compose(scaling(s, m.apply(apex)), m);
    any_affine = true;
    parts.push_back("scale " + a.scale);
  }
  if (!a.rotate.empty()) {
    const auto [axis, rest] = axis_and_rest(a.rotate, "--rotate");
    if (rest.size() != 1) throw UsageError("--rotate: expected AX,AY,AZ,DEGREES or x|y|z,DEGREES");
    double used = 0;
    // The apex after the matrix and scale (both keep it or move it: rotate about the current one).
    m = compose(rotation(axis, parse_double(rest[0], "--rotate"), m.apply(apex), &used), m);
    any_affine = true;
    std::ostringstream s;
    s << "rotate " << a.rotate << " (angle used " << std::setprecision(12) << used << " degrees)";
    parts.push_back(s.str());
  }
  if (!a.translate.empty()) {
    m = compose(translation(parse_exact_vector(a.translate, "--translate")), m);
    any_affine = true;
    parts.push_back("translate " + a.translate);
  }
  if (any_affine) out.push_back(affine_of(m, "affine map"));
  if (!a.rays.empty()) {
    Deformation d;
    d.kind = Deformation::Kind::rays;
    d.rays = read_ray_file(a.rays, rays);
    d.name = "rays " + a.rays;
    parts.push_back(d.name + " (" + std::to_string(d.rays.size()) + " rays)");
    out.push_back(std::move(d));
  }
  auto add_field = [&](const std::string& text, FieldKind kind, const char* option) {
    if (text.empty()) return;
    Deformation d;
    d.kind = Deformation::Kind::field;
    d.field.kind = kind;
    auto [axis, rest] = axis_and_rest(text, option);
    d.field.axis = axis;
    if (kind == FieldKind::bend) {
      if (rest.empty()) throw UsageError(std::string(option) + ": expected AXIS,ALONG,DEGREES");
      std::string along_text;
      for (std::size_t i = 0; i + 1 < rest.size(); ++i) along_text += (i ? "," : "") + rest[i];
      d.field.along = parse_axis(along_text, option);
      rest = {rest.back()};
    }
    if (rest.size() != 1) throw UsageError(std::string(option) + ": bad value '" + text + "'");
    d.field.amount = parse_double(rest[0], option);
    d.name = std::string(field_name(kind)) + " " + text;
    parts.push_back(d.name);
    out.push_back(std::move(d));
  };
  add_field(a.twist, FieldKind::twist, "--twist");
  add_field(a.bend, FieldKind::bend, "--bend");
  add_field(a.taper, FieldKind::taper, "--taper");
  add_field(a.bulge, FieldKind::bulge, "--bulge");
  if (out.empty()) throw UsageError("deform: no deformation given (see --help)");
  for (const auto& p : parts) report += (report.empty() ? "" : "; ") + p;
  return out;
}

}  // namespace

int run_deform(const DeformArgs& a) {
  check_output_path(a.output, {".ply", ".vtp", ".off", ".obj"}, "output mesh");
  check_output_path(a.exact_out, {".ttx", ".ttb"}, "exact model");
  check_output_path(a.stats, {}, "stats");
  if (a.threads < 1) throw UsageError("--threads must be >= 1");
  OutputSet outputs;  // every output registered, and checked against the inputs, before any work
  for (const std::string* in : {&a.model, &a.input}) outputs.add_input(*in);
  outputs.add_output(a.output, ".ply");
  outputs.add_output(a.exact_out, ".ttx");
  outputs.add_output(a.stats);
  const auto t0 = std::chrono::steady_clock::now();
  const auto progress = progress_reporter("deform");
  const Model model = read_model(a.model);
  const Mesh input = read_mesh(a.input);
  check_model_input(model, a.model, input, a.input);
  const double read_s = since(t0);
  if (progress) progress(0.1);
  auto t = std::chrono::steady_clock::now();
  const Deformer df(model, input);
  const double prepare_s = since(t);
  if (progress) progress(0.4);
  std::string what;
  const auto steps = deformations(a, df.state().apex, df.rays(), what);
  t = std::chrono::steady_clock::now();
  RayState s = df.state();
  for (const auto& d : steps) s = apply(d, df.rays(), s);
  const double apply_s = since(t);
  if (progress) progress(0.5);
  t = std::chrono::steady_clock::now();
  DeformOptions o;
  o.exact = !a.exact_out.empty();
  o.threads = a.threads;
  const Model out = df.model(s, o);
  const double points_s = since(t);
  if (progress) progress(0.8);
  t = std::chrono::steady_clock::now();
  if (!a.output.empty()) {
    ModelWriteOptions w;
    w.ascii = a.ascii;
    w.comments.push_back("tetratree-deformation " + what);
    write_output_mesh(a.output, outputs.path(a.output), out, w);
  }
  if (!a.exact_out.empty()) write_model(outputs.path(a.exact_out), out);
  const double write_s = since(t);
  std::size_t hanging = 0;
  for (bool h : df.rays().hanging) hanging += h;
  const double total_s = since(t0);
  if (!a.stats.empty()) {
    nlohmann::json j;
    j["model"] = a.model;
    j["input"] = a.input;
    j["deformation"] = what;
    j["triangles"] = out.triangles.size();
    j["points"] = out.vertex_count();
    j["leaves"] = df.rays().leaves.size();
    j["rays"] = df.rays().ids.size();
    j["hanging_rays"] = hanging;
    j["tree"] = out.tree.describe();
    j["seconds"] = {{"read", read_s}, {"prepare", prepare_s}, {"apply", apply_s}, {"points", points_s},
                    {"write", write_s}, {"total", total_s}};
    write_json(outputs.path(a.stats), j);
  }
  outputs.commit();
  if (progress) progress(1.0);
  std::cout << "deform: " << out.triangles.size() << " triangles / " << out.vertex_count() << " points, "
            << df.rays().ids.size() << " rays (" << hanging << " hanging), " << df.rays().leaves.size() << " leaves; "
            << what << "; " << std::fixed << std::setprecision(3) << total_s << " s\n";
  return 0;
}

int run_rays(const RaysArgs& a) {
  const Model model = read_model(a.model);
  const TreeRays rays = tree_rays(model.tree);
  const RayState s = current_state(model, rays);
  std::ostringstream out;
  out << "# tetratree rays: " << rays.ids.size() << " rays of " << model.tree.describe()
      << (model.deformed ? " (deformed)" : "") << "\n"
      << "# one line per free ray: ID (its standard vector) then its vector; hanging rays (derived) are comments\n";
  for (std::size_t i = 0; i < rays.ids.size(); ++i)
    out << (rays.hanging[i] ? "# hanging " : "") << ray_line(rays.ids[i], s.rays[i]) << "\n";
  std::cout << out.str();
  return 0;
}

void print_deformed_locations(const Model& model, const std::vector<Vec3>& points) {
  std::vector<RVec3> q;
  q.reserve(points.size());
  for (const Vec3& p : points) q.push_back(to_rational(p));
  const auto found = locate_deformed(model, q);
  std::cout << "tree: " << model.tree.describe() << " (deformed)\n";
  for (std::size_t i = 0; i < points.size(); ++i) {
    std::cout << "point " << i << " (" << std::setprecision(17) << points[i][0] << ", " << points[i][1] << ", "
              << points[i][2] << "): " << found[i].size() << (found[i].size() == 1 ? " leaf" : " leaves") << "\n";
    for (const auto& l : found[i])
      std::cout << "  leaf " << key_to_string(l.leaf) << " (key " << l.leaf << "): " << to_string(l.where) << "\n";
  }
}

}  // namespace tetratree::cli
