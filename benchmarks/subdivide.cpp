// 1-to-4 midpoint subdivision, for the scaling benchmark (benchmarks/README.md).
//
//   tetratree_subdivide IN OUT.off [LEVELS]
//
// Each level splits every triangle (a, b, c) into (a, m_ab, m_ca),
// (m_ab, b, m_bc), (m_ca, m_bc, c), (m_ab, m_bc, m_ca); a midpoint (in double)
// is made once per edge, so a closed manifold stays closed. Triangles x 4 per
// level; V' = V + E.
#include <cstdlib>
#include <iostream>
#include <string>
#include <unordered_map>

#include "tetratree/io/mesh_io.h"

namespace {

tetratree::Mesh subdivide(const tetratree::Mesh& m) {
  tetratree::Mesh out;
  out.points = m.points;
  std::unordered_map<std::uint64_t, std::uint32_t> mid;
  mid.reserve(m.triangles.size() * 2);
  auto midpoint = [&](std::uint32_t a, std::uint32_t b) {
    if (a > b) std::swap(a, b);
    const std::uint64_t key = (static_cast<std::uint64_t>(a) << 32) | b;
    auto it = mid.find(key);
    if (it != mid.end()) return it->second;
    const auto &p = out.points[a], &q = out.points[b];
    out.points.push_back({0.5 * (p[0] + q[0]), 0.5 * (p[1] + q[1]), 0.5 * (p[2] + q[2])});
    const auto id = static_cast<std::uint32_t>(out.points.size() - 1);
    mid.emplace(key, id);
    return id;
  };
  out.triangles.reserve(m.triangles.size() * 4);
  for (const auto& t : m.triangles) {
    const std::uint32_t ab = midpoint(t[0], t[1]), bc = midpoint(t[1], t[2]), ca = midpoint(t[2], t[0]);
    out.triangles.push_back({t[0], ab, ca});
    out.triangles.push_back({ab, t[1], bc});
    out.triangles.push_back({ca, bc, t[2]});
    out.triangles.push_back({ab, bc, ca});
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3 || argc > 4) {
    std::cerr << "usage: tetratree_subdivide IN OUT.off [LEVELS=1]\n";
    return 2;
  }
  try {
    tetratree::Mesh m = tetratree::read_mesh(argv[1]);
    const int levels = argc == 4 ? std::atoi(argv[3]) : 1;
    for (int i = 0; i < levels; ++i) m = subdivide(m);
    tetratree::write_off(argv[2], m.points, m.triangles);
    std::cout << argv[2] << ": " << m.triangles.size() << " triangles / " << m.points.size() << " points\n";
  } catch (const std::exception& e) {
    std::cerr << "tetratree_subdivide: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
