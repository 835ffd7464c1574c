// Tests of node_key.h: the key layout (sentinel bit, 5-bit root, 2 bits per
// level), round trips key <-> (root, path) and key <-> text, and rejection of
// everything that is not a key.
#include "tetratree/tree/node_key.h"

#include <gtest/gtest.h>

#include <random>
#include <set>
#include <string>
#include <vector>

#include "tetratree/error.h"

namespace tetratree {
namespace {

// The key of (root, path) by the documented layout, built independently.
NodeKey layout_key(int root, const std::vector<int>& path) {
  NodeKey k = 32 + static_cast<NodeKey>(root);
  for (int c : path) k = (k << 2) | static_cast<NodeKey>(c);
  return k;
}

NodeKey key_of(int root, const std::vector<int>& path) {
  NodeKey k = root_key(root);
  for (int c : path) k = child_key(k, c);
  return k;
}

std::string text_of(int root, const std::vector<int>& path) {
  std::string s = "r" + std::to_string(root);
  for (int c : path) s += "." + std::to_string(c);
  return s;
}

TEST(NodeKey, CubeRootKeysAre32To55) {
  for (int r = 0; r < 24; ++r) {
    EXPECT_EQ(root_key(r), static_cast<NodeKey>(32 + r));
    EXPECT_EQ(key_depth(root_key(r)), 1);
    EXPECT_EQ(key_root(root_key(r)), r);
    EXPECT_TRUE(key_path(root_key(r)).empty());
  }
  EXPECT_EQ(root_key(31), 63u);
  EXPECT_THROW(root_key(32), UsageError);
  EXPECT_THROW(root_key(-1), UsageError);
}

TEST(NodeKey, ChildKeyFollowsTheLayout) {
  EXPECT_EQ(child_key(root_key(5), 0), 37u * 4);
  EXPECT_EQ(child_key(root_key(5), 3), 37u * 4 + 3);
  EXPECT_EQ(child_key(child_key(root_key(0), 2), 1), (32u * 4 + 2) * 4 + 1);
  EXPECT_THROW(child_key(root_key(0), 4), UsageError);
  EXPECT_THROW(child_key(root_key(0), -1), UsageError);
}

TEST(NodeKey, RandomPathsRoundTripAtEveryDepth) {
  std::mt19937 rng(42);
  std::uniform_int_distribution<int> root(0, 31), child(0, 3);
  for (int depth = 1; depth <= kMaxDepth; ++depth) {
    for (int n = 0; n < 200; ++n) {
      const int r = root(rng);
      std::vector<int> path(depth - 1);
      for (int& c : path) c = child(rng);
      const NodeKey k = key_of(r, path);
      ASSERT_EQ(k, layout_key(r, path)) << text_of(r, path);
      ASSERT_TRUE(is_valid_key(k));
      ASSERT_EQ(key_depth(k), depth);
      ASSERT_EQ(key_root(k), r);
      ASSERT_EQ(key_path(k), path);
      ASSERT_EQ(key_to_string(k), text_of(r, path));
      ASSERT_EQ(key_from_string(text_of(r, path)), k);
      ASSERT_EQ(key_from_string(key_to_string(k)), k);
    }
  }
}

TEST(NodeKey, ParentAndChildAreInverse) {
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> root(0, 23), child(0, 3);
  for (int depth = 1; depth < kMaxDepth; ++depth) {
    std::vector<int> path(depth - 1);
    for (int& c : path) c = child(rng);
    const NodeKey k = key_of(root(rng), path);
    for (int i = 0; i < 4; ++i) {
      const NodeKey c = child_key(k, i);
      EXPECT_EQ(parent_key(c), k);
      EXPECT_EQ(key_depth(c), depth + 1);
      EXPECT_EQ(key_root(c), key_root(k));
      EXPECT_EQ(key_path(c).back(), i);
    }
  }
  EXPECT_THROW(parent_key(root_key(3)), UsageError);
}

TEST(NodeKey, KeysAreUniqueAcrossDepths) {
  std::set<NodeKey> seen;
  std::vector<NodeKey> level;
  for (int r = 0; r < 24; ++r) level.push_back(root_key(r));
  for (int depth = 1; depth <= 5; ++depth) {
    std::vector<NodeKey> next;
    for (NodeKey k : level) {
      EXPECT_TRUE(seen.insert(k).second) << k;
      if (depth < 5)
        for (int i = 0; i < 4; ++i) next.push_back(child_key(k, i));
    }
    level = next;
  }
  EXPECT_EQ(seen.size(), 24u * (1 + 4 + 16 + 64 + 256));
}

TEST(NodeKey, KeysUpToMaxDepthFitIn32Bits) {
  // The largest key of any depth <= kMaxDepth: root 31, every child 3.
  NodeKey k = root_key(31);
  for (int d = 2; d <= kMaxDepth; ++d) k = child_key(k, 3);
  EXPECT_EQ(key_depth(k), kMaxDepth);
  EXPECT_LE(k, 0xffffffffull);
  // And the tree cannot be made deeper.
  EXPECT_THROW(child_key(k, 0), UsageError);
  EXPECT_THROW(child_key(key_of(0, std::vector<int>(kMaxDepth - 1, 0)), 2), UsageError);
}

TEST(NodeKey, InvalidKeysAreRejected) {
  // Below the smallest root key, odd bit widths (between two depths), deeper
  // than kMaxDepth.
  const std::vector<NodeKey> bad = {0, 1, 17, 31, 64, 100, 127, NodeKey(1) << 8, (NodeKey(1) << 9) - 1, (NodeKey(1) << 33) + 5,
                                    ~NodeKey(0)};
  for (NodeKey k : bad) {
    SCOPED_TRACE(k);
    EXPECT_FALSE(is_valid_key(k));
    EXPECT_THROW(key_depth(k), UsageError);
    EXPECT_THROW(key_path(k), UsageError);
    EXPECT_THROW(key_to_string(k), UsageError);
  }
  // Depth kMaxDepth + 1 has the right parity but is too deep.
  EXPECT_FALSE(is_valid_key(layout_key(0, std::vector<int>(kMaxDepth, 0))));
  EXPECT_TRUE(is_valid_key(layout_key(0, std::vector<int>(kMaxDepth - 1, 0))));
  for (NodeKey k = 32; k < 64; ++k) EXPECT_TRUE(is_valid_key(k));
  for (NodeKey k = 128; k < 256; ++k) EXPECT_TRUE(is_valid_key(k));
  for (NodeKey k = 64; k < 128; ++k) EXPECT_FALSE(is_valid_key(k));
}

TEST(NodeKey, StringExamples) {
  EXPECT_EQ(key_to_string(root_key(5)), "r5");
  EXPECT_EQ(key_to_string(key_of(5, {0, 3, 1})), "r5.0.3.1");
  EXPECT_EQ(key_from_string("r5.0.3.1"), layout_key(5, {0, 3, 1}));
  EXPECT_EQ(key_from_string("r23"), 55u);
  EXPECT_EQ(key_from_string("r31.3"), 63u * 4 + 3);
}

TEST(NodeKey, MalformedStringsThrowUsageError) {
  const std::vector<std::string> bad = {
      "",      "r",       "5",        "x5",        "R5",       "r32",     "r-1",      "r99999999999999999999",
      "r5.",   "r5..1",   "r5.4",     "r5.-1",     "r5.12",    "r5.1x",   "r5x",      "r5,1",
      "r5.1.", "r.1",     "rr5",      "r5.a",      "r1e1",     "r5:1",    "r5/1",     "r5.0.3.1.",
      "r0....", " r5"};
  for (const std::string& s : bad) {
    SCOPED_TRACE("'" + s + "'");
    EXPECT_THROW(key_from_string(s), UsageError);
  }
  // Deeper than kMaxDepth.
  std::string deep = "r0";
  for (int d = 1; d <= kMaxDepth; ++d) deep += ".0";
  EXPECT_THROW(key_from_string(deep), UsageError);
  EXPECT_NO_THROW(key_from_string(deep.substr(0, deep.size() - 2)));
}

// The text form is the canonical spelling key_to_string produces; anything
// else must be rejected, not silently read as another spelling of a key.
// LIBRARY BUG (src/node_key.cpp, key_from_string): the parser reads with
// std::istringstream >>, which skips whitespace and accepts signs and leading
// zeros, so "r 5", "r5 ", "r5. 1", "r+5", "r05", "r5.+1", "r5.-0" and
// "r5.01" are all accepted as keys (e.g. key_from_string("r05") == 37). This test fails until fixed.
TEST(NodeKey, NonCanonicalSpellingsThrowUsageError) {
  const std::vector<std::string> bad = {"r 5",  "r5 ",   "r5\n", "r5. 1", "r5 .1", "r+5",
                                        "r05",  "r5.+1", "r5.-0", "r5.01", "r5.1\t"};
  for (const std::string& s : bad) {
    SCOPED_TRACE("'" + s + "'");
    EXPECT_THROW(key_from_string(s), UsageError);
  }
}

}  // namespace
}  // namespace tetratree
