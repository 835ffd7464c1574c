// The .ttb exact binary format: the content of a .ttx (io/model_io.h), little
// endian, rationals as GMP limbs, laid out in columns so that reading and
// writing are mostly memcpy. Layout (version 3):
//
//   "TTB\n" u32 version (3)
//   u8 roots (0 cube, 1 octahedron), u8 flags (1 uniform, 2 deformed)
//   f64 apex[3]; u32 depth (uniform) | u32 n, u64 key[n] (adaptive)
//   u64 fingerprint points, triangles, hash
//   deformed: rational apex[3], u64 r, then r × (f64 id[3], rational v[3])
//   u64 input_points N, u64 new_vertices M, u64 triangles F
//   f64 point[3] × (N + M): the input vertices as given (deformed: the
//       correctly rounded moved ones), then the new vertices' correctly
//       rounded doubles
//   M × (u8 kind, u32 a, u32 b, i64 dir[3]): the new vertices' definitions
//   rational[3] × M (deformed: × (N + M), the input vertices first)
//   u32 v[3] × F, then u32 node × F, u32 source × F, i32 case × F
//   "END\n", u64 checksum of every byte before it
//
// A rational: u32 numerator limb count with the sign in its top bit, u32
// denominator limb count, then the limbs (u64 little endian, least
// significant first), in lowest terms. Version 2 (rows instead of columns,
// a one-lane checksum) is refused, naming its version.
//
// Checks: the checksum (64-bit, four lanes, word at a time) is taken in as
// the body is parsed and verified before the model is returned or any other
// problem is reported, so that a damaged file is refused as a whole, as
// such; counts are checked against the bytes left before anything is reserved;
// every double must be finite (the new vertices' are trusted to be their
// rationals correctly rounded), every index in range, every support as a
// .ttx can state it; a rational must be
// normalized (no zero top limb, a denominator >= 1, zero as 0/1 without a
// sign) and may not have both terms even. Lowest terms beyond that are
// trusted as written by ttb_bytes: a gcd per coordinate would cost more
// than twice the whole reading (21.6 ms against 8 ms, man.off at depth 4).
#include <gmp.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "model_common.h"
#include "tetratree/error.h"
#include "tetratree/io/model_io.h"

namespace tetratree {

namespace {

constexpr char kMagic[4] = {'T', 'T', 'B', '\n'};
constexpr std::uint32_t kVersion = 3;
constexpr std::size_t kDefinitionBytes = 1 + 4 + 4 + 3 * 8;  // u8 kind, u32 a, u32 b, i64 dir[3]
constexpr std::size_t kMinRationalBytes = 8 + 8;             // the counts and one denominator limb
constexpr std::size_t kTriangleBytes = 6 * 4;                // v[3], node, source, case

static_assert(sizeof(mp_limb_t) == 8, "the .ttb format stores 64-bit GMP limbs");
static_assert(sizeof(Vec3) == 24 && sizeof(Tri) == 12, "points and triangles are copied as arrays");

// The 64-bit checksum of bytes [0, n): four lanes of multiply-xorshift over
// the 32-byte blocks in order (independent, so they run in parallel), then
// the tail word by word (the last one zero-padded), then the lanes folded in.
// Not cryptographic: it tells a damaged or truncated file from ours; a change
// of one word changes its lane's state (each step is a bijection) and so the
// fold. Fed as the writer and the reader go, while the bytes are in cache:
// the file is then gone through once, not twice.
class Checksum {
 public:
  Checksum(const char* p, std::size_t n) : p_(p), n_(n) {
    for (std::uint64_t j = 0; j < 4; ++j) lane_[j] = 0x9E3779B97F4A7C15ull ^ n ^ (j << 56);
  }
  // Takes in every whole block below `pos`.
  void upto(std::size_t pos) {
    const std::size_t end = std::min(pos, n_) / 32 * 32;
    for (; done_ < end; done_ += 32) {
      std::uint64_t w[4];
      std::memcpy(w, p_ + done_, 32);
      for (int j = 0; j < 4; ++j) {
        lane_[j] = (lane_[j] ^ w[j]) * kMul;
        lane_[j] ^= lane_[j] >> 32;
      }
    }
  }
  std::uint64_t value() {
    upto(n_);
    std::uint64_t h = 0x9E3779B97F4A7C15ull;
    for (std::size_t i = done_; i < n_; i += 8) {
      std::uint64_t w = 0;
      std::memcpy(&w, p_ + i, std::min<std::size_t>(8, n_ - i));
      h = (h ^ w) * kMul;
      h ^= h >> 32;
    }
    for (std::uint64_t l : lane_) {
      h = (h ^ l) * kFold;
      h ^= h >> 29;
    }
    return h;
  }

 private:
  static constexpr std::uint64_t kMul = 0xff51afd7ed558ccdull, kFold = 0xc4ceb9fe1a85ec53ull;
  const char* p_;
  std::size_t n_, done_ = 0;
  std::uint64_t lane_[4];
};

// Writes into a buffer of the file's exact size, computed first (appending
// to a std::string value by value cost more than the content itself), and
// takes the checksum in as it goes (sum_written), while the bytes are in cache.
class Writer {
 public:
  explicit Writer(std::size_t body) : out_(body + 8, '\0'), sum_(out_.data(), body), body_(body) {}
  template <class T>
  void raw(T v) {  // little endian host (x86-64, aarch64): checked below
    bytes(&v, sizeof v);
  }
  void bytes(const void* p, std::size_t n) {
    TETRATREE_CHECK(n <= body_ - pos_, "ttb: more bytes than the size computed");
    if (n) std::memcpy(&out_[pos_], p, n);
    pos_ += n;
  }
  static std::size_t rational_bytes(const Rational& r) {
    const mpq_srcptr q = r.mpq();
    return 8 + 8 * (mpz_size(mpq_numref(q)) + mpz_size(mpq_denref(q)));
  }
  static std::size_t rvec_bytes(const RVec3& v) { return rational_bytes(v[0]) + rational_bytes(v[1]) + rational_bytes(v[2]); }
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
  void sum_written() { sum_.upto(pos_); }
  // The file: the body, then its checksum.
  std::string finish() {
    TETRATREE_CHECK(pos_ == body_, "ttb: fewer bytes than the size computed");
    const std::uint64_t sum = sum_.value();
    std::memcpy(&out_[body_], &sum, 8);
    return std::move(out_);
  }

 private:
  std::string out_;  // never reallocated: sum_ points into it
  Checksum sum_;
  std::size_t body_, pos_ = 0;
};

// Reads from the bytes in memory: every read is bounds-checked, in bulk
// (need) for the columns.
class Reader {
 public:
  // The file's bytes before its checksum: [0, end).
  Reader(const std::string& data, std::size_t end, const std::string& name) : d_(data), end_(end), name_(name), sum_(data.data(), end) {}
  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(name_, "byte " + std::to_string(pos_) + ": " + what);
  }
  void need(std::uint64_t n) const {
    if (n > end_ - pos_) fail("truncated file");
  }
  template <class T>
  T raw() {
    need(sizeof(T));
    T v;
    std::memcpy(&v, d_.data() + pos_, sizeof v);
    pos_ += sizeof v;
    return v;
  }
  double finite(const char* what) {
    const double x = raw<double>();
    if (!std::isfinite(x)) fail(std::string(what) + " is not finite");
    return x;
  }
  // n bytes copied to `to`.
  void bytes(void* to, std::size_t n) {
    need(n);
    if (n) std::memcpy(to, d_.data() + pos_, n);
    pos_ += n;
  }
  // A count of items of at least `item_bytes` each, checked against what is left.
  std::uint64_t count(std::uint64_t item_bytes) {
    const std::uint64_t n = raw<std::uint64_t>();
    if (n > UINT32_MAX || n > left() / item_bytes) fail("count " + std::to_string(n) + " exceeds what the file can hold");
    return n;
  }
  // Into r, a fresh Rational (0, not shared): the limbs go straight into its
  // numerator and denominator (no temporary, no canonicalisation).
  void rational(Rational& r) {
    need(8);
    std::uint32_t counts[2];
    std::memcpy(counts, d_.data() + pos_, 8);
    pos_ += 8;
    const bool neg = counts[0] & 0x80000000u;
    const std::uint32_t nn = counts[0] & 0x7fffffffu, nd = counts[1];
    need(8ull * (static_cast<std::uint64_t>(nn) + nd));
    const char* num = d_.data() + pos_;
    const char* den = num + 8ull * nn;
    if (nd == 0 || limb(den, nd - 1) == 0 || (nn > 0 && limb(num, nn - 1) == 0)) fail("rational not normalized");
    if (nn == 0 ? (neg || nd != 1 || limb(den, 0) != 1) : ((limb(num, 0) | limb(den, 0)) & 1) == 0)
      fail("rational not in lowest terms");
    const mpq_ptr q = r.mpq();
    limbs_into(mpq_numref(q), num, nn, neg);
    limbs_into(mpq_denref(q), den, nd, false);
    pos_ += 8ull * (static_cast<std::uint64_t>(nn) + nd);
  }
  void rvec(RVec3& v) {
    for (Rational& x : v) rational(x);
  }
  std::size_t left() const { return end_ - pos_; }
  // The checksum of what was read so far (call after each section).
  void sum_read() { sum_.upto(pos_); }
  // Whether the whole body's checksum is `stored`.
  bool sealed(std::uint64_t stored) { return sum_.value() == stored; }

 private:
  static mp_limb_t limb(const char* p, std::size_t i) {
    mp_limb_t l;
    std::memcpy(&l, p + 8 * i, 8);
    return l;
  }
  static void limbs_into(mpz_ptr z, const char* p, std::uint32_t n, bool neg) {
    if (n == 0) return;  // a fresh mpz is 0 and needs no limb
    mp_limb_t* d = mpz_limbs_write(z, n);
    if (n <= 2) {  // most coordinates: inline copies rather than a call
      d[0] = limb(p, 0);
      if (n == 2) d[1] = limb(p, 1);
    } else {
      std::memcpy(d, p, 8ull * n);
    }
    const mp_size_t size = static_cast<mp_size_t>(n);
    mpz_limbs_finish(z, neg ? -size : size);
  }
  const std::string& d_;
  std::size_t end_;
  std::string name_;
  Checksum sum_;
  std::size_t pos_ = 0;
};

// q (fresh: 0) = x exactly, finite x; what mpq_set_d gives, without its
// temporaries when the numerator and the denominator fit in one limb (every
// double of magnitude in [2^-11, 2^64), and more).
void set_double(mpq_ptr q, double x) {
  std::uint64_t bits;
  std::memcpy(&bits, &x, 8);
  const int biased = static_cast<int>((bits >> 52) & 0x7ff);
  std::uint64_t mant = bits & ((1ull << 52) - 1);
  if (biased == 0 && mant == 0) {  // ±0
    mpz_set_ui(mpq_denref(q), 1);
    return;
  }
  if (biased != 0) mant |= 1ull << 52;
  int e = (biased == 0 ? 1 : biased) - 1075;  // x = ±mant 2^e
  const int tz = std::min(__builtin_ctzll(mant), std::max(-e, 0));
  mant >>= tz;
  e += tz;
  if (e > 11 || e < -63) {  // more than one limb
    mpq_set_d(q, x);
    return;
  }
  const mpz_ptr num = mpq_numref(q);
  mpz_set_ui(num, e >= 0 ? mant << e : mant);
  if (bits >> 63) mpz_neg(num, num);
  mpz_set_ui(mpq_denref(q), e >= 0 ? 1 : 1ull << -e);  // mpq_init gave it its limb
}

bool host_little_endian() {
  const std::uint32_t one = 1;
  unsigned char c;
  std::memcpy(&c, &one, 1);
  return c == 1;
}

}  // namespace

std::string ttb_bytes(const Model& m) {
  require_exact_points(m, "a .ttb");
  if (!host_little_endian()) throw UsageError(".ttb needs a little-endian machine");
  const std::size_t nv = m.vertex_count(), nt = m.triangles.size();
  const bool have_doubles = m.points.size() == nv;
  TETRATREE_CHECK(m.node.size() == nt && m.source.size() == nt && m.kase.size() == nt, "ttb: a triangle without node, source or case");
  const std::size_t first_exact = m.deformed ? 0 : m.input_points;
  const std::vector<NodeKey> leaves = m.tree.is_uniform() ? std::vector<NodeKey>() : m.tree.leaves();
  // The exact size, in the order of the layout.
  std::size_t size = 4 + 4 + 2 + 24 + (m.tree.is_uniform() ? 4 : 4 + sizeof(NodeKey) * leaves.size()) + 24;
  if (m.deformed) {
    size += Writer::rvec_bytes(m.deformed->apex) + 8;
    for (const auto& ray : m.deformed->rays) size += 24 + Writer::rvec_bytes(ray.second);
  }
  size += 24 + 24 * nv + kDefinitionBytes * m.new_vertices.size();
  for (std::size_t i = first_exact; i < nv; ++i) size += Writer::rvec_bytes(m.exact_points[i]);
  size += kTriangleBytes * nt + 4;
  Writer w(size);
  w.bytes(kMagic, 4);
  w.raw<std::uint32_t>(kVersion);
  w.raw<std::uint8_t>(m.tree.roots() == RootKind::cube ? 0 : 1);
  w.raw<std::uint8_t>(static_cast<std::uint8_t>((m.tree.is_uniform() ? 1 : 0) | (m.deformed ? 2 : 0)));
  for (double x : m.tree.apex()) w.raw(x);
  if (m.tree.is_uniform()) {
    w.raw<std::uint32_t>(static_cast<std::uint32_t>(m.tree.uniform_depth()));
  } else {
    w.raw<std::uint32_t>(static_cast<std::uint32_t>(leaves.size()));
    w.bytes(leaves.data(), sizeof(NodeKey) * leaves.size());
  }
  w.raw<std::uint64_t>(m.input.points);
  w.raw<std::uint64_t>(m.input.triangles);
  w.raw<std::uint64_t>(m.input.hash);
  if (m.deformed) {
    w.rvec(m.deformed->apex);
    w.raw<std::uint64_t>(m.deformed->rays.size());
    for (const auto& [id, v] : m.deformed->rays) {
      w.bytes(id.data(), sizeof id);
      w.rvec(v);
    }
  }
  w.raw<std::uint64_t>(m.input_points);
  w.raw<std::uint64_t>(m.new_vertices.size());
  w.raw<std::uint64_t>(nt);
  // The doubles: input vertices as given (the model's exact points of them
  // are those doubles: Model's contract, checked by the readers) or moved
  // (deformed), then the new vertices'.
  if (have_doubles) {
    w.bytes(m.points.data(), sizeof(Vec3) * nv);
  } else {
    for (std::size_t i = 0; i < nv; ++i) {
      Vec3 d;
      if (i < m.input_points && !m.deformed) {
        for (int k = 0; k < 3; ++k) TETRATREE_CHECK(exact_double(m.exact_points[i][k], d[k]), "ttb: an input vertex is not a double point");
      } else {
        d = to_double(m.exact_points[i]);
      }
      w.bytes(d.data(), sizeof d);
    }
  }
  w.sum_written();
  for (const NewVertex& v : m.new_vertices) {
    w.raw<std::uint8_t>(static_cast<std::uint8_t>(v.support.kind));
    w.raw<std::uint32_t>(v.support.a);
    w.raw<std::uint32_t>(v.support.b);
    w.bytes(v.dir.data(), sizeof v.dir);
  }
  w.sum_written();
  for (std::size_t i = first_exact; i < nv; ++i) {
    w.rvec(m.exact_points[i]);
    w.sum_written();
  }
  w.bytes(m.triangles.data(), sizeof(Tri) * nt);
  w.sum_written();
  for (NodeKey k : m.node) w.raw<std::uint32_t>(static_cast<std::uint32_t>(k));
  w.sum_written();
  w.bytes(m.source.data(), 4 * nt);
  w.sum_written();
  w.bytes(m.kase.data(), 4 * nt);
  w.bytes("END\n", 4);
  return w.finish();
}

namespace {

// The tree, the input's fingerprint and the deformed tree.
Model read_head(Reader& r, const std::string& name) {
  TreeRecord tree;
  const std::uint8_t roots = r.raw<std::uint8_t>(), flags = r.raw<std::uint8_t>();
  if (roots > 1 || flags > 3) r.fail("bad tree flags");
  tree.roots = roots == 0 ? RootKind::cube : RootKind::octahedron;
  for (double& x : tree.apex) x = r.finite("the apex");
  if (flags & 1) {
    const std::uint32_t depth = r.raw<std::uint32_t>();
    if (depth < 1 || depth > static_cast<std::uint32_t>(kMaxDepth)) r.fail("depth out of range");
    tree.depth = static_cast<int>(depth);
  } else {
    const std::uint32_t n = r.raw<std::uint32_t>();
    r.need(8ull * n);
    tree.leaves.resize(n);
    r.bytes(tree.leaves.data(), sizeof(NodeKey) * n);
  }
  Model m;
  m.tree = tree.build(name);
  m.input.points = r.raw<std::uint64_t>();
  m.input.triangles = r.raw<std::uint64_t>();
  m.input.hash = r.raw<std::uint64_t>();
  if (flags & 2) {
    DeformedTree d;
    r.rvec(d.apex);
    const std::uint64_t nr = r.count(24 + 3 * kMinRationalBytes);
    d.rays.resize(nr);
    for (std::uint64_t i = 0; i < nr; ++i) {
      Vec3& id = d.rays[i].first;
      for (double& x : id) x = r.finite("a ray id");
      if (i > 0 && !(d.rays[i - 1].first < id)) r.fail("ray ids must be sorted and distinct");
      r.rvec(d.rays[i].second);
    }
    m.deformed = std::move(d);
  }
  return m;
}

void read_vertices(Reader& r, Model& m, std::uint64_t n_in, std::uint64_t n_new) {
  const std::uint64_t nv = n_in + n_new;
  m.input_points = n_in;
  m.points.resize(nv);
  r.bytes(m.points.data(), sizeof(Vec3) * nv);
  r.sum_read();
  for (const Vec3& p : m.points)
    if (!(std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]))) r.fail("a vertex is not finite");
  m.new_vertices.resize(n_new);
  r.need(kDefinitionBytes * n_new);
  for (NewVertex& v : m.new_vertices) {
    const std::uint8_t kind = r.raw<std::uint8_t>();
    if (kind > VertexSupport::unknown) r.fail("bad support kind");
    v.support.kind = static_cast<VertexSupport::Kind>(kind);
    v.support.a = r.raw<std::uint32_t>();
    v.support.b = r.raw<std::uint32_t>();
    r.bytes(v.dir.data(), sizeof v.dir);
    // As a .ttx can say it: A < B on an edge, B = 0 in a face, nothing else when unknown.
    if (kind == VertexSupport::edge ? !(v.support.a < v.support.b)
        : kind == VertexSupport::face ? v.support.b != 0
                                      : (v.support.a | v.support.b) != 0 || v.dir != IVec3{0, 0, 0})
      r.fail("bad support");
  }
  r.sum_read();
  // Input vertices are the doubles as given (Model's contract), unless moved.
  // Each made and filled at once, while its blocks are in cache.
  m.exact_points.reserve(nv);
  for (std::uint64_t i = 0; i < nv; ++i) {
    RVec3& q = m.exact_points.emplace_back();
    if (i < n_in && !m.deformed)
      for (int k = 0; k < 3; ++k) set_double(q[static_cast<std::size_t>(k)].mpq(), m.points[i][static_cast<std::size_t>(k)]);
    else
      r.rvec(q);
    r.sum_read();
  }
}

void read_triangles(Reader& r, Model& m, std::uint64_t n_tri) {
  m.triangles.resize(n_tri);
  r.bytes(m.triangles.data(), sizeof(Tri) * n_tri);
  r.sum_read();
  std::uint32_t top = 0;
  for (const Tri& t : m.triangles) top = std::max({top, t[0], t[1], t[2]});
  if (n_tri > 0 && top >= m.vertex_count()) r.fail("vertex index " + std::to_string(top) + " out of range");
  m.node.resize(n_tri);
  r.need(4 * n_tri);
  for (NodeKey& k : m.node) k = r.raw<std::uint32_t>();
  m.source.resize(n_tri);
  r.sum_read();
  r.bytes(m.source.data(), 4 * n_tri);
  r.sum_read();
  m.kase.resize(n_tri);
  r.bytes(m.kase.data(), 4 * n_tri);
}

// Everything after the version.
Model read_body(Reader& r, const std::string& name) {
  Model m = read_head(r, name);
  const std::uint64_t n_in = r.raw<std::uint64_t>(), n_new = r.raw<std::uint64_t>(), n_tri = r.raw<std::uint64_t>();
  if (n_in > UINT32_MAX || n_new > UINT32_MAX || n_in + n_new > UINT32_MAX || n_tri > UINT32_MAX) r.fail("counts out of range");
  const std::uint64_t nv = n_in + n_new, n_exact = m.deformed ? nv : n_new;
  if (nv * 24 + n_new * kDefinitionBytes + n_exact * 3 * kMinRationalBytes + n_tri * kTriangleBytes > r.left())
    r.fail("counts exceed what the file can hold");
  read_vertices(r, m, n_in, n_new);
  read_triangles(r, m, n_tri);
  if (r.raw<std::uint32_t>() != 0x0a444e45u) r.fail("no 'END' marker");
  if (r.left() != 0) r.fail("unexpected bytes after the end");
  return m;
}

}  // namespace

Model parse_ttb(const std::string& bytes, const std::string& name) {
  if (!host_little_endian()) throw InputError(name, ".ttb needs a little-endian machine");
  if (bytes.size() >= 4 && std::memcmp(bytes.data(), kMagic, 4) != 0)
    throw InputError(name, "byte 0: not a tetratree binary model (no 'TTB' magic)");
  if (bytes.size() < 16) throw InputError(name, "damaged or truncated .ttb file (checksum mismatch)");
  std::uint32_t version;
  std::memcpy(&version, bytes.data() + 4, 4);
  if (version != kVersion)
    throw InputError(name, "byte 4: unsupported .ttb version " + std::to_string(version) + " (expected 3; write the model again)");
  std::uint64_t stored;
  std::memcpy(&stored, bytes.data() + bytes.size() - 8, 8);
  Reader r(bytes, bytes.size() - 8, name);
  const auto damaged = [&] { return InputError(name, "damaged or truncated .ttb file (checksum mismatch)"); };
  // The checksum is taken in as the body is read, and checked before the
  // model is returned or any other problem reported: a damaged file is
  // refused as a whole, as such, and a model returned can trust its bytes.
  Model m = [&] {
    try {
      (void)r.raw<std::uint64_t>();  // magic and version, checked above
      return read_body(r, name);
    } catch (const InputError&) {
      if (!r.sealed(stored)) throw damaged();
      throw;
    }
  }();
  if (!r.sealed(stored)) throw damaged();
  return m;
}

}  // namespace tetratree
