// STL reading (see stl.h).
#include "tetratree/io/stl.h"

#include <cmath>
#include <cstring>
#include <unordered_map>

#include "parse.h"
#include "tetratree/error.h"

namespace tetratree {
namespace {
using namespace io_detail;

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

// The size and first bytes decide, before the rest is read: a binary file's
// size is 84 + 50 * its count; an ASCII file starts with "solid" and never
// holds a NUL byte (binary triangles nearly always do: the attribute bytes are
// usually 0), which tells a damaged binary file whose header starts with
// "solid" from a damaged ASCII one.
Soup parse_stl(InputFile& file) {
  const std::string& path = file.path();
  const std::uint64_t size = file.size();
  const std::string_view head = file.head();
  std::uint64_t expected = 0;
  if (size >= 84) {
    expected = 84 + 50 * std::uint64_t(load_le32(head.data() + 80));
    if (size == expected) return parse_binary_stl(file.all(), load_le32(head.data() + 80), path);
  }
  std::size_t start = 0;
  while (start < head.size() && is_blank(head[start])) ++start;
  if (head.substr(start, 5) == "solid" && (head.size() == start + 5 || is_blank(head[start + 5])) &&
      head.find('\0') == std::string_view::npos) {
    const std::string_view data = file.all();
    if (data.find('\0') == std::string_view::npos) return parse_ascii_stl(data, path);
  }
  if (size < 84)
    throw InputError(path, "not an STL file: no 'solid' keyword and too short (" + str(size) +
                               " bytes) for a binary STL");
  const std::string sizes = "the binary header announces " + str((expected - 84) / 50) + " triangles (" +
                            str(expected) + " bytes), the file has " + str(size) + " bytes";
  if (size < expected) throw InputError(path, "truncated binary STL: " + sizes);
  throw InputError(path, "binary STL with extra data: " + sizes);
}

}  // namespace

Mesh read_stl(const std::string& path) {
  InputFile file(path);
  return soup_to_mesh(parse_stl(file), path);
}

}  // namespace tetratree
