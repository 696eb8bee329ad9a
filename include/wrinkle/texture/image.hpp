// wrinkle/texture/image.hpp — images in memory and on disk (PNG, EXR).
//
// An Image holds width × height texels of 1 to 4 float channels. Row 0 is the *bottom* row
// of the image as displayed, so texel (x, y) sits at texture coordinates ((x + ½)/w, (y + ½)/h)
// with t = 0 at the bottom, as in OpenGL (docs/MATH.md §5); the PNG and EXR readers and writers flip
// rows accordingly. Values are stored as read: 8- and 16-bit PNG samples map to k/255 and
// k/65535 (no color-space conversion: see srgb_to_linear), EXR half/float to float.
//
// Reading refuses, with an ImageError naming the file: unknown formats, truncated or corrupt
// files, images over 16384 texels a side, over 1 GiB decoded or over the memory budget
// (core/limits.hpp; estimated before decoding). Writing goes through a
// temporary file and a rename, so a failed write leaves no damaged file.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "wrinkle/core/error.hpp"
#include "wrinkle/core/types.hpp"

namespace wrinkle {
inline namespace texture {

class ImageError : public Error {
 public:
  using Error::Error;
};

inline constexpr int kMaxImageSide = 16384;
inline constexpr std::size_t kMaxImageBytes = std::size_t{1} << 30;

class Image {
 public:
  Image() = default;
  /// A zero image; throws ImageError for sizes outside 1 … 16384 or channels outside 1 … 4.
  Image(int width, int height, int channels);

  int width() const { return width_; }
  int height() const { return height_; }
  int channels() const { return channels_; }
  bool empty() const { return data_.empty(); }

  float& at(int x, int y, int c) { return data_[index(x, y, c)]; }
  float at(int x, int y, int c) const { return data_[index(x, y, c)]; }
  /// Channels 0..3 of texel (x, y); missing channels read as (0, 0, 0, 1).
  Eigen::Vector4d texel(int x, int y) const;
  float* data() { return data_.data(); }
  const float* data() const { return data_.data(); }

 private:
  std::size_t index(int x, int y, int c) const {
    return (static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) +
            static_cast<std::size_t>(x)) *
               static_cast<std::size_t>(channels_) +
           static_cast<std::size_t>(c);
  }
  int width_ = 0, height_ = 0, channels_ = 0;
  std::vector<float> data_;
};

/// How a file stored its samples.
struct ImageInfo {
  int bits = 0;  ///< 8 or 16 (PNG), 16 (EXR half) or 32 (EXR float)
  int file_channels = 0;
};

/// Reads a PNG or EXR image (by extension).
Image read_image(const std::string& path, ImageInfo* info = nullptr);
/// Decodes a PNG held in memory (an image embedded in a glTF file); `name` names it in errors.
Image decode_png(std::span<const unsigned char> bytes, const std::string& name,
                 ImageInfo* info = nullptr);

/// Writes a PNG with 8 or 16 bits per sample: round(clamp(x, 0, 1) · (2^bits − 1)).
void write_png(const std::string& path, const Image& image, int bits = 8);
/// Writes RGBA8 bytes (4 · width · height, row 0 the bottom row: a render's Rgba8Image) as an
/// 8-bit RGBA PNG, byte for byte, without a detour through floats.
void write_png(const std::string& path, std::span<const std::uint8_t> rgba8, int width, int height);
/// The PNG file write_png would write, in memory (a glTF's embedded image); errors name `name`.
std::vector<unsigned char> encode_png(const Image& image, int bits, const std::string& name);
/// Writes an EXR with 32-bit float channels (R, G, B, A, or Y for one channel): exact.
void write_exr(const std::string& path, const Image& image);
/// write_png or write_exr by extension.
void write_image(const std::string& path, const Image& image);

/// The sRGB transfer functions (IEC 61966-2-1), per value.
double srgb_to_linear(double encoded);
double linear_to_srgb(double linear);
/// Converts channels 0–2 of every texel (alpha stays linear).
Image srgb_to_linear(const Image& encoded);
Image linear_to_srgb(const Image& linear);

}  // namespace texture
}  // namespace wrinkle
