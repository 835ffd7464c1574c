// OFF reading and writing (see off.h).
#include "tetratree/io/off.h"

#include <algorithm>
#include <charconv>

#include "parse.h"
#include "tetratree/error.h"
#include "tetratree/io/output.h"

namespace tetratree {
namespace {
using namespace io_detail;

// Record by record: a line that is not blank once comments are dropped.
struct OffCursor {
  LineCursor lines;
  std::vector<std::string_view> tok;
  OffCursor(std::string_view text) : lines(text, '#') {}
  bool next_record() {
    std::string_view line;
    while (lines.next(line)) {
      split(line, tok);
      if (!tok.empty()) return true;
    }
    return false;
  }
  std::string at_line(const std::string& problem) const { return "line " + str(lines.number()) + ": " + problem; }
};

struct OffHeader {
  std::size_t nv = 0, nf = 0;
};

// The keyword and counts at the start of `c`. Returns false if the text ends
// before them and `text_is_partial` (only the file's head was given).
bool parse_off_header(OffCursor& c, const std::string& path, bool text_is_partial, OffHeader& h) {
  if (!c.next_record()) {
    if (text_is_partial) return false;
    throw InputError(path, "not an OFF file (only blanks and comments)");
  }
  std::string_view kw = c.tok[0];
  for (std::string_view prefix : {"ST", "C", "N"})
    if (kw.substr(0, prefix.size()) == prefix) kw.remove_prefix(prefix.size());
  if (kw.size() > 3 && kw.substr(kw.size() - 3) == "OFF" && (kw[0] == '4' || kw[0] == 'n'))
    throw InputError(path, "OFF variant " + shown(c.tok[0]) + " (homogeneous or n-dimensional) is not supported");
  if (kw != "OFF")
    throw InputError(path, c.at_line("not an OFF file: expected the keyword OFF (or COFF, NOFF...), found " +
                                     shown(c.tok[0])));
  std::size_t first_count = 1;
  if (c.tok.size() > 1 && c.tok[1] == "BINARY") throw InputError(path, "binary OFF is not supported (only ASCII OFF)");
  if (c.tok.size() == 1) {  // counts on their own line
    if (!c.next_record()) {
      if (text_is_partial) return false;
      throw InputError(path, "truncated file: no vertex and face counts after the OFF keyword");
    }
    first_count = 0;
  }
  const std::size_t ncounts = c.tok.size() - first_count;
  std::int64_t counts[3] = {0, 0, 0};
  bool counts_ok = ncounts == 2 || ncounts == 3;
  for (std::size_t i = 0; counts_ok && i < ncounts; ++i)
    counts_ok = parse_int(c.tok[first_count + i], counts[i]) && counts[i] >= 0;
  if (!counts_ok) throw InputError(path, c.at_line("bad OFF counts (expected 'vertices faces edges')"));
  if (static_cast<std::uint64_t>(counts[0]) > kMaxIndex || static_cast<std::uint64_t>(counts[1]) > kMaxIndex)
    throw InputError(path, c.at_line("OFF counts too large"));
  h.nv = static_cast<std::size_t>(counts[0]);
  h.nf = static_cast<std::size_t>(counts[1]);
  return true;
}

// A record is a non-blank line: at least one character and a newline (the
// last newline may be missing).
void check_off_size(const OffHeader& h, std::uint64_t after_header, const std::string& path) {
  const std::uint64_t need = 2 * (std::uint64_t(h.nv) + std::uint64_t(h.nf));
  if (need > 0 && after_header + 1 < need)
    throw InputError(path, "truncated file: the header announces " + str(h.nv) + " vertices and " + str(h.nf) +
                               " faces, which take at least " + str(need - 1) + " bytes, but only " +
                               str(after_header) + " bytes follow it");
}

// The fast path of the record loops: numbers read straight from the line
// with from_chars, no token list. It accepts exactly what the general path
// (split + parse_double/parse_int) accepts and reads the same values; on
// anything else (a '+', a value out of range, too few numbers...) it returns
// `other` and the general path reads the line, or reports its problem.
enum class Fast { blank, ok, other };

template <typename Number>
bool fast_number(const char*& p, const char* end, Number& out) {
  while (p != end && is_blank(*p)) ++p;
  if (p == end) return false;
  const auto r = std::from_chars(p, end, out);
  if (r.ec != std::errc() || (r.ptr != end && !is_blank(*r.ptr))) return false;
  p = r.ptr;
  return true;
}

Fast fast_vertex(std::string_view line, Vec3& v) {
  const char* p = line.data();
  const char* const end = p + line.size();
  while (p != end && is_blank(*p)) ++p;
  if (p == end) return Fast::blank;
  for (double& c : v)
    if (!fast_number(p, end, c)) return Fast::other;
  return Fast::ok;  // what follows (normal, colour...) is ignored
}

Fast fast_face(std::string_view line, std::vector<std::int64_t>& corners) {
  const char* p = line.data();
  const char* const end = p + line.size();
  while (p != end && is_blank(*p)) ++p;
  if (p == end) return Fast::blank;
  std::int64_t k, c[8];
  if (!fast_number(p, end, k) || k < 0 || k > 8) return Fast::other;
  for (std::int64_t i = 0; i < k; ++i)
    if (!fast_number(p, end, c[i])) return Fast::other;
  corners.insert(corners.end(), c, c + k);  // what follows (a colour) is ignored
  return Fast::ok;
}

Soup parse_off(std::string_view text, const std::string& path) {
  OffCursor c(text);
  OffHeader h;
  parse_off_header(c, path, false, h);
  const std::size_t nv = h.nv, nf = h.nf;
  auto& tok = c.tok;
  auto at_line = [&](const std::string& problem) { return c.at_line(problem); };

  Soup soup;
  // The header cannot make us reserve more than the file could hold.
  soup.points.reserve(std::min(nv, text.size() / 6));
  soup.face_start.reserve(std::min(nf, text.size() / 8) + 1);
  soup.corners.reserve(3 * std::min(nf, text.size() / 8));
  std::string_view line;
  for (std::size_t i = 0; i < nv;) {
    if (!c.lines.next(line))
      throw InputError(path, "truncated file: the header announces " + str(nv) + " vertices, the file ends after " +
                                 str(i));
    Vec3 p;
    const Fast fast = fast_vertex(line, p);
    if (fast == Fast::blank) continue;
    if (fast == Fast::other) {
      split(line, tok);
      if (tok.size() < 3) throw InputError(path, at_line("vertex " + str(i) + " has fewer than 3 coordinates"));
      for (int k = 0; k < 3; ++k)
        if (!parse_double(tok[k], p[k]))
          throw InputError(path, at_line("vertex " + str(i) + ": bad coordinate " + shown(tok[k])));
    }
    soup.points.push_back(p);
    ++i;
  }
  for (std::size_t f = 0; f < nf;) {
    if (!c.lines.next(line))
      throw InputError(path, "truncated file: the header announces " + str(nf) + " faces, the file ends after " +
                                 str(f));
    const Fast fast = fast_face(line, soup.corners);
    if (fast == Fast::blank) continue;
    if (fast == Fast::other) {
      split(line, tok);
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
    }
    soup.end_face();
    ++f;
  }
  if (c.next_record())
    throw InputError(path, at_line("unexpected data after the " + str(nf) + " faces announced in the header"));
  return soup;
}

}  // namespace

Mesh read_off(const std::string& path) {
  InputFile file(path);
  std::string_view head = file.head();
  check_text_head(head, path, "OFF");
  if (!file.head_is_all()) {  // A large file: its header's counts must fit in it before the rest is read.
    // (A file no larger than its head is parsed at once, for the parser's precise message.)
    head = head.substr(0, head.rfind('\n') + 1);  // complete lines only
    const std::string_view text = without_bom(head);
    OffCursor c(text);
    OffHeader h;
    if (parse_off_header(c, path, true, h))
      check_off_size(h, file.size() - (head.size() - text.size()) - c.lines.offset(), path);
  }
  return soup_to_mesh(parse_off(without_bom(file.all()), path), path);
}

std::string off_text(const std::vector<Vec3>& points, const std::vector<Tri>& triangles) {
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
    for (std::uint32_t v : t) out += ' ', append_uint(out, v);
    out += '\n';
  }
  return out;
}

void write_off(const std::string& path, const std::vector<Vec3>& points, const std::vector<Tri>& triangles) {
  write_text_file(path, off_text(points, triangles));
}

}  // namespace tetratree
