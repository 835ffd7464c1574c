// PLY reading and writing (see ply.h).
#include "tetratree/io/ply.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "parse.h"
#include "tetratree/error.h"
#include "tetratree/io/output.h"

namespace tetratree {
namespace {
using namespace io_detail;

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

// Parses the header at the start of `data`. Returns false if `data_is_partial`
// (only the file's complete head lines) and it ends before 'end_header'.
bool parse_ply_header(std::string_view data, const std::string& path, bool data_is_partial, PlyHeader& h) {
  LineCursor lines(data, '\0');
  std::string_view line;
  std::vector<std::string_view> tok;
  if (!lines.next(line) || (split(line, tok), tok.size() != 1 || tok[0] != "ply"))
    throw InputError(path, "not a PLY file (the first line is not 'ply')");
  bool have_format = false;
  for (;;) {
    if (!lines.next(line)) {
      if (data_is_partial) return false;
      throw InputError(path, "truncated PLY header (no 'end_header' line)");
    }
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
      if (h.elements.back().find(p.name) >= 0) throw bad("property " + shown(p.name) + " appears twice");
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
  return true;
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
    if (slot && *slot) throw InputError(path, "PLY file has two " + shown(e.name) + " elements");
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
    if (e.properties.empty()) continue;  // its items hold no bytes (and a huge count must not spin)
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
              throw InputError(path, "truncated file: the data ends in " + printable(e.name) + " " + str(item) + " of " +
                                         str(e.count));
            case PlyValues::Status::bad: break;
          }
          throw InputError(path, "line " + str(values.line()) + ": bad value " + shown(values.token()) +
                                     " for property " + shown(prop.name) + " of " + printable(e.name) + " " + str(item));
        };
        if (prop.is_list) {
          const double n = get(prop.count_type);
          if (n < 0)
            throw InputError(path, "negative list length for property " + shown(prop.name) + " of " + printable(e.name) + " " +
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
      throw fail("unexpected vertex property " + shown(p.name));
    const PlyType expected = p.name == "support_kind" ? PlyType::uint8 : PlyType::uint32;
    if (p.is_list || p.type != expected)
      throw fail("vertex property " + shown(p.name) + " must be " + (p.name == "support_kind" ? "uchar" : "uint"));
  }
  const auto& fp = h.elements[1].properties;
  if (fp.empty() || !fp[0].is_list || (fp[0].name != "vertex_indices" && fp[0].name != "vertex_index") ||
      fp[0].count_type != PlyType::uint8 || fp[0].type != PlyType::uint32)
    throw fail("the first face property must be 'list uchar uint vertex_indices'");
  for (std::size_t i = 1; i < fp.size(); ++i) {
    const PlyProperty& p = fp[i];
    const bool colour = p.name == "red" || p.name == "green" || p.name == "blue";
    if (p.name != "node" && p.name != "source" && p.name != "case" && p.name != "layer" && !colour)
      throw fail("unexpected face property " + shown(p.name));
    const bool is_int = p.name == "case" || p.name == "layer";
    const PlyType expected = colour ? PlyType::uint8 : is_int ? PlyType::int32 : PlyType::uint32;
    if (p.is_list || p.type != expected)
      throw fail("face property " + shown(p.name) + " must be " + (colour ? "uchar" : is_int ? "int" : "uint"));
  }
  const int colours = (h.elements[1].find("red") >= 0) + (h.elements[1].find("green") >= 0) + (h.elements[1].find("blue") >= 0);
  if (colours != 0 && colours != 3) throw fail("face colours need all of red, green and blue");
}

// Little-endian bytes whatever the host's order.
// Stores the low `Bytes` bytes of `bits` at p, little-endian; returns p + Bytes.
template <int Bytes>
char* store_le(char* p, std::uint64_t bits) {
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
  std::memcpy(p, &bits, Bytes);
#else
  for (int i = 0; i < Bytes; ++i) p[i] = static_cast<char>((bits >> (8 * i)) & 0xff);
#endif
  return p + Bytes;
}

char* store_double(char* p, double v) {
  std::uint64_t bits;
  std::memcpy(&bits, &v, sizeof bits);
  return store_le<8>(p, bits);
}

// The fewest bytes the body of `h` can take: per item, at least a digit and a
// blank per property (ASCII; the last blank may be missing) or the size of
// each property (binary; a list at least its count).
std::uint64_t ply_min_body_bytes(const PlyHeader& h) {
  std::uint64_t total = 0;
  for (const PlyElement& e : h.elements) {
    std::uint64_t item = 0;
    for (const PlyProperty& prop : e.properties)
      item += h.format == PlyFormat::ascii ? 2 : ply_size(prop.is_list ? prop.count_type : prop.type);
    if (item > 0 && e.count > (std::numeric_limits<std::uint64_t>::max() - total) / item)
      return std::numeric_limits<std::uint64_t>::max();
    total += item * e.count;
  }
  return h.format == PlyFormat::ascii && total > 0 ? total - 1 : total;
}

// The header, read from the file's head (or the whole file if the header is
// longer). In a file larger than its head, the body the header announces
// must fit in the file before the rest is read (a smaller file is read at
// once and the body's reader gives its precise message).
PlyHeader read_ply_header(InputFile& file) {
  PlyHeader h;
  std::string_view head = file.head();
  const bool partial = !file.head_is_all();
  if (partial) head = head.substr(0, head.rfind('\n') + 1);
  if (!parse_ply_header(head, file.path(), partial, h)) {
    h = PlyHeader{};
    parse_ply_header(file.all(), file.path(), false, h);
  }
  const std::uint64_t need = ply_min_body_bytes(h), have = file.size() - h.body_offset;
  if (partial && have < need) {
    std::string counts;
    for (const PlyElement& e : h.elements)
      counts += (counts.empty() ? "" : ", ") + str(e.count) + " " + printable(e.name);
    throw InputError(file.path(), "truncated file: the header announces " + counts + ", which take at least " +
                                      str(need) + " bytes, but only " + str(have) + " bytes follow it");
  }
  return h;
}

}  // namespace

Mesh read_ply(const std::string& path) {
  InputFile file(path);
  const PlyHeader header = read_ply_header(file);
  return soup_to_mesh(std::move(read_ply_body(header, file.all(), path, {}).soup), path);
}

PlyModel read_ply_model(const std::string& path) {
  InputFile file(path);
  PlyHeader header = read_ply_header(file);
  check_tetratree_ply(header, path);
  PlyContent content = read_ply_body(header, file.all(), path, {"node", "source", "case", "red", "green", "blue", "layer"},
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
  for (std::size_t f = 0; f < content.face_scalars[3].size(); ++f)
    model.faces.color.push_back({static_cast<std::uint8_t>(content.face_scalars[3][f]),
                                 static_cast<std::uint8_t>(content.face_scalars[4][f]),
                                 static_cast<std::uint8_t>(content.face_scalars[5][f])});
  for (double v : content.face_scalars[6]) model.faces.layer.push_back(static_cast<std::int32_t>(v));
  for (double v : content.vertex_scalars[0]) model.vertices.support_kind.push_back(static_cast<std::uint8_t>(v));
  for (double v : content.vertex_scalars[1]) model.vertices.support_a.push_back(static_cast<std::uint32_t>(v));
  for (double v : content.vertex_scalars[2]) model.vertices.support_b.push_back(static_cast<std::uint32_t>(v));
  model.comments = std::move(header.comments);
  return model;
}

std::string ply_bytes(const std::vector<Vec3>& points, const std::vector<Tri>& triangles, const FaceProperties& faces,
                      const std::vector<std::string>& comments, bool binary, const VertexProperties& vertices) {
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
  TETRATREE_CHECK(faces.color.empty() || faces.color.size() == nt, "write_ply: color needs one value per triangle");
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
  if (!faces.color.empty()) out += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  if (!faces.layer.empty()) out += "property int layer\n";
  out += "end_header\n";

  if (binary) {
    // Fixed-size records: the body's size is known, written in place.
    const std::size_t vertex_bytes = 24 + (vertices.support_kind.empty() ? 0 : 1) +
                                     (vertices.support_a.empty() ? 0 : 4) + (vertices.support_b.empty() ? 0 : 4);
    const std::size_t face_bytes = 13 + (faces.node.empty() ? 0 : 4) + (faces.source.empty() ? 0 : 4) +
                                   (faces.kase.empty() ? 0 : 4) + (faces.color.empty() ? 0 : 3) +
                                   (faces.layer.empty() ? 0 : 4);
    const std::size_t header = out.size();
    out.resize(header + vertex_bytes * np + face_bytes * nt);
    char* p = &out[header];
    for (std::size_t i = 0; i < np; ++i) {
      for (double c : points[i]) p = store_double(p, c);
      if (!vertices.support_kind.empty()) p = store_le<1>(p, vertices.support_kind[i]);
      if (!vertices.support_a.empty()) p = store_le<4>(p, vertices.support_a[i]);
      if (!vertices.support_b.empty()) p = store_le<4>(p, vertices.support_b[i]);
    }
    for (std::size_t t = 0; t < nt; ++t) {
      p = store_le<1>(p, 3);
      for (std::uint32_t v : triangles[t]) p = store_le<4>(p, v);
      if (!faces.node.empty()) p = store_le<4>(p, faces.node[t]);
      if (!faces.source.empty()) p = store_le<4>(p, faces.source[t]);
      if (!faces.kase.empty()) p = store_le<4>(p, static_cast<std::uint32_t>(faces.kase[t]));
      if (!faces.color.empty())
        for (std::uint8_t c : faces.color[t]) p = store_le<1>(p, c);
      if (!faces.layer.empty()) p = store_le<4>(p, static_cast<std::uint32_t>(faces.layer[t]));
    }
    TETRATREE_CHECK(p == out.data() + out.size(), "write_ply: record sizes");
  } else {
    for (std::size_t i = 0; i < np; ++i) {
      for (int k = 0; k < 3; ++k) {
        if (k) out += ' ';
        append_double(out, points[i][k]);
      }
      if (!vertices.support_kind.empty()) out += ' ', append_uint(out, vertices.support_kind[i]);
      if (!vertices.support_a.empty()) out += ' ', append_uint(out, vertices.support_a[i]);
      if (!vertices.support_b.empty()) out += ' ', append_uint(out, vertices.support_b[i]);
      out += '\n';
    }
    for (std::size_t t = 0; t < nt; ++t) {
      out += '3';
      for (std::uint32_t v : triangles[t]) out += ' ', append_uint(out, v);
      if (!faces.node.empty()) out += ' ', append_uint(out, faces.node[t]);
      if (!faces.source.empty()) out += ' ', append_uint(out, faces.source[t]);
      if (!faces.kase.empty()) out += ' ', append_int(out, faces.kase[t]);
      if (!faces.color.empty())
        for (std::uint8_t c : faces.color[t]) out += ' ', append_int(out, static_cast<unsigned>(c));
      if (!faces.layer.empty()) out += ' ', append_int(out, faces.layer[t]);
      out += '\n';
    }
  }
  return out;
}

void write_ply(const std::string& path, const std::vector<Vec3>& points, const std::vector<Tri>& triangles,
               const FaceProperties& faces, const std::vector<std::string>& comments, bool binary,
               const VertexProperties& vertices) {
  write_text_file(path, ply_bytes(points, triangles, faces, comments, binary, vertices));
}

}  // namespace tetratree
