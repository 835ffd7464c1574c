// Shared reading and writing pieces (see parse.h).
#include "parse.h"

#include <fcntl.h>
#include <locale.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include "tetratree/error.h"

namespace fs = std::filesystem;

namespace tetratree::io_detail {

std::string printable(std::string_view token) {
  std::string s;
  for (char c : token.substr(0, 32)) s += std::isprint(static_cast<unsigned char>(c)) ? c : '?';
  if (token.size() > 32) s += "...";
  return s;
}

std::string shown(std::string_view token) { return "'" + printable(token) + "'"; }

std::string shown(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

// ---------------------------------------------------------------------------
// InputFile: one clear message per way getting the bytes can fail.

void check_input_path(const std::string& path) {
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (st.type() == fs::file_type::not_found) throw InputError(path, "file does not exist");
  if (ec) throw InputError(path, "cannot access file (" + ec.message() + ")");
  if (st.type() == fs::file_type::directory) throw InputError(path, "is a directory, not a mesh file");
}

InputFile::InputFile(const std::string& path) : path_(path) {
  check_input_path(path);
  fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd_ < 0) throw InputError(path, std::string("cannot open file for reading (") + std::strerror(errno) + ")");
  struct stat sb;
  if (::fstat(fd_, &sb) == 0 && S_ISREG(sb.st_mode)) {
    size_ = static_cast<std::uint64_t>(sb.st_size);
  } else {  // a pipe or a device: no size to check against, read it all now
    char buf[1 << 16];
    for (;;) {
      const ssize_t n = ::read(fd_, buf, sizeof buf);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) throw InputError(path, std::string("read error (") + std::strerror(errno) + ")");
      if (n == 0) break;
      head_.append(buf, static_cast<std::size_t>(n));
    }
    size_ = head_.size();
  }
  if (size_ == 0) throw InputError(path, "file is empty (0 bytes)");
}

InputFile::~InputFile() {
  if (fd_ >= 0) ::close(fd_);
}

void InputFile::read_to(std::size_t n) {
  if (n <= head_.size()) return;
  std::size_t have = head_.size();
  head_.resize(n);
  while (have < n) {
    const ssize_t r = ::read(fd_, &head_[have], n - have);
    if (r < 0 && errno == EINTR) continue;
    if (r < 0) throw InputError(path_, std::string("read error (") + std::strerror(errno) + ")");
    if (r == 0) break;  // the file shrank while being read
    have += static_cast<std::size_t>(r);
  }
  head_.resize(have);
  if (have < n) size_ = have;
}

std::string_view InputFile::head(std::size_t n) {
  read_to(static_cast<std::size_t>(std::min<std::uint64_t>(n, size_)));
  return std::string_view(head_).substr(0, std::min<std::size_t>(n, head_.size()));
}

std::string_view InputFile::all() {
  if (size_ > std::numeric_limits<std::size_t>::max() / 2) throw InputError(path_, "file too large");
  read_to(static_cast<std::size_t>(size_));
  return head_;
}

void check_text_head(std::string_view head, const std::string& path, const char* format) {
  const std::size_t nul = head.find('\0');
  if (nul != std::string_view::npos)
    throw InputError(path, std::string("not an ") + format + " file: a NUL byte at offset " + str(nul) +
                               " (binary data in a text format)");
}

std::string_view without_bom(std::string_view text) {
  return text.substr(text.substr(0, 3) == "\xEF\xBB\xBF" ? 3 : 0);
}

// ---------------------------------------------------------------------------
// Tokens and numbers.

void split(std::string_view s, std::vector<std::string_view>& out) {
  out.clear();
  const char* p = s.data();
  const char* const end = p + s.size();
  for (;;) {
    while (p != end && is_blank(*p)) ++p;
    if (p == end) return;
    const char* q = p + 1;
    while (q != end && !is_blank(*q)) ++q;
    out.emplace_back(p, static_cast<std::size_t>(q - p));
    p = q;
  }
}

namespace {
// from_chars does not take a leading '+'; files sometimes have one.
bool strip_plus(std::string_view& s) {
  if (!s.empty() && s[0] == '+') {
    s.remove_prefix(1);
    if (s.empty() || s[0] == '-' || s[0] == '+') return false;
  }
  return !s.empty();
}
}  // namespace

bool parse_double(std::string_view s, double& out) {
  if (!strip_plus(s)) return false;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), out);
  if (r.ptr != s.data() + s.size()) return false;
  if (r.ec == std::errc::result_out_of_range) {
    // from_chars leaves `out` alone then; strtod in the C locale gives the
    // saturated value. Only reached for exponents beyond +-308.
    static const locale_t c_locale = newlocale(LC_ALL_MASK, "C", locale_t(nullptr));
    out = strtod_l(std::string(s).c_str(), nullptr, c_locale);
    return true;
  }
  return r.ec == std::errc();
}

bool parse_int(std::string_view s, std::int64_t& out) {
  if (!strip_plus(s)) return false;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), out);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

// ---------------------------------------------------------------------------
// The soup's check and fanning into a Mesh.

Mesh soup_to_mesh(Soup&& soup, const std::string& path, bool allow_no_faces) {
  const std::size_t nv = soup.points.size(), nf = soup.faces();
  if (nv > kMaxIndex) throw InputError(path, "too many vertices (" + str(nv) + ")");
  if (nf > kMaxIndex) throw InputError(path, "too many faces (" + str(nf) + ")");
  for (std::size_t i = 0; i < nv; ++i)
    for (double c : soup.points[i])
      if (!std::isfinite(c))
        throw InputError(path, "vertex " + str(i + soup.shown_base) + " has a non-finite coordinate (" +
                                   shown(c) + ")");
  if (nf == 0 && !allow_no_faces)
    throw InputError(path, "no faces (the file has " + str(nv) + " vertices and no faces)");

  Mesh mesh;
  mesh.file_faces = nf;
  std::size_t triangles = 0;
  for (std::size_t f = 0; f < nf; ++f) {
    const std::size_t k = soup.face_start[f + 1] - soup.face_start[f];
    if (k < 3)
      throw InputError(path, "face " + str(f) + " has " + str(k) + " vertices (a face needs at least 3)");
    for (std::size_t c = soup.face_start[f]; c < soup.face_start[f + 1]; ++c) {
      const std::int64_t v = soup.corners[c];
      if (v < 0 || static_cast<std::uint64_t>(v) >= nv)
        throw InputError(path, "face " + str(f) + ": vertex index " + std::to_string(v + soup.shown_base) +
                                   " is out of range (the file has " + str(nv) + " vertices" +
                                   (soup.shown_base == 1 ? ", numbered from 1)" : ")"));
    }
    triangles += k - 2;
  }
  if (triangles > kMaxIndex) throw InputError(path, "too many triangles after fanning (" + str(triangles) + ")");

  mesh.triangles.reserve(triangles);
  mesh.source_face.reserve(triangles);
  for (std::size_t f = 0; f < nf; ++f) {
    const auto* c = soup.corners.data() + soup.face_start[f];
    const std::size_t k = soup.face_start[f + 1] - soup.face_start[f];
    for (std::size_t i = 1; i + 1 < k; ++i) {
      mesh.triangles.push_back({static_cast<std::uint32_t>(c[0]), static_cast<std::uint32_t>(c[i]),
                                static_cast<std::uint32_t>(c[i + 1])});
      mesh.source_face.push_back(static_cast<std::uint32_t>(f));
    }
  }
  mesh.points = std::move(soup.points);
  return mesh;
}

// ---------------------------------------------------------------------------
// Writing.

void check_geometry(const std::vector<Vec3>& points, const std::vector<Tri>& triangles, const char* who) {
  TETRATREE_CHECK(points.size() <= kMaxIndex, std::string(who) + ": too many points");
  for (const Vec3& p : points)
    for (double c : p) TETRATREE_CHECK(std::isfinite(c), std::string(who) + ": non-finite coordinate");
  for (const Tri& t : triangles)
    for (std::uint32_t v : t) TETRATREE_CHECK(v < points.size(), std::string(who) + ": index out of range");
}

// to_chars, unlike printf, ignores the locale's decimal separator.
void append_double(std::string& out, double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 17);
  out.append(buf, r.ptr);
}

void append_uint(std::string& out, std::uint64_t v) {
  char buf[24];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

void append_int(std::string& out, std::int64_t v) {
  char buf[24];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

}  // namespace tetratree::io_detail
