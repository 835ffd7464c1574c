#include "tetratree/study/study.h"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <sstream>

#include "tetratree/study/limit_cases.h"
#include "tetratree/io/mesh_io.h"

namespace tetratree {

std::vector<MovedMesh> moved_meshes(const Mesh& mesh, const std::string& name, int depth) {
  std::vector<MovedMesh> out;
  const auto box = bounding_box(mesh);
  double extent = 0;
  for (int i = 0; i < 3; ++i) extent = std::max(extent, box[1][i] - box[0][i]);
  // Snapped: a dyadic grid step of about extent/64, apex on the grid.
  {
    MovedMesh m{name + "/snapped", mesh, {}};
    const double step = std::ldexp(1.0, static_cast<int>(std::floor(std::log2(extent / 64))));
    for (auto& p : m.mesh.points)
      for (double& x : p) x = std::round(x / step) * step;
    m.tree.apex_mode = ApexMode::point;
    for (int i = 0; i < 3; ++i) m.tree.apex_point[i] = std::round(0.5 * (box[0][i] + box[1][i]) / step) * step;
    out.push_back(std::move(m));
  }
  // Rotated by 45 degrees about z around the bbox centre.
  {
    MovedMesh m{name + "/rotated", mesh, {}};
    const double c = std::cos(M_PI / 4), s = std::sin(M_PI / 4);
    Vec3 o;
    for (int i = 0; i < 3; ++i) o[i] = 0.5 * (box[0][i] + box[1][i]);
    for (auto& p : m.mesh.points) {
      const double x = p[0] - o[0], y = p[1] - o[1];
      p[0] = o[0] + c * x - s * y;
      p[1] = o[1] + s * x + c * y;
    }
    out.push_back(std::move(m));
  }
  // Apex at a mesh vertex: triangles through the apex, vertices at it.
  {
    MovedMesh m{name + "/apex_at_vertex", mesh, {}};
    m.tree.apex_mode = ApexMode::point;
    m.tree.apex_point = mesh.points[mesh.triangles[mesh.triangles.size() / 2][0]];
    out.push_back(std::move(m));
  }
  for (auto& m : out) m.tree.depth = depth;
  return out;
}

namespace {

std::size_t violations(const VerifyReport& r) {
  std::size_t n = 0;
  for (const auto& c : r.checks) n += c.failures;
  return n;
}

StudyRow study_one(const std::string& family, const std::string& detail, const Mesh& mesh, const TreeOptions& tree,
                   const StudyOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  StudyRow row;
  row.family = family;
  row.detail = detail;
  row.triangles = mesh.triangles.size();
  row.points = mesh.points.size();
  RemeshOptions ro;
  ro.tree = tree;
  ro.epsilon = o.epsilon;
  row.cc = cross_check(mesh, ro);
  row.fast_violations = violations(row.cc.fast_verify);
  row.filtered_violations = violations(row.cc.exact_verify);
  const auto& st = row.cc.exact_stats;
  row.fallback_rate = st.sign_evaluations ? static_cast<double>(st.exact_fallbacks) / static_cast<double>(st.sign_evaluations) : 0;
  if (o.exact_oracle) {
    ro.arithmetic = Arithmetic::exact;
    const Model e = remesh(mesh, ro);
    row.exact_violations = violations(verify(e, mesh));
    row.exact_run = true;
  }
  row.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return row;
}

}  // namespace

std::vector<StudyRow> run_study(const StudyOptions& o) {
  std::vector<StudyRow> rows;
  LimitCaseOptions lo;
  lo.seed = o.seed;
  lo.triangles = o.size;
  lo.depth = o.depth;
  for (const std::string& name : limit_case_names()) {
    if (o.progress) o.progress(name);
    LimitCase c = limit_case(name, lo);
    rows.push_back(study_one(c.name, c.detail, c.mesh, c.tree, o));
  }
  for (const std::string& path : o.meshes) {
    const Mesh mesh = read_mesh(path);
    const std::string base = std::filesystem::path(path).stem().string();
    for (MovedMesh& m : moved_meshes(mesh, base, o.depth)) {
      if (o.progress) o.progress(m.name);
      rows.push_back(study_one(m.name, "real mesh moved onto the boundaries", m.mesh, m.tree, o));
    }
  }
  return rows;
}

namespace {
const char* kViolationChecks[] = {"in_cone", "tiling", "non_degenerate", "conforming", "minimal", "tie_break"};
std::size_t check(const VerifyReport& r, const char* name) { return r.failures(name); }
}  // namespace

std::string study_markdown(const std::vector<StudyRow>& rows) {
  std::ostringstream s;
  s << "| family | triangles | points | fast wrong: inside / face / ray / apex | case diff | pairs missing / extra "
       "| fast points vs exact | fast violations: in_cone / tiling / degenerate / conforming / minimal / tie | "
       "filtered viol. | exact viol. | fallback rate |\n";
  s << "|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : rows) {
    const auto& c = r.cc;
    s << "| " << r.family << " | " << r.triangles << " | " << r.points << " | ";
    for (int k = 0; k < 4; ++k) s << c.point_disagreements[k] << "/" << c.points[k] << (k < 3 ? " · " : "");
    s << " | " << c.case_disagreements << " | " << c.missing_in_fast << " / " << c.extra_in_fast << " | " << c.fast_points
      << " vs " << c.exact_points << " | ";
    for (int k = 0; k < 6; ++k) s << check(c.fast_verify, kViolationChecks[k]) << (k < 5 ? " / " : "");
    s << " | " << r.filtered_violations << " | " << (r.exact_run ? std::to_string(r.exact_violations) : "-") << " | "
      << std::setprecision(3) << std::scientific << r.fallback_rate << std::defaultfloat << " |\n";
  }
  return s.str();
}

std::string study_csv(const std::vector<StudyRow>& rows) {
  std::ostringstream s;
  s << "family,triangles,points";
  for (const char* k : kLocationClassNames) s << ",points_" << k << ",fast_wrong_" << k;
  s << ",pairs,case_disagreements,missing_in_fast,extra_in_fast,piece_count_disagreements,exact_points,fast_points";
  for (const char* k : kViolationChecks) s << ",fast_" << k;
  s << ",filtered_violations,exact_violations,fallback_rate,seconds\n";
  for (const auto& r : rows) {
    const auto& c = r.cc;
    s << r.family << ',' << r.triangles << ',' << r.points;
    for (int k = 0; k < 4; ++k) s << ',' << c.points[k] << ',' << c.point_disagreements[k];
    s << ',' << c.pairs << ',' << c.case_disagreements << ',' << c.missing_in_fast << ',' << c.extra_in_fast << ','
      << c.piece_count_disagreements << ',' << c.exact_points << ',' << c.fast_points;
    for (const char* k : kViolationChecks) s << ',' << check(c.fast_verify, k);
    s << ',' << r.filtered_violations << ',' << (r.exact_run ? std::to_string(r.exact_violations) : "") << ','
      << r.fallback_rate << ',' << r.seconds << "\n";
  }
  return s.str();
}

}  // namespace tetratree
