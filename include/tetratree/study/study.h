// The robustness study (`tetratree study`): families of limit-case inputs
// with fixed seeds (limit_cases.h) and real meshes moved onto the cone
// boundaries, each cross-checked fast vs exact (cross_check.h), with the
// filtered and exact outputs proved by the verifier. One table row per family.
#pragma once
#include <string>
#include <vector>

#include "tetratree/remesh/cross_check.h"

namespace tetratree {

struct StudyOptions {
  std::uint64_t seed = 1;
  int depth = 3;
  std::size_t size = 200;           // triangles per synthetic family
  std::vector<std::string> meshes;  // real meshes for the moved families
  double epsilon = 0;               // fast path tolerance
  bool exact_oracle = true;         // also run and verify the exact path
  std::function<void(const std::string&)> progress;  // called per family
};

struct StudyRow {
  std::string family, detail;
  std::size_t triangles = 0, points = 0;
  CrossCheckReport cc;
  std::size_t fast_violations = 0;      // triangles/vertices flagged, all checks
  std::size_t filtered_violations = 0;  // must be 0
  std::size_t exact_violations = 0;     // must be 0 (or not run)
  bool exact_run = false;
  double fallback_rate = 0;             // filtered: exact fallbacks / sign evaluations
  double seconds = 0;
};

std::vector<StudyRow> run_study(const StudyOptions& options);
std::string study_markdown(const std::vector<StudyRow>& rows);
std::string study_csv(const std::vector<StudyRow>& rows);

// Real-mesh variants: "snapped" (coordinates on a dyadic grid, apex on the
// grid: many vertices exactly on cone faces and rays), "rotated" (45 degrees
// about z: vertices near the faces x = ±y), "apex_at_vertex".
struct MovedMesh {
  std::string name;
  Mesh mesh;
  TreeOptions tree;
};
std::vector<MovedMesh> moved_meshes(const Mesh& mesh, const std::string& name, int depth);

}  // namespace tetratree
