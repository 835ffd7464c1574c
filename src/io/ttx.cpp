// The .ttx exact text format (io/model_io.h documents it).
#include <algorithm>
#include <charconv>
#include <cmath>
#include <string_view>

#include "model_common.h"
#include "tetratree/error.h"
#include "tetratree/io/model_io.h"

namespace tetratree {

namespace {

void put_rational(std::string& out, const Rational& r) { out += rational_to_string(r); }

void put_rvec(std::string& out, const RVec3& p) {
  put_rational(out, p[0]);
  out += ' ';
  put_rational(out, p[1]);
  out += ' ';
  put_rational(out, p[2]);
}

template <class Int>
void put_int(std::string& out, Int v) {
  char buf[24];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

// Lines of the text, split into words, '#' comments and blank lines skipped.
class Lines {
 public:
  Lines(const std::string& text, const std::string& name) : text_(text), name_(name) {}

  bool next() {
    while (pos_ < text_.size()) {
      const std::size_t end = std::min(text_.find('\n', pos_), text_.size());
      std::string_view line = text_.substr(pos_, end - pos_);
      pos_ = end + 1;
      ++line_no_;
      const auto hash = line.find('#');
      if (hash != std::string_view::npos) line = line.substr(0, hash);
      words_.clear();
      for (std::size_t i = 0; i < line.size();) {
        while (i < line.size() && is_blank(line[i])) ++i;
        std::size_t j = i;
        while (j < line.size() && !is_blank(line[j])) ++j;
        if (j > i) words_.push_back(line.substr(i, j - i));
        i = j;
      }
      if (!words_.empty()) return true;
    }
    return false;
  }
  const std::vector<std::string_view>& words() const { return words_; }
  std::string_view word(std::size_t i) const { return words_[i]; }
  std::size_t size() const { return words_.size(); }
  std::size_t bytes_left() const { return pos_ < text_.size() ? text_.size() - pos_ : 0; }

  // The next line must be "keyword v1 .. vn".
  void expect(std::string_view keyword, std::size_t n_values) {
    if (!next()) fail("truncated file: expected '" + std::string(keyword) + "'");
    if (word(0) != keyword) fail("expected '" + std::string(keyword) + "', found " + shown_token(word(0)));
    if (size() != n_values + 1)
      fail("'" + std::string(keyword) + "' needs " + std::to_string(n_values) + " value(s)");
  }
  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(name_, "line " + std::to_string(line_no_) + ": " + what);
  }
  std::uint64_t integer(std::string_view s, std::uint64_t max) const {
    std::uint64_t v = 0;
    if (!parse_uint(s, v)) fail("bad integer " + shown_token(s));
    if (v > max) fail("integer out of range: " + shown_token(s));
    return v;
  }
  std::int32_t signed_integer(std::string_view s) const {
    std::int32_t v = 0;
    const char* end = s.data() + s.size();
    const auto r = std::from_chars(s.data(), end, v);
    if (s.empty() || r.ec != std::errc() || r.ptr != end) fail("bad integer " + shown_token(s));
    return v;
  }
  Rational rational(std::string_view s) const {
    Rational r;
    if (!rational_from_string(std::string(s), r)) fail("bad rational " + shown_token(s));
    return r;
  }
  RVec3 rvec(std::size_t first) const { return {rational(word(first)), rational(word(first + 1)), rational(word(first + 2))}; }
  IVec3 ivec(std::size_t first) const {
    IVec3 v;
    for (int k = 0; k < 3; ++k) {
      const std::string_view s = word(first + static_cast<std::size_t>(k));
      const char* end = s.data() + s.size();
      const auto r = std::from_chars(s.data(), end, v[static_cast<std::size_t>(k)]);
      if (s.empty() || r.ec != std::errc() || r.ptr != end) fail("bad integer " + shown_token(s));
    }
    return v;
  }
  // A count claimed by the file cannot exceed what the rest of it can hold.
  std::uint64_t count(std::string_view s, std::size_t min_line_bytes) const {
    const std::uint64_t n = integer(s, UINT32_MAX);
    if (n > bytes_left() / min_line_bytes + 1)
      fail("count " + std::to_string(n) + " exceeds what the file can hold");
    return n;
  }

 private:
  static bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }
  std::string_view text_;
  std::string name_;
  std::size_t pos_ = 0, line_no_ = 0;
  std::vector<std::string_view> words_;
};

}  // namespace

std::string ttx_text(const Model& m) {
  require_exact_points(m, "a .ttx");
  std::string out = "tetratree-model 2\n";
  out += "# " + m.tree.describe() + "\n";
  out += "roots " + std::string(root_kind_name(m.tree.roots())) + "\n";
  out += "apex ";
  put_rvec(out, to_rational(m.tree.apex()));
  out += "\n";
  if (m.tree.is_uniform()) {
    out += "depth " + std::to_string(m.tree.uniform_depth()) + "\n";
  } else {
    const auto leaves = m.tree.leaves();
    out += "leaves " + std::to_string(leaves.size());
    for (NodeKey k : leaves) out += ' ', put_int(out, k);
    out += "\n";
  }
  out += "input " + std::to_string(m.input.points) + ' ' + std::to_string(m.input.triangles) + ' ' +
         fingerprint_hex(m.input.hash) + "\n";
  if (m.deformed) {
    out += "deformed_apex ";
    put_rvec(out, m.deformed->apex);
    out += "\ndeformed_rays " + std::to_string(m.deformed->rays.size()) + "\n";
    for (const auto& [id, v] : m.deformed->rays) {
      put_rvec(out, to_rational(id));
      out += ' ';
      put_rvec(out, v);
      out += '\n';
    }
  }
  out += "input_points " + std::to_string(m.input_points) + "\n";
  out += "vertices " + std::to_string(m.exact_points.size()) + "\n";
  for (std::size_t i = 0; i < m.exact_points.size(); ++i) {
    put_rvec(out, m.exact_points[i]);
    if (i >= m.input_points) {
      const NewVertex& v = m.new_vertices[i - m.input_points];
      switch (v.support.kind) {
        case VertexSupport::edge:
          out += " e ", put_int(out, v.support.a), out += ' ', put_int(out, v.support.b);
          break;
        case VertexSupport::face: out += " f ", put_int(out, v.support.a); break;
        case VertexSupport::unknown: out += " u"; break;
      }
      if (v.support.kind != VertexSupport::unknown)
        for (auto x : v.dir) out += ' ', put_int(out, x);
    }
    out += '\n';
  }
  out += "triangles " + std::to_string(m.triangles.size()) + "\n";
  for (std::size_t i = 0; i < m.triangles.size(); ++i) {
    for (std::uint32_t v : m.triangles[i]) put_int(out, v), out += ' ';
    put_int(out, m.node[i]);
    out += ' ';
    put_int(out, m.source[i]);
    out += ' ';
    put_int(out, m.kase[i]);
    out += '\n';
  }
  out += "end\n";
  return out;
}

Model parse_ttx(const std::string& text, const std::string& name) {
  Lines in(text, name);
  Model m;
  if (!in.next() || in.size() != 2 ||
      !((in.word(0) == "tetratree-model" && in.word(1) == "2") || (in.word(0) == "tetratree-exact" && in.word(1) == "1")))
    in.fail("not a tetratree exact model (expected 'tetratree-model 2' or 'tetratree-exact 1')");
  const int version = in.word(0) == "tetratree-model" ? 2 : 1;

  TreeRecord tree;
  in.expect("roots", 1);
  if (in.word(1) == "cube") tree.roots = RootKind::cube;
  else if (in.word(1) == "octahedron") tree.roots = RootKind::octahedron;
  else in.fail("unknown roots " + shown_token(in.word(1)));
  in.expect("apex", 3);
  for (int i = 0; i < 3; ++i) {
    const Rational a = in.rational(in.word(1 + static_cast<std::size_t>(i)));
    if (!exact_double(a, tree.apex[static_cast<std::size_t>(i)])) in.fail("the apex is not a finite double");
  }
  if (!in.next()) in.fail("truncated file: expected 'depth' or 'leaves'");
  if (in.word(0) == "depth" && in.size() == 2) {
    tree.depth = static_cast<int>(in.integer(in.word(1), kMaxDepth));
    if (tree.depth < 1) in.fail("depth must be >= 1");
  } else if (in.word(0) == "leaves" && in.size() >= 2) {
    const std::uint64_t n = in.integer(in.word(1), 1u << 30);
    if (in.size() != n + 2) in.fail("'leaves' count does not match the keys given");
    tree.leaves.reserve(n);
    for (std::size_t i = 0; i < n; ++i) tree.leaves.push_back(in.integer(in.word(2 + i), UINT32_MAX));
  } else {
    in.fail("expected 'depth D' or 'leaves N keys...'");
  }
  m.tree = tree.build(name);

  if (version == 2) {
    in.expect("input", 3);
    m.input.points = in.integer(in.word(1), UINT32_MAX);
    m.input.triangles = in.integer(in.word(2), UINT32_MAX);
    if (!parse_hex64(in.word(3), m.input.hash)) in.fail("bad fingerprint " + shown_token(in.word(3)));
  }
  if (!in.next()) in.fail("truncated file: expected 'input_points'");
  if (version == 2 && in.word(0) == "deformed_apex") {
    if (in.size() != 4) in.fail("'deformed_apex' needs 3 value(s)");
    DeformedTree d;
    d.apex = in.rvec(1);
    in.expect("deformed_rays", 1);
    const std::size_t nr = in.count(in.word(1), 12);
    d.rays.reserve(nr);
    for (std::size_t i = 0; i < nr; ++i) {
      if (!in.next()) in.fail("truncated file: deformed ray " + std::to_string(i) + " missing");
      if (in.size() != 6) in.fail("a deformed ray needs 6 values (id and vector)");
      Vec3 id;
      const RVec3 qid = in.rvec(0);
      for (int k = 0; k < 3; ++k)
        if (!exact_double(qid[static_cast<std::size_t>(k)], id[static_cast<std::size_t>(k)])) in.fail("a ray id is not a finite double");
      if (!d.rays.empty() && !(d.rays.back().first < id)) in.fail("ray ids must be sorted and distinct");
      d.rays.push_back({id, in.rvec(3)});
    }
    m.deformed = std::move(d);
    if (!in.next()) in.fail("truncated file: expected 'input_points'");
  }
  if (in.word(0) != "input_points" || in.size() != 2) in.fail("expected 'input_points N'");
  m.input_points = in.integer(in.word(1), UINT32_MAX);
  in.expect("vertices", 1);
  const std::size_t nv = in.count(in.word(1), 6);
  if (nv < m.input_points) in.fail("fewer vertices than input points");
  m.exact_points.reserve(nv);
  m.points.reserve(nv);
  m.new_vertices.reserve(nv - m.input_points);
  for (std::size_t i = 0; i < nv; ++i) {
    if (!in.next()) in.fail("truncated file: vertex " + std::to_string(i) + " missing");
    const bool is_new = i >= m.input_points;
    if (version == 1 || !is_new) {
      if (in.size() != 3) in.fail("a vertex needs 3 coordinates");
      if (is_new) m.new_vertices.push_back({{VertexSupport::unknown, 0, 0}, {0, 0, 0}});
    } else {
      NewVertex v{{VertexSupport::unknown, 0, 0}, {0, 0, 0}};
      if (in.size() == 4 && in.word(3) == "u") {
      } else if (in.size() == 9 && in.word(3) == "e") {
        v.support = {VertexSupport::edge, static_cast<std::uint32_t>(in.integer(in.word(4), UINT32_MAX)),
                     static_cast<std::uint32_t>(in.integer(in.word(5), UINT32_MAX))};
        if (!(v.support.a < v.support.b)) in.fail("an edge support needs A < B");
        v.dir = in.ivec(6);
      } else if (in.size() == 8 && in.word(3) == "f") {
        v.support = {VertexSupport::face, static_cast<std::uint32_t>(in.integer(in.word(4), UINT32_MAX)), 0};
        v.dir = in.ivec(5);
      } else {
        in.fail("a new vertex needs 'X Y Z e A B DX DY DZ' or 'X Y Z f T DX DY DZ'");
      }
      m.new_vertices.push_back(v);
    }
    RVec3 q = in.rvec(0);
    Vec3 d;
    for (int k = 0; k < 3; ++k) {
      d[static_cast<std::size_t>(k)] = rational_to_double(q[static_cast<std::size_t>(k)]);
      if (!std::isfinite(d[static_cast<std::size_t>(k)])) in.fail("a coordinate is beyond the double range");
    }
    if (!is_new && (Rational(d[0]) != q[0] || Rational(d[1]) != q[1] || Rational(d[2]) != q[2]))
      in.fail("an input vertex is not a double point");
    m.points.push_back(d);
    m.exact_points.push_back(std::move(q));
  }
  in.expect("triangles", 1);
  const std::size_t nf = in.count(in.word(1), 12);
  m.triangles.reserve(nf);
  m.node.reserve(nf);
  m.source.reserve(nf);
  m.kase.reserve(nf);
  for (std::size_t i = 0; i < nf; ++i) {
    if (!in.next()) in.fail("truncated file: triangle " + std::to_string(i) + " missing");
    if (in.size() != 6) in.fail("a triangle needs 6 values (3 vertices, node, source, case)");
    Tri t;
    for (int k = 0; k < 3; ++k) {
      t[static_cast<std::size_t>(k)] = static_cast<std::uint32_t>(in.integer(in.word(static_cast<std::size_t>(k)), UINT32_MAX));
      if (t[static_cast<std::size_t>(k)] >= nv) in.fail("vertex index " + shown_token(in.word(static_cast<std::size_t>(k))) + " out of range");
    }
    m.triangles.push_back(t);
    m.node.push_back(in.integer(in.word(3), UINT32_MAX));
    m.source.push_back(static_cast<std::uint32_t>(in.integer(in.word(4), UINT32_MAX)));
    m.kase.push_back(in.signed_integer(in.word(5)));
  }
  in.expect("end", 0);
  if (in.next()) in.fail("unexpected content after 'end'");
  return m;
}

}  // namespace tetratree
