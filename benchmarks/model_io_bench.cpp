// Model file benchmarks (Google Benchmark): writing and reading the exact
// model as .ttx (text) and .ttb (binary), in memory (no disk: the formats'
// own cost).
//
// BM_Model{Write,Read}{Ttx,Ttb}
//   The filtered model of TETRATREE_BENCH_MESH (default
//   data/meshes/sphere966.off) at uniform depth 4, with exact coordinates.
//   Counters: output triangles/s and bytes. Reading times the parse into a
//   Model, not the freeing of that Model afterwards.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <string>

#include "tetratree/io/mesh_io.h"
#include "tetratree/io/model_io.h"
#include "tetratree/remesh/remesh.h"

namespace {

const tetratree::Model& bench_model() {
  static const tetratree::Model model = [] {
    const char* env = std::getenv("TETRATREE_BENCH_MESH");
    const std::string path = env ? env : std::string(TETRATREE_SOURCE_DIR) + "/data/meshes/sphere966.off";
    tetratree::RemeshOptions o;
    o.tree.depth = 4;
    return tetratree::remesh(tetratree::read_mesh(path), o);
  }();
  return model;
}

template <bool Binary>
void write_bench(benchmark::State& state) {
  const tetratree::Model& m = bench_model();
  std::size_t bytes = 0;
  for (auto _ : state) {
    const std::string s = Binary ? tetratree::ttb_bytes(m) : tetratree::ttx_text(m);
    bytes = s.size();
    benchmark::DoNotOptimize(s.data());
  }
  state.counters["triangles/s"] = benchmark::Counter(static_cast<double>(m.triangles.size()), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["bytes"] = static_cast<double>(bytes);
}

template <bool Binary>
void read_bench(benchmark::State& state) {
  const tetratree::Model& m = bench_model();
  const std::string s = Binary ? tetratree::ttb_bytes(m) : tetratree::ttx_text(m);
  for (auto _ : state) {
    tetratree::Model back = Binary ? tetratree::parse_ttb(s, "bench.ttb") : tetratree::parse_ttx(s, "bench.ttx");
    benchmark::DoNotOptimize(back.triangles.data());
    state.PauseTiming();  // freeing the model is its user's cost, not the reader's
    back = tetratree::Model();
    state.ResumeTiming();
  }
  state.counters["triangles/s"] = benchmark::Counter(static_cast<double>(m.triangles.size()), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["bytes"] = static_cast<double>(s.size());
}

void BM_ModelWriteTtx(benchmark::State& s) { write_bench<false>(s); }
void BM_ModelWriteTtb(benchmark::State& s) { write_bench<true>(s); }
void BM_ModelReadTtx(benchmark::State& s) { read_bench<false>(s); }
void BM_ModelReadTtb(benchmark::State& s) { read_bench<true>(s); }

}  // namespace

BENCHMARK(BM_ModelWriteTtx)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ModelWriteTtb)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ModelReadTtx)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ModelReadTtb)->Unit(benchmark::kMillisecond);
