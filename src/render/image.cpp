#include "tetratree/render/image.h"

#include <png.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>

#include "tetratree/error.h"
#include "tetratree/io/mesh_io.h"

namespace tetratree {

Image::Image(int w, int h, Rgb fill) : width(w), height(h), rgb(static_cast<std::size_t>(w) * h * 3) {
  for (std::size_t i = 0; i < rgb.size(); i += 3) std::memcpy(&rgb[i], fill.data(), 3);
}

Rgb Image::at(int x, int y) const {
  const std::size_t i = (static_cast<std::size_t>(y) * width + x) * 3;
  return {rgb[i], rgb[i + 1], rgb[i + 2]};
}

void Image::set(int x, int y, Rgb c) {
  const std::size_t i = (static_cast<std::size_t>(y) * width + x) * 3;
  std::memcpy(&rgb[i], c.data(), 3);
}

Image beside(const Image& left, const Image& right, Rgb fill) {
  Image out(left.width + right.width, std::max(left.height, right.height), fill);
  for (int y = 0; y < left.height; ++y)
    std::memcpy(&out.rgb[static_cast<std::size_t>(y) * out.width * 3], &left.rgb[static_cast<std::size_t>(y) * left.width * 3],
                static_cast<std::size_t>(left.width) * 3);
  for (int y = 0; y < right.height; ++y)
    std::memcpy(&out.rgb[(static_cast<std::size_t>(y) * out.width + left.width) * 3],
                &right.rgb[static_cast<std::size_t>(y) * right.width * 3], static_cast<std::size_t>(right.width) * 3);
  return out;
}

namespace {

// libpng reports errors through longjmp by default; an error callback that
// throws is not allowed either (C frames), so errors are recorded and
// png_error's longjmp brings us back to the setjmp below.
void on_png_warning(png_structp, png_const_charp) {}

struct FileCloser {
  void operator()(std::FILE* f) const {
    if (f) std::fclose(f);
  }
};

}  // namespace

void write_png(const std::string& path, const Image& image) {
  TETRATREE_CHECK(image.width > 0 && image.height > 0 &&
                      image.rgb.size() == static_cast<std::size_t>(image.width) * image.height * 3,
                  "write_png: bad image");
  AtomicFile file(path);
  std::FILE* f = std::fopen(file.temp_path().c_str(), "wb");
  if (!f) throw OutputError(path, std::string("cannot create file (") + std::strerror(errno) + ")");
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, on_png_warning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) {
    png_destroy_write_struct(&png, &info);
    std::fclose(f);
    throw OutputError(path, "out of memory in libpng");
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    std::fclose(f);
    throw OutputError(path, "write failed (libpng)");
  }
  png_init_io(png, f);
  // Fixed choices, so that the bytes depend on the pixels only.
  png_set_compression_level(png, 9);
  png_set_compression_mem_level(png, 9);
  png_set_compression_strategy(png, 0);  // Z_DEFAULT_STRATEGY
  png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_ALL_FILTERS);
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.width), static_cast<png_uint_32>(image.height), 8,
               PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_BASE, PNG_FILTER_TYPE_BASE);
  png_write_info(png, info);
  for (int y = 0; y < image.height; ++y)
    png_write_row(png, image.rgb.data() + static_cast<std::size_t>(y) * image.width * 3);
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  const bool ok = std::fflush(f) == 0;
  const int err = errno;
  if (std::fclose(f) != 0 || !ok) throw OutputError(path, std::string("write failed (") + std::strerror(err) + ")");
  file.commit();
}

Image read_png(const std::string& path) {
  if (std::filesystem::is_directory(path)) throw InputError(path, "is a directory");
  std::unique_ptr<std::FILE, FileCloser> f(std::fopen(path.c_str(), "rb"));
  if (!f) throw InputError(path, "cannot open file");
  png_byte sig[8];
  if (std::fread(sig, 1, 8, f.get()) != 8 || png_sig_cmp(sig, 0, 8) != 0) throw InputError(path, "not a PNG file");
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, on_png_warning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw InputError(path, "out of memory in libpng");
  }
  Image image;
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw InputError(path, "corrupt PNG");
  }
  png_init_io(png, f.get());
  png_set_sig_bytes(png, 8);
  png_read_info(png, info);
  const bool rgb8 = png_get_bit_depth(png, info) == 8 && png_get_color_type(png, info) == PNG_COLOR_TYPE_RGB &&
                    png_get_interlace_type(png, info) == PNG_INTERLACE_NONE;
  if (!rgb8) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw InputError(path, "not an 8-bit RGB PNG");
  }
  image.width = static_cast<int>(png_get_image_width(png, info));
  image.height = static_cast<int>(png_get_image_height(png, info));
  image.rgb.resize(static_cast<std::size_t>(image.width) * image.height * 3);
  for (int y = 0; y < image.height; ++y)
    png_read_row(png, image.rgb.data() + static_cast<std::size_t>(y) * image.width * 3, nullptr);
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  return image;
}

}  // namespace tetratree
