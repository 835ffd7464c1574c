// Shared by the libFuzzer harnesses (fuzz/*_fuzz.cpp): the readers take a
// path, so each input is written to one scratch file per process and
// extension; a reader may throw InputError (the input is bad: fine) and
// nothing else (any other exception, a crash, a sanitizer report or a hang is
// a bug the harness reports by aborting).
#pragma once
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <set>
#include <string>

#include "tetratree/error.h"
#include "tetratree/io/mesh_io.h"

namespace tetratree::fuzz {

// The process's scratch files, removed when it exits (a crash leaves them:
// libFuzzer saves the input that did it anyway).
struct ScratchFiles {
  std::set<std::string> paths;
  ~ScratchFiles() {
    for (const auto& p : paths) std::remove(p.c_str());
  }
};

inline std::string scratch_file(const std::uint8_t* data, std::size_t size, const std::string& ext) {
  static ScratchFiles files;
  const char* dir = std::getenv("TMPDIR");
  const std::string path = std::string(dir && *dir ? dir : "/tmp") + "/tetratree-fuzz-" +
                           std::to_string(::getpid()) + ext;
  files.paths.insert(path);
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

// The mesh readers' harness: read_mesh on a file of extension `ext` either
// throws InputError or returns what it promises: finite coordinates, indices
// in range, at least one triangle.
inline void read_mesh_or_reject(const std::uint8_t* data, std::size_t size, const std::string& ext) {
  read_or_reject(data, size, ext, [](const std::string& path) {
    const Mesh m = read_mesh(path);
    if (m.triangles.empty()) fail("a mesh without triangles");
    for (const auto& p : m.points)
      for (double c : p)
        if (!std::isfinite(c)) fail("a non-finite coordinate");
    for (const auto& t : m.triangles)
      for (auto v : t)
        if (v >= m.points.size()) fail("an index out of range");
  });
}

}  // namespace tetratree::fuzz
