#include "tetratree/update/edits.h"

#include <charconv>
#include <cmath>
#include <sstream>
#include <string_view>

#include "tetratree/error.h"
#include "tetratree/io/mesh_io.h"

namespace tetratree {

namespace {

std::vector<std::string_view> tokens(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; };
  while (i < line.size()) {
    while (i < line.size() && blank(line[i])) ++i;
    std::size_t j = i;
    while (j < line.size() && !blank(line[j])) ++j;
    if (j > i) out.push_back(line.substr(i, j - i));
    i = j;
  }
  return out;
}

// "FILE: line N: problem" (or "FILE: problem" for edits not from a file).
InputError edit_error(const Edits& edits, std::size_t line, const std::string& problem) {
  return InputError(edits.file, line ? "line " + std::to_string(line) + ": " + problem : problem);
}

}  // namespace

Edits parse_edits(const std::string& text, const std::string& file) {
  Edits e;
  e.file = file;
  std::size_t number = 0, pos = 0;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    std::string_view line(text.data() + pos, end - pos);
    pos = end + 1;
    ++number;
    line = line.substr(0, line.find('#'));
    const auto tok = tokens(line);
    if (tok.empty()) continue;
    auto fail = [&](const std::string& problem) { return edit_error(e, number, problem); };
    auto index = [&](std::string_view s) {
      std::uint64_t v = 0;
      const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
      if (r.ec != std::errc() || r.ptr != s.data() + s.size() || v > 0xfffffffeull)
        throw fail("'" + std::string(s) + "' is not an index (a non-negative integer)");
      return static_cast<std::uint32_t>(v);
    };
    auto coordinate = [&](std::string_view s) {
      double x = 0;
      if (!parse_decimal(s, x)) throw fail("'" + std::string(s) + "' is not a number");
      if (!std::isfinite(x)) throw fail("non-finite coordinate '" + std::string(s) + "'");
      return x;
    };
    Edit ed;
    ed.line = number;
    const std::string_view cmd = tok[0];
    std::size_t want = 0;
    if (cmd == "v") ed.kind = Edit::Kind::move_vertex, want = 5;
    else if (cmd == "a") ed.kind = Edit::Kind::add_vertex, want = 4;
    else if (cmd == "f") ed.kind = Edit::Kind::add_face, want = 4;
    else if (cmd == "r") ed.kind = Edit::Kind::remove_face, want = 2;
    else throw fail("unknown edit '" + std::string(cmd) + "' (expected v, a, f or r)");
    if (tok.size() != want)
      throw fail("'" + std::string(cmd) + "' takes " + std::to_string(want - 1) + " values, not " +
                 std::to_string(tok.size() - 1));
    switch (ed.kind) {
      case Edit::Kind::move_vertex:
        ed.index = index(tok[1]);
        for (int k = 0; k < 3; ++k) ed.point[k] = coordinate(tok[2 + k]);
        break;
      case Edit::Kind::add_vertex:
        for (int k = 0; k < 3; ++k) ed.point[k] = coordinate(tok[1 + k]);
        break;
      case Edit::Kind::add_face:
        for (int k = 0; k < 3; ++k) ed.corners[k] = index(tok[1 + k]);
        break;
      default:
        ed.index = index(tok[1]);
    }
    e.list.push_back(ed);
  }
  return e;
}

Edits read_edits(const std::string& path) { return parse_edits(read_text_file(path), path); }

Edits diff_meshes(const Mesh& old_mesh, const Mesh& new_mesh, const std::string& new_file) {
  if (new_mesh.points.size() != old_mesh.points.size())
    throw InputError(new_file, "has " + std::to_string(new_mesh.points.size()) + " vertices, the old mesh " +
                                   std::to_string(old_mesh.points.size()));
  if (new_mesh.triangles.size() != old_mesh.triangles.size())
    throw InputError(new_file, "has " + std::to_string(new_mesh.triangles.size()) + " triangles, the old mesh " +
                                   std::to_string(old_mesh.triangles.size()));
  Edits e;
  e.file = new_file;
  for (std::size_t i = 0; i < new_mesh.points.size(); ++i)
    if (new_mesh.points[i] != old_mesh.points[i]) {
      Edit ed;
      ed.kind = Edit::Kind::move_vertex;
      ed.index = static_cast<std::uint32_t>(i);
      ed.point = new_mesh.points[i];
      e.list.push_back(ed);
    }
  for (std::size_t f = 0; f < new_mesh.triangles.size(); ++f)
    if (new_mesh.triangles[f] != old_mesh.triangles[f]) {
      Edit ed;
      ed.kind = Edit::Kind::set_face;
      ed.index = static_cast<std::uint32_t>(f);
      ed.corners = new_mesh.triangles[f];
      e.list.push_back(ed);
    }
  return e;
}

void apply_in_place(Mesh& m, const Edits& edits) {
  // Undo log: every change is undone, in reverse, when an edit is refused.
  struct Undo {
    bool face;
    std::uint32_t index;
    Vec3 point;
    Tri corners;
  };
  std::vector<Undo> undo;
  const std::size_t np = m.points.size(), nt = m.triangles.size(), ns = m.source_face.size(), nfile = m.file_faces;
  try {
    if (m.source_face.size() != m.triangles.size()) m.source_face.resize(m.triangles.size(), 0);
    for (const Edit& ed : edits.list) {
      auto fail = [&](const std::string& problem) { return edit_error(edits, ed.line, problem); };
      auto check_vertex = [&](std::uint32_t i) {
        if (i >= m.points.size())
          throw fail("vertex " + std::to_string(i) + " does not exist (the mesh has " + std::to_string(m.points.size()) +
                     " vertices)");
      };
      auto check_face = [&](std::uint32_t f) {
        if (f >= m.triangles.size())
          throw fail("triangle " + std::to_string(f) + " does not exist (the mesh has " +
                     std::to_string(m.triangles.size()) + " triangles)");
      };
      auto check_corners = [&](const Tri& t) {
        for (std::uint32_t v : t) check_vertex(v);
        if (is_removed(t)) throw fail("a triangle needs corners that are not all one vertex");
      };
      auto set_face = [&](std::uint32_t f, const Tri& t) {
        if (f < nt) undo.push_back({true, f, {}, m.triangles[f]});
        m.triangles[f] = t;
      };
      for (double x : ed.point)
        if (!std::isfinite(x)) throw fail("non-finite coordinate");
      switch (ed.kind) {
        case Edit::Kind::move_vertex:
          check_vertex(ed.index);
          if (ed.index < np) undo.push_back({false, ed.index, m.points[ed.index], {}});
          m.points[ed.index] = ed.point;
          break;
        case Edit::Kind::add_vertex:
          if (m.points.size() >= 0xffffffffu) throw fail("too many vertices");
          m.points.push_back(ed.point);
          break;
        case Edit::Kind::add_face:
          check_corners(ed.corners);
          if (m.triangles.size() >= 0xffffffffu) throw fail("too many triangles");
          m.triangles.push_back(ed.corners);
          m.source_face.push_back(static_cast<std::uint32_t>(m.file_faces++));
          break;
        case Edit::Kind::remove_face: {
          check_face(ed.index);
          const Tri& t = m.triangles[ed.index];
          if (is_removed(t)) throw fail("triangle " + std::to_string(ed.index) + " is already removed");
          set_face(ed.index, {t[0], t[0], t[0]});
          break;
        }
        case Edit::Kind::set_face:
          check_face(ed.index);
          for (std::uint32_t v : ed.corners) check_vertex(v);
          set_face(ed.index, ed.corners);
          break;
      }
    }
  } catch (...) {
    for (auto u = undo.rbegin(); u != undo.rend(); ++u) {
      if (u->face) m.triangles[u->index] = u->corners;
      else m.points[u->index] = u->point;
    }
    m.points.resize(np);
    m.triangles.resize(nt);
    m.source_face.resize(ns);
    m.file_faces = nfile;
    throw;
  }
}

Mesh apply(const Mesh& mesh, const Edits& edits) {
  Mesh m = mesh;
  apply_in_place(m, edits);
  return m;
}

}  // namespace tetratree
