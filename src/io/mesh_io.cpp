// Mesh input and output (see mesh_io.h for the contract).
//
// Why our own parsers and not CGAL's soup readers (CGAL 5.5.1): those readers
// are built to be forgiving, and some of their forgiveness silently changes
// the mesh instead of failing, which "validate afterwards" cannot undo:
//  - read_OBJ skips to the next ' ' after each face index, so a face written
//    with tabs ("f 1\t2\t3") comes back as the one-vertex face [0]; its index
//    check is off by one (index n+1 of n vertices is accepted);
//  - read_STL merges corners in a std::map<Point,int>, whose ordering breaks
//    on NaN (a NaN corner may be merged into an unrelated vertex and vanish);
//  - read_PLY indexes the last element for a "property" line that precedes
//    any "element" (undefined behaviour), resizes a face list to whatever
//    count the file says (a corrupt uint count asks for gigabytes), and the
//    stream overload prints to std::cerr by default;
//  - in every text format a "nan" or "inf" coordinate is only a failed
//    `is >> double`, so the error cannot say which vertex is at fault.
// The formats are small, so each gets a strict parser below that reports the
// exact problem (line, vertex, face) and never prints anything. Numbers are
// converted with std::from_chars: correctly rounded (the same doubles CGAL's
// reader gets) and independent of the C locale.
#include "tetratree/io/mesh_io.h"

#include <fcntl.h>
#include <locale.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>
#include <memory>
#include <string_view>
#include <unordered_map>
#include <utility>

#include "tetratree/error.h"

namespace fs = std::filesystem;

namespace tetratree {
namespace {

constexpr std::uint64_t kMaxIndex = std::numeric_limits<std::uint32_t>::max();

std::string str(std::uint64_t n) { return std::to_string(n); }

// A token of the file, made safe to quote in a one-line message: at most 32
// characters, anything unprintable (binary garbage) shown as '?'.
std::string shown(std::string_view token) {
  std::string s;
  for (char c : token.substr(0, 32)) s += std::isprint(static_cast<unsigned char>(c)) ? c : '?';
  if (token.size() > 32) s += "...";
  return "'" + s + "'";
}

std::string shown(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

// Lower-case extension with its dot ("" when there is none).
std::string lower_extension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

// ---------------------------------------------------------------------------
// Getting the bytes of an input file, with one clear message per way it fails.

void check_input_path(const std::string& path) {
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (st.type() == fs::file_type::not_found) throw InputError(path, "file does not exist");
  if (ec) throw InputError(path, "cannot access file (" + ec.message() + ")");
  if (st.type() == fs::file_type::directory) throw InputError(path, "is a directory, not a mesh file");
}

std::string load_file(const std::string& path) {
  errno = 0;
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!f) throw InputError(path, std::string("cannot open file for reading (") + std::strerror(errno) + ")");
  std::string data;
  std::error_code ec;
  const auto size = fs::file_size(path, ec);
  if (!ec) data.reserve(static_cast<std::size_t>(size));
  char buf[1 << 16];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f.get())) > 0) data.append(buf, n);
  if (std::ferror(f.get())) throw InputError(path, std::string("read error (") + std::strerror(errno) + ")");
  if (data.empty()) throw InputError(path, "file is empty (0 bytes)");
  return data;
}

// ---------------------------------------------------------------------------
// Text: lines, tokens, numbers.

// Walks a text line by line. A line ends at '\n' (a '\r' before it is dropped);
// with a comment character, the line stops at its first occurrence.
class LineCursor {
 public:
  LineCursor(std::string_view text, char comment) : text_(text), comment_(comment) {}

  bool next(std::string_view& line) {
    if (pos_ >= text_.size()) return false;
    std::size_t end = text_.find('\n', pos_);
    if (end == std::string_view::npos) end = text_.size();
    line = text_.substr(pos_, end - pos_);
    pos_ = end + 1;
    ++number_;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (comment_ != '\0') line = line.substr(0, line.find(comment_));
    return true;
  }
  std::size_t number() const { return number_; }  // 1-based, of the last line returned
  std::size_t offset() const { return std::min(pos_, text_.size()); }  // just after it

 private:
  std::string_view text_;
  char comment_;
  std::size_t pos_ = 0, number_ = 0;
};

bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f'; }

void split(std::string_view s, std::vector<std::string_view>& out) {
  out.clear();
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && is_blank(s[i])) ++i;
    std::size_t j = i;
    while (j < s.size() && !is_blank(s[j])) ++j;
    if (j > i) out.push_back(s.substr(i, j - i));
    i = j;
  }
}

// from_chars does not take a leading '+'; files sometimes have one.
bool strip_plus(std::string_view& s) {
  if (!s.empty() && s[0] == '+') {
    s.remove_prefix(1);
    if (s.empty() || s[0] == '-' || s[0] == '+') return false;
  }
  return !s.empty();
}

// Decimal to double, correctly rounded and locale-independent. "nan" and "inf"
// are accepted here (the mesh check reports them with the vertex), a value
// beyond the double range becomes +-inf and one below it +-0, as strtod does.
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
// The polygon soup every parser produces, and its check and fanning into a Mesh.

struct Soup {
  std::vector<Vec3> points;
  std::vector<std::size_t> face_start{0};  // face f: corners[face_start[f], face_start[f+1])
  std::vector<std::int64_t> corners;       // 0-based vertex indices, not yet range-checked
  int shown_base = 0;  // added to vertex numbers in messages: 1 for OBJ, as its files count

  std::size_t faces() const { return face_start.size() - 1; }
  void end_face() { face_start.push_back(corners.size()); }
};

// Checks what every format shares (finite coordinates, faces of >= 3 valid
// indices, at least one face unless `allow_no_faces`) and fans the polygons.
Mesh soup_to_mesh(Soup&& soup, const std::string& path, bool allow_no_faces = false) {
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
// OFF (ASCII): keyword [ST][C][N]OFF, counts "V F [E]", one vertex per line
// (x y z first; normals, colours, texture coordinates after are ignored), one
// face per line ("k i1 .. ik", a colour after is ignored). '#' starts a comment.
// The counts are binding: fewer records is a truncated file, more is an error.

Soup parse_off(std::string_view text, const std::string& path) {
  LineCursor lines(text, '#');
  std::vector<std::string_view> tok;
  auto next_record = [&] {
    std::string_view line;
    while (lines.next(line)) {
      split(line, tok);
      if (!tok.empty()) return true;
    }
    return false;
  };
  auto at_line = [&](const std::string& problem) { return "line " + str(lines.number()) + ": " + problem; };

  if (!next_record()) throw InputError(path, "not an OFF file (only blanks and comments)");
  std::string_view kw = tok[0];
  const std::string keyword(kw);
  for (std::string_view prefix : {"ST", "C", "N"})
    if (kw.substr(0, prefix.size()) == prefix) kw.remove_prefix(prefix.size());
  if (kw.size() > 3 && kw.substr(kw.size() - 3) == "OFF" && (kw[0] == '4' || kw[0] == 'n'))
    throw InputError(path, "OFF variant '" + keyword + "' (homogeneous or n-dimensional) is not supported");
  if (kw != "OFF")
    throw InputError(path, at_line("not an OFF file: expected the keyword OFF (or COFF, NOFF...), found " +
                                   shown(tok[0])));
  std::size_t first_count = 1;
  if (tok.size() > 1 && tok[1] == "BINARY") throw InputError(path, "binary OFF is not supported (only ASCII OFF)");
  if (tok.size() == 1) {  // counts on their own line
    if (!next_record()) throw InputError(path, "truncated file: no vertex and face counts after the OFF keyword");
    first_count = 0;
  }
  const std::size_t ncounts = tok.size() - first_count;
  std::int64_t counts[3] = {0, 0, 0};
  bool counts_ok = ncounts == 2 || ncounts == 3;
  for (std::size_t i = 0; counts_ok && i < ncounts; ++i)
    counts_ok = parse_int(tok[first_count + i], counts[i]) && counts[i] >= 0;
  if (!counts_ok) throw InputError(path, at_line("bad OFF counts (expected 'vertices faces edges')"));
  if (static_cast<std::uint64_t>(counts[0]) > kMaxIndex || static_cast<std::uint64_t>(counts[1]) > kMaxIndex)
    throw InputError(path, at_line("OFF counts too large"));
  const auto nv = static_cast<std::size_t>(counts[0]), nf = static_cast<std::size_t>(counts[1]);

  Soup soup;
  // The header cannot make us reserve more than the file could hold.
  soup.points.reserve(std::min(nv, text.size() / 6));
  soup.face_start.reserve(std::min(nf, text.size() / 8) + 1);
  for (std::size_t i = 0; i < nv; ++i) {
    if (!next_record())
      throw InputError(path, "truncated file: the header announces " + str(nv) + " vertices, the file ends after " +
                                 str(i));
    if (tok.size() < 3) throw InputError(path, at_line("vertex " + str(i) + " has fewer than 3 coordinates"));
    Vec3 p;
    for (int k = 0; k < 3; ++k)
      if (!parse_double(tok[k], p[k]))
        throw InputError(path, at_line("vertex " + str(i) + ": bad coordinate " + shown(tok[k])));
    soup.points.push_back(p);
  }
  for (std::size_t f = 0; f < nf; ++f) {
    if (!next_record())
      throw InputError(path, "truncated file: the header announces " + str(nf) + " faces, the file ends after " +
                                 str(f));
    std::int64_t k;
    if (!parse_int(tok[0], k) || k < 0)
      throw InputError(path, at_line("face " + str(f) + ": bad vertex count " + shown(tok[0])));
    if (static_cast<std::uint64_t>(k) >= tok.size())
      throw InputError(path, at_line("face " + str(f) + " announces " + std::to_string(k) + " vertices but lists " +
                                     str(tok.size() - 1)));
    for (std::int64_t i = 1; i <= k; ++i) {
      std::int64_t v;
      if (!parse_int(tok[i], v))
        throw InputError(path, at_line("face " + str(f) + ": bad vertex index " + shown(tok[i])));
      soup.corners.push_back(v);
    }
    soup.end_face();
  }
  if (next_record())
    throw InputError(path, at_line("unexpected data after the " + str(nf) + " faces announced in the header"));
  return soup;
}

// ---------------------------------------------------------------------------
// OBJ: "v x y z [w]" and "f v1 v2 v3 ..." where each corner is v, v/vt, v//vn
// or v/vt/vn; indices count from 1, negative ones from the last vertex read.
// Every other statement (vt, vn, g, o, s, usemtl, l...) carries nothing we use.

Soup parse_obj(std::string_view text, const std::string& path) {
  LineCursor lines(text, '#');
  std::vector<std::string_view> tok;
  std::string_view line;
  auto at_line = [&](const std::string& problem) { return "line " + str(lines.number()) + ": " + problem; };
  Soup soup;
  soup.shown_base = 1;
  while (lines.next(line)) {
    split(line, tok);
    if (tok.empty()) continue;
    if (tok[0] == "v") {
      if (tok.size() < 4)
        throw InputError(path, at_line("vertex " + str(soup.points.size() + 1) + " has fewer than 3 coordinates"));
      Vec3 p;
      for (int k = 0; k < 3; ++k)
        if (!parse_double(tok[k + 1], p[k]))
          throw InputError(path, at_line("vertex " + str(soup.points.size() + 1) + ": bad coordinate " +
                                         shown(tok[k + 1])));
      soup.points.push_back(p);
    } else if (tok[0] == "f") {
      const std::string face = "face " + str(soup.faces());
      for (std::size_t i = 1; i < tok.size(); ++i) {
        std::int64_t v;
        if (!parse_int(tok[i].substr(0, tok[i].find('/')), v))
          throw InputError(path, at_line(face + ": bad vertex reference " + shown(tok[i])));
        if (v == 0) throw InputError(path, at_line(face + ": vertex index 0 is invalid (OBJ counts from 1)"));
        if (v < 0) {  // relative: -1 is the last vertex read so far
          const std::int64_t absolute = static_cast<std::int64_t>(soup.points.size()) + v;
          if (absolute < 0)
            throw InputError(path, at_line(face + ": relative vertex index " + std::to_string(v) +
                                           " is out of range (only " + str(soup.points.size()) +
                                           " vertices before it)"));
          soup.corners.push_back(absolute);
        } else {
          soup.corners.push_back(v - 1);
        }
      }
      soup.end_face();
    }
  }
  return soup;
}

// ---------------------------------------------------------------------------
// STL, binary or ASCII. STL has no shared vertices: each triangle lists its
// three corners. Corners with equal coordinates become one vertex, numbered in
// order of first appearance (as CGAL's reader does), so that the mesh keeps its
// connectivity. Non-finite corners are rejected before merging.

struct Vec3Hash {
  std::size_t operator()(const Vec3& p) const {
    std::size_t h = 0;
    for (double c : p) {
      const double d = c + 0.0;  // -0 and +0 are equal, so they must hash alike
      std::uint64_t bits;
      std::memcpy(&bits, &d, sizeof bits);
      h = (h ^ bits) * 0x100000001b3ULL + (h >> 29);
    }
    return h;
  }
};

class CornerMerger {
 public:
  explicit CornerMerger(Soup& soup) : soup_(soup) {}
  void add(const Vec3& p) {
    const auto it = index_.try_emplace(p, soup_.points.size()).first;
    if (it->second == soup_.points.size()) soup_.points.push_back(p);
    soup_.corners.push_back(static_cast<std::int64_t>(it->second));
  }

 private:
  Soup& soup_;
  std::unordered_map<Vec3, std::size_t, Vec3Hash> index_;
};

void check_stl_corner(const Vec3& p, std::size_t facet, int corner, const std::string& path) {
  for (double c : p)
    if (!std::isfinite(c))
      throw InputError(path, "facet " + str(facet) + ", corner " + str(corner) + " has a non-finite coordinate (" +
                                 shown(c) + ")");
}

std::uint32_t load_le32(const char* p) {
  std::uint32_t u = 0;
  for (int i = 3; i >= 0; --i) u = (u << 8) | static_cast<unsigned char>(p[i]);
  return u;
}

// 80-byte header, uint32 count, then per triangle: normal, 3 corners (float32
// little-endian), 2 attribute bytes.
Soup parse_binary_stl(std::string_view data, std::uint32_t n, const std::string& path) {
  Soup soup;
  CornerMerger merger(soup);
  const char* p = data.data() + 84;
  for (std::size_t t = 0; t < n; ++t, p += 50) {
    for (int c = 0; c < 3; ++c) {
      Vec3 v;
      for (int k = 0; k < 3; ++k) {
        const std::uint32_t bits = load_le32(p + 12 + 12 * c + 4 * k);
        float x;
        std::memcpy(&x, &bits, sizeof x);
        v[k] = x;
      }
      check_stl_corner(v, t, c, path);
      merger.add(v);
    }
    soup.end_face();
  }
  return soup;
}

// solid NAME / facet normal nx ny nz / outer loop / vertex x y z (x3) /
// endloop / endfacet / ... / endsolid NAME; several solids may follow.
Soup parse_ascii_stl(std::string_view text, const std::string& path) {
  LineCursor lines(text, '\0');
  std::vector<std::string_view> tok;
  std::size_t ti = 0;
  // Next token; names after "solid"/"endsolid" are skipped by skip_line().
  auto next = [&](std::string_view& out) {
    while (ti >= tok.size()) {
      std::string_view line;
      if (!lines.next(line)) return false;
      split(line, tok);
      ti = 0;
    }
    out = tok[ti++];
    return true;
  };
  auto skip_line = [&] { ti = tok.size(); };
  auto at_line = [&](const std::string& problem) { return "line " + str(lines.number()) + ": " + problem; };
  auto expect = [&](std::string_view word) {
    std::string_view t;
    if (!next(t)) throw InputError(path, "truncated ASCII STL: file ends while expecting '" + std::string(word) + "'");
    if (t != word)
      throw InputError(path, at_line("expected '" + std::string(word) + "', found " + shown(t)));
  };
  auto number = [&](const char* what) {
    std::string_view t;
    double v;
    if (!next(t)) throw InputError(path, std::string("truncated ASCII STL: file ends inside a ") + what);
    if (!parse_double(t, v)) throw InputError(path, at_line(std::string("bad ") + what + " coordinate " + shown(t)));
    return v;
  };

  Soup soup;
  CornerMerger merger(soup);
  std::string_view t;
  while (next(t)) {  // one solid per round
    if (t != "solid") throw InputError(path, at_line("expected 'solid', found " + shown(t)));
    skip_line();
    for (;;) {
      if (!next(t)) throw InputError(path, "truncated ASCII STL: file ends before 'endsolid'");
      if (t == "endsolid") {
        skip_line();
        break;
      }
      if (t != "facet") throw InputError(path, at_line("expected 'facet' or 'endsolid', found " + shown(t)));
      const std::size_t facet = soup.faces();
      expect("normal");
      for (int k = 0; k < 3; ++k) number("normal");  // recomputed downstream if needed
      expect("outer");
      expect("loop");
      int corner = 0;
      for (;;) {
        if (!next(t)) throw InputError(path, "truncated ASCII STL: file ends inside facet " + str(facet));
        if (t == "endloop") break;
        if (t != "vertex") throw InputError(path, at_line("expected 'vertex' or 'endloop', found " + shown(t)));
        Vec3 v;
        for (int k = 0; k < 3; ++k) v[k] = number("vertex");
        check_stl_corner(v, facet, corner++, path);
        merger.add(v);
      }
      expect("endfacet");
      soup.end_face();
    }
  }
  return soup;
}

Soup parse_stl(std::string_view data, const std::string& path) {
  // Size decides first: many binary files start their header with "solid" too.
  std::uint64_t expected = 0;
  if (data.size() >= 84) {
    expected = 84 + 50 * std::uint64_t(load_le32(data.data() + 80));
    if (data.size() == expected) return parse_binary_stl(data, load_le32(data.data() + 80), path);
  }
  // ASCII STL never holds a NUL byte; binary triangles nearly always do (the
  // attribute bytes are usually 0), which tells a damaged binary file whose
  // header starts with "solid" from a damaged ASCII one.
  std::size_t start = 0;
  while (start < data.size() && is_blank(data[start])) ++start;
  if (data.substr(start, 5) == "solid" && (data.size() == start + 5 || is_blank(data[start + 5])) &&
      data.find('\0') == std::string_view::npos)
    return parse_ascii_stl(data, path);
  if (data.size() < 84)
    throw InputError(path, "not an STL file: no 'solid' keyword and too short (" + str(data.size()) +
                               " bytes) for a binary STL");
  const std::string sizes = "the binary header announces " + str((expected - 84) / 50) + " triangles (" +
                            str(expected) + " bytes), the file has " + str(data.size()) + " bytes";
  if (data.size() < expected) throw InputError(path, "truncated binary STL: " + sizes);
  throw InputError(path, "binary STL with extra data: " + sizes);
}

// ---------------------------------------------------------------------------
// PLY: a header of elements and their properties, then the data in ASCII or
// binary. One generic reader serves read_mesh (any PLY with vertex x y z and a
// face list) and read_ply_model (which first checks for tetratree's family).

enum class PlyFormat { ascii, binary_little_endian, binary_big_endian };
enum class PlyType { int8, uint8, int16, uint16, int32, uint32, float32, float64 };

bool ply_type_from_name(std::string_view name, PlyType& type) {
  static const std::pair<std::string_view, PlyType> names[] = {
      {"char", PlyType::int8},     {"int8", PlyType::int8},       {"uchar", PlyType::uint8},
      {"uint8", PlyType::uint8},   {"short", PlyType::int16},     {"int16", PlyType::int16},
      {"ushort", PlyType::uint16}, {"uint16", PlyType::uint16},   {"int", PlyType::int32},
      {"int32", PlyType::int32},   {"uint", PlyType::uint32},     {"uint32", PlyType::uint32},
      {"float", PlyType::float32}, {"float32", PlyType::float32}, {"double", PlyType::float64},
      {"float64", PlyType::float64}};
  for (const auto& [n, t] : names)
    if (n == name) {
      type = t;
      return true;
    }
  return false;
}

std::size_t ply_size(PlyType t) {
  switch (t) {
    case PlyType::int8: case PlyType::uint8: return 1;
    case PlyType::int16: case PlyType::uint16: return 2;
    case PlyType::int32: case PlyType::uint32: case PlyType::float32: return 4;
    case PlyType::float64: return 8;
  }
  return 0;
}

bool ply_is_integer(PlyType t) { return t != PlyType::float32 && t != PlyType::float64; }

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::float32;  // of the items, for a list
  bool is_list = false;
  PlyType count_type = PlyType::uint8;
};

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> properties;
  int find(std::string_view wanted) const {
    for (std::size_t i = 0; i < properties.size(); ++i)
      if (properties[i].name == wanted) return static_cast<int>(i);
    return -1;
  }
};

struct PlyHeader {
  PlyFormat format = PlyFormat::ascii;
  std::vector<PlyElement> elements;
  std::vector<std::string> comments;
  std::size_t body_offset = 0;  // first byte after the end_header line
};

PlyHeader parse_ply_header(std::string_view data, const std::string& path) {
  LineCursor lines(data, '\0');
  std::string_view line;
  std::vector<std::string_view> tok;
  if (!lines.next(line) || (split(line, tok), tok.size() != 1 || tok[0] != "ply"))
    throw InputError(path, "not a PLY file (the first line is not 'ply')");
  PlyHeader h;
  bool have_format = false;
  for (;;) {
    if (!lines.next(line)) throw InputError(path, "truncated PLY header (no 'end_header' line)");
    auto bad = [&](const std::string& problem) {
      return InputError(path, "PLY header line " + str(lines.number()) + ": " + problem);
    };
    split(line, tok);
    if (tok.empty()) continue;
    const std::string_view kw = tok[0];
    if (kw == "comment") {
      std::string_view text = line.substr(line.find("comment") + 7);
      if (!text.empty() && (text[0] == ' ' || text[0] == '\t')) text.remove_prefix(1);
      h.comments.emplace_back(text);
    } else if (kw == "obj_info") {
      // free text, like a comment; nothing we use
    } else if (kw == "format") {
      if (have_format) throw bad("second 'format' line");
      if (tok.size() != 3 || tok[2] != "1.0") throw bad("expected 'format <ascii|binary_little_endian|...> 1.0'");
      if (tok[1] == "ascii") h.format = PlyFormat::ascii;
      else if (tok[1] == "binary_little_endian") h.format = PlyFormat::binary_little_endian;
      else if (tok[1] == "binary_big_endian") h.format = PlyFormat::binary_big_endian;
      else throw bad("unknown PLY format " + shown(tok[1]));
      have_format = true;
    } else if (kw == "element") {
      std::int64_t count;
      if (tok.size() != 3 || !parse_int(tok[2], count) || count < 0) throw bad("expected 'element <name> <count>'");
      h.elements.push_back({std::string(tok[1]), static_cast<std::uint64_t>(count), {}});
    } else if (kw == "property") {
      if (h.elements.empty()) throw bad("'property' before any 'element'");
      PlyProperty p;
      if (tok.size() == 5 && tok[1] == "list") {
        p.is_list = true;
        if (!ply_type_from_name(tok[2], p.count_type) || !ply_is_integer(p.count_type))
          throw bad("bad list count type " + shown(tok[2]));
        if (!ply_type_from_name(tok[3], p.type)) throw bad("unknown property type " + shown(tok[3]));
        p.name = std::string(tok[4]);
      } else if (tok.size() == 3) {
        if (!ply_type_from_name(tok[1], p.type)) throw bad("unknown property type " + shown(tok[1]));
        p.name = std::string(tok[2]);
      } else {
        throw bad("expected 'property <type> <name>' or 'property list <count type> <type> <name>'");
      }
      if (h.elements.back().find(p.name) >= 0) throw bad("property '" + p.name + "' appears twice");
      h.elements.back().properties.push_back(std::move(p));
    } else if (kw == "end_header") {
      if (tok.size() != 1) throw bad("unexpected text after 'end_header'");
      break;
    } else {
      throw bad("unknown keyword " + shown(kw));
    }
  }
  if (!have_format) throw InputError(path, "PLY header has no 'format' line");
  h.body_offset = lines.offset();
  return h;
}

// Reads the values of a PLY body one by one, each as a double (every PLY type
// converts exactly: at most 32-bit integers, float and double).
class PlyValues {
 public:
  enum class Status { ok, end, bad };

  PlyValues(std::string_view data, std::size_t offset, PlyFormat format)
      : data_(data), pos_(offset), format_(format) {}

  Status read(PlyType type, double& value) {
    return format_ == PlyFormat::ascii ? read_ascii(type, value) : read_binary(type, value);
  }

  // Nothing left but blanks (ASCII) or nothing at all (binary).
  bool at_end() {
    if (format_ == PlyFormat::ascii)
      while (pos_ < data_.size() && is_blank(data_[pos_])) ++pos_;
    return pos_ >= data_.size();
  }
  std::size_t left() const { return data_.size() - pos_; }
  std::string_view token() const { return token_; }  // last ASCII token read
  std::size_t line() const {                          // of that token
    const auto before = data_.substr(0, static_cast<std::size_t>(token_.data() - data_.data()));
    return 1 + static_cast<std::size_t>(std::count(before.begin(), before.end(), '\n'));
  }

 private:
  Status read_ascii(PlyType type, double& value) {
    if (at_end()) return Status::end;
    std::size_t end = pos_;
    while (end < data_.size() && !is_blank(data_[end])) ++end;
    token_ = data_.substr(pos_, end - pos_);
    pos_ = end;
    if (ply_is_integer(type)) {
      std::int64_t i;
      if (!parse_int(token_, i)) return Status::bad;
      const std::size_t bits = 8 * ply_size(type);
      const bool is_signed = type == PlyType::int8 || type == PlyType::int16 || type == PlyType::int32;
      const std::int64_t lo = is_signed ? -(std::int64_t(1) << (bits - 1)) : 0;
      const std::int64_t hi = is_signed ? (std::int64_t(1) << (bits - 1)) - 1 : (std::int64_t(1) << bits) - 1;
      if (i < lo || i > hi) return Status::bad;
      value = static_cast<double>(i);
      return Status::ok;
    }
    if (!parse_double(token_, value)) return Status::bad;
    if (type == PlyType::float32) {  // the value the file means is the float
      if (std::isfinite(value) && std::fabs(value) > std::numeric_limits<float>::max())
        value = std::copysign(std::numeric_limits<double>::infinity(), value);
      else
        value = static_cast<float>(value);
    }
    return Status::ok;
  }

  Status read_binary(PlyType type, double& value) {
    const std::size_t n = ply_size(type);
    if (left() < n) return Status::end;
    const auto* b = reinterpret_cast<const unsigned char*>(data_.data() + pos_);
    pos_ += n;
    std::uint64_t u = 0;
    for (std::size_t i = 0; i < n; ++i)
      u = (u << 8) | b[format_ == PlyFormat::binary_little_endian ? n - 1 - i : i];
    switch (type) {
      case PlyType::int8: value = static_cast<std::int8_t>(u); break;
      case PlyType::uint8: value = static_cast<std::uint8_t>(u); break;
      case PlyType::int16: value = static_cast<std::int16_t>(u); break;
      case PlyType::uint16: value = static_cast<std::uint16_t>(u); break;
      case PlyType::int32: value = static_cast<std::int32_t>(u); break;
      case PlyType::uint32: value = static_cast<std::uint32_t>(u); break;
      case PlyType::float32: {
        const auto bits = static_cast<std::uint32_t>(u);
        float f;
        std::memcpy(&f, &bits, sizeof f);
        value = f;
        break;
      }
      case PlyType::float64: std::memcpy(&value, &u, sizeof value); break;
    }
    return Status::ok;
  }

  std::string_view data_;
  std::size_t pos_;
  PlyFormat format_;
  std::string_view token_;
};

struct PlyContent {
  Soup soup;
  std::vector<std::vector<double>> face_scalars;    // per requested name: one value per face, or empty
  std::vector<std::vector<double>> vertex_scalars;  // likewise per vertex
};

// Reads the body: points from the element "vertex" (x, y, z), faces from the
// list "vertex_indices" (or "vertex_index") of the element "face", and the
// scalar face properties named in `face_scalar_names`; all else is skipped.
PlyContent read_ply_body(const PlyHeader& h, std::string_view data, const std::string& path,
                         const std::vector<std::string>& face_scalar_names,
                         const std::vector<std::string>& vertex_scalar_names = {}) {
  const PlyElement* vertex = nullptr;
  const PlyElement* face = nullptr;
  for (const PlyElement& e : h.elements) {
    const PlyElement** slot = e.name == "vertex" ? &vertex : e.name == "face" ? &face : nullptr;
    if (slot && *slot) throw InputError(path, "PLY file has two '" + e.name + "' elements");
    if (slot) *slot = &e;
  }
  if (!vertex) throw InputError(path, "PLY file has no 'vertex' element");
  int xyz[3];
  for (int k = 0; k < 3; ++k) {
    const std::string name(1, static_cast<char>('x' + k));
    xyz[k] = vertex->find(name);
    if (xyz[k] < 0) throw InputError(path, "PLY vertex element has no property '" + name + "'");
    if (vertex->properties[xyz[k]].is_list) throw InputError(path, "PLY vertex property '" + name + "' is a list");
  }
  std::vector<int> vscalars(vertex_scalar_names.size(), -1);
  for (std::size_t s = 0; s < vscalars.size(); ++s) {
    const int p = vertex->find(vertex_scalar_names[s]);
    if (p >= 0 && !vertex->properties[p].is_list) vscalars[s] = p;
  }
  int indices = -1;
  std::vector<int> scalars(face_scalar_names.size(), -1);
  if (face) {
    indices = face->find("vertex_indices");
    if (indices < 0) indices = face->find("vertex_index");
    if (indices < 0 || !face->properties[indices].is_list)
      throw InputError(path, "PLY face element has no 'vertex_indices' list");
    if (!ply_is_integer(face->properties[indices].type))
      throw InputError(path, "PLY face vertex indices are not integers");
    for (std::size_t s = 0; s < scalars.size(); ++s) {
      const int p = face->find(face_scalar_names[s]);
      if (p >= 0 && !face->properties[p].is_list) scalars[s] = p;
    }
  }

  PlyContent out;
  out.face_scalars.resize(face_scalar_names.size());
  out.vertex_scalars.resize(vertex_scalar_names.size());
  PlyValues values(data, h.body_offset, h.format);
  for (const PlyElement& e : h.elements) {
    const bool is_vertex = &e == vertex, is_face = &e == face;
    // A header count cannot make us reserve more than the data could hold:
    // an item takes at least a size (binary) or a digit and a blank (ASCII)
    // per property.
    std::uint64_t min_item_bytes = 1;
    for (const PlyProperty& prop : e.properties)
      min_item_bytes += h.format == PlyFormat::ascii ? 2 : ply_size(prop.is_list ? prop.count_type : prop.type);
    const auto reserve = static_cast<std::size_t>(std::min<std::uint64_t>(e.count, values.left() / min_item_bytes));
    if (is_vertex) out.soup.points.reserve(reserve);
    if (is_face) out.soup.face_start.reserve(reserve + 1);
    for (std::uint64_t item = 0; item < e.count; ++item) {
      Vec3 p{0.0, 0.0, 0.0};
      for (std::size_t pi = 0; pi < e.properties.size(); ++pi) {
        const PlyProperty& prop = e.properties[pi];
        auto get = [&](PlyType type) {
          double v = 0.0;
          switch (values.read(type, v)) {
            case PlyValues::Status::ok: return v;
            case PlyValues::Status::end:
              throw InputError(path, "truncated file: the data ends in " + e.name + " " + str(item) + " of " +
                                         str(e.count));
            case PlyValues::Status::bad: break;
          }
          throw InputError(path, "line " + str(values.line()) + ": bad value " + shown(values.token()) +
                                     " for property '" + prop.name + "' of " + e.name + " " + str(item));
        };
        if (prop.is_list) {
          const double n = get(prop.count_type);
          if (n < 0)
            throw InputError(path, "negative list length for property '" + prop.name + "' of " + e.name + " " +
                                       str(item));
          const bool keep = is_face && static_cast<int>(pi) == indices;
          for (std::uint64_t j = 0; j < static_cast<std::uint64_t>(n); ++j) {
            const double v = get(prop.type);
            if (keep) out.soup.corners.push_back(static_cast<std::int64_t>(v));
          }
          if (keep) out.soup.end_face();
        } else {
          const double v = get(prop.type);
          if (is_vertex) {
            for (int k = 0; k < 3; ++k)
              if (static_cast<int>(pi) == xyz[k]) p[k] = v;
            for (std::size_t s = 0; s < vscalars.size(); ++s)
              if (static_cast<int>(pi) == vscalars[s]) out.vertex_scalars[s].push_back(v);
          }
          if (is_face)
            for (std::size_t s = 0; s < scalars.size(); ++s)
              if (static_cast<int>(pi) == scalars[s]) out.face_scalars[s].push_back(v);
        }
      }
      if (is_vertex) out.soup.points.push_back(p);
    }
  }
  if (!values.at_end())
    throw InputError(path, "unexpected data after the last PLY element (" + str(values.left()) + " more bytes)");
  return out;
}

// tetratree's own PLY family (what write_ply writes): elements vertex then
// face; vertex x y z as float or double; face "list uchar uint vertex_indices"
// (or vertex_index), then any of node (uint), source (uint), case (int);
// vertex x y z may be followed by support_kind (uchar), support_a, support_b (uint).
void check_tetratree_ply(const PlyHeader& h, const std::string& path) {
  auto fail = [&](const std::string& what) { return InputError(path, "not a tetratree PLY: " + what); };
  if (h.format == PlyFormat::binary_big_endian)
    throw fail("format binary_big_endian (expected ascii or binary_little_endian)");
  if (h.elements.size() != 2 || h.elements[0].name != "vertex" || h.elements[1].name != "face")
    throw fail("expected exactly the elements 'vertex' and 'face', in this order");
  const auto& vp = h.elements[0].properties;
  bool xyz_ok = vp.size() >= 3;
  for (std::size_t k = 0; xyz_ok && k < 3; ++k)
    xyz_ok = vp[k].name == std::string(1, static_cast<char>('x' + k)) && !vp[k].is_list &&
             (vp[k].type == PlyType::float32 || vp[k].type == PlyType::float64);
  if (!xyz_ok) throw fail("vertex properties must be x, y, z as float or double");
  for (std::size_t i = 3; i < vp.size(); ++i) {
    const PlyProperty& p = vp[i];
    if (p.name != "support_kind" && p.name != "support_a" && p.name != "support_b")
      throw fail("unexpected vertex property '" + p.name + "'");
    const PlyType expected = p.name == "support_kind" ? PlyType::uint8 : PlyType::uint32;
    if (p.is_list || p.type != expected)
      throw fail("vertex property '" + p.name + "' must be " + (p.name == "support_kind" ? "uchar" : "uint"));
  }
  const auto& fp = h.elements[1].properties;
  if (fp.empty() || !fp[0].is_list || (fp[0].name != "vertex_indices" && fp[0].name != "vertex_index") ||
      fp[0].count_type != PlyType::uint8 || fp[0].type != PlyType::uint32)
    throw fail("the first face property must be 'list uchar uint vertex_indices'");
  for (std::size_t i = 1; i < fp.size(); ++i) {
    const PlyProperty& p = fp[i];
    if (p.name != "node" && p.name != "source" && p.name != "case" && p.name != "layer")
      throw fail("unexpected face property '" + p.name + "'");
    const bool signed_int = p.name == "case" || p.name == "layer";
    const PlyType expected = signed_int ? PlyType::int32 : PlyType::uint32;
    if (p.is_list || p.type != expected)
      throw fail("face property '" + p.name + "' must be " + (signed_int ? "int" : "uint"));
  }
}

// ---------------------------------------------------------------------------
// Writing.

// Geometry given to a writer must read back: finite coordinates, indices into
// `points`. Anything else is a bug of the caller, not a user error.
void check_geometry(const std::vector<Vec3>& points, const std::vector<Tri>& triangles, const char* who) {
  TETRATREE_CHECK(points.size() <= kMaxIndex, std::string(who) + ": too many points");
  for (const Vec3& p : points)
    for (double c : p) TETRATREE_CHECK(std::isfinite(c), std::string(who) + ": non-finite coordinate");
  for (const Tri& t : triangles)
    for (std::uint32_t v : t) TETRATREE_CHECK(v < points.size(), std::string(who) + ": index out of range");
}

// 17 significant digits: enough for every double to read back exactly;
// to_chars, unlike printf, ignores the locale's decimal separator.
void append_double(std::string& out, double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 17);
  out.append(buf, r.ptr);
}

template <typename Int>
void append_int(std::string& out, Int v) {
  char buf[24];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

// Little-endian bytes whatever the host's order.
void put_le(std::string& out, std::uint64_t bits, int bytes) {
  for (int i = 0; i < bytes; ++i) out += static_cast<char>((bits >> (8 * i)) & 0xff);
}

void put_double(std::string& out, double v) {
  std::uint64_t bits;
  std::memcpy(&bits, &v, sizeof bits);
  put_le(out, bits, 8);
}

void write_atomically(const std::string& path, const std::string& content) {
  AtomicFile file(path);
  std::FILE* f = std::fopen(file.temp_path().c_str(), "wb");
  if (!f) throw OutputError(path, std::string("cannot create file (") + std::strerror(errno) + ")");
  bool ok = std::fwrite(content.data(), 1, content.size(), f) == content.size() && std::fflush(f) == 0;
  int err = errno;
  if (std::fclose(f) != 0 && ok) {
    ok = false;
    err = errno;
  }
  if (!ok) throw OutputError(path, std::string("write failed (") + std::strerror(err) + ")");
  file.commit();
}

}  // namespace

void write_text_file(const std::string& path, const std::string& text) { write_atomically(path, text); }

// ---------------------------------------------------------------------------
// Public functions.

MeshFormat format_from_path(const std::string& path) {
  const std::string ext = lower_extension(path);
  if (ext == ".off") return MeshFormat::off;
  if (ext == ".obj") return MeshFormat::obj;
  if (ext == ".ply") return MeshFormat::ply;
  if (ext == ".stl") return MeshFormat::stl;
  throw InputError(path, ext.empty() ? "unknown mesh format (no file extension; expected .off, .obj, .ply or .stl)"
                                     : "unknown mesh format '" + ext + "' (expected .off, .obj, .ply or .stl)");
}

Mesh read_mesh(const std::string& path) {
  check_input_path(path);
  const MeshFormat format = format_from_path(path);
  const std::string data = load_file(path);
  // Editors on Windows may start a text file with a UTF-8 byte order mark.
  const std::string_view text = std::string_view(data).substr(data.rfind("\xEF\xBB\xBF", 0) == 0 ? 3 : 0);
  switch (format) {
    case MeshFormat::off: return soup_to_mesh(parse_off(text, path), path);
    case MeshFormat::obj: return soup_to_mesh(parse_obj(text, path), path);
    case MeshFormat::stl: return soup_to_mesh(parse_stl(data, path), path);
    case MeshFormat::ply: {
      const PlyHeader header = parse_ply_header(data, path);
      return soup_to_mesh(std::move(read_ply_body(header, data, path, {}).soup), path);
    }
  }
  throw InternalError("internal: read_mesh: unhandled MeshFormat");
}

PlyModel read_ply_model(const std::string& path) {
  check_input_path(path);
  const std::string data = load_file(path);
  PlyHeader header = parse_ply_header(data, path);
  check_tetratree_ply(header, path);
  PlyContent content = read_ply_body(header, data, path, {"node", "source", "case", "layer"},
                                     {"support_kind", "support_a", "support_b"});
  const Soup& soup = content.soup;
  for (std::size_t f = 0; f < soup.faces(); ++f)
    if (soup.face_start[f + 1] - soup.face_start[f] != 3)
      throw InputError(path, "face " + str(f) + " has " + str(soup.face_start[f + 1] - soup.face_start[f]) +
                                 " vertices (a tetratree PLY holds triangles only)");
  Mesh mesh = soup_to_mesh(std::move(content.soup), path, /*allow_no_faces=*/true);

  PlyModel model;
  model.points = std::move(mesh.points);
  model.triangles = std::move(mesh.triangles);
  // The values were read as their declared uint/int types, so the casts are exact.
  for (double v : content.face_scalars[0]) model.faces.node.push_back(static_cast<std::uint32_t>(v));
  for (double v : content.face_scalars[1]) model.faces.source.push_back(static_cast<std::uint32_t>(v));
  for (double v : content.face_scalars[2]) model.faces.kase.push_back(static_cast<std::int32_t>(v));
  for (double v : content.face_scalars[3]) model.faces.layer.push_back(static_cast<std::int32_t>(v));
  for (double v : content.vertex_scalars[0]) model.vertices.support_kind.push_back(static_cast<std::uint8_t>(v));
  for (double v : content.vertex_scalars[1]) model.vertices.support_a.push_back(static_cast<std::uint32_t>(v));
  for (double v : content.vertex_scalars[2]) model.vertices.support_b.push_back(static_cast<std::uint32_t>(v));
  model.comments = std::move(header.comments);
  return model;
}

void write_ply(const std::string& path, const std::vector<Vec3>& points, const std::vector<Tri>& triangles,
               const FaceProperties& faces, const std::vector<std::string>& comments, bool binary,
               const VertexProperties& vertices) {
  check_geometry(points, triangles, "write_ply");
  const std::size_t np = points.size();
  TETRATREE_CHECK(vertices.support_kind.empty() || vertices.support_kind.size() == np,
                  "write_ply: support_kind needs one value per vertex");
  TETRATREE_CHECK(vertices.support_a.empty() || vertices.support_a.size() == np,
                  "write_ply: support_a needs one value per vertex");
  TETRATREE_CHECK(vertices.support_b.empty() || vertices.support_b.size() == np,
                  "write_ply: support_b needs one value per vertex");
  const std::size_t nt = triangles.size();
  TETRATREE_CHECK(nt <= kMaxIndex, "write_ply: too many triangles");
  TETRATREE_CHECK(faces.node.empty() || faces.node.size() == nt, "write_ply: node needs one value per triangle");
  TETRATREE_CHECK(faces.source.empty() || faces.source.size() == nt,
                  "write_ply: source needs one value per triangle");
  TETRATREE_CHECK(faces.kase.empty() || faces.kase.size() == nt, "write_ply: case needs one value per triangle");
  TETRATREE_CHECK(faces.layer.empty() || faces.layer.size() == nt, "write_ply: layer needs one value per triangle");
  for (const std::string& c : comments)
    TETRATREE_CHECK(c.find_first_of("\r\n") == std::string::npos, "write_ply: comment with a line break");

  std::string out = "ply\n";
  out += binary ? "format binary_little_endian 1.0\n" : "format ascii 1.0\n";
  for (const std::string& c : comments) out += "comment " + c + "\n";
  out += "element vertex " + str(points.size()) + "\n";
  out += "property double x\nproperty double y\nproperty double z\n";
  if (!vertices.support_kind.empty()) out += "property uchar support_kind\n";
  if (!vertices.support_a.empty()) out += "property uint support_a\n";
  if (!vertices.support_b.empty()) out += "property uint support_b\n";
  out += "element face " + str(nt) + "\n";
  out += "property list uchar uint vertex_indices\n";
  if (!faces.node.empty()) out += "property uint node\n";
  if (!faces.source.empty()) out += "property uint source\n";
  if (!faces.kase.empty()) out += "property int case\n";
  if (!faces.layer.empty()) out += "property int layer\n";
  out += "end_header\n";

  if (binary) {
    out.reserve(out.size() + 33 * points.size() + 25 * nt);
    for (std::size_t i = 0; i < np; ++i) {
      for (double c : points[i]) put_double(out, c);
      if (!vertices.support_kind.empty()) put_le(out, vertices.support_kind[i], 1);
      if (!vertices.support_a.empty()) put_le(out, vertices.support_a[i], 4);
      if (!vertices.support_b.empty()) put_le(out, vertices.support_b[i], 4);
    }
    for (std::size_t t = 0; t < nt; ++t) {
      put_le(out, 3, 1);
      for (std::uint32_t v : triangles[t]) put_le(out, v, 4);
      if (!faces.node.empty()) put_le(out, faces.node[t], 4);
      if (!faces.source.empty()) put_le(out, faces.source[t], 4);
      if (!faces.kase.empty()) put_le(out, static_cast<std::uint32_t>(faces.kase[t]), 4);
      if (!faces.layer.empty()) put_le(out, static_cast<std::uint32_t>(faces.layer[t]), 4);
    }
  } else {
    for (std::size_t i = 0; i < np; ++i) {
      for (int k = 0; k < 3; ++k) {
        if (k) out += ' ';
        append_double(out, points[i][k]);
      }
      if (!vertices.support_kind.empty()) out += ' ', append_int(out, unsigned(vertices.support_kind[i]));
      if (!vertices.support_a.empty()) out += ' ', append_int(out, vertices.support_a[i]);
      if (!vertices.support_b.empty()) out += ' ', append_int(out, vertices.support_b[i]);
      out += '\n';
    }
    for (std::size_t t = 0; t < nt; ++t) {
      out += '3';
      for (std::uint32_t v : triangles[t]) out += ' ', append_int(out, v);
      if (!faces.node.empty()) out += ' ', append_int(out, faces.node[t]);
      if (!faces.source.empty()) out += ' ', append_int(out, faces.source[t]);
      if (!faces.kase.empty()) out += ' ', append_int(out, faces.kase[t]);
      if (!faces.layer.empty()) out += ' ', append_int(out, faces.layer[t]);
      out += '\n';
    }
  }
  write_atomically(path, out);
}

void write_off(const std::string& path, const std::vector<Vec3>& points, const std::vector<Tri>& triangles) {
  check_geometry(points, triangles, "write_off");
  std::string out = "OFF\n" + str(points.size()) + " " + str(triangles.size()) + " 0\n";
  for (const Vec3& p : points) {
    for (int k = 0; k < 3; ++k) {
      if (k) out += ' ';
      append_double(out, p[k]);
    }
    out += '\n';
  }
  for (const Tri& t : triangles) {
    out += '3';
    for (std::uint32_t v : t) out += ' ', append_int(out, v);
    out += '\n';
  }
  write_atomically(path, out);
}

void write_obj(const std::string& path, const std::vector<Vec3>& points, const std::vector<Tri>& triangles) {
  check_geometry(points, triangles, "write_obj");
  std::string out;
  for (const Vec3& p : points) {
    out += 'v';
    for (double c : p) out += ' ', append_double(out, c);
    out += '\n';
  }
  for (const Tri& t : triangles) {
    out += 'f';
    for (std::uint32_t v : t) out += ' ', append_int(out, std::uint64_t(v) + 1);  // OBJ counts from 1
    out += '\n';
  }
  write_atomically(path, out);
}

void write_mesh(const std::string& path, const std::vector<Vec3>& points, const std::vector<Tri>& triangles) {
  const std::string ext = lower_extension(path);
  if (ext == ".ply") return write_ply(path, points, triangles, {}, {}, true);
  if (ext == ".off") return write_off(path, points, triangles);
  if (ext == ".obj") return write_obj(path, points, triangles);
  throw OutputError(path, "unknown output format '" + ext + "' (expected .ply, .off or .obj)");
}

// ---------------------------------------------------------------------------
// AtomicFile. The temporary is created here (exclusively, so that two writers
// never share one) in the target's directory, so that commit() is a rename
// within one file system: the target holds either its old or its new content.

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)) {
  static std::atomic<unsigned long> counter{0};
  for (int attempt = 0;; ++attempt) {
    temp_ = path_ + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(++counter);
    const int fd = ::open(temp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd >= 0) {
      ::close(fd);
      return;
    }
    if (errno != EEXIST || attempt == 100)  // EEXIST: a stale temporary of a dead process
      throw OutputError(path_, std::string("cannot create file (") + std::strerror(errno) + ")");
  }
}

AtomicFile::~AtomicFile() {
  if (!committed_) ::unlink(temp_.c_str());
}

void AtomicFile::commit() {
  if (committed_) return;
  if (std::rename(temp_.c_str(), path_.c_str()) != 0)
    throw OutputError(path_, std::string("cannot replace the file with the new one (") + std::strerror(errno) + ")");
  committed_ = true;
}

}  // namespace tetratree
