// The command line of the benchmark tools that remesh one mesh in one tree
// (baselines (a) and (b), the floor): MESH (--depth D | --adaptive N
// [--max-depth M]) [--stats S.json] [--all-planes] plus each tool's own
// options. Light (no CGAL), so that every tool can use it.
#pragma once
#include <cstddef>
#include <cstdlib>
#include <iostream>
#include <stdexcept>
#include <string>

namespace tetratree_bench {

struct TreeSpec {
  bool adaptive = false;
  int depth = 1;               // uniform
  std::size_t max_triangles = 64;
  int max_depth = 6;
  // Clip against all three faces of every child, also the two that children
  // 0..2 share with their parent (the literal Sutherland–Hodgman per child
  // cone; points on those faces then test zero, exactly).
  bool all_planes = false;
};

// Command line shared by the baselines: MESH (--depth D | --adaptive N
// [--max-depth M]) [--stats S.json] [--all-planes], plus the tool's own
// options, which `extra(option, value)` takes (returns false if unknown;
// `value()` fetches the option's argument). Exits 2 on a usage error.
struct BaselineArgs {
  std::string input, stats;
  TreeSpec spec;
};

template <class Extra>
BaselineArgs parse_baseline_args(int argc, char** argv, const std::string& tool, const std::string& usage_line,
                                 Extra&& extra) {
  auto usage = [&](const std::string& msg) {
    std::cerr << tool << ": " << msg << "\nusage: " << tool << " " << usage_line << "\n";
    std::exit(2);
  };
  BaselineArgs a;
  for (int i = 1; i < argc; ++i) {
    const std::string s = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) usage("missing value after " + s);
      return argv[++i];
    };
    try {
      if (s == "--depth" || s == "-d") a.spec.depth = std::stoi(value());
      else if (s == "--adaptive") a.spec.adaptive = true, a.spec.max_triangles = std::stoul(value());
      else if (s == "--max-depth") a.spec.max_depth = std::stoi(value());
      else if (s == "--stats") a.stats = value();
      else if (s == "--all-planes") a.spec.all_planes = true;
      else if (extra(s, value)) continue;
      else if (!s.empty() && s[0] == '-') usage("unknown option " + s);
      else if (a.input.empty()) a.input = s;
      else usage("more than one input");
    } catch (const std::logic_error&) {
      usage("bad value for " + s);
    }
  }
  if (a.input.empty()) usage("no input mesh");
  return a;
}

}  // namespace tetratree_bench
