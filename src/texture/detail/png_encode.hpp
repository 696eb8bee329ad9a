// texture/detail: the PNG writer. libspng filters and deflates on one thread in one stream, so
// the library writes the PNG container itself and hands zlib fixed strips of rows, deflated in
// parallel (pigz's scheme): each strip is its own deflate stream primed with the 32 KiB before
// it, ends on a byte boundary (sync flush), and is one IDAT chunk. The strips depend only on the
// image's size, so the file is the same at any thread count.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "wrinkle/texture/image.hpp"

namespace wrinkle::detail {

/// The encoder's choices. The defaults are the measured choice (bench_io `BM_Png*`, README "Textures").
struct PngEncoding {
  int level = 4;    ///< zlib level, 1 … 9
  int filters = 6;  ///< the row filters tried, bits 1 << type (0 none, 1 sub, 2 up, 3 average,
                    ///< 4 Paeth): each row takes the one with the least sum of |signed byte|
  int strip_bytes = 256 << 10;  ///< filtered bytes per strip (whole rows, at least one)
  int threads = 0;              ///< 0: thread_count()
};

/// The PNG file of `img` with 8 or 16 bits per sample: round(clamp(x, 0, 1) · (2^bits − 1)), rows
/// top to bottom. `name` names the image in errors.
std::vector<unsigned char> encode_png(const texture::Image& img, int bits, const std::string& name,
                                      const PngEncoding& how = {});
/// The same from RGBA8 bytes, row 0 the bottom row (a render's Rgba8Image): the bytes as they are.
std::vector<unsigned char> encode_png_rgba8(std::span<const std::uint8_t> rgba, int width,
                                            int height, const std::string& name,
                                            const PngEncoding& how = {});
/// PNG row y (top first, width × channels samples of bits / 8 bytes, big-endian) into `out`;
/// called from several threads at once.
using PngRow = std::function<void(std::size_t y, unsigned char* out)>;
/// The PNG of any rows: the encoder both of the above use.
std::vector<unsigned char> encode_png_rows(int width, int height, int channels, int bits,
                                           const std::string& name, const PngEncoding& how,
                                           const PngRow& row);

}  // namespace wrinkle::detail
