// PNG encoding: quantize, filter and deflate in fixed strips of rows on every thread.
// PNG 1.2 (ISO/IEC 15948): signature, IHDR, IDAT chunks holding one zlib stream (RFC 1950) of
// the filtered rows, IEND; every chunk carries the CRC-32 of its type and data.
#include "detail/png_encode.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <initializer_list>
#include <memory>
#include <span>

#include <omp.h>
#include <zlib.h>

#include "../core/detail/parallel.hpp"
#include "wrinkle/core/threads.hpp"

namespace wrinkle::detail {

namespace {

using Bytes = std::vector<unsigned char>;

void put32(unsigned char* p, std::uint32_t v) {
  p[0] = static_cast<unsigned char>(v >> 24);
  p[1] = static_cast<unsigned char>(v >> 16);
  p[2] = static_cast<unsigned char>(v >> 8);
  p[3] = static_cast<unsigned char>(v);
}

// Appends a chunk: length, type, data (the pieces in order), CRC-32 of type and data.
void chunk(Bytes& out, const char* type,
           std::initializer_list<std::span<const unsigned char>> data) {
  std::size_t n = 0;
  for (const auto& d : data) n += d.size();
  const std::size_t at = out.size();
  out.resize(at + 12 + n);
  unsigned char* p = out.data() + at;
  put32(p, static_cast<std::uint32_t>(n));
  std::memcpy(p + 4, type, 4);
  std::size_t k = 8;
  for (const auto& d : data) {
    if (!d.empty()) std::memcpy(p + k, d.data(), d.size());
    k += d.size();
  }
  put32(p + 8 + n, static_cast<std::uint32_t>(crc32(0, p + 4, static_cast<uInt>(n + 4))));
}

// One row of samples, top row first: round(clamp(x, 0, 1) · maxv), big-endian for 16 bits.
// v · maxv is exact in double (a float times a 16-bit integer), so + 0.5 and truncation round
// half away from zero as lround does; a NaN fails both comparisons and writes 0.
void quantize_row(const float* src, std::size_t samples, int bits, unsigned char* out) {
  const double maxv = bits == 16 ? 65535.0 : 255.0;
  for (std::size_t i = 0; i < samples; ++i) {
    const double x = src[i];
    const double v = x > 0.0 ? (x < 1.0 ? x : 1.0) : 0.0;
    const auto q = static_cast<std::uint32_t>(v * maxv + 0.5);
    if (bits == 16) {
      out[2 * i] = static_cast<unsigned char>(q >> 8);
      out[2 * i + 1] = static_cast<unsigned char>(q);
    } else {
      out[i] = static_cast<unsigned char>(q);
    }
  }
}

int paeth(int a, int b, int c) {
  const int pa = std::abs(b - c), pb = std::abs(a - c), pc = std::abs(a + b - 2 * c);
  return pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
}

// Filters `row` (n bytes, `prev` the row above or zeros) with filter `type` into out.
void filter_row(int type, const unsigned char* row, const unsigned char* prev, std::size_t n,
                std::size_t bpp, unsigned char* out) {
  const auto u8 = [](int v) { return static_cast<unsigned char>(v); };
  const std::size_t head = std::min(bpp, n);
  for (std::size_t i = 0; i < head; ++i) {  // left neighbors a and c are 0
    const int b = prev[i];
    const int p = type == 2 ? b : type == 3 ? b >> 1 : type == 4 ? paeth(0, b, 0) : 0;
    out[i] = u8(row[i] - p);
  }
  switch (type) {
    case 0:
      std::memcpy(out + head, row + head, n - head);
      break;
    case 1:
      for (std::size_t i = head; i < n; ++i) out[i] = u8(row[i] - row[i - bpp]);
      break;
    case 2:
      for (std::size_t i = head; i < n; ++i) out[i] = u8(row[i] - prev[i]);
      break;
    case 3:
      for (std::size_t i = head; i < n; ++i) out[i] = u8(row[i] - ((row[i - bpp] + prev[i]) >> 1));
      break;
    default:
      for (std::size_t i = head; i < n; ++i)
        out[i] = u8(row[i] - paeth(row[i - bpp], prev[i], prev[i - bpp]));
      break;
  }
}

// The filter heuristic of the PNG specification's §12.8: least sum of |byte as signed|.
std::uint64_t cost(const unsigned char* p, std::size_t n) {
  std::uint64_t s = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const int v = static_cast<signed char>(p[i]);
    s += static_cast<std::uint64_t>(v < 0 ? -v : v);
  }
  return s;
}

// The zlib header (RFC 1950 §2.2): deflate, 32 KiB window, the level's FLEVEL, check bits.
std::array<unsigned char, 2> zlib_header(int level) {
  const unsigned cmf = 0x78;
  const unsigned flevel = level <= 1 ? 0 : level <= 5 ? 1 : level == 6 ? 2 : 3;
  unsigned flg = flevel << 6;
  flg += 31 - (cmf * 256 + flg) % 31;
  return {static_cast<unsigned char>(cmf), static_cast<unsigned char>(flg)};
}

// A deflate state kept across strips: raw deflate (no zlib header), 32 KiB window.
struct Deflater {
  z_stream z{};
  bool live = false;
  Deflater() = default;
  Deflater(const Deflater&) = delete;
  Deflater& operator=(const Deflater&) = delete;
  ~Deflater() {
    if (live) deflateEnd(&z);
  }
  z_stream& start(int level, const std::string& name) {
    const int r =
        live ? deflateReset(&z) : deflateInit2(&z, level, Z_DEFLATED, -15, 8, Z_DEFAULT_STRATEGY);
    if (r != Z_OK)
      throw texture::ImageError(name + ": PNG encoding failed (zlib could not start: error " +
                                std::to_string(r) + ")");
    live = true;
    return z;
  }
};

struct Packed {  // one strip's deflated bytes
  std::unique_ptr<unsigned char[]> data;
  std::size_t size = 0;
};

}  // namespace

std::vector<unsigned char> encode_png(const texture::Image& img, int bits, const std::string& name,
                                      const PngEncoding& how) {
  if (bits != 8 && bits != 16)
    throw texture::ImageError(name + ": PNG bit depth must be 8 or 16, got " +
                              std::to_string(bits));
  if (img.empty()) throw texture::ImageError(name + ": empty image");
  const auto w = static_cast<std::size_t>(img.width()), h = static_cast<std::size_t>(img.height());
  const auto ch = static_cast<std::size_t>(img.channels());
  return encode_png_rows(img.width(), img.height(), img.channels(), bits, name, how,
                         [&](std::size_t y, unsigned char* out) {  // the image's row h - 1 - y
                           quantize_row(img.data() + (h - 1 - y) * w * ch, w * ch, bits, out);
                         });
}

std::vector<unsigned char> encode_png_rgba8(std::span<const std::uint8_t> rgba, int width,
                                            int height, const std::string& name,
                                            const PngEncoding& how) {
  if (width < 1 || height < 1 || width > 16384 || height > 16384 ||
      rgba.size() != 4 * static_cast<std::size_t>(width) * static_cast<std::size_t>(height))
    throw texture::ImageError(name + ": " + std::to_string(rgba.size()) +
                              " bytes are not an RGBA8 image of " + std::to_string(width) + " x " +
                              std::to_string(height));
  const std::size_t n = 4 * static_cast<std::size_t>(width), h = static_cast<std::size_t>(height);
  return encode_png_rows(width, height, 4, 8, name, how, [&](std::size_t y, unsigned char* out) {
    std::memcpy(out, rgba.data() + (h - 1 - y) * n, n);  // row 0 of the buffer is the bottom
  });
}

std::vector<unsigned char> encode_png_rows(int width, int height, int channels, int bits,
                                           const std::string& name, const PngEncoding& how,
                                           const PngRow& source_row) {
  const auto w = static_cast<std::size_t>(width), h = static_cast<std::size_t>(height);
  const auto ch = static_cast<std::size_t>(channels);
  const std::size_t bpp = ch * static_cast<std::size_t>(bits / 8);  // bytes per pixel
  const std::size_t n = w * bpp, stride = n + 1;  // a filtered row: its filter byte, then n bytes
  const std::size_t rows =
      std::max<std::size_t>(1, static_cast<std::size_t>(how.strip_bytes) / stride);
  const std::size_t strips = (h + rows - 1) / rows;
  const int threads = thread_count(how.threads);

  // Every byte of `filtered` is written before it is read, so it is not zeroed first.
  const std::unique_ptr<unsigned char[]> filtered(new unsigned char[stride * h]);
  std::vector<Packed> packed(strips);
  // One deflate state per thread, reset for each strip (a fresh one costs its allocation and
  // the faults of zeroing its 64 KiB hash table in new memory).
  const std::unique_ptr<Deflater[]> deflaters(new Deflater[static_cast<std::size_t>(threads)]);
  std::vector<uLong> adler(strips);
  // First each strip quantizes and filters its rows (the row above it quantized once more).
  wrinkle::detail::parallel_for(static_cast<int>(strips), threads, [&](int s) {
    const std::size_t y0 = static_cast<std::size_t>(s) * rows, y1 = std::min(h, y0 + rows);
    Bytes prev(n, 0), row(n), scratch(n);
    if (y0 > 0) source_row(y0 - 1, prev.data());
    for (std::size_t y = y0; y < y1; ++y) {
      source_row(y, row.data());
      unsigned char* out = filtered.get() + y * stride;
      int best = -1;
      std::uint64_t best_cost = 0;
      for (int type = 0; type < 5; ++type) {
        if (!(how.filters >> type & 1)) continue;
        filter_row(type, row.data(), prev.data(), n, bpp, scratch.data());
        const std::uint64_t c = cost(scratch.data(), n);
        if (best < 0 || c < best_cost) {
          best = type;
          best_cost = c;
          std::memcpy(out + 1, scratch.data(), n);
        }
      }
      out[0] = static_cast<unsigned char>(best);
      std::swap(prev, row);
    }
  });
  // Then each strip is deflated as its own raw stream, primed with the 32 KiB before it (which
  // the first loop wrote, whichever thread did).
  wrinkle::detail::parallel_for(static_cast<int>(strips), threads, [&](int s) {
    const std::size_t y0 = static_cast<std::size_t>(s) * rows, y1 = std::min(h, y0 + rows);
    const unsigned char* in = filtered.get() + y0 * stride;
    const std::size_t len = (y1 - y0) * stride;
    z_stream& z = deflaters[static_cast<std::size_t>(omp_get_thread_num())].start(how.level, name);
    if (y0 > 0) {
      const std::size_t d = std::min<std::size_t>(32768, y0 * stride);
      deflateSetDictionary(&z, in - d, static_cast<uInt>(d));
    }
    Packed& o = packed[static_cast<std::size_t>(s)];
    const std::size_t room = deflateBound(&z, static_cast<uLong>(len)) + 16;
    o.data.reset(new unsigned char[room]);  // not zeroed: deflate writes what is kept
    z.next_in = const_cast<unsigned char*>(in);
    z.avail_in = static_cast<uInt>(len);
    z.next_out = o.data.get();
    z.avail_out = static_cast<uInt>(room);
    const bool last = static_cast<std::size_t>(s) + 1 == strips;
    const int r = deflate(&z, last ? Z_FINISH : Z_SYNC_FLUSH);
    if (r != (last ? Z_STREAM_END : Z_OK) || z.avail_in != 0)
      throw texture::ImageError(name + ": PNG encoding failed (zlib error " + std::to_string(r) +
                                ")");
    o.size = z.total_out;
    adler[static_cast<std::size_t>(s)] = adler32(1, in, static_cast<uInt>(len));
  });

  uLong check = adler[0];
  for (std::size_t s = 1; s < strips; ++s) {
    const std::size_t y0 = s * rows, y1 = std::min(h, y0 + rows);
    check = adler32_combine(check, adler[s], static_cast<z_off_t>((y1 - y0) * stride));
  }
  const auto head = zlib_header(how.level);
  std::array<unsigned char, 4> tail{};
  put32(tail.data(), static_cast<std::uint32_t>(check));

  std::size_t total = 8 + 25 + 12 + head.size() + tail.size();
  for (const Packed& p : packed) total += p.size + 12;
  Bytes png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};  // the signature
  png.reserve(total);
  unsigned char ihdr[13];
  put32(ihdr, static_cast<std::uint32_t>(w));
  put32(ihdr + 4, static_cast<std::uint32_t>(h));
  const unsigned char color[4] = {0, 4, 2, 6};  // gray, gray+alpha, RGB, RGBA
  ihdr[8] = static_cast<unsigned char>(bits);
  ihdr[9] = color[ch - 1];
  ihdr[10] = ihdr[11] = ihdr[12] = 0;  // deflate, adaptive filtering, no interlace
  chunk(png, "IHDR", {ihdr});
  // The zlib header opens the first IDAT and the Adler-32 of all filtered bytes closes the last.
  for (std::size_t s = 0; s < strips; ++s)
    chunk(png, "IDAT",
          {s == 0 ? std::span<const unsigned char>(head) : std::span<const unsigned char>(),
           std::span<const unsigned char>(packed[s].data.get(), packed[s].size),
           s + 1 == strips ? std::span<const unsigned char>(tail)
                           : std::span<const unsigned char>()});
  chunk(png, "IEND", {});
  return png;
}

}  // namespace wrinkle::detail
