// Typed errors of the library. The CLI maps each to one line on stderr and a
// non-zero exit status (see src/cli/main.cpp); the library never exits.
#pragma once
#include <stdexcept>
#include <string>

namespace tetratree {

// Base of every error the library throws on bad input or bad usage.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A file could not be read or parsed. what() is "FILE: problem".
class InputError : public Error {
 public:
  InputError(const std::string& file, const std::string& problem)
      : Error(file + ": " + problem) {}
};

// An output file could not be written. what() is "FILE: problem".
class OutputError : public Error {
 public:
  OutputError(const std::string& file, const std::string& problem)
      : Error(file + ": " + problem) {}
};

// Invalid options (depth out of range, bad apex string...).
class UsageError : public Error {
 public:
  using Error::Error;
};

// An internal invariant failed: a bug, never the user's input.
class InternalError : public Error {
 public:
  using Error::Error;
};

// Always-on check for internal invariants (STYLE 7): never compiled out.
#define TETRATREE_CHECK(cond, msg)                                              \
  do {                                                                          \
    if (!(cond)) throw ::tetratree::InternalError(std::string("internal: ") + (msg)); \
  } while (0)

}  // namespace tetratree
