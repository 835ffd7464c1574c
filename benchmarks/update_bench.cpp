// Update vs full rebuild, in process (issue 11; benchmarks/README.md).
//
//   tetratree_update_bench MESH [--depths 4,6] [--fractions 0.001,0.01,0.1]
//                          [--drags 1000] [--reps 1] [--check] [--csv FILE]
//                          [--updates-only]
//
// For each depth (uniform tree, default apex): the exact model of MESH
// (exact coordinates, as --exact-out writes it); then for each fraction f and
// each pattern (random: f·V vertices drawn uniformly; clustered: the f·V
// vertices nearest to a random vertex) every chosen vertex moves by a random
// offset of 0.1% of the bounding box, and the same edit is applied three
// ways, interleaved, best of --reps: UpdateSession::update (the session made
// before the clock starts, on a copy of the model with room reserved as a
// loop's model has after its first update), then model() on it ("model() s":
// the deferred hash of the edited mesh, once), the one-shot update_in_place
// (on such a copy; "one-shot s"), and remesh(edited mesh) in the model's
// tree. Then the interactive loop: one vertex dragged --drags times, each
// step a session update, model() taken once at the end. --check compares the
// session's model with the rebuild (same_model). Prints a markdown table and,
// per depth, the session's construction time and index size; --csv writes
// the rows. --updates-only runs the session updates without the rebuild and
// the one-shot (speed-up not measured): for profilers (perf, callgrind).
//
// Times are the process's CPU time (single-threaded runs), so that a loaded
// machine slows both sides alike; the phases of an update (UpdateStats, wall
// clock) are given as shares of its wall time.
#include <algorithm>
#include <chrono>
#include <ctime>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "tetratree/io/mesh_io.h"
#include "tetratree/remesh/remesh.h"
#include "tetratree/update/canonical.h"
#include "tetratree/update/update.h"

using namespace tetratree;

namespace {

// CPU seconds of this process.
double cpu_now() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}
double since(double t) { return cpu_now() - t; }

std::vector<std::string> split_list(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string x; std::getline(ss, x, ',');) out.push_back(x);
  return out;
}

Model rebuild(const Mesh& mesh, const Tree& tree) {
  RemeshOptions o;
  o.given_tree = tree;
  return remesh(mesh, o);
}

std::vector<std::uint32_t> choose(const Mesh& m, std::size_t k, bool clustered, std::mt19937_64& rng) {
  const std::size_t n = m.points.size();
  std::vector<std::uint32_t> idx(n);
  for (std::size_t i = 0; i < n; ++i) idx[i] = static_cast<std::uint32_t>(i);
  if (!clustered) {
    std::shuffle(idx.begin(), idx.end(), rng);
  } else {
    const Vec3 c = m.points[std::uniform_int_distribution<std::size_t>(0, n - 1)(rng)];
    auto d2 = [&](std::uint32_t i) {
      double s = 0;
      for (int k2 = 0; k2 < 3; ++k2) s += (m.points[i][k2] - c[k2]) * (m.points[i][k2] - c[k2]);
      return s;
    };
    std::nth_element(idx.begin(), idx.begin() + static_cast<std::ptrdiff_t>(k), idx.end(),
                     [&](std::uint32_t a, std::uint32_t b) { return d2(a) < d2(b); });
  }
  idx.resize(k);
  return idx;
}

Edits moves(const Mesh& m, const std::vector<std::uint32_t>& which, double step, std::mt19937_64& rng) {
  Edits e;
  e.file = "bench";
  std::uniform_real_distribution<double> u(-step, step);
  for (std::uint32_t i : which) {
    Edit ed;
    ed.kind = Edit::Kind::move_vertex;
    ed.index = i;
    ed.point = m.points[i];
    for (auto& x : ed.point) x += u(rng);
    e.list.push_back(ed);
  }
  return e;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: tetratree_update_bench MESH [--depths 4,6] [--fractions 0.001,0.01,0.1] [--drags 1000] "
                 "[--reps 1] [--check] [--csv FILE] [--updates-only]\n";
    return 2;
  }
  std::string mesh_path = argv[1], depths = "4,6", fractions = "0.001,0.01,0.1", csv;
  int drags = 1000, reps = 1;
  bool check = false, updates_only = false;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::cerr << "tetratree_update_bench: " << a << " needs a value\n";
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--depths") depths = value();
    else if (a == "--fractions") fractions = value();
    else if (a == "--drags") drags = std::atoi(value().c_str());
    else if (a == "--reps") reps = std::max(1, std::atoi(value().c_str()));
    else if (a == "--check") check = true;
    else if (a == "--updates-only") updates_only = true;
    else if (a == "--csv") csv = value();
    else {
      std::cerr << "tetratree_update_bench: unknown option " << a << "\n";
      return 2;
    }
  }
  try {
    const Mesh mesh = read_mesh(mesh_path);
    const auto box = bounding_box(mesh);
    double extent = 0;
    for (int k = 0; k < 3; ++k) extent = std::max(extent, box[1][k] - box[0][k]);
    const double step = 1e-3 * extent;
    std::ostringstream rows;
    rows << "mesh,triangles,depth,pattern,fraction,moved,resplit,rebuild_cpu_s,update_cpu_s,speedup,engine_share,"
            "splice_share,renumber_share,model_s,oneshot_s,updates_per_s,same\n";
    std::cout << "| triangles | depth | edit | moved | re-split | rebuild cpu s | update cpu s | speed-up | engine | splice "
                 "| renumber | model() s | one-shot s | same |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    std::mt19937_64 rng(42);
    for (const std::string& ds : split_list(depths)) {
      TreeOptions to;
      to.depth = std::atoi(ds.c_str());
      const Tree tree = build_tree(mesh, to);
      const Model model = rebuild(mesh, tree);
      auto session_of = [&] {
        Model copy = model;
        reserve_for_updates(copy);  // as a loop's model after its first update (a copy has no room)
        return UpdateSession(std::move(copy), mesh);
      };
      {
        const double t = cpu_now();
        const UpdateSession s = session_of();
        const double made = since(t);
        std::cout << "  session: " << mesh.triangles.size() << " triangles, depth " << to.depth << ": made in "
                  << std::setprecision(4) << std::fixed << made << " CPU s (model copy, check hash, adjacency, lists); index "
                  << std::setprecision(1) << static_cast<double>(s.index_bytes()) / 1048576.0 << " MB" << std::endl;
      }
      auto row = [&](const std::string& pattern, double f, std::size_t moved, const UpdateStats& st, double rb,
                     double up, double ups, double model_s, double oneshot, const std::string& same) {
        const double wall = st.seconds_total > 0 ? st.seconds_total : 1;
        const double e = st.seconds_engine / wall, sp = st.seconds_splice / wall, rn = st.seconds_renumber / wall;
        std::cout << std::fixed << "| " << mesh.triangles.size() << " | " << to.depth << " | " << pattern;
        if (f > 0) std::cout << " " << std::setprecision(1) << 100 * f << "%";
        std::cout << " | " << moved << " | " << st.resplit_triangles << " | " << std::setprecision(3) << rb << " | "
                  << std::setprecision(4) << up << " | " << std::setprecision(1) << (rb > 0 ? rb / up : 0) << "x | "
                  << std::setprecision(0) << 100 * e << "% | " << 100 * sp << "% | " << 100 * rn << "% | "
                  << std::setprecision(4) << model_s << " | ";
        if (oneshot > 0) std::cout << oneshot;
        else std::cout << "-";
        std::cout << " | " << same << " |" << std::endl;
        rows << mesh_path << "," << mesh.triangles.size() << "," << to.depth << "," << pattern << "," << f << ","
             << moved << "," << st.resplit_triangles << "," << rb << "," << up << "," << (rb > 0 ? rb / up : 0) << ","
             << e << "," << sp << "," << rn << "," << model_s << "," << oneshot << "," << ups << "," << same << "\n";
      };
      for (const std::string& fs : split_list(fractions)) {
        const double f = std::atof(fs.c_str());
        for (bool clustered : {false, true}) {
          const std::size_t k = std::max<std::size_t>(1, static_cast<std::size_t>(f * static_cast<double>(mesh.points.size())));
          const Edits e = moves(mesh, choose(mesh, k, clustered, rng), step, rng);
          double best_up = 1e30, best_rb = 1e30, best_model = 1e30, best_one = 1e30;
          UpdateStats best_st;
          std::string same = "-";
          for (int r = 0; r < reps; ++r) {  // interleaved: the machine's load hits both alike
            UpdateStats st;
            {
              UpdateSession s = session_of();
              auto t = cpu_now();
              s.update(e, &st);
              const double up = since(t);
              t = cpu_now();
              const Model& u = s.model();
              best_model = std::min(best_model, since(t));
              if (up < best_up) best_up = up, best_st = st;
              if (updates_only) continue;
              t = cpu_now();
              const Model full = rebuild(s.mesh(), tree);
              best_rb = std::min(best_rb, since(t));
              if (check && r == 0) same = same_model(u, full).empty() ? "yes" : "NO";
            }
            if (updates_only) continue;
            Model one = model;
            reserve_for_updates(one);
            const auto t = cpu_now();
            update_in_place(one, mesh, e);
            best_one = std::min(best_one, since(t));
          }
          row(clustered ? "clustered" : "random", f, k, best_st, best_rb, best_up, 0, best_model, best_one, same);
        }
      }
      // Interactive: drag one vertex, each step a session update; the model
      // (and so the hash of the mesh) taken once at the end.
      if (drags > 0) {
        UpdateSession s = session_of();
        const std::uint32_t v = static_cast<std::uint32_t>(std::uniform_int_distribution<std::size_t>(0, mesh.points.size() - 1)(rng));
        UpdateStats sum, st;
        const double t = cpu_now();
        for (int i = 0; i < drags; ++i) {
          Edits e;
          e.file = "drag";
          Edit ed;
          ed.kind = Edit::Kind::move_vertex;
          ed.index = v;
          ed.point = s.mesh().points[v];
          ed.point[i % 3] += (i % 2 ? -0.5 : 1.0) * step;
          e.list.push_back(ed);
          s.update(e, &st);
          sum.seconds_engine += st.seconds_engine;
          sum.seconds_splice += st.seconds_splice;
          sum.seconds_renumber += st.seconds_renumber;
          sum.seconds_total += st.seconds_total;
          sum.resplit_triangles = std::max(sum.resplit_triangles, st.resplit_triangles);
        }
        const double total = since(t);
        const double per = total / drags;
        sum.seconds_engine /= drags;
        sum.seconds_splice /= drags;
        sum.seconds_renumber /= drags;
        sum.seconds_total /= drags;
        double tm = cpu_now();
        const Model& m = s.model();
        const double model_s = since(tm);
        tm = cpu_now();
        const Model full = rebuild(s.mesh(), tree);
        const double rb = since(tm);
        const std::string same = check ? (same_model(m, full).empty() ? "yes" : "NO") : "-";
        row("drag x" + std::to_string(drags), 0, 1, sum, rb, per, 1.0 / per, model_s, 0, same);
        std::cout << "  drag: " << mesh.triangles.size() << " triangles, depth " << to.depth << ": "
                  << std::setprecision(1) << 1.0 / per << " updates/s (" << std::setprecision(5) << per
                  << " CPU s each; model() once at the end " << std::setprecision(4) << model_s << " s)" << std::endl;
      }
    }
    if (!csv.empty()) write_text_file(csv, rows.str());
  } catch (const std::exception& e) {
    std::cerr << "tetratree_update_bench: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
