#include "tetratree/model/exact_model.h"

#include <fstream>
#include <sstream>

#include "tetratree/error.h"
#include "tetratree/io/mesh_io.h"

namespace tetratree {

Tree ExactModel::tree() const {
  if (depth > 0) return Tree::uniform(roots, apex, depth);
  return Tree::from_leaves(roots, apex, leaves);
}

void write_exact_model(const std::string& path, const Model& r) {
  if (r.exact_points.size() != r.input_points + r.new_vertices.size())
    throw UsageError("no exact coordinates to write (run with exact coordinates)");
  std::ostringstream out;
  out << "tetratree-exact 1\n";
  out << "# " << r.tree.describe() << "\n";
  out << "roots " << root_kind_name(r.tree.roots()) << "\n";
  const RVec3 apex = to_rational(r.tree.apex());
  out << "apex " << rational_to_string(apex[0]) << ' ' << rational_to_string(apex[1]) << ' '
      << rational_to_string(apex[2]) << "\n";
  if (r.tree.is_uniform()) {
    out << "depth " << r.tree.uniform_depth() << "\n";
  } else {
    const auto leaves = r.tree.leaves();
    out << "leaves " << leaves.size();
    for (NodeKey k : leaves) out << ' ' << k;
    out << "\n";
  }
  out << "input_points " << r.input_points << "\n";
  out << "vertices " << r.exact_points.size() << "\n";
  for (const RVec3& p : r.exact_points)
    out << rational_to_string(p[0]) << ' ' << rational_to_string(p[1]) << ' ' << rational_to_string(p[2]) << "\n";
  out << "triangles " << r.triangles.size() << "\n";
  for (std::size_t i = 0; i < r.triangles.size(); ++i)
    out << r.triangles[i][0] << ' ' << r.triangles[i][1] << ' ' << r.triangles[i][2] << ' ' << r.node[i] << ' '
        << r.source[i] << ' ' << r.kase[i] << "\n";
  out << "end\n";
  write_text_file(path, out.str());
}

namespace {

class LineReader {
 public:
  LineReader(const std::string& path) : path_(path), in_(path, std::ios::binary) {
    if (!in_) throw InputError(path, "cannot open file");
  }
  // Next non-empty, non-comment line split into words; false at end of file.
  bool next(std::vector<std::string>& words) {
    std::string line;
    while (std::getline(in_, line)) {
      ++line_no_;
      const auto hash = line.find('#');
      if (hash != std::string::npos) line.resize(hash);
      std::istringstream s(line);
      words.clear();
      for (std::string w; s >> w;) words.push_back(w);
      if (!words.empty()) return true;
    }
    return false;
  }
  std::vector<std::string> expect(const std::string& keyword, std::size_t n_values) {
    std::vector<std::string> w;
    if (!next(w)) fail("truncated file: expected '" + keyword + "'");
    if (w[0] != keyword) fail("expected '" + keyword + "', found '" + w[0] + "'");
    if (w.size() != n_values + 1) fail("'" + keyword + "' needs " + std::to_string(n_values) + " value(s)");
    return w;
  }
  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(path_, "line " + std::to_string(line_no_) + ": " + what);
  }
  std::uint64_t integer(const std::string& s, std::uint64_t max) const {
    if (s.empty() || s.size() > 20 || s.find_first_not_of("0123456789") != std::string::npos)
      fail("bad integer '" + s + "'");
    const unsigned long long v = std::stoull(s);
    if (v > max) fail("integer out of range: " + s);
    return v;
  }
  Rational rational(const std::string& s) const {
    Rational r;
    if (!rational_from_string(s, r)) fail("bad rational '" + s + "'");
    return r;
  }

 private:
  std::string path_;
  std::ifstream in_;
  std::size_t line_no_ = 0;
};

}  // namespace

ExactModel read_exact_model(const std::string& path) {
  LineReader in(path);
  ExactModel m;
  std::vector<std::string> w;
  if (!in.next(w) || w.size() != 2 || w[0] != "tetratree-exact" || w[1] != "1")
    in.fail("not a tetratree exact model (expected 'tetratree-exact 1')");
  w = in.expect("roots", 1);
  try {
    m.roots = root_kind_from_name(w[1]);
  } catch (const UsageError&) {
    in.fail("unknown roots '" + w[1] + "'");
  }
  w = in.expect("apex", 3);
  for (int i = 0; i < 3; ++i) {
    const Rational a = in.rational(w[1 + i]);
    m.apex[i] = rational_to_double(a);
    if (Rational(m.apex[i]) != a) in.fail("apex is not a double");
  }
  if (!in.next(w)) in.fail("truncated file: expected 'depth' or 'leaves'");
  if (w[0] == "depth" && w.size() == 2) {
    m.depth = static_cast<int>(in.integer(w[1], kMaxDepth));
    if (m.depth < 1) in.fail("depth must be >= 1");
  } else if (w[0] == "leaves" && w.size() >= 2) {
    const std::uint64_t n = in.integer(w[1], 1u << 30);
    if (w.size() != n + 2) in.fail("'leaves' count does not match the keys given");
    for (std::size_t i = 0; i < n; ++i) m.leaves.push_back(in.integer(w[2 + i], UINT32_MAX));
  } else {
    in.fail("expected 'depth D' or 'leaves N keys...'");
  }
  m.input_points = in.integer(in.expect("input_points", 1)[1], UINT32_MAX);
  const std::size_t nv = in.integer(in.expect("vertices", 1)[1], UINT32_MAX);
  if (nv < m.input_points) in.fail("fewer vertices than input points");
  m.points.reserve(nv);
  for (std::size_t i = 0; i < nv; ++i) {
    if (!in.next(w)) in.fail("truncated file: vertex " + std::to_string(i) + " missing");
    if (w.size() != 3) in.fail("a vertex needs 3 coordinates");
    m.points.push_back({in.rational(w[0]), in.rational(w[1]), in.rational(w[2])});
  }
  const std::size_t nf = in.integer(in.expect("triangles", 1)[1], UINT32_MAX);
  for (std::size_t i = 0; i < nf; ++i) {
    if (!in.next(w)) in.fail("truncated file: triangle " + std::to_string(i) + " missing");
    if (w.size() != 6) in.fail("a triangle needs 6 values (3 vertices, node, source, case)");
    Tri t;
    for (int k = 0; k < 3; ++k) {
      t[k] = static_cast<std::uint32_t>(in.integer(w[k], UINT32_MAX));
      if (t[k] >= nv) in.fail("vertex index " + w[k] + " out of range");
    }
    m.triangles.push_back(t);
    m.node.push_back(in.integer(w[3], UINT32_MAX));
    m.source.push_back(static_cast<std::uint32_t>(in.integer(w[4], UINT32_MAX)));
    const std::string& c = w[5];
    if (c.empty() || c.find_first_not_of("-0123456789") != std::string::npos || c.size() > 6) in.fail("bad case '" + c + "'");
    m.kase.push_back(std::stoi(c));
  }
  w = in.expect("end", 0);
  if (in.next(w)) in.fail("unexpected content after 'end'");
  try {
    (void)m.tree();
  } catch (const UsageError& e) {
    throw InputError(path, std::string("bad tree: ") + e.what());
  }
  return m;
}

std::vector<std::string> tree_comments(const Tree& tree) {
  std::vector<std::string> c{"tetratree " + tree.describe()};
  if (!tree.is_uniform()) {
    std::ostringstream s;
    s << "tetratree-leaves";
    for (NodeKey k : tree.leaves()) s << ' ' << k;
    c.push_back(s.str());
  }
  return c;
}

Tree tree_from_comments(const std::string& file, const std::vector<std::string>& comments) {
  std::string desc, leaves;
  for (const auto& c : comments) {
    if (c.rfind("tetratree-leaves ", 0) == 0) leaves = c.substr(17);
    else if (c.rfind("tetratree ", 0) == 0) desc = c.substr(10);
  }
  if (desc.empty()) throw InputError(file, "no tetratree tree description in the header");
  std::istringstream s(desc);
  RootKind roots = RootKind::cube;
  Vec3 apex{0, 0, 0};
  int depth = 0;
  bool have_apex = false;
  try {
    for (std::string w; s >> w;) {
      if (w.rfind("roots=", 0) == 0) roots = root_kind_from_name(w.substr(6));
      else if (w.rfind("apex=", 0) == 0) {
        std::istringstream a(w.substr(5));
        char c1, c2;
        if (!(a >> apex[0] >> c1 >> apex[1] >> c2 >> apex[2])) throw UsageError("bad apex");
        have_apex = true;
      } else if (w.rfind("depth=", 0) == 0) {
        depth = std::stoi(w.substr(6));
      }
    }
    if (!have_apex) throw UsageError("no apex");
    if (depth > 0) return Tree::uniform(roots, apex, depth);
    std::istringstream l(leaves);
    std::vector<NodeKey> keys;
    for (NodeKey k; l >> k;) keys.push_back(k);
    return Tree::from_leaves(roots, apex, keys);
  } catch (const std::exception& e) {
    throw InputError(file, std::string("bad tree description: ") + e.what());
  }
}

}  // namespace tetratree
