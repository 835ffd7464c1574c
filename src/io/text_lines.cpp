#include "tetratree/io/text_lines.h"

#include <filesystem>
#include <fstream>
#include <iostream>

#include "tetratree/error.h"

namespace tetratree {

void for_each_data_line(std::istream& in, const std::string& name, const DataLineFn& f) {
  std::string line;
  std::size_t no = 0;
  while (std::getline(in, line)) {
    ++no;
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    if (line.find_first_not_of(" \t\r,") == std::string::npos) continue;
    try {
      f(line, no);
    } catch (const UsageError& e) {
      throw InputError(name, "line " + std::to_string(no) + ": " + e.what());
    }
  }
}

std::ifstream open_text_file(const std::string& path) {
  if (std::filesystem::is_directory(path)) throw InputError(path, "is a directory");
  std::ifstream in(path);
  if (!in) throw InputError(path, "cannot open file");
  return in;
}

void for_each_data_line(const std::string& path, const DataLineFn& f) {
  if (path.empty()) return for_each_data_line(std::cin, "<stdin>", f);
  std::ifstream in = open_text_file(path);
  for_each_data_line(in, path, f);
}

}  // namespace tetratree
