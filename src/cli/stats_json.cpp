#include "stats_json.h"

#include <fstream>
#include <map>
#include <sstream>

#include "tetratree/error.h"
#include "tetratree/io/mesh_io.h"
#include "tetratree/system/huge_pages.h"

namespace tetratree {

namespace {
// Case codes that appear in tables: whole, 1..11, then the special ones.
std::vector<int> table_codes() {
  std::vector<int> c;
  for (int i = 0; i < kCaseCodeCount; ++i)
    if (is_case_code(i)) c.push_back(i);
  return c;
}

// Output triangles by the depth of their leaf, and the mean depth: a piece
// at depth d passed d − 1 splits, so this is what the split's cost per
// output triangle follows (an adaptive tree's small leaves are deep).
nlohmann::json leaf_depths(const Model& r) {
  std::map<int, std::size_t> at;
  for (const NodeKey k : r.node) ++at[key_depth(k)];
  nlohmann::json triangles = nlohmann::json::object();
  double sum = 0;
  for (const auto& [depth, n] : at) {
    triangles[std::to_string(depth)] = n;
    sum += static_cast<double>(depth) * static_cast<double>(n);
  }
  return {{"mean", r.node.empty() ? 0.0 : sum / static_cast<double>(r.node.size())}, {"triangles", triangles}};
}
}  // namespace

nlohmann::json stats_to_json(const Model& r) {
  const RemeshStats& s = r.stats;
  nlohmann::json cases = nlohmann::json::object();
  for (int code : table_codes()) cases[case_name(static_cast<Case>(code))] = s.cases[code];
  nlohmann::json j = {
      {"input_triangles", s.input_triangles},
      {"input_points", s.input_points},
      {"final_triangles", s.final_triangles},
      {"final_points", s.final_points},
      {"degenerate_input_triangles", s.degenerate_input_triangles},
      {"nodes", s.nodes},
      {"leaves", s.leaves},
      {"depth", s.depth},
      {"leaf_depth", leaf_depths(r)},
      {"pieces", s.pieces},
      {"located_triangles", s.located_triangles},
      {"tree", r.tree.describe()},
      {"roots", root_kind_name(r.tree.roots())},
      {"apex", {r.tree.apex()[0], r.tree.apex()[1], r.tree.apex()[2]}},
      {"adaptive", !r.tree.is_uniform()},
      {"arithmetic", arithmetic_name(s.arithmetic)},
      {"threads", s.threads},
      {"cases", cases},
      {"filter", {{"sign_evaluations", s.sign_evaluations},
                  {"exact_fallbacks", s.exact_fallbacks},
                  {"fallback_rate", s.sign_evaluations ? static_cast<double>(s.exact_fallbacks) / static_cast<double>(s.sign_evaluations) : 0.0},
                  {"coordinate_fallbacks", s.coordinate_fallbacks}}},
      {"timings", {{"tree", s.seconds_tree}, {"split", s.seconds_split}, {"assemble", s.seconds_assemble},
                   {"number", s.seconds_number}, {"t_junctions", s.seconds_t_junctions}, {"triangulate", s.seconds_triangulate},
                   {"coordinates", s.seconds_coordinates}, {"total", s.seconds_total}}},
  };
  return j;
}

nlohmann::json memory_json() {
  return {{"huge_pages", malloc_uses_huge_pages()}, {"kernel_huge_page_mode", kernel_huge_page_mode()}};
}

void write_json(const std::string& path, const nlohmann::json& j) {
  write_text_file(path, j.dump(2) + "\n");
}

std::string table_markdown(const std::string& mesh, std::size_t in_tris, std::size_t in_pts, const std::vector<TableRow>& rows) {
  std::ostringstream s;
  s << "mesh: " << mesh << " (" << in_tris << " triangles / " << in_pts << " points)\n\n";
  s << "| TT depth | TT generated | final triangles | final points |";
  const auto codes = table_codes();
  for (int c : codes) s << " " << case_name(static_cast<Case>(c)) << " |";
  s << "\n|---|---|---|---|";
  for (std::size_t i = 0; i < codes.size(); ++i) s << "---|";
  s << "\n";
  for (const auto& r : rows) {
    s << "| " << r.depth << " | " << r.nodes << " | " << r.final_triangles << " | " << r.final_points << " |";
    for (int c : codes) s << " " << r.cases[c] << " |";
    s << "\n";
  }
  return s.str();
}

std::string table_csv(const std::string& mesh, const std::vector<TableRow>& rows, bool header) {
  std::ostringstream s;
  const auto codes = table_codes();
  if (header) {
    s << "mesh,depth,tt_generated,final_triangles,final_points";
    for (int c : codes) s << ",case_" << case_name(static_cast<Case>(c));
    s << "\n";
  }
  for (const auto& r : rows) {
    s << mesh << ',' << r.depth << ',' << r.nodes << ',' << r.final_triangles << ',' << r.final_points;
    for (int c : codes) s << ',' << r.cases[c];
    s << "\n";
  }
  return s.str();
}

nlohmann::json table_json(const std::string& mesh, std::size_t in_tris, std::size_t in_pts, const std::vector<TableRow>& rows) {
  nlohmann::json j = {{"mesh", mesh}, {"input_triangles", in_tris}, {"input_points", in_pts}, {"rows", nlohmann::json::array()}};
  for (const auto& r : rows) {
    nlohmann::json cases = nlohmann::json::object();
    for (int c : table_codes()) cases[case_name(static_cast<Case>(c))] = r.cases[c];
    j["rows"].push_back({{"depth", r.depth}, {"tt_generated", r.nodes}, {"final_triangles", r.final_triangles},
                         {"final_points", r.final_points}, {"cases", cases}});
  }
  return j;
}

nlohmann::json cross_check_to_json(const CrossCheckReport& r) {
  nlohmann::json pts = nlohmann::json::object(), bad = nlohmann::json::object(), viol = nlohmann::json::object();
  for (int c = 0; c < 4; ++c) {
    pts[kLocationClassNames[c]] = r.points[c];
    bad[kLocationClassNames[c]] = r.point_disagreements[c];
  }
  for (const auto& c : r.fast_verify.checks) viol[c.name] = c.failures;
  return {{"exact", {{"final_triangles", r.exact_triangles}, {"final_points", r.exact_points}}},
          {"fast", {{"final_triangles", r.fast_triangles}, {"final_points", r.fast_points}}},
          {"points", pts},
          {"point_disagreements", bad},
          {"pairs", r.pairs},
          {"case_disagreements", r.case_disagreements},
          {"missing_in_fast", r.missing_in_fast},
          {"extra_in_fast", r.extra_in_fast},
          {"piece_count_disagreements", r.piece_count_disagreements},
          {"exact_pair_disagreements", r.exact_pair_disagreements},
          {"fast_violations", viol},
          {"exact_model_ok", r.exact_verify.ok()}};
}

nlohmann::json update_stats_to_json(const UpdateStats& s) {
  nlohmann::json j;
  j["moved_vertices"] = s.moved_vertices;
  j["added_vertices"] = s.added_vertices;
  j["added_triangles"] = s.added_triangles;
  j["removed_triangles"] = s.removed_triangles;
  j["changed_triangles"] = s.changed_triangles;
  j["resplit_triangles"] = s.resplit_triangles;
  j["neighbour_triangles"] = s.neighbour_triangles;
  j["engine_triangles"] = s.engine_triangles;
  j["kept_triangles"] = s.kept_triangles;
  j["kept_output_triangles"] = s.kept_output_triangles;
  j["new_output_triangles"] = s.new_output_triangles;
  j["dropped_output_triangles"] = s.dropped_output_triangles;
  j["kept_new_vertices"] = s.kept_new_vertices;
  j["made_new_vertices"] = s.made_new_vertices;
  j["dropped_new_vertices"] = s.dropped_new_vertices;
  j["seconds"] = {{"apply", s.seconds_apply},   {"select", s.seconds_select},
                  {"engine", s.seconds_engine}, {"splice", s.seconds_splice},
                  {"renumber", s.seconds_renumber}, {"fingerprint", s.seconds_fingerprint},
                  {"copy", s.seconds_copy},     {"total", s.seconds_total}};
  return j;
}

}  // namespace tetratree
