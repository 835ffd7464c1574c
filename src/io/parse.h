// Shared pieces of the mesh readers and writers (private to src/io): getting
// an input file's bytes with its header checked first, lines and tokens,
// numbers, the polygon soup every parser produces and its check and fanning
// into a Mesh, and the number formatting of the text writers.
#pragma once
#include "tetratree/io/output.h"  // lower_extension
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "tetratree/mesh/mesh.h"

namespace tetratree::io_detail {

constexpr std::uint64_t kMaxIndex = std::numeric_limits<std::uint32_t>::max();

inline std::string str(std::uint64_t n) { return std::to_string(n); }

// A token of the file, made safe to quote in a one-line message: at most 32
// characters, anything unprintable (binary garbage, NUL) shown as '?'.
std::string shown(std::string_view token);
std::string printable(std::string_view token);  // the same without the quotes
std::string shown(double v);

// Missing, inaccessible, a directory: throws InputError naming the file.
void check_input_path(const std::string& path);

// An input file, opened and sized before anything is read, so that a reader
// can check its header against the file's size before reading the rest or
// reserving anything (a sparse 2 GB file or a header announcing 4e9 vertices
// fails at once). Throws InputError naming the file: missing, unreadable, a
// directory, empty, read error.
class InputFile {
 public:
  explicit InputFile(const std::string& path);
  ~InputFile();
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;

  const std::string& path() const { return path_; }
  std::uint64_t size() const { return size_; }
  // The first min(n, size) bytes (read once, kept).
  std::string_view head(std::size_t n = 1 << 16);
  // The whole file, read at once (a UTF-8 byte order mark is kept).
  std::string_view all();
  // Head only: whether it is the whole file.
  bool head_is_all() const { return head_.size() == size_; }

 private:
  void read_to(std::size_t n);
  std::string path_;
  int fd_ = -1;
  std::uint64_t size_ = 0;
  std::string head_;  // grows to the whole file in all()
};

// Text files never hold a NUL byte: a text reader calls this on the head so
// that binary garbage (or a sparse file of zeros) fails before the rest is read.
void check_text_head(std::string_view head, const std::string& path, const char* format);

// Drops a UTF-8 byte order mark (editors on Windows may start a text file with one).
std::string_view without_bom(std::string_view text);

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
  std::size_t offset() const { return pos_ < text_.size() ? pos_ : text_.size(); }  // just after it
  bool at_end() const { return pos_ >= text_.size(); }

 private:
  std::string_view text_;
  char comment_;
  std::size_t pos_ = 0, number_ = 0;
};

// ' ', '\t', '\r', '\n', '\v', '\f' (a table: the tokenizer is the readers' hot loop).
struct BlankTable {
  bool blank[256] = {};
  constexpr BlankTable() : blank() {
    for (unsigned char c : {' ', '\t', '\r', '\n', '\v', '\f'}) blank[c] = true;
  }
};
inline constexpr BlankTable kBlanks{};
inline bool is_blank(char c) { return kBlanks.blank[static_cast<unsigned char>(c)]; }

// Splits at blanks into `out` (cleared first).
void split(std::string_view s, std::vector<std::string_view>& out);

// Decimal to double, correctly rounded and locale-independent (std::from_chars).
// "nan" and "inf" are accepted here (the mesh check reports them with the
// vertex), a value beyond the double range becomes +-inf and one below it +-0,
// as strtod does. A leading '+' is accepted.
bool parse_double(std::string_view s, double& out);
bool parse_int(std::string_view s, std::int64_t& out);

// The polygon soup every parser produces.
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
Mesh soup_to_mesh(Soup&& soup, const std::string& path, bool allow_no_faces = false);

// Writers. Geometry given to a writer must read back: finite coordinates,
// indices into `points`; anything else is a bug of the caller (InternalError).
void check_geometry(const std::vector<Vec3>& points, const std::vector<Tri>& triangles, const char* who);
// 17 significant digits: every double reads back exactly; locale-independent.
void append_double(std::string& out, double v);
void append_uint(std::string& out, std::uint64_t v);
void append_int(std::string& out, std::int64_t v);

}  // namespace tetratree::io_detail
