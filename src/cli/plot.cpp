#include "plot.h"

#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <sstream>

#include "tetratree/cases/cases.h"
#include "tetratree/error.h"
#include "tetratree/io/mesh_io.h"
#include "tetratree/render/colors.h"

namespace tetratree::cli {

namespace {

// A gnuplot single-quoted string ('' stands for one quote).
std::string quoted(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

std::string percent(std::uint64_t part, std::uint64_t whole) {
  std::ostringstream s;
  s << std::setprecision(6) << (whole ? 100.0 * static_cast<double>(part) / static_cast<double>(whole) : 0.0);
  return s.str();
}

std::string hex(Rgb c) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", c[0], c[1], c[2]);
  return buf;
}

}  // namespace

std::string beside(const std::string& png, const std::string& suffix, const std::string& ext) {
  std::filesystem::path p(png);
  return (p.parent_path() / (p.stem().string() + suffix + ext)).string();
}

void run_gnuplot(const std::string& png, const std::string& out, const std::string& script, int width, int height) {
  const std::string full = "set terminal pngcairo size " + std::to_string(width) + "," + std::to_string(height) +
                           " font 'Sans,10' noenhanced\nset output " + quoted(out) + "\n" + script + "\nset output\n";
  std::FILE* g = ::popen("gnuplot 2>&1", "w");
  if (!g) throw OutputError(png, "cannot run gnuplot");
  const bool wrote = std::fwrite(full.data(), 1, full.size(), g) == full.size();
  const int status = ::pclose(g);
  std::error_code ec;
  if (!wrote || status != 0 || std::filesystem::file_size(out, ec) == 0 || ec)
    throw OutputError(png, "gnuplot failed (status " + std::to_string(status) + "; is gnuplot with pngcairo installed?)");
}

std::vector<std::string> table_plot_files(const std::string& png) {
  return {png, beside(png, "", ".csv"), beside(png, "_cases", ".png"), beside(png, "_cases", ".csv")};
}

void plot_table(const std::string& png, const std::vector<MeshTable>& tables, const OutputSet& outputs) {
  const std::vector<std::string> names = table_plot_files(png);
  // Everything goes to the run's temporaries; the script reads the CSV there.
  const std::string &out = outputs.path(names[0]), &csv = outputs.path(names[1]), &cases_png = outputs.path(names[2]),
                    &cases_csv = outputs.path(names[3]);
  // Figure 9 data: one block per mesh (two blank lines between: gnuplot's index).
  std::ostringstream data;
  data << "mesh,depth,tt_generated,final_triangles,final_points\n";
  for (std::size_t m = 0; m < tables.size(); ++m) {
    if (m) data << "\n\n";
    for (const TableRow& r : tables[m].rows)
      data << tables[m].name << ',' << r.depth << ',' << r.nodes << ',' << r.final_triangles << ',' << r.final_points
           << '\n';
  }
  write_text_file(csv, data.str());

  std::ostringstream g;
  g << "set datafile separator ','\nset key bottom right\nset grid\nset xlabel 'TT depth'\nset ylabel 'count'\n"
    << "set title 'Growth of the exact model with the tree depth'\nset xtics 1\n";
  if (tables.size() > 1) g << "set logscale y\n";
  g << "plot ";
  for (std::size_t m = 0; m < tables.size(); ++m) {
    g << (m ? ", " : "") << quoted(csv) << " index " << m << " skip " << (m ? 0 : 1)
      << " using 2:4 with linespoints lw 2 pt 7 lc " << m + 1 << " title " << quoted(tables[m].name + " final triangles")
      << ", " << quoted(csv) << " index " << m << " skip " << (m ? 0 : 1) << " using 2:5 with linespoints lw 2 dt 2 pt 5 lc "
      << m + 1 << " title " << quoted(tables[m].name + " final points");
  }
  run_gnuplot(png, out, g.str(), 800, 560);

  // Case distribution: the share of (triangle, leaf) pairs per case at each
  // depth, only the cases that occur somewhere.
  std::vector<int> codes;
  for (int c = 0; c < kCaseCodeCount; ++c) {
    if (!is_case_code(c)) continue;
    bool any = false;
    for (const auto& t : tables)
      for (const auto& r : t.rows) any = any || r.cases[c] > 0;
    if (any) codes.push_back(c);
  }
  std::ostringstream cd;
  cd << "mesh,depth,pairs";
  for (int c : codes) cd << ",percent_" << case_name(static_cast<Case>(c));
  cd << '\n';
  for (std::size_t m = 0; m < tables.size(); ++m) {
    if (m) cd << "\n\n";
    for (const TableRow& r : tables[m].rows) {
      std::uint64_t total = 0;
      for (int c : codes) total += r.cases[c];
      cd << tables[m].name << ',' << r.depth << ',' << total;
      for (int c : codes) cd << ',' << percent(r.cases[c], total);
      cd << '\n';
    }
  }
  write_text_file(cases_csv, cd.str());
  std::ostringstream h;
  h << "set datafile separator ','\nset style data histograms\nset style histogram rowstacked title offset 0,-1\n"
    << "set style fill solid 0.9 border -1\nset boxwidth 0.8\nset key outside right top vertical\n"
    << "set ylabel 'share of (triangle, leaf) pairs, %'\nset yrange [0:100]\n"
    << "set title 'Case distribution per TT depth (bars: depths; groups: meshes)'\nset bmargin 5\n";
  h << "plot ";
  for (std::size_t m = 0; m < tables.size(); ++m) {
    h << (m ? ", " : "") << "newhistogram " << quoted(tables[m].name) << " lt 1";
    for (std::size_t k = 0; k < codes.size(); ++k) {
      h << ", " << quoted(cases_csv) << " index " << m << " skip " << (m ? 0 : 1) << " using " << 4 + k;
      if (k == 0) h << ":xtic(2)";
      h << " lc rgb " << quoted(hex(case_color(codes[k]))) << " title " << (m ? std::string("''") : quoted(case_name(static_cast<Case>(codes[k]))));
    }
  }
  run_gnuplot(names[2], cases_png, h.str(), 900, 560);
}

std::vector<std::string> study_plot_files(const std::string& png) { return {png, beside(png, "", ".csv")}; }

void plot_study(const std::string& png, const std::vector<StudyRow>& rows, const OutputSet& outputs) {
  const std::vector<std::string> names = study_plot_files(png);
  const std::string &out = outputs.path(names[0]), &csv = outputs.path(names[1]);
  std::ostringstream d;
  d << "family,input_vertices,wrongly_located,percent_vertices,pairs,classified_differently,percent_pairs\n";
  for (const StudyRow& r : rows) {
    const auto& c = r.cc;
    std::uint64_t vertices = 0;
    for (auto n : c.points) vertices += n;
    // Pairs of either model: the exact ones plus those only the fast path has.
    const std::uint64_t pairs = c.pairs + c.extra_in_fast;
    const std::uint64_t differ = c.case_disagreements + c.missing_in_fast + c.extra_in_fast;
    d << r.family << ',' << vertices << ',' << c.total_point_disagreements() << ','
      << percent(c.total_point_disagreements(), vertices) << ',' << pairs << ',' << differ << ',' << percent(differ, pairs)
      << '\n';
  }
  write_text_file(csv, d.str());
  std::ostringstream g;
  g << "set datafile separator ','\nset style data histograms\nset style histogram clustered gap 1\n"
    << "set style fill solid 0.9 border -1\nset key top left\nset grid ytics\nset xtics rotate by 30 right\nset rmargin 4\n"
    << "set ylabel 'share, %'\nset yrange [0:*]\nset bmargin 11\n"
    << "set title 'Where the fast path goes wrong, per limit-case family'\n"
    << "plot " << quoted(csv) << " skip 1 using 4:xtic(1) lc 4 title 'input vertices located wrongly', " << quoted(csv)
    << " skip 1 using 7 lc 1 title '(triangle, leaf) pairs classified differently'\n";
  run_gnuplot(png, out, g.str(), 1000, 600);
}

}  // namespace tetratree::cli
