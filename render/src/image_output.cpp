// Tone mapping, the error colour map with its colour bar, and the files: PNG through zlib (a
// minimal encoder: IHDR, sRGB, tEXt, IDAT, IEND), EXR through OpenEXR as lut_formats writes
// its tables. Not OpenImageIO: on Debian 12 it drags ~250 shared libraries into the `skylut`
// executable and adds ~0.25 s to the start of every command.
#include "skylut/render/image_output.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <string>
#include <system_error>

#include <unistd.h>

#include "skylut/lut_formats/atomic_file.hpp"
#include "skylut_math/shared_math.hpp"

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfDoubleAttribute.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfIntAttribute.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfStringAttribute.h>
#include <zlib.h>

#include "skylut/version.hpp"

namespace skylut::render {
namespace {

std::uint8_t to_byte(double v) {
  return static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0, 1.0) * 255.0));
}

// A 5-row pixel font for the colour bar's labels: one string per row, '#' = ink; glyphs are
// as wide as their rows.
struct Glyph {
  char c;
  const char* rows[5];
};
constexpr Glyph kFont[] = {
    {'0', {"###", "#.#", "#.#", "#.#", "###"}},
    {'1', {".#.", "##.", ".#.", ".#.", "###"}},
    {'.', {".", ".", ".", ".", "#"}},
    {'%', {"##..#", "##.#.", "..#..", ".#.##", "#..##"}},
};
constexpr int kGlyphH = 5, kGlyphScale = 2;

const Glyph* glyph(char c) {
  for (const Glyph& g : kFont)
    if (g.c == c) return &g;
  return nullptr;
}

int glyph_width(const Glyph* g) { return g ? static_cast<int>(std::string(g->rows[0]).size()) : 3; }

int text_width_px(const std::string& s) {
  int w = 0;
  for (char c : s) w += (glyph_width(glyph(c)) + 1) * kGlyphScale;
  return w - kGlyphScale;
}

void put(Srgb8Image& img, int x, int y, std::array<std::uint8_t, 3> c) {
  if (x < 0 || y < 0 || x >= img.width || y >= img.height) return;
  std::uint8_t* p = &img.rgb[(static_cast<std::size_t>(y) * static_cast<std::size_t>(img.width) +
                              static_cast<std::size_t>(x)) * 3];
  p[0] = c[0], p[1] = c[1], p[2] = c[2];
}

void draw_text(Srgb8Image& img, int x0, int y0, const std::string& s) {
  int gx = x0;
  for (char c : s) {
    const Glyph* g = glyph(c);
    const int w = glyph_width(g);
    if (g)
      for (int row = 0; row < kGlyphH; ++row)
        for (int col = 0; col < w; ++col)
          if (g->rows[row][col] == '#')
            for (int dy = 0; dy < kGlyphScale; ++dy)
              for (int dx = 0; dx < kGlyphScale; ++dx)
                put(img, gx + col * kGlyphScale + dx, y0 + row * kGlyphScale + dy, {255, 255, 255});
    gx += (w + 1) * kGlyphScale;
  }
}

// PNG: a chunk is length (big-endian), type, data, CRC-32 of type + data.
void put_u32(std::string& out, std::uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8) out.push_back(static_cast<char>((v >> shift) & 0xff));
}

void put_chunk(std::string& out, const char type[4], const std::string& data) {
  put_u32(out, static_cast<std::uint32_t>(data.size()));
  const std::size_t start = out.size();
  out.append(type, 4);
  out += data;
  const auto crc = ::crc32(0L, reinterpret_cast<const Bytef*>(out.data() + start),
                           static_cast<uInt>(out.size() - start));
  put_u32(out, static_cast<std::uint32_t>(crc));
}

int paeth(int a, int b, int c) {
  const int p = a + b - c, pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
  return pa <= pb && pa <= pc ? a : (pb <= pc ? b : c);
}

// Each row filtered with the PNG filter (0-4) that minimises the sum of absolute signed
// bytes (the PNG specification's recommended heuristic): smooth skies shrink several-fold.
std::string filtered_rows(const Srgb8Image& img) {
  const std::size_t stride = static_cast<std::size_t>(img.width) * 3;
  std::string out;
  out.reserve((stride + 1) * static_cast<std::size_t>(img.height));
  std::vector<std::uint8_t> candidate(stride), best(stride);
  const std::vector<std::uint8_t> zeros(stride, 0);
  for (int y = 0; y < img.height; ++y) {
    const std::uint8_t* row = &img.rgb[static_cast<std::size_t>(y) * stride];
    const std::uint8_t* prev = y > 0 ? row - stride : zeros.data();
    long best_cost = -1;
    int best_filter = 0;
    for (int f = 0; f <= 4; ++f) {
      long cost = 0;
      for (std::size_t i = 0; i < stride; ++i) {
        const int a = i >= 3 ? row[i - 3] : 0, b = prev[i], c = i >= 3 ? prev[i - 3] : 0;
        const int predictor = f == 0 ? 0 : f == 1 ? a : f == 2 ? b : f == 3 ? (a + b) / 2 : paeth(a, b, c);
        candidate[i] = static_cast<std::uint8_t>(row[i] - predictor);
        cost += std::abs(static_cast<int>(static_cast<std::int8_t>(candidate[i])));
      }
      if (best_cost < 0 || cost < best_cost) {
        best_cost = cost;
        best_filter = f;
        best.swap(candidate);
      }
    }
    out.push_back(static_cast<char>(best_filter));
    out.append(reinterpret_cast<const char*>(best.data()), stride);
  }
  return out;
}

}  // namespace

double tone_curve(double x) { return shared_math::f64::skylut_tone_curve(x); }

double srgb_encode(double l) { return shared_math::f64::skylut_srgb_encode(l); }

Srgb8Image tone_map(const FloatImage& radiance, double scale) {
  Srgb8Image out{radiance.width, radiance.height, {}};
  out.rgb.resize(static_cast<std::size_t>(radiance.width) * static_cast<std::size_t>(radiance.height) * 3);
  for (int y = 0; y < radiance.height; ++y)
    for (int x = 0; x < radiance.width; ++x) {
      const float* p = radiance.at(x, y);
      std::uint8_t* q = &out.rgb[(static_cast<std::size_t>(y) * static_cast<std::size_t>(radiance.width) +
                                  static_cast<std::size_t>(x)) * 3];
      for (int c = 0; c < 3; ++c) q[c] = to_byte(srgb_encode(tone_curve(scale * p[c])));
    }
  return out;
}

std::array<std::uint8_t, 3> error_colour(double e) {
  const double lo = std::log10(kErrorMapMin), hi = std::log10(kErrorMapMax);
  const double t = e > 0.0 ? std::clamp((std::log10(e) - lo) / (hi - lo), 0.0, 1.0) : 0.0;
  namespace sm = shared_math::f64;  // Turbo (display.glsl), display-encoded output
  return {to_byte(sm::skylut_turbo_red(t)), to_byte(sm::skylut_turbo_green(t)), to_byte(sm::skylut_turbo_blue(t))};
}

Srgb8Image error_map(const FloatImage& error) {
  Srgb8Image out{error.width, error.height + kColourBarHeightPx, {}};
  out.rgb.assign(static_cast<std::size_t>(out.width) * static_cast<std::size_t>(out.height) * 3, 0);
  for (int y = 0; y < error.height; ++y)
    for (int x = 0; x < error.width; ++x) {
      const float* p = error.at(x, y);
      if (p[1] > 0.5f) put(out, x, y, error_colour(p[0]));
    }
  // The colour bar: rows 4-15 the strip, 16-19 the decade ticks, 21-30 the labels.
  const int top = error.height;
  const int margin = std::max(2, out.width / 16);
  const int x0 = margin, x1 = out.width - margin;  // strip covers [x0, x1)
  if (x1 - x0 < 2) return out;
  const double lo = std::log10(kErrorMapMin), hi = std::log10(kErrorMapMax);
  for (int x = x0; x < x1; ++x) {
    const double t = (x + 0.5 - x0) / (x1 - x0);
    const auto c = error_colour(std::pow(10.0, lo + t * (hi - lo)));
    for (int y = top + 4; y < top + 16; ++y) put(out, x, y, c);
  }
  const char* labels[] = {"0.01%", "0.1%", "1%", "10%"};
  const int decades = static_cast<int>(std::lround(hi - lo));
  const double spacing_px = double(x1 - 1 - x0) / decades;
  const bool room = spacing_px >= text_width_px("0.01%") + 4;
  for (int k = 0; k <= decades; ++k) {
    const int xt = x0 + static_cast<int>(std::lround(k * spacing_px));
    for (int y = top + 16; y < top + 20; ++y) put(out, xt, y, {255, 255, 255});
    if (!room || k >= 4) continue;
    const std::string s = labels[k];
    const int w = text_width_px(s);
    draw_text(out, std::clamp(xt - w / 2, 0, out.width - w), top + 21, s);
  }
  return out;
}

void write_png(const std::filesystem::path& path, const Srgb8Image& image) {
  std::string ihdr;
  put_u32(ihdr, static_cast<std::uint32_t>(image.width));
  put_u32(ihdr, static_cast<std::uint32_t>(image.height));
  ihdr += std::string("\x08\x02\x00\x00\x00", 5);  // 8 bits, RGB, deflate, filters, no interlace
  const std::string raw = filtered_rows(image);
  uLongf packed_size = ::compressBound(static_cast<uLong>(raw.size()));
  std::string packed(packed_size, '\0');
  if (::compress2(reinterpret_cast<Bytef*>(packed.data()), &packed_size, reinterpret_cast<const Bytef*>(raw.data()),
                  static_cast<uLong>(raw.size()), 9) != Z_OK)
    throw std::runtime_error(path.string() + ": zlib compression failed");
  packed.resize(packed_size);

  std::string file("\x89PNG\r\n\x1a\n", 8);
  put_chunk(file, "IHDR", ihdr);
  put_chunk(file, "sRGB", std::string(1, '\0'));  // perceptual rendering intent
  put_chunk(file, "tEXt", std::string("Software") + '\0' + "skylut " + kVersion);
  put_chunk(file, "IDAT", packed);
  put_chunk(file, "IEND", "");
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(file.data(), static_cast<std::streamsize>(file.size()));
  out.close();
  if (!out) throw std::runtime_error(path.string() + ": cannot write");
}

void write_exr(const std::filesystem::path& path, const FloatImage& image,
               const std::vector<std::string>& channel_names, const std::vector<Attribute>& attributes) {
  if (channel_names.size() != static_cast<std::size_t>(image.channels))
    throw std::logic_error("write_exr: one channel name per channel");
  try {
    Imf::Header header(image.width, image.height);
    header.lineOrder() = Imf::INCREASING_Y;  // row 0 at the top, as every viewer shows it
    header.compression() = Imf::ZIP_COMPRESSION;
    for (const std::string& name : channel_names) header.channels().insert(name, Imf::Channel(Imf::FLOAT));
    header.insert("software", Imf::StringAttribute(std::string("skylut ") + kVersion));
    for (const Attribute& a : attributes) {
      if (const int* i = std::get_if<int>(&a.value)) header.insert(a.name, Imf::IntAttribute(*i));
      else if (const double* d = std::get_if<double>(&a.value)) header.insert(a.name, Imf::DoubleAttribute(*d));
      else header.insert(a.name, Imf::StringAttribute(std::get<std::string>(a.value)));
    }
    Imf::FrameBuffer frame;
    const std::size_t nc = static_cast<std::size_t>(image.channels);
    // OutputFile only reads through the slice pointers.
    char* base = reinterpret_cast<char*>(const_cast<float*>(image.pixels.data()));
    for (std::size_t c = 0; c < nc; ++c)
      frame.insert(channel_names[c], Imf::Slice(Imf::FLOAT, base + c * sizeof(float), nc * sizeof(float),
                                                nc * sizeof(float) * static_cast<std::size_t>(image.width)));
    Imf::OutputFile out(path.c_str(), header);
    out.setFrameBuffer(frame);
    out.writePixels(image.height);
  } catch (const std::exception& e) {
    throw std::runtime_error(path.string() + ": cannot write: " + e.what());
  }
}

StagedFiles::~StagedFiles() {
  if (committed_) return;
  for (const auto& [temp, final_path] : files_) {
    std::error_code ignored;
    std::filesystem::remove(temp, ignored);
  }
}

std::filesystem::path StagedFiles::stage(const std::filesystem::path& final_path) {
  const std::filesystem::path temp = lut_formats::temporary_path_for(final_path);
  files_.emplace_back(temp, final_path);
  return temp;
}

void StagedFiles::commit() {
  // Durable before they replace anything (as lut_formats::atomic_write does for one file).
  for (const auto& [temp, final_path] : files_) {
    try {
      lut_formats::fsync_file(temp);
    } catch (const std::exception& e) {
      throw std::runtime_error(final_path.string() + ": cannot write (through temporary " +
                               temp.filename().string() + "): " + e.what());
    }
  }
  for (std::size_t i = 0; i < files_.size(); ++i) {
    std::error_code ec;
    std::filesystem::rename(files_[i].first, files_[i].second, ec);
    if (ec) {
      // Not yet renamed: the destructor removes the temporaries from i on.
      files_.erase(files_.begin(), files_.begin() + static_cast<std::ptrdiff_t>(i));
      throw std::runtime_error(files_.front().second.string() + ": cannot rename the finished file into place: " +
                               ec.message());
    }
  }
  committed_ = true;
  for (const auto& [temp, final_path] : files_) lut_formats::fsync_directory(final_path.parent_path());
}

}  // namespace skylut::render
