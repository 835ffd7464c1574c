#include "tetratree/tree/node_key.h"

#include <sstream>
#include <string>

#include "tetratree/error.h"

namespace tetratree {

void key_detail::throw_invalid(NodeKey key) { throw UsageError("invalid node key " + std::to_string(key)); }

NodeKey root_key(int root) {
  if (root < 0 || root >= 32) throw UsageError("root index out of range");
  return 32u + static_cast<NodeKey>(root);
}

NodeKey child_key(NodeKey parent, int child) {
  if (child < 0 || child > 3) throw UsageError("child index out of range");
  if (key_depth(parent) >= kMaxDepth) throw UsageError("tree deeper than the maximum depth");
  return parent * 4 + static_cast<NodeKey>(child);
}

NodeKey parent_key(NodeKey key) {
  if (key_depth(key) <= 1) throw UsageError("a root has no parent");
  return key >> 2;
}

std::vector<int> key_path(NodeKey key) {
  const int d = key_depth(key);
  std::vector<int> path(d - 1);
  for (int i = d - 2; i >= 0; --i) {
    path[i] = static_cast<int>(key & 3u);
    key >>= 2;
  }
  return path;
}

std::string key_to_string(NodeKey key) {
  std::ostringstream s;
  s << 'r' << key_root(key);
  for (int c : key_path(key)) s << '.' << c;
  return s.str();
}

// Accepts exactly the spelling key_to_string produces: "r<root>" then
// ".<child>" per level, decimal without signs, spaces or leading zeros.
NodeKey key_from_string(const std::string& text) {
  const auto bad = [&]() { return UsageError("bad node key '" + text + "' (expected e.g. r5.0.3)"); };
  if (text.size() < 2 || text[0] != 'r') throw bad();
  std::size_t i = 1;
  const auto number = [&](int max) {
    const std::size_t start = i;
    while (i < text.size() && text[i] >= '0' && text[i] <= '9') ++i;
    const std::size_t len = i - start;
    if (len == 0 || len > 2 || (len == 2 && text[start] == '0')) throw bad();
    const int v = std::stoi(text.substr(start, len));
    if (v > max) throw bad();
    return v;
  };
  NodeKey k = root_key(number(31));
  while (i < text.size()) {
    if (text[i] != '.') throw bad();
    ++i;
    k = child_key(k, number(3));
  }
  return k;
}

}  // namespace tetratree
