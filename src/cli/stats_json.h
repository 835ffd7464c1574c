// STATS.json of `remesh` (DESIGN §6) and the paper-style table of `table`.
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tetratree/remesh/cross_check.h"
#include "tetratree/remesh/remesh.h"
#include "tetratree/update/update.h"

namespace tetratree {

// input_triangles, input_points, final_triangles, final_points, nodes, leaves,
// depth, tree, cases {name: count} (pairs per case code), filter counters and
// timings in seconds.
nlohmann::json stats_to_json(const Model& result);

// UpdateStats (update/update.h) as JSON: edit counts, triangles re-split and
// kept (input and output), new vertices kept, made and dropped, and the
// seconds of each phase.
nlohmann::json update_stats_to_json(const UpdateStats& stats);

// How the process gets its memory: {"huge_pages": whether malloc runs with
// glibc.malloc.hugetlb (system/huge_pages.h), "kernel_huge_page_mode"}.
// Timings depend on it, results never.
nlohmann::json memory_json();

// The cross-check report of `remesh --cross-check` as JSON.
nlohmann::json cross_check_to_json(const CrossCheckReport& report);

// Writes JSON atomically (throws OutputError).
void write_json(const std::string& path, const nlohmann::json& j);

// One row of the paper's Figure 4 table.
struct TableRow {
  int depth;
  std::uint64_t nodes;  // "TT generated"
  std::size_t final_triangles, final_points;
  std::array<std::uint64_t, kCaseCodeCount> cases;
};
std::string table_markdown(const std::string& mesh, std::size_t in_tris, std::size_t in_pts, const std::vector<TableRow>& rows);
// CSV rows of one mesh, after the header line when `header`.
std::string table_csv(const std::string& mesh, const std::vector<TableRow>& rows, bool header = true);
nlohmann::json table_json(const std::string& mesh, std::size_t in_tris, std::size_t in_pts, const std::vector<TableRow>& rows);

}  // namespace tetratree
