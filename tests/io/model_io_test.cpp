// Model files (.ttx v1 and v2, .ttb, .ply): round trips that keep the model
// exactly, and every malformed file rejected with one InputError naming the
// file (and the line).
#include <gtest/gtest.h>

#include <gmp.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <random>

#include "test_support.h"
#include "tetratree/error.h"
#include "tetratree/io/mesh_io.h"
#include "tetratree/io/model_io.h"

using namespace tetratree;
using namespace tetratree::test;

namespace {
const char* kGoodV1 =
    "tetratree-exact 1\nroots cube\napex 0 1/2 -3/4\ndepth 1\ninput_points 1\nvertices 3\n"
    "1 0 0\n2 1/3 0\n2 0 1/3\ntriangles 1\n0 1 2 32 0 0\nend\n";
// Version 2: one new vertex on edge 0-1, cut by the plane x = y.
const char* kGoodV2 =
    "tetratree-model 2\nroots cube\napex 0 0 0\ndepth 1\ninput 3 1 0123456789abcdef\ninput_points 3\nvertices 4\n"
    "1 0 0\n0 1 0\n0 0 1\n1/2 1/2 0 e 0 1 1 -1 0\ntriangles 1\n0 3 2 32 0 0\nend\n";

std::string replaced(std::string s, const std::string& what, const std::string& with) {
  const auto at = s.find(what);
  EXPECT_NE(at, std::string::npos) << what;
  return s.replace(at, what.size(), with);
}

void expect_rejected(const std::string& name, const std::string& ext, const std::string& text, const std::string& word) {
  const std::string path = write_scratch(name + ext, text);
  try {
    (void)read_model(path);
    ADD_FAILURE() << name << ": accepted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    EXPECT_NE(what.find(word), std::string::npos) << name << ": " << what;
    EXPECT_EQ(what.find('\n'), std::string::npos);
    EXPECT_LT(what.size(), 300u) << name << ": message too long";
  }
}

// The same model: tree, fingerprint, vertices (exactly, with supports and
// definitions), triangles and provenance.
void expect_same(const Model& a, const Model& b) {
  EXPECT_EQ(a.tree.describe(), b.tree.describe());
  EXPECT_EQ(a.tree.leaves(), b.tree.leaves());
  EXPECT_TRUE(a.input == b.input);
  EXPECT_EQ(a.input_points, b.input_points);
  EXPECT_EQ(a.new_vertices, b.new_vertices);
  EXPECT_EQ(a.exact_points, b.exact_points);
  EXPECT_EQ(a.points, b.points);
  EXPECT_EQ(a.triangles, b.triangles);
  EXPECT_EQ(a.node, b.node);
  EXPECT_EQ(a.source, b.source);
  EXPECT_EQ(a.kase, b.kase);
}

Model sphere_model(bool adaptive) {
  const Mesh mesh = read_mesh(repo_mesh_dir() + "/sphere966.off");
  TreeOptions t;
  if (adaptive) {
    t.adaptive = true;
    t.max_triangles = 32;
    t.max_depth = 4;
  }
  return run(mesh, Arithmetic::filtered, 3, t);
}
}  // namespace

TEST(ModelIo, ReadsVersionOne) {
  const Model m = read_model(write_scratch("good_v1.ttx", kGoodV1));
  ASSERT_EQ(m.exact_points.size(), 3u);
  EXPECT_EQ(m.exact_points[1][1], Rational(1, 3));
  EXPECT_EQ(m.points[1][1], 1.0 / 3.0);
  EXPECT_EQ(m.tree.apex()[2], -0.75);
  EXPECT_EQ(m.tree.leaf_count(), 24u);
  EXPECT_FALSE(m.approximate);
}

TEST(ModelIo, ReadsVersionTwo) {
  const Model m = read_model(write_scratch("good_v2.ttx", kGoodV2));
  ASSERT_EQ(m.new_vertices.size(), 1u);
  EXPECT_EQ(m.new_vertices[0].support, (VertexSupport{VertexSupport::edge, 0, 1}));
  EXPECT_EQ(m.new_vertices[0].dir, (IVec3{1, -1, 0}));
  EXPECT_EQ(m.input.hash, 0x0123456789abcdefull);
  EXPECT_EQ(m.input.points, 3u);
}

TEST(ModelIo, RoundTripsExactlyInEveryFormat) {
  for (bool adaptive : {false, true}) {
    const Model m = sphere_model(adaptive);
    ASSERT_FALSE(m.new_vertices.empty());
    const std::string dir = scratch_dir(adaptive ? "model_rt_adaptive" : "model_rt");
    for (const char* ext : {".ttx", ".ttb"}) {
      SCOPED_TRACE(std::string(ext) + (adaptive ? " adaptive" : " uniform"));
      write_model(dir + "/m" + ext, m);
      const Model back = read_model(dir + "/m" + ext);
      EXPECT_FALSE(back.approximate);
      expect_same(m, back);
    }
  }
}

TEST(ModelIo, DefinitionsGiveTheExactPoints) {
  const Mesh mesh = read_mesh(repo_mesh_dir() + "/sphere966.off");
  for (Arithmetic a : {Arithmetic::filtered, Arithmetic::exact}) {
    const Model m = run(mesh, a, 3);
    for (std::size_t i = 0; i < m.new_vertices.size(); ++i)
      ASSERT_EQ(exact_new_vertex(m, mesh, i), m.exact_points[m.input_points + i]) << "vertex " << i;
    Model rebuilt = m;
    rebuilt.exact_points.clear();
    build_exact_points(rebuilt, mesh, 2);
    EXPECT_EQ(rebuilt.exact_points, m.exact_points);
  }
}

TEST(ModelIo, DeformedTreeRoundTrips) {
  Model m = sphere_model(false);
  DeformedTree d;
  d.apex = {Rational(1, 3), Rational(0), Rational(-2)};
  d.rays = {{{-1, -1, -1}, {Rational(-1), Rational(-3, 2), Rational(-1)}}, {{1, 1, 1}, {Rational(2), Rational(1), Rational(7, 5)}}};
  m.deformed = d;
  const std::string dir = scratch_dir("model_deformed");
  for (const char* ext : {".ttx", ".ttb"}) {
    write_model(dir + "/m" + ext, m);
    const Model back = read_model(dir + "/m" + ext);
    ASSERT_TRUE(back.deformed.has_value()) << ext;
    EXPECT_EQ(back.deformed->apex, d.apex);
    EXPECT_EQ(back.deformed->rays, d.rays);
  }
}

TEST(ModelIo, PlyIsAnApproximateModelWithSupports) {
  const Model m = sphere_model(true);
  const std::string path = scratch_dir("model_ply") + "/m.ply";
  for (bool ascii : {false, true}) {
    ModelWriteOptions o;
    o.ascii = ascii;
    write_model(path, m, o);
    const Model back = read_model(path);
    EXPECT_TRUE(back.approximate);
    EXPECT_EQ(back.points, m.points);
    EXPECT_EQ(back.input_points, m.input_points);
    ASSERT_EQ(back.new_vertices.size(), m.new_vertices.size());
    for (std::size_t i = 0; i < m.new_vertices.size(); ++i) ASSERT_EQ(back.new_vertices[i].support, m.new_vertices[i].support);
    EXPECT_EQ(back.triangles, m.triangles);
    EXPECT_EQ(back.node, m.node);
    EXPECT_EQ(back.source, m.source);
    EXPECT_EQ(back.kase, m.kase);
    EXPECT_TRUE(back.input == m.input);
    EXPECT_EQ(back.tree.leaves(), m.tree.leaves());
  }
}

TEST(ModelIo, RejectsMalformedText) {
  const std::string v1 = kGoodV1, v2 = kGoodV2;
  expect_rejected("magic", ".ttx", "tetratree-exact 2\n" + v1.substr(v1.find('\n') + 1), "not a tetratree exact model");
  expect_rejected("truncated", ".ttx", v1.substr(0, v1.find("triangles")), "truncated");
  expect_rejected("bad_rational", ".ttx", replaced(v1, "1/3", "1/x"), "bad rational");
  expect_rejected("zero_denominator", ".ttx", replaced(v1, "1/3", "1/0"), "bad rational");
  expect_rejected("index", ".ttx", replaced(v1, "0 1 2 32", "0 1 7 32"), "out of range");
  expect_rejected("trailing", ".ttx", v1 + "1 2 3\n", "after 'end'");
  expect_rejected("roots", ".ttx", replaced(v1, "cube", "dodeca"), "unknown roots");
  expect_rejected("apex_not_double", ".ttx", replaced(v1, "1/2", "1/3"), "apex");
  expect_rejected("apex_beyond_double", ".ttx", replaced(v1, "1/2", "1" + std::string(400, '0')), "apex");
  expect_rejected("coordinate_beyond_double", ".ttx", replaced(v1, "2 1/3 0", "2 1/3 1" + std::string(400, '0')), "double range");
  expect_rejected("bad_leaves", ".ttx", replaced(v1, "depth 1", "leaves 2 32 33"), "bad tree");
  expect_rejected("empty", ".ttx", "", "empty");
  // Numbers are parsed strictly, never by exceptions escaping as internal errors.
  expect_rejected("case_dash", ".ttx", replaced(v1, "32 0 0\n", "32 0 -\n"), "bad integer");
  expect_rejected("case_range", ".ttx", replaced(v1, "32 0 0\n", "32 0 1-4\n"), "bad integer");
  expect_rejected("index_20_digits", ".ttx", replaced(v1, "0 1 2 32", "0 1 99999999999999999999 32"), "integer");
  expect_rejected("index_21_digits", ".ttx", replaced(v1, "0 1 2 32", "0 1 999999999999999999999 32"), "bad integer");
  // A claimed count is checked against the file's size before any memory is reserved.
  expect_rejected("huge_count", ".ttx", replaced(v1, "vertices 3", "vertices 4294967295"), "exceeds");
  expect_rejected("huge_triangles", ".ttx", replaced(v1, "triangles 1", "triangles 4294967295"), "exceeds");
  // Long garbage is not echoed whole.
  expect_rejected("long_token", ".ttx", replaced(v1, "1/3", std::string(100000, 'x')), "...");
  expect_rejected("nul_bytes", ".ttx", replaced(v1, "1/3", std::string("a\0b", 3)), "bad rational");
  // Version 2.
  expect_rejected("v2_fingerprint", ".ttx", replaced(v2, "0123456789abcdef", "xyz"), "fingerprint");
  expect_rejected("v2_support", ".ttx", replaced(v2, " e 0 1 ", " q 0 1 "), "new vertex");
  expect_rejected("v2_edge_order", ".ttx", replaced(v2, " e 0 1 ", " e 1 0 "), "A < B");
  expect_rejected("v2_input_point", ".ttx", replaced(v2, "1 0 0\n", "1/3 0 0\n"), "not a double point");
}

TEST(ModelIo, RejectsMalformedBinary) {
  const Model m = run(read_mesh(repo_mesh_dir() + "/sphere966.off"), Arithmetic::filtered, 1);
  const std::string good = ttb_bytes(m);
  ASSERT_NO_THROW((void)parse_ttb(good, "x.ttb"));
  expect_rejected("ttb_magic", ".ttb", "XYZ\n" + good.substr(4), "magic");
  expect_rejected("ttb_empty", ".ttb", "", "empty");
  for (std::size_t cut : {std::size_t(3), std::size_t(10), good.size() / 3, good.size() / 2, good.size() - 5}) {
    SCOPED_TRACE(cut);
    expect_rejected("ttb_truncated_" + std::to_string(cut), ".ttb", good.substr(0, cut), "");
  }
  expect_rejected("ttb_trailing", ".ttb", good + "x", "checksum");
  // Every single-byte corruption is refused by the checksum.
  for (std::size_t i = 0; i < good.size(); i += good.size() / 300 + 1) {
    std::string bad = good;
    bad[i] = static_cast<char>(bad[i] ^ 0x5a);
    EXPECT_THROW((void)parse_ttb(bad, "bad.ttb"), InputError) << "byte " << i;
  }
}

// A .ttb of another version is refused naming it (the version is read
// before the checksum, so this file is otherwise intact).
TEST(ModelIo, TtbRefusesOtherVersions) {
  const Model m = run(read_mesh(repo_mesh_dir() + "/sphere966.off"), Arithmetic::filtered, 1);
  std::string old = ttb_bytes(m);
  ASSERT_EQ(old[4], 3);
  old[4] = 2;
  expect_rejected("ttb_version2", ".ttb", old, "version 2");
}

// Input vertices are stored as doubles and read back as the rationals
// mpq_set_d gives, in lowest terms, for every kind of double: zeros,
// integers, dyadic fractions, subnormals, the extremes, and values whose
// numerator or denominator needs more than one limb.
TEST(ModelIo, TtbReadsEveryKindOfInputDoubleExactly) {
  Model m = run(read_mesh(repo_mesh_dir() + "/sphere966.off"), Arithmetic::filtered, 1);
  const double big = std::numeric_limits<double>::max(), tiny = std::numeric_limits<double>::denorm_min();
  const std::vector<double> specials = {0.0, -0.0, 1.0, -1.0, 0.5, -0.75, 3.0, 1e-300, -1e300, big, -big, tiny, -tiny,
                                        std::numeric_limits<double>::min(), std::ldexp(1.0, 63), std::ldexp(1.0, 64),
                                        std::ldexp(3.0, 63), std::ldexp(1.0, -63), std::ldexp(1.0, -64), std::ldexp(5.0, -66),
                                        std::nextafter(1.0, 2.0), 0.1, -1.0 / 3.0, 12345678.9};
  ASSERT_GE(m.input_points * 3, specials.size());
  for (std::size_t j = 0; j < specials.size(); ++j) {
    m.points[j / 3][j % 3] = specials[j];
    m.exact_points[j / 3][j % 3] = Rational(specials[j]);
  }
  const Model back = parse_ttb(ttb_bytes(m), "specials.ttb");
  for (std::size_t j = 0; j < specials.size(); ++j) {
    const Rational& q = back.exact_points[j / 3][j % 3];
    SCOPED_TRACE(specials[j]);
    EXPECT_EQ(q, Rational(specials[j]));
    mpq_t c;
    mpq_init(c);
    mpq_set(c, q.mpq());
    mpq_canonicalize(c);
    EXPECT_EQ(mpz_cmp(mpq_numref(c), mpq_numref(q.mpq())), 0);
    EXPECT_EQ(mpz_cmp(mpq_denref(c), mpq_denref(q.mpq())), 0);
    mpq_clear(c);
  }
  EXPECT_EQ(back.exact_points, m.exact_points);
}

// The reader takes rationals as written, without canonicalising them: what
// is not normalized (a zero denominator, a zero that is not 0/1) or has both
// terms even is refused, in a file whose checksum is right.
TEST(ModelIo, TtbRejectsNonCanonicalRationals) {
  const Model good = run(read_mesh(repo_mesh_dir() + "/sphere966.off"), Arithmetic::filtered, 1);
  ASSERT_FALSE(good.new_vertices.empty());
  const std::size_t v = good.input_points;  // the first new vertex
  struct Bad {
    const char* name;
    long num;
    unsigned long den;
    const char* word;
  };
  for (const Bad& b : {Bad{"ttb_two_fourths", 2, 4, "lowest terms"}, Bad{"ttb_minus_six_tenths", -6, 10, "lowest terms"},
                       Bad{"ttb_zero_halves", 0, 2, "lowest terms"}, Bad{"ttb_zero_denominator", 1, 0, "normalized"}}) {
    Model m = good;
    Rational q;  // not shared with `good`
    mpz_set_si(mpq_numref(q.mpq()), b.num);
    mpz_set_ui(mpq_denref(q.mpq()), b.den);
    m.exact_points[v][1] = q;
    expect_rejected(b.name, ".ttb", ttb_bytes(m), b.word);
  }
}

// A model without doubles (Model::points empty) is written with the doubles
// of its exact points: the input's exactly, the new vertices' rounded.
TEST(ModelIo, TtbWritesAModelWithoutDoubles) {
  const Model m = sphere_model(false);
  Model bare = m;
  bare.points.clear();
  const Model back = parse_ttb(ttb_bytes(bare), "bare.ttb");
  expect_same(m, back);
  EXPECT_TRUE(ttb_bytes(back) == ttb_bytes(m));
}

// Supports that a .ttx cannot state are refused in a .ttb too.
TEST(ModelIo, TtbRejectsBadSupports) {
  const Model good = run(read_mesh(repo_mesh_dir() + "/sphere966.off"), Arithmetic::filtered, 1);
  ASSERT_FALSE(good.new_vertices.empty());
  Model edge = good, face = good, unknown = good;
  edge.new_vertices[0].support = {VertexSupport::edge, 5, 5};
  face.new_vertices[0].support = {VertexSupport::face, 5, 1};
  unknown.new_vertices[0].support = {VertexSupport::unknown, 0, 0};  // its dir is not zero
  expect_rejected("ttb_edge_a_b", ".ttb", ttb_bytes(edge), "bad support");
  expect_rejected("ttb_face_b", ".ttb", ttb_bytes(face), "bad support");
  expect_rejected("ttb_unknown_dir", ".ttb", ttb_bytes(unknown), "bad support");
}

namespace {
// The .ttb checksum as src/io/ttb.cpp specifies it (four lanes of
// multiply-xorshift over 8-byte words, the tail zero-padded, then folded),
// so that a test can forge files that pass it and reach the parser.
std::uint64_t ttb_checksum(const std::string& s) {
  constexpr std::uint64_t kMul = 0xff51afd7ed558ccdull, kFold = 0xc4ceb9fe1a85ec53ull;
  const std::size_t n = s.size();
  std::uint64_t lane[4];
  for (std::uint64_t j = 0; j < 4; ++j) lane[j] = 0x9E3779B97F4A7C15ull ^ n ^ (j << 56);
  std::size_t i = 0;
  for (; i + 32 <= n; i += 32)
    for (int j = 0; j < 4; ++j) {
      std::uint64_t w;
      std::memcpy(&w, s.data() + i + 8 * j, 8);
      lane[j] = (lane[j] ^ w) * kMul;
      lane[j] ^= lane[j] >> 32;
    }
  std::uint64_t h = 0x9E3779B97F4A7C15ull;
  for (; i < n; i += 8) {
    std::uint64_t w = 0;
    std::memcpy(&w, s.data() + i, std::min<std::size_t>(8, n - i));
    h = (h ^ w) * kMul;
    h ^= h >> 32;
  }
  for (std::uint64_t l : lane) {
    h = (h ^ l) * kFold;
    h ^= h >> 29;
  }
  return h;
}
// `body` (a .ttb without its checksum) with its checksum appended.
std::string sealed(std::string body) {
  const std::uint64_t c = ttb_checksum(body);
  return body.append(reinterpret_cast<const char*>(&c), 8);
}
}  // namespace

// Files that pass the checksum yet lie: counts that overflow or exceed the
// file, an odd limb count, and random damage. Each is a model or one
// InputError, never another exception, a crash or an index out of range.
TEST(ModelIo, TtbForgedFilesAreModelsOrInputErrors) {
  const Model m = run(read_mesh(repo_mesh_dir() + "/sphere966.off"), Arithmetic::filtered, 1);
  const std::string good = ttb_bytes(m), body = good.substr(0, good.size() - 8);
  ASSERT_EQ(sealed(body), good);
  ASSERT_TRUE(m.tree.is_uniform() && !m.deformed);
  const std::size_t counts = 4 + 4 + 2 + 24 + 4 + 24;  // input_points, new_vertices, triangles
  auto with_u64 = [&](std::size_t at, std::uint64_t v) {
    std::string b = body;
    std::memcpy(&b[at], &v, 8);
    return sealed(b);
  };
  ASSERT_NO_THROW((void)parse_ttb(with_u64(counts, m.input_points), "same.ttb"));
  expect_rejected("ttb_overflowing_counts", ".ttb", [&] {
    std::string b = body;
    const std::uint64_t huge = ~0ull, two = 2;
    std::memcpy(&b[counts], &huge, 8);
    std::memcpy(&b[counts + 8], &two, 8);
    return sealed(b);
  }(), "counts out of range");
  expect_rejected("ttb_huge_triangles", ".ttb", with_u64(counts + 16, UINT32_MAX), "exceed");
  expect_rejected("ttb_huge_new_vertices", ".ttb", with_u64(counts + 8, UINT32_MAX - m.input_points), "exceed");
  std::mt19937_64 rng(7);
  int models = 0, errors = 0;
  for (int it = 0; it < 2000; ++it) {
    std::string b = body;
    for (int k = 1 + static_cast<int>(rng() % 3); k > 0; --k) {
      const std::size_t at = rng() % b.size();
      switch (rng() % 4) {
        case 0: b[at] = static_cast<char>(b[at] ^ (1 << (rng() % 8))); break;
        case 1: b.erase(at, rng() % 12); break;
        case 2: b.insert(at, std::string(rng() % 12, static_cast<char>(rng()))); break;
        default:
          if (at + 4 <= b.size()) {
            const std::uint32_t v = rng() % 4 == 0 ? 0xffffffffu : static_cast<std::uint32_t>(rng() % 6);
            std::memcpy(&b[at], &v, 4);
          }
      }
    }
    try {
      const Model back = parse_ttb(sealed(b), "forged.ttb");
      for (const Tri& t : back.triangles)
        for (std::uint32_t v : t) ASSERT_LT(v, back.exact_points.size());
      ASSERT_EQ(back.exact_points.size(), back.vertex_count());
      ++models;
    } catch (const InputError&) {
      ++errors;
    }
  }
  EXPECT_GT(errors, 500);  // the parser itself was reached, past the checksum
  EXPECT_GT(models, 0);    // and damage it cannot see (a double, a hash) gives a model
}

TEST(ModelIo, CliVerifyChecksTheFingerprint) {
  const std::string dir = scratch_dir("model_fingerprint");
  const std::string sphere = repo_mesh_dir() + "/sphere966.off";
  // The same points and counts, one face reoriented: another mesh.
  Mesh other = read_mesh(sphere);
  std::swap(other.triangles[0][1], other.triangles[0][2]);
  write_off(dir + "/other.off", other.points, other.triangles);
  auto r = run_cli({"remesh", sphere, "--depth", "2", "--exact-out", dir + "/m.ttx", "-o", dir + "/m.ply"});
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* model : {"/m.ttx", "/m.ply"}) {
    auto ok = run_cli({"verify", dir + model, "--input", sphere});
    EXPECT_EQ(ok.err, "") << model;
    auto bad = run_cli({"verify", dir + model, "--input", dir + "/other.off"});
    EXPECT_EQ(bad.status, 1) << model;
    EXPECT_NE(bad.err.find("made from another mesh"), std::string::npos) << bad.err;
    EXPECT_EQ(std::count(bad.err.begin(), bad.err.end(), '\n'), 1) << bad.err;
  }
}

TEST(ModelIo, VerifyOfABadModelFileIsOneLine) {
  const std::string path = write_scratch("trunc.ttx", std::string(kGoodV1).substr(0, 60));
  auto r = run_cli({"verify", path, "--input", repo_mesh_dir() + "/sphere966.off"});
  EXPECT_NE(r.status, 0);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find(path), std::string::npos);
}

// Every shared mesh at depth 4 (the benchmark's models): .ttb and .ttx keep
// the model exactly, and writing what was read gives the same bytes.
TEST(ModelIoSlow, RoundTripsBitForBitOnEveryMesh) {
  for (const std::string& path : all_test_meshes()) {
    SCOPED_TRACE(path);
    const Model m = run(read_mesh(path), Arithmetic::filtered, 4);
    const std::string bytes = ttb_bytes(m), text = ttx_text(m);
    const Model from_ttb = parse_ttb(bytes, "m.ttb"), from_ttx = parse_ttx(text, "m.ttx");
    expect_same(m, from_ttb);
    expect_same(m, from_ttx);
    EXPECT_TRUE(ttb_bytes(from_ttb) == bytes);
    EXPECT_TRUE(ttx_text(from_ttb) == text);
    EXPECT_TRUE(ttx_text(from_ttx) == text);
    // (Not ttb_bytes(from_ttx): a .ttx holds rationals, so an input
    // coordinate -0.0 reads back as +0.0, as in cube-meshed.off.)
  }
}
