#include "tetratree/model/model.h"

#include <cstring>
#include <thread>

#include "tetratree/error.h"
#include "tetratree/numbers/vec.h"

namespace tetratree {

namespace {

struct Fnv {
  std::uint64_t h = 0xcbf29ce484222325ull;
  void bytes(const void* p, std::size_t n) {
    const auto* c = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ c[i]) * 0x100000001b3ull;
  }
  void u64(std::uint64_t x) { bytes(&x, sizeof x); }
};

RVec3 rational_dir(const IVec3& d) {
  return {Rational(static_cast<double>(d[0])), Rational(static_cast<double>(d[1])), Rational(static_cast<double>(d[2]))};
}

}  // namespace

Fingerprint fingerprint(const Mesh& mesh) {
  Fnv f;
  f.u64(mesh.points.size());
  f.u64(mesh.triangles.size());
  for (const Vec3& p : mesh.points)
    for (double x : p) {
      std::uint64_t bits;
      std::memcpy(&bits, &x, sizeof bits);
      f.u64(bits);
    }
  for (const Tri& t : mesh.triangles) f.bytes(t.data(), sizeof t);
  return {mesh.points.size(), mesh.triangles.size(), f.h};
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
  const RVec3 o = to_rational(model.tree.apex());
  const RVec3 d = rational_dir(v.dir);
  auto rel = [&](std::uint32_t k) { return vec::sub(to_rational(input.points.at(k)), o); };
  RVec3 off;
  if (v.support.kind == VertexSupport::edge) {
    // Edge (a, b) ∩ {n·(P − O) = 0}: P − O = (fb·qa − fa·qb) / (fb − fa).
    const RVec3 qa = rel(v.support.a), qb = rel(v.support.b);
    const Rational fa = vec::dot(qa, d), fb = vec::dot(qb, d), den = fb - fa;
    if (den == 0) throw InputError("model", "new vertex " + std::to_string(i) + ": its edge is parallel to its plane");
    for (int k = 0; k < 3; ++k) off[k] = (qa[k] * fb - qb[k] * fa) / den;
  } else {
    const Tri& t = input.triangles.at(v.support.a);
    const RVec3 a = rel(t[0]);
    const RVec3 n = vec::cross(vec::sub(rel(t[1]), a), vec::sub(rel(t[2]), a));
    const Rational na = vec::dot(n, a);
    if (na == 0) {
      off = {Rational(0), Rational(0), Rational(0)};  // T's plane holds O: the vertex is O
    } else {
      const Rational nd = vec::dot(n, d);
      if (nd == 0) throw InputError("model", "new vertex " + std::to_string(i) + ": its line is parallel to its triangle");
      const Rational s = na / nd;
      for (int k = 0; k < 3; ++k) off[k] = s * d[k];
    }
  }
  return vec::add(off, o);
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
