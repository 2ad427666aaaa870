#include "lsmap/render/png.h"

#include <png.h>

#include <csetjmp>
#include <string>

#include "lsmap/core/error.h"

namespace lsmap {

namespace {

struct Sink {
  std::vector<unsigned char>* bytes;
  bool failed;
};

void write_bytes(png_structp png, png_bytep data, png_size_t length) {
  auto* sink = static_cast<Sink*>(png_get_io_ptr(png));
  try {
    sink->bytes->insert(sink->bytes->end(), data, data + length);
  } catch (...) {
    sink->failed = true;
    png_error(png, "out of memory");
  }
}

void flush_bytes(png_structp) {}

// The libpng calls. Only trivially destructible locals live in this frame, so
// that a longjmp out of libpng skips no destructor. Returns false on failure.
bool encode(const unsigned char* pixels, png_uint_32 width, png_uint_32 height, Sink* sink) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  if (png == nullptr) return false;
  png_infop info = png_create_info_struct(png);
  if (info == nullptr) {
    png_destroy_write_struct(&png, nullptr);
    return false;
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_set_write_fn(png, sink, write_bytes, flush_bytes);
  png_set_compression_level(png, 6);
  png_set_IHDR(png, info, width, height, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (png_uint_32 y = 0; y < height; ++y) {
    png_write_row(png, pixels + static_cast<size_t>(y) * width * 3);
  }
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}

}  // namespace

std::vector<unsigned char> encode_png(const Image& image) {
  if (image.empty()) {
    throw UsageError("encode_png: the image is empty (" + std::to_string(image.width()) + "x" +
                     std::to_string(image.height()) + ")");
  }
  std::vector<unsigned char> bytes;
  bytes.reserve(image.data().size() / 4 + 1024);
  Sink sink{&bytes, false};
  if (!encode(image.data().data(), static_cast<png_uint_32>(image.width()),
              static_cast<png_uint_32>(image.height()), &sink)) {
    throw NumericalError(std::string("encode_png: libpng failed") +
                         (sink.failed ? " (out of memory)" : ""));
  }
  return bytes;
}

}  // namespace lsmap
