#include "tetratree/model/model.h"

#include <algorithm>
#include <array>
#include <cstring>
#include <utility>
#include <thread>

#include "tetratree/error.h"
#include "tetratree/numbers/vec.h"

namespace tetratree {

namespace {

constexpr std::uint64_t kFnvBasis = 0xcbf29ce484222325ull, kFnvPrime = 0x100000001b3ull;

// The bytes a fingerprint hashes, in order: the two counts, the points'
// doubles, the triangles' indices (as they lie in memory, little-endian).
struct MeshBytes {
  std::uint64_t counts[2];
  std::array<std::pair<const unsigned char*, std::size_t>, 3> part;
  std::size_t at = 0;  // current part
  explicit MeshBytes(const Mesh& m) : counts{m.points.size(), m.triangles.size()} {
    part[0] = {reinterpret_cast<const unsigned char*>(counts), sizeof counts};
    part[1] = {reinterpret_cast<const unsigned char*>(m.points.data()), m.points.size() * sizeof(Vec3)};
    part[2] = {reinterpret_cast<const unsigned char*>(m.triangles.data()), m.triangles.size() * sizeof(Tri)};
    skip_empty();
  }
  bool done() const { return at == part.size(); }
  void advance(std::size_t n) {
    part[at].first += n;
    part[at].second -= n;
    skip_empty();
  }
  void skip_empty() {
    while (at < part.size() && part[at].second == 0) ++at;
  }
};
static_assert(sizeof(Vec3) == 3 * sizeof(double) && sizeof(Tri) == 3 * sizeof(std::uint32_t), "packed mesh arrays");

void fnv(std::uint64_t& h, const unsigned char* c, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) h = (h ^ c[i]) * kFnvPrime;
}

}  // namespace

Fingerprint fingerprint(const Mesh& mesh) {
  std::uint64_t h = kFnvBasis;
  for (MeshBytes b(mesh); !b.done(); b.advance(b.part[b.at].second)) fnv(h, b.part[b.at].first, b.part[b.at].second);
  return {mesh.points.size(), mesh.triangles.size(), h};
}

std::pair<Fingerprint, Fingerprint> fingerprints(const Mesh& a, const Mesh& b) {
  // FNV-1a is one chain of multiplications per byte: two chains side by side
  // take about the time of one.
  std::uint64_t ha = kFnvBasis, hb = kFnvBasis;
  MeshBytes x(a), y(b);
  while (!x.done() && !y.done()) {
    const std::size_t n = std::min(x.part[x.at].second, y.part[y.at].second);
    const unsigned char *p = x.part[x.at].first, *q = y.part[y.at].first;
    for (std::size_t i = 0; i < n; ++i) {
      ha = (ha ^ p[i]) * kFnvPrime;
      hb = (hb ^ q[i]) * kFnvPrime;
    }
    x.advance(n);
    y.advance(n);
  }
  for (; !x.done(); x.advance(x.part[x.at].second)) fnv(ha, x.part[x.at].first, x.part[x.at].second);
  for (; !y.done(); y.advance(y.part[y.at].second)) fnv(hb, y.part[y.at].first, y.part[y.at].second);
  return {{a.points.size(), a.triangles.size(), ha}, {b.points.size(), b.triangles.size(), hb}};
}

std::string fingerprint_hex(std::uint64_t hash) {
  static const char* digits = "0123456789abcdef";
  std::string s(16, '0');
  for (int i = 15; i >= 0; --i, hash >>= 4) s[static_cast<std::size_t>(i)] = digits[hash & 15];
  return s;
}

RVec3 exact_new_vertex(const Model& model, const Mesh& input, std::size_t i) {
  TETRATREE_CHECK(i < model.new_vertices.size(), "new vertex index out of range");
  const NewVertex& v = model.new_vertices[i];
  RVec3 p;
  if (v.support.kind == VertexSupport::edge) {
    // Edge (a, b) ∩ {n·(P − O) = 0}.
    if (!edge_plane_point(input.points.at(v.support.a), input.points.at(v.support.b), model.tree.apex(), v.dir,
                          false, p))
      throw InputError("model", "new vertex " + std::to_string(i) + ": its edge is parallel to its plane");
  } else {
    // {O + s·d} ∩ plane(T), or O when that plane holds O.
    const Tri& t = input.triangles.at(v.support.a);
    if (!line_plane_point(input.points.at(t[0]), input.points.at(t[1]), input.points.at(t[2]), model.tree.apex(),
                          v.dir, false, p))
      throw InputError("model", "new vertex " + std::to_string(i) + ": its line is parallel to its triangle");
  }
  return p;
}

void build_exact_points(Model& model, const Mesh& input, int threads) {
  if (model.exact_points.size() == model.vertex_count()) return;
  if (model.deformed || model.approximate)
    throw UsageError("exact coordinates of a deformed or approximate model cannot be rebuilt from definitions");
  const std::size_t n_in = model.input_points;
  std::vector<RVec3> q(model.vertex_count());
  for (std::size_t i = 0; i < n_in; ++i) q[i] = to_rational(input.points.at(i));
  const std::size_t n = model.new_vertices.size();
  const int nt = std::max(1, threads);
  std::vector<std::thread> pool;
  for (int w = 0; w < nt; ++w)
    pool.emplace_back([&, w]() {
      for (std::size_t i = static_cast<std::size_t>(w); i < n; i += static_cast<std::size_t>(nt))
        q[n_in + i] = exact_new_vertex(model, input, i);
    });
  for (auto& t : pool) t.join();
  model.exact_points = std::move(q);
}

}  // namespace tetratree
