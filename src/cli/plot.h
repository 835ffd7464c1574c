// Plots drawn by gnuplot (pngcairo terminal), called from the CLI. The data
// behind every plot is written beside it as CSV (same stem, .csv), and the
// gnuplot script reads that file, so a person can redraw or inspect it.
#pragma once
#include <string>
#include <vector>

#include "stats_json.h"
#include "tetratree/io/output.h"
#include "tetratree/study/study.h"

namespace tetratree::cli {

// Beside `png`: the same path with `suffix` + ".csv" (or ".png") in place of
// its extension, e.g. ("growth.png", "_cases", ".png") -> "growth_cases.png".
std::string beside(const std::string& png, const std::string& suffix, const std::string& ext);

// Runs gnuplot on `script` with the terminal and the output set to `out`
// (the OutputSet's temporary for `png`). Throws OutputError naming `png` if
// gnuplot is missing or fails.
void run_gnuplot(const std::string& png, const std::string& out, const std::string& script, int width, int height);

struct MeshTable {
  std::string name;
  std::vector<TableRow> rows;
};

// `table --plot growth.png`: the paper's Figure 9 (final triangles and final
// points against the TT depth, one pair of curves per mesh) in growth.png with
// its data in growth.csv, and the case distribution per depth as stacked bars
// of shares (one group of bars per mesh) in growth_cases.png with
// growth_cases.csv. table_plot_files lists them, for the run's OutputSet,
// which must hold them all: every file goes to its temporary there.
std::vector<std::string> table_plot_files(const std::string& png);
void plot_table(const std::string& png, const std::vector<MeshTable>& tables, const OutputSet& outputs);

// `study --plot study.png`: per family, the share of input vertices the fast
// path locates wrongly and the share of (triangle, leaf) pairs it classifies
// differently (another case, or missing or extra), in percent; data in
// study.csv (study_plot_files; written as plot_table's).
std::vector<std::string> study_plot_files(const std::string& png);
void plot_study(const std::string& png, const std::vector<StudyRow>& rows, const OutputSet& outputs);

}  // namespace tetratree::cli
