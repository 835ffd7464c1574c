// read_model / write_model by extension, and the model as a tetratree PLY.
#include "tetratree/io/model_io.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <sstream>

#include "model_common.h"
#include "tetratree/error.h"
#include "tetratree/io/mesh_io.h"
#include "tetratree/io/output.h"

namespace tetratree {

namespace {

// Support kinds as the PLY stores them (io/model_io.h).
enum PlySupport : std::uint8_t { ply_input = 0, ply_edge = 1, ply_face = 2, ply_unknown = 3 };

Tree tree_from_comments(const std::string& file, const std::vector<std::string>& comments) {
  std::string desc, leaves;
  for (const auto& c : comments) {
    if (c.rfind("tetratree-leaves ", 0) == 0) leaves = c.substr(17);
    else if (c.rfind("tetratree ", 0) == 0) desc = c.substr(10);
  }
  if (desc.empty()) throw InputError(file, "no tetratree tree description in the header");
  std::istringstream s(desc);
  TreeRecord t;
  bool have_apex = false;
  for (std::string w; s >> w;) {
    if (w.rfind("roots=", 0) == 0) {
      const std::string r = w.substr(6);
      if (r == "cube") t.roots = RootKind::cube;
      else if (r == "octahedron") t.roots = RootKind::octahedron;
      else throw InputError(file, "bad tree description: unknown roots " + shown_token(r));
    } else if (w.rfind("apex=", 0) == 0) {
      std::istringstream a(w.substr(5));
      char c1 = 0, c2 = 0;
      if (!(a >> t.apex[0] >> c1 >> t.apex[1] >> c2 >> t.apex[2]) || c1 != ',' || c2 != ',')
        throw InputError(file, "bad tree description: bad apex");
      have_apex = true;
    } else if (w.rfind("depth=", 0) == 0) {
      std::uint64_t d = 0;
      if (!parse_uint(w.substr(6), d) || d < 1 || d > static_cast<std::uint64_t>(kMaxDepth))
        throw InputError(file, "bad tree description: bad depth");
      t.depth = static_cast<int>(d);
    }
  }
  if (!have_apex) throw InputError(file, "bad tree description: no apex");
  if (t.depth == 0) {
    std::istringstream l(leaves);
    for (std::string k; l >> k;) {
      std::uint64_t v = 0;
      if (!parse_uint(k, v)) throw InputError(file, "bad leaf key " + shown_token(k));
      t.leaves.push_back(v);
    }
  }
  return t.build(file);
}

bool fingerprint_from_comments(const std::vector<std::string>& comments, Fingerprint& f) {
  for (const auto& c : comments) {
    if (c.rfind("tetratree-input ", 0) != 0) continue;
    std::istringstream s(c.substr(16));
    std::string p, t, h;
    if (!(s >> p >> t >> h)) return false;
    return parse_uint(p, f.points) && parse_uint(t, f.triangles) && parse_hex64(h, f.hash);
  }
  return false;
}

void write_model_ply(const std::string& path, const Model& m, const ModelWriteOptions& o) {
  if (m.points.size() != m.vertex_count()) throw UsageError("no double coordinates to write a PLY");
  VertexProperties v;
  const std::size_t n = m.vertex_count();
  v.support_kind.resize(n);
  v.support_a.resize(n);
  v.support_b.resize(n);
  for (std::size_t i = 0; i < m.input_points; ++i) {
    v.support_kind[i] = ply_input;
    v.support_a[i] = static_cast<std::uint32_t>(i);
  }
  for (std::size_t i = 0; i < m.new_vertices.size(); ++i) {
    const VertexSupport& s = m.new_vertices[i].support;
    const std::size_t k = m.input_points + i;
    v.support_kind[k] = s.kind == VertexSupport::edge ? ply_edge : s.kind == VertexSupport::face ? ply_face : ply_unknown;
    v.support_a[k] = s.a;
    v.support_b[k] = s.b;
  }
  FaceProperties f;
  f.node.reserve(m.node.size());
  for (NodeKey k : m.node) f.node.push_back(static_cast<std::uint32_t>(k));
  f.source = m.source;
  f.kase = m.kase;
  f.color = o.face_colors;
  f.layer = o.layer;
  std::vector<std::string> comments = model_comments(m);
  // Its doubles are the deformed points, its tree comments the original tree.
  if (m.deformed) comments.push_back("tetratree-deformed (exact deformed tree in the .ttx/.ttb)");
  comments.insert(comments.end(), o.comments.begin(), o.comments.end());
  write_ply(path, m.points, m.triangles, f, comments, !o.ascii, v);
}

Model read_model_ply(const std::string& path) {
  PlyModel ply = read_ply_model(path);
  Model m;
  m.tree = tree_from_comments(path, ply.comments);
  for (const auto& c : ply.comments)
    if (c.rfind("tetratree-deformed", 0) == 0)
      throw InputError(path, "a deformed model's PLY holds doubles only; read its .ttx or .ttb");
  const bool have_fp = fingerprint_from_comments(ply.comments, m.input);
  const std::size_t n = ply.points.size();
  const auto& vk = ply.vertices.support_kind;
  if (!vk.empty()) {
    if (ply.vertices.support_a.size() != n || ply.vertices.support_b.size() != n)
      throw InputError(path, "support_kind needs support_a and support_b");
    while (m.input_points < n && vk[m.input_points] == ply_input) ++m.input_points;
    for (std::size_t i = m.input_points; i < n; ++i) {
      const std::uint32_t a = ply.vertices.support_a[i], b = ply.vertices.support_b[i];
      switch (vk[i]) {
        case ply_edge:
          if (!(a < b)) throw InputError(path, "vertex " + std::to_string(i) + ": an edge support needs a < b");
          m.new_vertices.push_back({{VertexSupport::edge, a, b}, {0, 0, 0}});
          break;
        case ply_face: m.new_vertices.push_back({{VertexSupport::face, a, 0}, {0, 0, 0}}); break;
        case ply_unknown: m.new_vertices.push_back({{VertexSupport::unknown, 0, 0}, {0, 0, 0}}); break;
        default:
          throw InputError(path, "vertex " + std::to_string(i) + ": " +
                                     (vk[i] == ply_input ? "input vertices must come first" : "bad support_kind"));
      }
    }
  } else if (have_fp && m.input.points <= n) {
    m.input_points = m.input.points;
    m.new_vertices.assign(n - m.input_points, {{VertexSupport::unknown, 0, 0}, {0, 0, 0}});
  } else {
    throw InputError(path, "the PLY does not say which vertices are the input's (no support_kind, no tetratree-input comment)");
  }
  if (ply.faces.node.size() != ply.triangles.size() || ply.faces.source.size() != ply.triangles.size() ||
      ply.faces.kase.size() != ply.triangles.size())
    throw InputError(path, "a tetratree PLY model needs the face properties node, source and case");
  m.points = std::move(ply.points);
  m.exact_points.reserve(n);
  for (const Vec3& p : m.points) m.exact_points.push_back(to_rational(p));
  m.approximate = true;
  m.triangles = std::move(ply.triangles);
  m.node.assign(ply.faces.node.begin(), ply.faces.node.end());
  m.source = std::move(ply.faces.source);
  m.kase = std::move(ply.faces.kase);
  return m;
}

}  // namespace

ModelFormat model_format_from_path(const std::string& path) {
  const std::string e = lower_extension(path);
  if (e == ".ttx") return ModelFormat::ttx;
  if (e == ".ttb") return ModelFormat::ttb;
  if (e == ".ply") return ModelFormat::ply;
  throw UsageError(path + ": unknown model format '" + e + "' (expected .ttx, .ttb or .ply)");
}

bool is_model_path(const std::string& path) {
  const std::string e = lower_extension(path);
  return e == ".ttx" || e == ".ttb" || e == ".ply";
}

std::vector<std::string> model_comments(const Model& m) {
  std::vector<std::string> c{"tetratree " + m.tree.describe()};
  if (!m.tree.is_uniform()) {
    std::string s = "tetratree-leaves";
    for (NodeKey k : m.tree.leaves()) s += ' ' + std::to_string(k);
    c.push_back(std::move(s));
  }
  c.push_back("tetratree-input " + std::to_string(m.input.points) + ' ' + std::to_string(m.input.triangles) + ' ' +
              fingerprint_hex(m.input.hash));
  return c;
}

Model read_model(const std::string& path) {
  switch (model_format_from_path(path)) {
    case ModelFormat::ttx: return parse_ttx(read_model_file(path), path);
    case ModelFormat::ttb: return parse_ttb(read_model_file(path), path);
    case ModelFormat::ply: return read_model_ply(path);
  }
  throw InternalError("internal: read_model: unhandled format");
}

void write_model(const std::string& path, const Model& model, const ModelWriteOptions& options) {
  switch (model_format_from_path(path)) {
    case ModelFormat::ttx: return write_text_file(path, ttx_text(model));
    case ModelFormat::ttb: return write_text_file(path, ttb_bytes(model));
    case ModelFormat::ply: return write_model_ply(path, model, options);
  }
  throw InternalError("internal: write_model: unhandled format");
}

}  // namespace tetratree
