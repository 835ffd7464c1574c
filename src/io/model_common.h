// Pieces shared by the model formats (.ttx, .ttb, .ply): private to src/io.
#pragma once
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "tetratree/model/model.h"

namespace tetratree {

// A token of a file made safe to quote in a one-line message: at most 32
// characters, anything unprintable shown as '?', in quotes.
std::string shown_token(std::string_view token);
// Decimal digits only, no sign, at most 20 of them, no overflow.
bool parse_uint(std::string_view s, std::uint64_t& out);
bool parse_hex64(std::string_view s, std::uint64_t& out);  // exactly 16 hex digits
// Whether r is a finite double; if so, sets d to it.
bool exact_double(const Rational& r, double& d);
// The whole content of a regular, non-empty input file (InputError otherwise).
std::string read_model_file(const std::string& path);
// UsageError unless the model has exact coordinates for every vertex.
void require_exact_points(const Model& model, const std::string& format);

// A tree as a model file describes it, checked and built on demand.
struct TreeRecord {
  RootKind roots = RootKind::cube;
  Vec3 apex{0, 0, 0};
  int depth = 0;                // > 0: uniform
  std::vector<NodeKey> leaves;  // adaptive: its leaves
  Tree build(const std::string& file) const;  // InputError if inconsistent
};

}  // namespace tetratree
