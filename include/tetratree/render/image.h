// An RGB picture and its PNG file (libpng, behind this header).
//
// PNG output is byte-for-byte deterministic: fixed zlib level 9, fixed
// filters, no time or text chunks, one row order. The same Image gives the
// same file on every run.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace tetratree {

using Rgb = std::array<std::uint8_t, 3>;

struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  // row-major, top row first, 3 bytes per pixel

  Image() = default;
  Image(int w, int h, Rgb fill);
  Rgb at(int x, int y) const;
  void set(int x, int y, Rgb c);
};

// Side by side, `left` then `right`, top-aligned, the gap filled with `fill`.
Image beside(const Image& left, const Image& right, Rgb fill);

// Writes an 8-bit RGB PNG atomically (AtomicFile: nothing half-written).
// Throws OutputError on failure.
void write_png(const std::string& path, const Image& image);
// Reads an 8-bit RGB PNG (what write_png writes). Throws InputError otherwise.
Image read_png(const std::string& path);

}  // namespace tetratree
