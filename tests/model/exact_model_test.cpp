// The exact model file: round trip, and every malformed file rejected with
// one InputError naming the file (and the line).
#include <gtest/gtest.h>

#include "test_support.h"
#include "tetratree/error.h"
#include "tetratree/model/exact_model.h"
#include "tetratree/io/mesh_io.h"

using namespace tetratree;
using namespace tetratree::test;

namespace {
const char* kGood =
    "tetratree-exact 1\nroots cube\napex 0 1/2 -3/4\ndepth 1\ninput_points 3\nvertices 3\n"
    "1 0 0\n2 1/3 0\n2 0 1/3\ntriangles 1\n0 1 2 32 0 0\nend\n";

void expect_rejected(const std::string& name, const std::string& text, const std::string& word) {
  const std::string path = write_scratch(name + ".ttx", text);
  try {
    (void)read_exact_model(path);
    ADD_FAILURE() << name << ": accepted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    EXPECT_NE(what.find(word), std::string::npos) << name << ": " << what;
    EXPECT_EQ(what.find('\n'), std::string::npos);
  }
}
}  // namespace

TEST(ExactModel, ReadsAWellFormedFile) {
  const ExactModel m = read_exact_model(write_scratch("good.ttx", kGood));
  EXPECT_EQ(m.points.size(), 3u);
  EXPECT_EQ(m.points[1][1], Rational(1, 3));
  EXPECT_EQ(m.apex[2], -0.75);
  EXPECT_EQ(m.tree().leaf_count(), 24u);
}

TEST(ExactModel, RejectsMalformedFiles) {
  std::string s = kGood;
  expect_rejected("magic", "tetratree-exact 2\n" + s.substr(s.find('\n') + 1), "not a tetratree exact model");
  expect_rejected("truncated", s.substr(0, s.find("triangles")), "truncated");
  expect_rejected("bad_rational", std::string(kGood).replace(s.find("1/3"), 3, "1/x"), "bad rational");
  expect_rejected("zero_denominator", std::string(kGood).replace(s.find("1/3"), 3, "1/0"), "bad rational");
  expect_rejected("index", std::string(kGood).replace(s.find("0 1 2 32"), 8, "0 1 7 32"), "out of range");
  expect_rejected("trailing", s + "1 2 3\n", "after 'end'");
  expect_rejected("roots", std::string(kGood).replace(s.find("cube"), 4, "dodeca"), "unknown roots");
  expect_rejected("apex_not_double", std::string(kGood).replace(s.find("1/2"), 3, "1/3"), "apex");
  expect_rejected("bad_leaves", std::string(kGood).replace(s.find("depth 1"), 7, "leaves 2 32 33"), "bad tree");
  expect_rejected("empty", "", "not a tetratree exact model");
}

TEST(ExactModel, VerifyOfABadModelFileIsOneLine) {
  const std::string path = write_scratch("trunc.ttx", std::string(kGood).substr(0, 60));
  auto r = run_cli({"verify", path, "--input", repo_mesh_dir() + "/sphere966.off"});
  EXPECT_NE(r.status, 0);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find(path), std::string::npos);
}
