// Line-oriented text inputs (point lists, ray lists, deformation files):
// '#' starts a comment; blank lines (spaces, tabs, commas only) are skipped.
#pragma once
#include <cstddef>
#include <fstream>
#include <functional>
#include <istream>
#include <string>

namespace tetratree {

// f(line, N) for every data line (N counts from 1, blank lines included). A
// UsageError thrown by f becomes InputError(name, "line N: " + its message).
using DataLineFn = std::function<void(const std::string& line, std::size_t number)>;
void for_each_data_line(std::istream& in, const std::string& name, const DataLineFn& f);
// The same for a file (open_text_file), or standard input ("<stdin>") when
// `path` is empty.
void for_each_data_line(const std::string& path, const DataLineFn& f);
// A text file opened for reading. Throws InputError(path, ...) for a
// directory or a file that cannot be opened.
std::ifstream open_text_file(const std::string& path);

}  // namespace tetratree
