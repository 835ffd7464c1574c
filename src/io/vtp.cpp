#include "tetratree/io/vtp.h"

#include <charconv>
#include <cmath>
#include <type_traits>

#include "tetratree/error.h"
#include "tetratree/io/mesh_io.h"
#include "tetratree/tree/node_key.h"

namespace tetratree {

namespace {

template <typename T>
void append_number(std::string& out, T v) {
  char buf[32];
  std::to_chars_result r;
  if constexpr (std::is_floating_point_v<T>) r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 17);
  else r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
  out += ' ';
}

// One <DataArray> of n values value(i), ten per line.
template <typename F>
void data_array(std::string& out, const char* type, const char* name, int components, std::size_t n, F value) {
  out += "        <DataArray type=\"";
  out += type;
  out += "\"";
  if (name) out += std::string(" Name=\"") + name + "\"";
  if (components > 1) out += " NumberOfComponents=\"" + std::to_string(components) + "\"";
  out += " format=\"ascii\">\n";
  for (std::size_t i = 0; i < n; ++i) {
    value(out, i);
    if (i % 10 == 9 || i + 1 == n) out += '\n';
  }
  out += "        </DataArray>\n";
}

}  // namespace

void write_vtp(const std::string& path, const Model& m, const std::vector<std::int32_t>* layer) {
  const std::size_t np = m.points.size(), nt = m.triangles.size();
  TETRATREE_CHECK(np > 0 || nt == 0, "write_vtp: the model has no coordinates");
  TETRATREE_CHECK(m.node.size() == nt && m.source.size() == nt, "write_vtp: node and source per triangle needed");
  TETRATREE_CHECK(m.kase.empty() || m.kase.size() == nt, "write_vtp: case per triangle");
  TETRATREE_CHECK(!layer || layer->size() == nt, "write_vtp: layer per triangle");
  for (const Tri& t : m.triangles)
    for (std::uint32_t v : t) TETRATREE_CHECK(v < np, "write_vtp: index out of range");
  const bool supports = m.input_points + m.new_vertices.size() == np && m.input_points <= np;

  std::string out;
  out.reserve(64 * np + 64 * nt + 1024);
  out += "<?xml version=\"1.0\"?>\n<!-- tetratree model: ";
  out += m.tree.describe();
  out += " -->\n<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
         "  <PolyData>\n    <Piece NumberOfPoints=\"" +
         std::to_string(np) + "\" NumberOfVerts=\"0\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"" +
         std::to_string(nt) + "\">\n";
  if (supports) {
    out += "      <PointData Scalars=\"support_kind\">\n";
    const std::size_t in = m.input_points;
    // Coded as the PLY's vertex properties (io/model_io.h).
    data_array(out, "Int32", "support_kind", 1, np, [&](std::string& o, std::size_t i) {
      if (i < in) return append_number(o, 0);
      const auto k = m.new_vertices[i - in].support.kind;
      append_number(o, k == VertexSupport::edge ? 1 : k == VertexSupport::face ? 2 : 3);
    });
    data_array(out, "Int64", "support_a", 1, np, [&](std::string& o, std::size_t i) {
      append_number(o, i < in ? std::int64_t(i) : std::int64_t{m.new_vertices[i - in].support.a});
    });
    data_array(out, "Int64", "support_b", 1, np, [&](std::string& o, std::size_t i) {
      append_number(o, i < in ? std::int64_t{0} : std::int64_t{m.new_vertices[i - in].support.b});
    });
    out += "      </PointData>\n";
  }
  out += "      <CellData Scalars=\"node\">\n";
  data_array(out, "UInt32", "node", 1, nt,
             [&](std::string& o, std::size_t t) { append_number(o, static_cast<std::uint32_t>(m.node[t])); });
  data_array(out, "Int32", "root", 1, nt, [&](std::string& o, std::size_t t) { append_number(o, key_root(m.node[t])); });
  data_array(out, "UInt32", "source", 1, nt, [&](std::string& o, std::size_t t) { append_number(o, m.source[t]); });
  if (!m.kase.empty())
    data_array(out, "Int32", "case", 1, nt, [&](std::string& o, std::size_t t) { append_number(o, m.kase[t]); });
  if (layer) data_array(out, "Int32", "layer", 1, nt, [&](std::string& o, std::size_t t) { append_number(o, (*layer)[t]); });
  out += "      </CellData>\n      <Points>\n";
  data_array(out, "Float64", "Points", 3, np, [&](std::string& o, std::size_t i) {
    for (double c : m.points[i]) {
      TETRATREE_CHECK(std::isfinite(c), "write_vtp: non-finite coordinate");
      append_number(o, c);
    }
  });
  out += "      </Points>\n      <Polys>\n";
  data_array(out, "Int64", "connectivity", 1, nt, [&](std::string& o, std::size_t t) {
    for (std::uint32_t v : m.triangles[t]) append_number(o, v);
  });
  data_array(out, "Int64", "offsets", 1, nt, [&](std::string& o, std::size_t t) { append_number(o, 3 * (t + 1)); });
  out += "      </Polys>\n    </Piece>\n  </PolyData>\n</VTKFile>\n";
  write_text_file(path, out);
}

}  // namespace tetratree
