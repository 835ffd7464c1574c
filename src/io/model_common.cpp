#include "model_common.h"

#include <cmath>

#include "parse.h"
#include "tetratree/error.h"

namespace tetratree {

std::string shown_token(std::string_view token) { return io_detail::shown(token); }

bool parse_uint(std::string_view s, std::uint64_t& out) {
  if (s.empty() || s.size() > 20) return false;
  std::uint64_t v = 0;
  for (char c : s) {
    if (c < '0' || c > '9') return false;
    const std::uint64_t d = static_cast<std::uint64_t>(c - '0');
    if (v > (UINT64_MAX - d) / 10) return false;
    v = v * 10 + d;
  }
  out = v;
  return true;
}

bool parse_hex64(std::string_view s, std::uint64_t& out) {
  if (s.size() != 16) return false;
  std::uint64_t v = 0;
  for (char c : s) {
    int d;
    if (c >= '0' && c <= '9') d = c - '0';
    else if (c >= 'a' && c <= 'f') d = c - 'a' + 10;
    else return false;
    v = (v << 4) | static_cast<std::uint64_t>(d);
  }
  out = v;
  return true;
}

bool exact_double(const Rational& r, double& d) {
  d = rational_to_double(r);
  return std::isfinite(d) && Rational(d) == r;
}

std::string read_model_file(const std::string& path) {
  // Missing, unreadable, a directory or empty: one InputError naming the file.
  io_detail::InputFile file(path);
  return std::string(file.all());
}

void require_exact_points(const Model& m, const std::string& format) {
  if (m.exact_points.size() != m.vertex_count())
    throw UsageError("no exact coordinates to write " + format + " (remesh with exact coordinates)");
  if (m.approximate) throw UsageError("an approximate model (read from a PLY) cannot be written as " + format);
}

Tree TreeRecord::build(const std::string& file) const {
  try {
    if (depth > 0) return Tree::uniform(roots, apex, depth);
    return Tree::from_leaves(roots, apex, leaves);
  } catch (const UsageError& e) {
    throw InputError(file, std::string("bad tree: ") + e.what());
  }
}

}  // namespace tetratree
