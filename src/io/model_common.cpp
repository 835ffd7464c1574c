#include "model_common.h"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>

#include "tetratree/error.h"

namespace tetratree {

std::string shown_token(std::string_view token) {
  std::string s;
  for (char c : token.substr(0, 32)) s += std::isprint(static_cast<unsigned char>(c)) ? c : '?';
  if (token.size() > 32) s += "...";
  return "'" + s + "'";
}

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
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (st.type() == fs::file_type::not_found) throw InputError(path, "file does not exist");
  if (ec) throw InputError(path, "cannot access file (" + ec.message() + ")");
  if (st.type() == fs::file_type::directory) throw InputError(path, "is a directory, not a model file");
  errno = 0;
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!f) throw InputError(path, std::string("cannot open file for reading (") + std::strerror(errno) + ")");
  std::string data;
  const auto size = fs::file_size(path, ec);
  if (!ec) data.reserve(static_cast<std::size_t>(size));
  char buf[1 << 16];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f.get())) > 0) data.append(buf, n);
  if (std::ferror(f.get())) throw InputError(path, std::string("read error (") + std::strerror(errno) + ")");
  if (data.empty()) throw InputError(path, "file is empty (0 bytes)");
  return data;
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
