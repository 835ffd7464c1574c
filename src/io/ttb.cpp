// The .ttb exact binary format: the content of a .ttx (io/model_io.h), little
// endian, rationals as GMP limbs. Layout:
//
//   "TTB\n" u32 version (2)
//   u8 roots (0 cube, 1 octahedron), u8 flags (1 uniform, 2 deformed)
//   f64 apex[3]; u32 depth (uniform) | u32 n, u64 key[n] (adaptive)
//   u64 fingerprint points, triangles, hash
//   deformed: rational apex[3], u64 r, then r × (f64 id[3], rational v[3])
//   u64 input_points, u64 new_vertices, u64 triangles
//   input vertices: f64[3] each
//   new vertices: u8 kind, u32 a, u32 b, i64 dir[3], f64[3] (the correctly
//                 rounded doubles), rational[3] each
//   triangles: u32 v[3], u32 node, u32 source, i32 case each
//   "END\n", u64 checksum of every byte before it
//
// A rational: u32 numerator limb count with the sign in its top bit, u32
// denominator limb count, then the limbs (u64 little endian, least
// significant first), in lowest terms. Counts are checked against the bytes
// left before anything is reserved; the checksum (64-bit, word at a time) is
// checked before anything is parsed, so that a damaged file is refused as a
// whole and the stored doubles and lowest terms can be trusted.
#include <gmp.h>

#include <cmath>
#include <cstring>

#include "model_common.h"
#include "tetratree/error.h"
#include "tetratree/io/model_io.h"

namespace tetratree {

namespace {

constexpr char kMagic[4] = {'T', 'T', 'B', '\n'};
constexpr std::uint32_t kVersion = 2;

// Writes into a buffer sized beforehand (reserve), by memcpy: appending to a
// std::string value by value cost more than the content itself.
class Writer {
 public:
  explicit Writer(std::size_t bytes) : out(bytes, '\0') {}
  template <class T>
  void raw(T v) {  // little endian host (x86-64, aarch64): checked below
    grow(sizeof v);
    std::memcpy(&out[pos], &v, sizeof v);
    pos += sizeof v;
  }
  void f64(double v) { raw(v); }
  void bytes(const void* p, std::size_t n) {
    grow(n);
    std::memcpy(&out[pos], p, n);
    pos += n;
  }
  static std::size_t rational_bytes(const Rational& r) {
    const mpq_srcptr q = r.mpq();
    return 8 + 8 * (mpz_size(mpq_numref(q)) + mpz_size(mpq_denref(q)));
  }
  void rational(const Rational& r) {
    const mpq_srcptr q = r.mpq();
    const mpz_srcptr num = mpq_numref(q), den = mpq_denref(q);
    const std::uint32_t nn = static_cast<std::uint32_t>(mpz_size(num)), nd = static_cast<std::uint32_t>(mpz_size(den));
    raw<std::uint32_t>(nn | (mpz_sgn(num) < 0 ? 0x80000000u : 0u));
    raw<std::uint32_t>(nd);
    bytes(mpz_limbs_read(num), 8 * nn);
    bytes(mpz_limbs_read(den), 8 * nd);
  }
  void rvec(const RVec3& v) {
    for (const Rational& x : v) rational(x);
  }
  std::string finish() {
    out.resize(pos);
    return std::move(out);
  }

 private:
  void grow(std::size_t n) {
    if (pos + n > out.size()) out.resize(std::max(out.size() * 2, pos + n));
  }
  std::string out;
  std::size_t pos = 0;
};

class Reader {
 public:
  Reader(const std::string& data, const std::string& name) : d_(data), name_(name) {}
  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(name_, "byte " + std::to_string(pos_) + ": " + what);
  }
  void need(std::uint64_t n) const {
    if (n > d_.size() - pos_) fail("truncated file");
  }
  template <class T>
  T raw() {
    need(sizeof(T));
    T v;
    std::memcpy(&v, d_.data() + pos_, sizeof v);
    pos_ += sizeof v;
    return v;
  }
  double f64() { return raw<double>(); }
  // A count of items of at least `item_bytes` each, checked against what is left.
  std::uint64_t count(std::uint64_t item_bytes, std::uint64_t max = UINT32_MAX) {
    const std::uint64_t n = raw<std::uint64_t>();
    if (n > max || n > (d_.size() - pos_) / item_bytes) fail("count " + std::to_string(n) + " exceeds what the file can hold");
    return n;
  }
  Rational rational() {
    const std::uint32_t nn_s = raw<std::uint32_t>(), nd = raw<std::uint32_t>();
    const bool neg = nn_s & 0x80000000u;
    const std::uint32_t nn = nn_s & 0x7fffffffu;
    need(8ull * (static_cast<std::uint64_t>(nn) + nd));
    if (nd == 0) fail("rational with a zero denominator");
    // Limbs straight into the result (no temporary: allocation is most of
    // the cost of reading).
    Rational r;
    const mpq_ptr q = r.mpq();
    mpz_import(mpq_numref(q), nn, -1, 8, -1, 0, d_.data() + pos_);
    pos_ += 8ull * nn;
    mpz_import(mpq_denref(q), nd, -1, 8, -1, 0, d_.data() + pos_);
    pos_ += 8ull * nd;
    if (neg) mpz_neg(mpq_numref(q), mpq_numref(q));
    // Lowest terms are trusted (the checksum matched); a zero must be 0/1.
    if (mpz_sgn(mpq_numref(q)) == 0 && mpz_cmp_ui(mpq_denref(q), 1) != 0) fail("rational not in lowest terms");
    return r;
  }
  RVec3 rvec() { return {rational(), rational(), rational()}; }
  bool at_end() const { return pos_ == d_.size(); }
  std::size_t left() const { return d_.size() - pos_; }

 private:
  const std::string& d_;
  std::string name_;
  std::size_t pos_ = 0;
};

static_assert(sizeof(mp_limb_t) == 8, "the .ttb format stores 64-bit GMP limbs");

bool host_little_endian() {
  const std::uint32_t one = 1;
  unsigned char c;
  std::memcpy(&c, &one, 1);
  return c == 1;
}

// A 64-bit checksum of bytes, eight at a time (multiply-xorshift mixing; not
// cryptographic: it tells a damaged or truncated file from ours).
std::uint64_t checksum(const char* p, std::size_t n) {
  std::uint64_t h = 0x9E3779B97F4A7C15ull ^ n;
  std::size_t i = 0;
  for (; i + 8 <= n; i += 8) {
    std::uint64_t w;
    std::memcpy(&w, p + i, 8);
    h = (h ^ w) * 0xff51afd7ed558ccdull;
    h ^= h >> 32;
  }
  std::uint64_t w = 0;
  std::memcpy(&w, p + i, n - i);
  h = (h ^ w) * 0xc4ceb9fe1a85ec53ull;
  return h ^ (h >> 29);
}

}  // namespace

std::string ttb_bytes(const Model& m) {
  require_exact_points(m, "a .ttb");
  if (!host_little_endian()) throw UsageError(".ttb needs a little-endian machine");
  const bool have_doubles = m.points.size() == m.vertex_count();
  std::size_t size = 256 + 8 * m.tree.leaf_count() + 24 * m.input_points + 57 * m.new_vertices.size() + 24 * m.triangles.size();
  for (std::size_t i = m.input_points; i < m.exact_points.size(); ++i)
    for (const Rational& x : m.exact_points[i]) size += Writer::rational_bytes(x);
  Writer w(size);
  w.bytes(kMagic, 4);
  w.raw<std::uint32_t>(kVersion);
  w.raw<std::uint8_t>(m.tree.roots() == RootKind::cube ? 0 : 1);
  w.raw<std::uint8_t>(static_cast<std::uint8_t>((m.tree.is_uniform() ? 1 : 0) | (m.deformed ? 2 : 0)));
  for (double x : m.tree.apex()) w.f64(x);
  if (m.tree.is_uniform()) {
    w.raw<std::uint32_t>(static_cast<std::uint32_t>(m.tree.uniform_depth()));
  } else {
    const auto leaves = m.tree.leaves();
    w.raw<std::uint32_t>(static_cast<std::uint32_t>(leaves.size()));
    for (NodeKey k : leaves) w.raw<std::uint64_t>(k);
  }
  w.raw<std::uint64_t>(m.input.points);
  w.raw<std::uint64_t>(m.input.triangles);
  w.raw<std::uint64_t>(m.input.hash);
  if (m.deformed) {
    w.rvec(m.deformed->apex);
    w.raw<std::uint64_t>(m.deformed->rays.size());
    for (const auto& [id, v] : m.deformed->rays) {
      for (double x : id) w.f64(x);
      w.rvec(v);
    }
  }
  w.raw<std::uint64_t>(m.input_points);
  w.raw<std::uint64_t>(m.new_vertices.size());
  w.raw<std::uint64_t>(m.triangles.size());
  // Input vertices are doubles as given (the model's exact points of them are
  // those doubles: Model's contract, checked by the readers).
  for (std::size_t i = 0; i < m.input_points; ++i) {
    Vec3 d;
    if (have_doubles) d = m.points[i];
    else
      for (int k = 0; k < 3; ++k) TETRATREE_CHECK(exact_double(m.exact_points[i][k], d[k]), "ttb: an input vertex is not a double point");
    w.bytes(d.data(), sizeof d);
  }
  for (std::size_t i = 0; i < m.new_vertices.size(); ++i) {
    const NewVertex& v = m.new_vertices[i];
    w.raw<std::uint8_t>(static_cast<std::uint8_t>(v.support.kind));
    w.raw<std::uint32_t>(v.support.a);
    w.raw<std::uint32_t>(v.support.b);
    w.bytes(v.dir.data(), sizeof v.dir);
    const RVec3& q = m.exact_points[m.input_points + i];
    const Vec3 d = have_doubles ? m.points[m.input_points + i] : to_double(q);
    w.bytes(d.data(), sizeof d);
    w.rvec(q);
  }
  for (std::size_t i = 0; i < m.triangles.size(); ++i) {
    w.bytes(m.triangles[i].data(), sizeof(Tri));
    w.raw<std::uint32_t>(static_cast<std::uint32_t>(m.node[i]));
    w.raw<std::uint32_t>(m.source[i]);
    w.raw<std::int32_t>(m.kase[i]);
  }
  w.bytes("END\n", 4);
  std::string out = w.finish();
  const std::uint64_t sum = checksum(out.data(), out.size());
  out.append(reinterpret_cast<const char*>(&sum), 8);
  return out;
}

Model parse_ttb(const std::string& bytes, const std::string& name) {
  if (!host_little_endian()) throw InputError(name, ".ttb needs a little-endian machine");
  Reader r(bytes, name);
  r.need(4);
  if (std::memcmp(bytes.data(), kMagic, 4) != 0) r.fail("not a tetratree binary model (no 'TTB' magic)");
  {
    std::uint64_t stored = 0;
    if (bytes.size() < 16 || (std::memcpy(&stored, bytes.data() + bytes.size() - 8, 8), stored) != checksum(bytes.data(), bytes.size() - 8))
      throw InputError(name, "damaged or truncated .ttb file (checksum mismatch)");
  }
  (void)r.raw<std::uint32_t>();  // the magic, read as a word
  if (r.raw<std::uint32_t>() != kVersion) r.fail("unsupported .ttb version (expected 2)");
  TreeRecord tree;
  const std::uint8_t roots = r.raw<std::uint8_t>(), flags = r.raw<std::uint8_t>();
  if (roots > 1 || flags > 3) r.fail("bad tree flags");
  tree.roots = roots == 0 ? RootKind::cube : RootKind::octahedron;
  for (double& x : tree.apex) {
    x = r.f64();
    if (!std::isfinite(x)) r.fail("the apex is not finite");
  }
  if (flags & 1) {
    const std::uint32_t depth = r.raw<std::uint32_t>();
    if (depth < 1 || depth > static_cast<std::uint32_t>(kMaxDepth)) r.fail("depth out of range");
    tree.depth = static_cast<int>(depth);
  } else {
    const std::uint32_t n = r.raw<std::uint32_t>();
    r.need(8ull * n);
    tree.leaves.resize(n);
    for (NodeKey& k : tree.leaves) k = r.raw<std::uint64_t>();
  }
  Model m;
  m.tree = tree.build(name);
  m.input.points = r.raw<std::uint64_t>();
  m.input.triangles = r.raw<std::uint64_t>();
  m.input.hash = r.raw<std::uint64_t>();
  if (flags & 2) {
    DeformedTree d;
    d.apex = r.rvec();
    const std::uint64_t nr = r.count(24 + 3 * 8);
    d.rays.reserve(nr);
    for (std::uint64_t i = 0; i < nr; ++i) {
      Vec3 id;
      for (double& x : id) {
        x = r.f64();
        if (!std::isfinite(x)) r.fail("a ray id is not finite");
      }
      if (!d.rays.empty() && !(d.rays.back().first < id)) r.fail("ray ids must be sorted and distinct");
      d.rays.push_back({id, r.rvec()});
    }
    m.deformed = std::move(d);
  }
  const std::uint64_t n_in = r.raw<std::uint64_t>(), n_new = r.raw<std::uint64_t>(), n_tri = r.raw<std::uint64_t>();
  if (n_in + n_new > UINT32_MAX || n_tri > UINT32_MAX) r.fail("counts out of range");
  if (n_in * 24 + n_new * 85 + n_tri * 24 > r.left()) r.fail("counts exceed what the file can hold");
  m.input_points = n_in;
  m.points.resize(n_in + n_new);
  m.exact_points.resize(n_in + n_new);
  m.new_vertices.resize(n_new);
  for (std::uint64_t i = 0; i < n_in; ++i) {
    for (int k = 0; k < 3; ++k) {
      const double x = r.f64();
      if (!std::isfinite(x)) r.fail("an input vertex is not finite");
      m.points[i][static_cast<std::size_t>(k)] = x;
      m.exact_points[i][static_cast<std::size_t>(k)] = Rational(x);
    }
  }
  for (std::uint64_t i = 0; i < n_new; ++i) {
    NewVertex& v = m.new_vertices[i];
    const std::uint8_t kind = r.raw<std::uint8_t>();
    if (kind > VertexSupport::unknown) r.fail("bad support kind");
    v.support.kind = static_cast<VertexSupport::Kind>(kind);
    v.support.a = r.raw<std::uint32_t>();
    v.support.b = r.raw<std::uint32_t>();
    for (auto& x : v.dir) x = r.raw<std::int64_t>();
    for (double& x : m.points[n_in + i]) {
      x = r.f64();
      if (!std::isfinite(x)) r.fail("a coordinate is beyond the double range");
    }
    m.exact_points[n_in + i] = r.rvec();
  }
  m.triangles.resize(n_tri);
  m.node.resize(n_tri);
  m.source.resize(n_tri);
  m.kase.resize(n_tri);
  for (std::uint64_t i = 0; i < n_tri; ++i) {
    for (auto& v : m.triangles[i]) {
      v = r.raw<std::uint32_t>();
      if (v >= n_in + n_new) r.fail("vertex index out of range");
    }
    m.node[i] = r.raw<std::uint32_t>();
    m.source[i] = r.raw<std::uint32_t>();
    m.kase[i] = r.raw<std::int32_t>();
  }
  if (r.raw<std::uint32_t>() != 0x0a444e45u) r.fail("no 'END' marker");
  if (r.left() != 8) r.fail("unexpected bytes after the end");
  return m;
}

}  // namespace tetratree
