// Tests of the VTK XML PolyData writer (io/vtp.h): the file read back holds
// the model's points, triangles, cell data (node, root, source, case, layer)
// and point data (vertex support) exactly as the model has them.
// scripts/check_viewers.sh also reads it with VTK's own reader.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "tetratree/io/mesh_io.h"
#include "tetratree/io/vtp.h"
#include "test_support.h"

namespace tetratree {
namespace {

// The whitespace-separated values of <DataArray ... Name="name" ...>.
std::vector<std::string> array_values(const std::string& xml, const std::string& name) {
  const auto at = xml.find("Name=\"" + name + "\"");
  if (at == std::string::npos) return {};
  const auto begin = xml.find('>', at) + 1, end = xml.find("</DataArray>", at);
  std::istringstream s(xml.substr(begin, end - begin));
  std::vector<std::string> out;
  for (std::string v; s >> v;) out.push_back(v);
  return out;
}

TEST(Vtp, HoldsTheModelAsCellAndPointData) {
  const Mesh in = read_mesh(test::repo_mesh_dir() + "/mesh_with_border.off");
  const Model m = test::run(in, Arithmetic::filtered, 2);
  ASSERT_TRUE(test::verify_result(m, in).ok());
  std::vector<std::int32_t> layer(m.triangles.size());
  for (std::size_t t = 0; t < layer.size(); ++t) layer[t] = static_cast<std::int32_t>(t % 3);
  const std::string path = test::scratch_dir("vtp") + "/m.vtp";
  write_vtp(path, m, &layer);
  std::ifstream f(path);
  const std::string xml((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  const std::size_t nt = m.triangles.size(), np = m.points.size();
  EXPECT_NE(xml.find("NumberOfPoints=\"" + std::to_string(np) + "\""), std::string::npos);
  EXPECT_NE(xml.find("NumberOfPolys=\"" + std::to_string(nt) + "\""), std::string::npos);
  const auto node = array_values(xml, "node"), root = array_values(xml, "root"), source = array_values(xml, "source"),
             kase = array_values(xml, "case"), lay = array_values(xml, "layer");
  ASSERT_EQ(node.size(), nt);
  ASSERT_EQ(root.size(), nt);
  ASSERT_EQ(source.size(), nt);
  ASSERT_EQ(kase.size(), nt);
  ASSERT_EQ(lay.size(), nt);
  for (std::size_t t = 0; t < nt; ++t) {
    EXPECT_EQ(node[t], std::to_string(m.node[t]));
    EXPECT_EQ(root[t], std::to_string(key_root(m.node[t])));
    EXPECT_EQ(source[t], std::to_string(m.source[t]));
    EXPECT_EQ(kase[t], std::to_string(m.kase[t]));
    EXPECT_EQ(lay[t], std::to_string(layer[t]));
  }
  const auto conn = array_values(xml, "connectivity"), offsets = array_values(xml, "offsets");
  ASSERT_EQ(conn.size(), 3 * nt);
  ASSERT_EQ(offsets.size(), nt);
  for (std::size_t t = 0; t < nt; ++t)
    for (int k = 0; k < 3; ++k) EXPECT_EQ(conn[3 * t + k], std::to_string(m.triangles[t][k]));
  EXPECT_EQ(offsets.back(), std::to_string(3 * nt));
  const auto points = array_values(xml, "Points");
  ASSERT_EQ(points.size(), 3 * np);
  for (std::size_t i = 0; i < np; ++i)
    for (int k = 0; k < 3; ++k) EXPECT_EQ(std::stod(points[3 * i + k]), m.points[i][k]);
  const auto kind = array_values(xml, "support_kind"), a = array_values(xml, "support_a"),
             b = array_values(xml, "support_b");
  ASSERT_EQ(kind.size(), np);
  ASSERT_EQ(a.size(), np);
  ASSERT_EQ(b.size(), np);
  for (std::size_t i = 0; i < np; ++i) {
    if (i < m.input_points) {
      EXPECT_EQ(kind[i], "0");
      EXPECT_EQ(a[i], std::to_string(i));
      EXPECT_EQ(b[i], "0");
      continue;
    }
    const VertexSupport& s = m.new_vertices[i - m.input_points].support;
    EXPECT_EQ(kind[i], s.kind == VertexSupport::edge ? "1" : "2");
    EXPECT_EQ(a[i], std::to_string(s.a));
    EXPECT_EQ(b[i], std::to_string(s.b));
  }
}

TEST(Vtp, RemeshWritesItByExtension) {
  const std::string dir = test::scratch_dir("vtp_cli");
  const auto r = test::run_cli({"remesh", test::repo_mesh_dir() + "/sphere966.off", "--depth", "3", "-o", dir + "/s.vtp"});
  ASSERT_EQ(r.status, 0) << r.err;
  std::ifstream f(dir + "/s.vtp");
  const std::string xml((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  EXPECT_NE(xml.find("NumberOfPoints=\"4290\""), std::string::npos);  // DESIGN §5, depth 3
  EXPECT_NE(xml.find("NumberOfPolys=\"8576\""), std::string::npos);
}

}  // namespace
}  // namespace tetratree
