// OBJ reading and writing (see obj.h).
#include "tetratree/io/obj.h"

#include "parse.h"
#include "tetratree/error.h"
#include "tetratree/io/output.h"

namespace tetratree {
namespace {
using namespace io_detail;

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

}  // namespace

Mesh read_obj(const std::string& path) {
  InputFile file(path);
  check_text_head(file.head(), path, "OBJ");
  return soup_to_mesh(parse_obj(without_bom(file.all()), path), path);
}

std::string obj_text(const std::vector<Vec3>& points, const std::vector<Tri>& triangles) {
  check_geometry(points, triangles, "write_obj");
  std::string out;
  for (const Vec3& p : points) {
    out += 'v';
    for (double c : p) out += ' ', append_double(out, c);
    out += '\n';
  }
  for (const Tri& t : triangles) {
    out += 'f';
    for (std::uint32_t v : t) out += ' ', append_uint(out, std::uint64_t(v) + 1);  // OBJ counts from 1
    out += '\n';
  }
  return out;
}

void write_obj(const std::string& path, const std::vector<Vec3>& points, const std::vector<Tri>& triangles) {
  write_text_file(path, obj_text(points, triangles));
}

}  // namespace tetratree
