// Shared by the libFuzzer harnesses (fuzz/*_fuzz.cpp): the readers take a
// path, so each input is written to one scratch file per process and
// extension; a reader may throw InputError (the input is bad: fine) and
// nothing else (any other exception, a crash, a sanitizer report or a hang is
// a bug the harness reports by aborting).
#pragma once
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <string>

#include "tetratree/error.h"

namespace tetratree::fuzz {

inline std::string scratch_file(const std::uint8_t* data, std::size_t size, const std::string& ext) {
  const char* dir = std::getenv("TMPDIR");
  const std::string path = std::string(dir && *dir ? dir : "/tmp") + "/tetratree-fuzz-" +
                           std::to_string(::getpid()) + ext;
  std::ofstream(path, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(data),
                                                                 static_cast<std::streamsize>(size));
  return path;
}

[[noreturn]] inline void fail(const std::string& what) {
  std::fprintf(stderr, "tetratree fuzz: %s\n", what.c_str());
  std::abort();
}

// Runs `read` on the bytes as a file with extension `ext`: InputError is an
// accepted answer, any other exception aborts.
template <typename Read>
void read_or_reject(const std::uint8_t* data, std::size_t size, const std::string& ext, Read read) {
  const std::string path = scratch_file(data, size, ext);
  try {
    read(path);
  } catch (const InputError&) {
  } catch (const std::exception& e) {
    fail(std::string("reader threw something other than InputError: ") + e.what());
  }
}

}  // namespace tetratree::fuzz
