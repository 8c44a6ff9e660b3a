// Images of `skylut render` and their files: linear float radiance, the tone curve that turns
// it into 8-bit sRGB, the false-colour error map, and PNG/EXR files written to temporary files
// that are renamed only once every file of a render is complete (docs/cli.md "skylut render").
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <variant>
#include <vector>

namespace skylut::render {

// Linear float pixels, row 0 at the top, `channels` floats per pixel.
struct FloatImage {
  int width = 0, height = 0, channels = 4;
  std::vector<float> pixels;
  FloatImage() = default;
  FloatImage(int w, int h, int c)
      : width(w), height(h), channels(c),
        pixels(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * static_cast<std::size_t>(c), 0.0f) {}
  float* at(int x, int y) {
    return &pixels[(static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)) *
                   static_cast<std::size_t>(channels)];
  }
  const float* at(int x, int y) const { return const_cast<FloatImage*>(this)->at(x, y); }
};

// 8-bit sRGB-encoded pixels, RGB, row 0 at the top.
struct Srgb8Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  // width * height * 3
};

// The PNG exposure: a pixel's displayed value per channel is
//   x = radiance / mean(solar irradiance) * kExposureScale * 2^exposure_ev
//   display = srgb_encode(1 - exp(-x))
// i.e. radiance measured in units of the sun's irradiance per sr (whatever unit the
// atmosphere gives its irradiance in), scaled by 20: Smutny 2021's (and Scratchapixel's) tone
// mapping, 1 - exp(-L) with a sun intensity of 20, so that the `seed` preset at EV 0 looks
// as Smutny 2021's own figures do, and the `earth` noon sky (blue ~0.02 E/sr) lands mid-range.
inline constexpr double kExposureScale = 20.0;

// 1 - exp(-x) for x >= 0 (negative values count 0).
double tone_curve(double x);
// IEC 61966-2-1 sRGB transfer function of a linear value in [0, 1].
double srgb_encode(double linear);

// Tone-maps the RGB of a radiance image (alpha ignored): `scale` = kExposureScale * 2^EV /
// mean(solar irradiance).
Srgb8Image tone_map(const FloatImage& radiance, double scale);

// Colour of a relative error on the map's log scale: kErrorMapMin -> the low end of the
// colour map, kErrorMapMax -> the high end, clamped outside (Turbo, Mikhailov 2019,
// polynomial approximation; already display-encoded).
inline constexpr double kErrorMapMin = 1e-4;
inline constexpr double kErrorMapMax = 1e-1;
std::array<std::uint8_t, 3> error_colour(double relative_error);

// Height of the colour bar appended below the error map: a strip of the colour scale from
// kErrorMapMin (left) to kErrorMapMax (right) with ticks at each decade, labelled
// 0.01% 0.1% 1% 10% where the image is wide enough.
inline constexpr int kColourBarHeightPx = 32;

// The false-colour map of a one-channel error image (channel 0 the relative error, channel 1
// 1 where measured, 0 where not: those pixels are black), with the colour bar below it:
// width x (height + kColourBarHeightPx).
Srgb8Image error_map(const FloatImage& error);

// An EXR header attribute (written as a native EXR int, double or string attribute).
using AttributeValue = std::variant<int, double, std::string>;
struct Attribute {
  std::string name;
  AttributeValue value;
};

// Writers: `path` is the file written (a temporary from StagedFiles; any name). Throw
// std::runtime_error naming the file.
// PNG: 8-bit RGB with an sRGB chunk.
void write_png(const std::filesystem::path& path, const Srgb8Image& image);
// EXR: float channels named `channel_names` (one per channel), ZIP, row 0 at the top, each
// attribute a native EXR int, double or string attribute.
void write_exr(const std::filesystem::path& path, const FloatImage& image,
               const std::vector<std::string>& channel_names, const std::vector<Attribute>& attributes);

// A set of output files that appear together or not at all: each file is first written to a
// temporary next to its final path (.NAME.tmp-PID-N, same directory, so the rename cannot
// cross file systems); commit() renames them all; the destructor removes temporaries that
// were not committed, so a failed render never leaves a partial file nor replaces an
// existing one.
class StagedFiles {
 public:
  StagedFiles() = default;
  StagedFiles(const StagedFiles&) = delete;
  StagedFiles& operator=(const StagedFiles&) = delete;
  ~StagedFiles();

  // The temporary path to write `final_path` to.
  std::filesystem::path stage(const std::filesystem::path& final_path);
  // Renames every staged file onto its final path, in the order staged. Throws
  // std::runtime_error naming the file if a rename fails (earlier renames stay done).
  void commit();

 private:
  std::vector<std::pair<std::filesystem::path, std::filesystem::path>> files_;  // (temp, final)
  bool committed_ = false;
};

}  // namespace skylut::render
