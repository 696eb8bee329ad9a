// Images: PNG through libspng, EXR through OpenEXR (both stay inside src/).
#include "wrinkle/texture/image.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <memory>

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>
#include <spng.h>

#include "../core/detail/atomic_write.hpp"
#include "../core/detail/memory.hpp"
#include "../core/detail/path.hpp"
#include "detail/png_encode.hpp"
#include "wrinkle/core/limits.hpp"

namespace wrinkle::texture {

Image::Image(int width, int height, int channels)
    : width_(width), height_(height), channels_(channels) {
  if (width < 1 || height < 1 || width > kMaxImageSide || height > kMaxImageSide)
    throw ImageError("image size " + std::to_string(width) + " x " + std::to_string(height) +
                     " outside 1 … " + std::to_string(kMaxImageSide) + " a side");
  if (channels < 1 || channels > 4)
    throw ImageError("image channels must be 1 … 4, got " + std::to_string(channels));
  // Every image, read, baked or rendered, goes through the memory budget before it is allocated.
  const std::size_t bytes = static_cast<std::size_t>(width) * static_cast<std::size_t>(height) *
                            static_cast<std::size_t>(channels) * sizeof(float);
  if (bytes > memory_budget())
    check_memory(bytes, "an image of " + std::to_string(width) + " x " + std::to_string(height) +
                            " x " + std::to_string(channels) + " floats");
  detail::assign_populated(data_,
                           static_cast<std::size_t>(width) * static_cast<std::size_t>(height) *
                               static_cast<std::size_t>(channels),
                           0.0f);
}

Eigen::Vector4d Image::texel(int x, int y) const {
  Eigen::Vector4d t(0, 0, 0, 1);
  for (int c = 0; c < channels_; ++c) t[c] = at(x, y, c);
  return t;
}

namespace {

void check_budget(const std::string& path, std::size_t width, std::size_t height,
                  std::size_t bytes_per_texel) {
  if (width > static_cast<std::size_t>(kMaxImageSide) ||
      height > static_cast<std::size_t>(kMaxImageSide))
    throw ImageError(path + ": " + std::to_string(width) + " x " + std::to_string(height) +
                     " texels exceeds " + std::to_string(kMaxImageSide) + " a side");
  if (width * height * bytes_per_texel > kMaxImageBytes)
    throw ImageError(path + ": " + std::to_string(width) + " x " + std::to_string(height) +
                     " decodes to more than 1 GiB");
  // Decoded texels plus the decoder's own buffer of the same order: twice the image.
  try {
    check_memory(2 * width * height * bytes_per_texel,
                 path + ": " + std::to_string(width) + " x " + std::to_string(height) + " texels");
  } catch (const Error& e) {
    throw ImageError(e.what());
  }
}

// --- PNG ---------------------------------------------------------------------------------

struct SpngDeleter {
  void operator()(spng_ctx* c) const { spng_ctx_free(c); }
};
using Spng = std::unique_ptr<spng_ctx, SpngDeleter>;

// `path` names the bytes in errors (a file, or "model.glb: images[2]").
Image decode_png_bytes(const void* bytes, std::size_t length, const std::string& path,
                       ImageInfo* info) {
  Spng ctx(spng_ctx_new(0));
  const auto fail = [&](int err) {
    return ImageError(path + ": not a valid PNG (" + spng_strerror(err) + ")");
  };
  spng_set_image_limits(ctx.get(), kMaxImageSide, kMaxImageSide);
  spng_set_chunk_limits(ctx.get(), 64u << 20, 64u << 20);
  int err = spng_set_png_buffer(ctx.get(), bytes, length);
  spng_ihdr ihdr{};
  if (!err) err = spng_get_ihdr(ctx.get(), &ihdr);
  if (err == SPNG_EWIDTH || err == SPNG_EHEIGHT || err == SPNG_EUSER_WIDTH ||
      err == SPNG_EUSER_HEIGHT)
    throw ImageError(path + ": image too large (over " + std::to_string(kMaxImageSide) +
                     " texels a side)");
  if (err) throw fail(err);
  const bool wide = ihdr.bit_depth == 16;
  const int fmt = wide ? SPNG_FMT_RGBA16 : SPNG_FMT_RGBA8;
  check_budget(path, ihdr.width, ihdr.height, wide ? 8 : 4);
  std::size_t size = 0;
  if ((err = spng_decoded_image_size(ctx.get(), fmt, &size))) throw fail(err);
  std::vector<unsigned char> raw(size);
  if ((err = spng_decode_image(ctx.get(), raw.data(), raw.size(), fmt, SPNG_DECODE_TRNS)))
    throw fail(err);
  int channels = 4;
  switch (ihdr.color_type) {
    case SPNG_COLOR_TYPE_GRAYSCALE:
      channels = 1;
      break;
    case SPNG_COLOR_TYPE_GRAYSCALE_ALPHA:
      channels = 2;
      break;
    case SPNG_COLOR_TYPE_TRUECOLOR:
      channels = 3;
      break;
    default:
      channels = 4;
      break;
  }
  // Gray+alpha keeps (gray, alpha) as channels 0 and 1.
  const int source[4][4] = {{0}, {0, 3}, {0, 1, 2}, {0, 1, 2, 3}};
  const int w = static_cast<int>(ihdr.width), h = static_cast<int>(ihdr.height);
  Image img(w, h, channels);
  const double scale = wide ? 1.0 / 65535.0 : 1.0 / 255.0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < channels; ++c) {
        const std::size_t k = (static_cast<std::size_t>(y) * static_cast<std::size_t>(w) +
                               static_cast<std::size_t>(x)) *
                                  4 +
                              static_cast<std::size_t>(source[channels - 1][c]);
        double v;
        if (wide) {
          std::uint16_t s;
          std::memcpy(&s, raw.data() + 2 * k, 2);
          v = s * scale;
        } else {
          v = raw[k] * scale;
        }
        img.at(x, h - 1 - y, c) = static_cast<float>(v);  // PNG rows run top to bottom
      }
  if (info) *info = {wide ? 16 : 8, channels};
  return img;
}

Image read_png(const std::string& path, ImageInfo* info) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ImageError(path + ": cannot open");
  const std::vector<char> file((std::istreambuf_iterator<char>(in)),
                               std::istreambuf_iterator<char>());
  return decode_png_bytes(file.data(), file.size(), path, info);
}

// Writes an encoded PNG to `path` through a temporary file and a rename.
void write_png_file(const std::string& path, const std::vector<unsigned char>& png) {
  detail::write_atomically<ImageError>(path, [&](const std::string& tmp) {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw ImageError(path + ": cannot create (is the folder writable?)");
    out.write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size()));
    out.close();
    if (!out) throw ImageError(path + ": write failed (disk full?)");
  });
}

// --- EXR ---------------------------------------------------------------------------------

const char* const kRGBA[4] = {"R", "G", "B", "A"};

// OpenEXR allocates what a header declares before reading it: a 300-byte file declaring a
// 1.6 GB attribute made it allocate 1.6 GB (the size is an int32), found as a fuzzing slowdown.
// Its typed attribute readers also consume what their type needs, not the declared size, so a
// size that disagrees with the type desynchronizes the header and garbage becomes the next
// size. So the header is walked first (OpenEXR file layout: magic, version, then attributes
// "name\0type\0<int32 size><value>" up to an empty name; multi-part files repeat headers up to
// an empty one): every size must fit in the file and agree with its type, and the first part's
// data window and channels must fit the budget, before OpenEXR sees the file.
std::size_t exr_fixed_size(const std::string& type) {
  static const std::pair<const char*, std::size_t> sizes[] = {
      {"box2i", 16},    {"box2f", 16},   {"compression", 1},
      {"lineOrder", 1}, {"envmap", 1},   {"deepImageState", 1},
      {"float", 4},     {"double", 8},   {"int", 4},
      {"v2i", 8},       {"v2f", 8},      {"v2d", 16},
      {"v3i", 12},      {"v3f", 12},     {"v3d", 24},
      {"m33f", 36},     {"m33d", 72},    {"m44f", 64},
      {"m44d", 128},    {"tiledesc", 9}, {"timecode", 8},
      {"keycode", 28},  {"rational", 8}, {"chromaticities", 32}};
  for (const auto& [name, size] : sizes)
    if (type == name) return size;
  return 0;  // variable: string, stringvector, floatvector, chlist, preview, opaque types
}

void prescan_exr(const std::string& path, std::ifstream& in) {
  in.seekg(0, std::ios::end);
  const auto file_bytes = static_cast<long long>(in.tellg());
  in.seekg(0);
  const auto bad = [&](const std::string& why) {
    return ImageError(path + ": not a valid EXR (" + why + ")");
  };
  unsigned char head[8];
  if (!in.read(reinterpret_cast<char*>(head), 8) || head[0] != 0x76 || head[1] != 0x2f ||
      head[2] != 0x31 || head[3] != 0x01)
    throw bad("no EXR magic number");
  const bool long_names = head[5] & 0x04, multipart = head[5] & 0x10;
  const std::size_t max_name = long_names ? 255 : 31;
  const auto read_string = [&](const char* what) {
    std::string r;
    for (char c; in.get(c) && c != 0;) {
      if (r.size() == max_name)
        throw bad(std::string(what) + " longer than " + std::to_string(max_name) + " bytes");
      r += c;
    }
    if (!in) throw bad("truncated header");
    return r;
  };
  const auto read_i32 = [&] {
    unsigned char b[4];
    if (!in.read(reinterpret_cast<char*>(b), 4)) throw bad("truncated header");
    return static_cast<std::int32_t>(
        static_cast<std::uint32_t>(b[0]) | static_cast<std::uint32_t>(b[1]) << 8 |
        static_cast<std::uint32_t>(b[2]) << 16 | static_cast<std::uint32_t>(b[3]) << 24);
  };
  const auto pos = [&] { return static_cast<long long>(in.tellg()); };
  for (int part = 0;; ++part) {
    long long w = -1, h = -1;
    std::size_t texel_channels = 0;  // of R, G, B, A, Y: what read_exr decodes
    int attributes = 0;
    for (;; ++attributes) {
      const std::string name = read_string("an attribute name");
      if (name.empty()) break;
      const std::string type = read_string("an attribute type");
      const std::int32_t size = read_i32();
      const long long start = pos(), end = start + size;
      const std::string what = "attribute '" + name + "' of type " + type;
      if (size < 0 || size > file_bytes - start)
        throw bad("attribute '" + name + "' declares " + std::to_string(size) + " bytes, " +
                  std::to_string(file_bytes - start) + " left in the file");
      const std::size_t fixed = exr_fixed_size(type);
      if (fixed && static_cast<std::size_t>(size) != fixed)
        throw bad(what + " has " + std::to_string(size) + " bytes, not " + std::to_string(fixed));
      if (type == "chlist") {  // entries "name\0" + 16 bytes, then "\0" exactly at the end
        for (;;) {
          if (pos() >= end) throw bad(what + ": the channel list overruns its size");
          const std::string c = read_string("a channel name");
          if (c.empty()) break;
          for (int k = 0; k < 4; ++k)
            read_i32();  // pixel type, pLinear + reserved, x and y sampling
          if (part == 0 && (c == "R" || c == "G" || c == "B" || c == "A" || c == "Y"))
            ++texel_channels;
        }
        if (pos() != end) throw bad(what + ": the channel list does not fill its size");
      } else if (type == "preview") {  // width, height, then 4 bytes per texel
        const auto pw = static_cast<std::uint32_t>(read_i32()),
                   ph = static_cast<std::uint32_t>(read_i32());
        if (size != 8 + 4.0 * pw * ph)
          throw bad(what + ": a " + std::to_string(pw) + " x " + std::to_string(ph) +
                    " preview in " + std::to_string(size) + " bytes");
      } else if (type == "stringvector") {  // (int32 length, bytes)… filling the size
        while (pos() < end) {
          const std::int32_t n = read_i32();
          if (n < 0 || n > end - pos())
            throw bad(what + ": a string of " + std::to_string(n) + " bytes overruns it");
          in.seekg(n, std::ios::cur);
        }
        if (pos() != end) throw bad(what + ": the strings overrun its size");
      } else if (part == 0 && name == "dataWindow" && type == "box2i") {
        const long long x0 = read_i32(), y0 = read_i32(), x1 = read_i32(), y1 = read_i32();
        w = x1 - x0 + 1, h = y1 - y0 + 1;
      }
      in.seekg(end);
    }
    if (attributes == 0) {
      if (multipart && part > 0) return;  // the empty header that ends a multi-part list
      throw bad("empty header");
    }
    if (part == 0 && w > 0 && h > 0 && texel_channels > 0)
      check_budget(path, static_cast<std::size_t>(w), static_cast<std::size_t>(h),
                   4 * std::min<std::size_t>(texel_channels, 4));
    if (!multipart) return;
  }
}

Image read_exr(const std::string& path, ImageInfo* info) {
  {
    std::ifstream probe(path, std::ios::binary);
    if (!probe) throw ImageError(path + ": cannot open");
    prescan_exr(path, probe);
  }
  try {
    Imf::InputFile file(path.c_str());
    const Imath::Box2i dw = file.header().dataWindow();
    const long long w = static_cast<long long>(dw.max.x) - dw.min.x + 1,
                    h = static_cast<long long>(dw.max.y) - dw.min.y + 1;
    if (w < 1 || h < 1) throw ImageError(path + ": empty data window");
    const Imf::ChannelList& cl = file.header().channels();
    std::vector<std::string> names;
    if (cl.findChannel("Y") && !cl.findChannel("R")) {
      names = {"Y"};
      if (cl.findChannel("A")) names.push_back("A");
    } else {
      for (const char* n : kRGBA)
        if (cl.findChannel(n)) names.push_back(n);
    }
    if (names.empty()) throw ImageError(path + ": no R, G, B, A or Y channel");
    check_budget(path, static_cast<std::size_t>(w), static_cast<std::size_t>(h), 4 * names.size());
    int bits = 16;
    for (const std::string& n : names)
      if (cl.findChannel(n)->type == Imf::FLOAT) bits = 32;
    const int W = static_cast<int>(w), H = static_cast<int>(h), C = static_cast<int>(names.size());
    std::vector<float> buf(static_cast<std::size_t>(W) * static_cast<std::size_t>(H) *
                           static_cast<std::size_t>(C));
    Imf::FrameBuffer fb;
    const std::size_t xs = sizeof(float) * static_cast<std::size_t>(C),
                      ys = xs * static_cast<std::size_t>(W);
    char* base = reinterpret_cast<char*>(buf.data()) -
                 static_cast<std::ptrdiff_t>(dw.min.x) * static_cast<std::ptrdiff_t>(xs) -
                 static_cast<std::ptrdiff_t>(dw.min.y) * static_cast<std::ptrdiff_t>(ys);
    for (int c = 0; c < C; ++c)
      fb.insert(names[static_cast<std::size_t>(c)],
                Imf::Slice(Imf::FLOAT, base + sizeof(float) * static_cast<std::size_t>(c), xs, ys,
                           1, 1, names[static_cast<std::size_t>(c)] == "A" ? 1.0 : 0.0));
    file.setFrameBuffer(fb);
    file.readPixels(dw.min.y, dw.max.y);
    Image img(W, H, C);
    for (int y = 0; y < H; ++y)  // EXR rows run top to bottom
      std::memcpy(&img.at(0, H - 1 - y, 0),
                  buf.data() + static_cast<std::size_t>(y) * static_cast<std::size_t>(W * C),
                  sizeof(float) * static_cast<std::size_t>(W * C));
    if (info) *info = {bits, C};
    return img;
  } catch (const ImageError&) {
    throw;
  } catch (const std::exception& e) {
    throw ImageError(path + ": not a valid EXR (" + e.what() + ")");
  }
}

void write_exr_file(const std::string& path, const Image& img) {
  const int W = img.width(), H = img.height(), C = img.channels();
  const std::vector<std::string> names = C == 1   ? std::vector<std::string>{"Y"}
                                         : C == 2 ? std::vector<std::string>{"Y", "A"}
                                                  : std::vector<std::string>(kRGBA, kRGBA + C);
  std::vector<float> buf(static_cast<std::size_t>(W) * static_cast<std::size_t>(H) *
                         static_cast<std::size_t>(C));
  for (int y = 0; y < H; ++y)
    std::memcpy(buf.data() + static_cast<std::size_t>(y) * static_cast<std::size_t>(W * C),
                img.data() + static_cast<std::size_t>(H - 1 - y) * static_cast<std::size_t>(W * C),
                sizeof(float) * static_cast<std::size_t>(W * C));
  detail::write_atomically<ImageError>(path, [&](const std::string& tmp) {
    try {
      Imf::Header header(W, H);
      for (const std::string& n : names) header.channels().insert(n, Imf::Channel(Imf::FLOAT));
      Imf::OutputFile file(tmp.c_str(), header);
      Imf::FrameBuffer fb;
      const std::size_t xs = sizeof(float) * static_cast<std::size_t>(C),
                        ys = xs * static_cast<std::size_t>(W);
      for (int c = 0; c < C; ++c)
        fb.insert(names[static_cast<std::size_t>(c)],
                  Imf::Slice(Imf::FLOAT,
                             reinterpret_cast<char*>(buf.data()) +
                                 sizeof(float) * static_cast<std::size_t>(c),
                             xs, ys));
      file.setFrameBuffer(fb);
      file.writePixels(H);
    } catch (const std::exception& e) {
      throw ImageError(path + ": EXR write failed (" + e.what() + ")");
    }
  });
}

}  // namespace

Image read_image(const std::string& path, ImageInfo* info) {
  const std::string ext = detail::lower_extension(path);
  if (ext == "png") return read_png(path, info);
  if (ext == "exr") return read_exr(path, info);
  throw ImageError(path + ": unknown image format '." + ext + "' (expected .png or .exr)");
}

Image decode_png(std::span<const unsigned char> bytes, const std::string& name, ImageInfo* info) {
  return decode_png_bytes(bytes.data(), bytes.size(), name, info);
}

void write_png(const std::string& path, const Image& image, int bits) {  // checks in the encoder
  write_png_file(path, detail::encode_png(image, bits, path));
}

void write_png(const std::string& path, std::span<const std::uint8_t> rgba8, int width,
               int height) {
  write_png_file(path, detail::encode_png_rgba8(rgba8, width, height, path));
}

std::vector<unsigned char> encode_png(const Image& image, int bits, const std::string& name) {
  return detail::encode_png(image, bits, name);
}

void write_exr(const std::string& path, const Image& image) {
  if (image.empty()) throw ImageError(path + ": empty image");
  write_exr_file(path, image);
}

void write_image(const std::string& path, const Image& image) {
  const std::string ext = detail::lower_extension(path);
  if (ext == "png") return write_png(path, image);
  if (ext == "exr") return write_exr(path, image);
  throw ImageError(path + ": unknown image format '." + ext + "' (expected .png or .exr)");
}

double srgb_to_linear(double e) {
  return e <= 0.04045 ? e / 12.92 : std::pow((e + 0.055) / 1.055, 2.4);
}
double linear_to_srgb(double l) {
  return l <= 0.0031308 ? 12.92 * l : 1.055 * std::pow(l, 1 / 2.4) - 0.055;
}

namespace {
Image map_color(const Image& in, double (*f)(double)) {
  Image out = in;
  const int color =
      std::min(in.channels(), 3) == 2 ? 1 : std::min(in.channels(), 3);  // gray+alpha: gray only
  for (int y = 0; y < in.height(); ++y)
    for (int x = 0; x < in.width(); ++x)
      for (int c = 0; c < color; ++c) out.at(x, y, c) = static_cast<float>(f(in.at(x, y, c)));
  return out;
}
}  // namespace

Image srgb_to_linear(const Image& encoded) {
  return map_color(encoded, static_cast<double (*)(double)>(&srgb_to_linear));
}
Image linear_to_srgb(const Image& linear) {
  return map_color(linear, static_cast<double (*)(double)>(&linear_to_srgb));
}

}  // namespace wrinkle::texture
