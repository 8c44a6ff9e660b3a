// compare_exr CANDIDATE.exr REFERENCE.exr --tolerance REL [--floor-of-median F]
// Compares two linear RGBA float images texel for texel (the consumer's image against
// `skylut render`'s): same size, the same alpha everywhere, and on every pixel with a ray
// (alpha 1) and every channel |candidate - reference| / max(|reference|, floor) <= REL, where
// floor = F (default 1e-3) x the median of the reference's RGB values: ground pixels seen from
// a few metres hold almost no light, and a relative difference there means nothing.
// Prints one JSON line; exit 0 within the tolerance, 1 outside it (or NaN, or a black
// reference: an empty image would match anything), 2 unreadable input or bad arguments.
#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

struct Image {
  int width = 0, height = 0;
  std::vector<float> rgba;  // row 0 at the top
};

Image read_rgba(const std::string& path) {
  Imf::InputFile file(path.c_str());
  const Imath::Box2i dw = file.header().dataWindow();
  Image im;
  im.width = dw.max.x - dw.min.x + 1;
  im.height = dw.max.y - dw.min.y + 1;
  im.rgba.assign(static_cast<std::size_t>(im.width) * static_cast<std::size_t>(im.height) * 4, 0.0f);
  Imf::FrameBuffer frame;
  const char* names[4] = {"R", "G", "B", "A"};
  const std::size_t pixel = 4 * sizeof(float), row = pixel * static_cast<std::size_t>(im.width);
  for (int c = 0; c < 4; ++c) {
    if (!file.header().channels().findChannel(names[c]))
      throw std::runtime_error(path + ": no channel " + names[c]);
    // OpenEXR addresses the slice from the data window's origin.
    char* base = reinterpret_cast<char*>(im.rgba.data() + c) - static_cast<std::ptrdiff_t>(dw.min.x * pixel) -
                 static_cast<std::ptrdiff_t>(dw.min.y * row);
    frame.insert(names[c], Imf::Slice(Imf::FLOAT, base, pixel, row));
  }
  file.setFrameBuffer(frame);
  file.readPixels(dw.min.y, dw.max.y);
  return im;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 5 || std::string(argv[3]) != "--tolerance") {
    std::fprintf(stderr, "usage: compare_exr CANDIDATE.exr REFERENCE.exr --tolerance REL [--floor-of-median F]\n");
    return 2;
  }
  double tolerance = 0, floor_of_median = 1e-3;
  Image a, b;
  try {
    tolerance = std::stod(argv[4]);
    if (argc == 7 && std::string(argv[5]) == "--floor-of-median") floor_of_median = std::stod(argv[6]);
    a = read_rgba(argv[1]);
    b = read_rgba(argv[2]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "compare_exr: %s\n", e.what());
    return 2;
  }
  if (a.width != b.width || a.height != b.height) {
    std::printf("{\"ok\":false,\"reason\":\"size %dx%d vs %dx%d\"}\n", a.width, a.height, b.width, b.height);
    return 1;
  }
  const std::size_t n = static_cast<std::size_t>(a.width) * static_cast<std::size_t>(a.height);
  std::vector<float> values;
  std::size_t alpha_mismatch = 0, rays = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (a.rgba[i * 4 + 3] != b.rgba[i * 4 + 3]) ++alpha_mismatch;
    if (b.rgba[i * 4 + 3] == 1.0f) {
      ++rays;
      for (int c = 0; c < 3; ++c) values.push_back(std::abs(b.rgba[i * 4 + c]));
    }
  }
  double median = 0;
  if (!values.empty()) {
    std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2), values.end());
    median = values[values.size() / 2];
  }
  const double floor = floor_of_median * median;
  double max_rel = 0, max_abs = 0;
  std::size_t differing = 0, max_i = 0;
  bool finite = true;
  for (std::size_t i = 0; i < n; ++i) {
    if (b.rgba[i * 4 + 3] != 1.0f) continue;
    bool differs = false;
    for (int c = 0; c < 3; ++c) {
      const double x = a.rgba[i * 4 + c], y = b.rgba[i * 4 + c];
      if (!std::isfinite(x) || !std::isfinite(y)) finite = false;
      const double d = std::abs(x - y);
      const double rel = d / std::max(std::abs(y), floor);
      if (d != 0) differs = true;
      max_abs = std::max(max_abs, d);
      if (rel > max_rel) max_rel = rel, max_i = i;
    }
    if (differs) ++differing;
  }
  const bool ok = finite && alpha_mismatch == 0 && median > 0 && max_rel <= tolerance;
  std::printf(
      "{\"ok\":%s,\"width\":%d,\"height\":%d,\"pixels_with_ray\":%zu,\"alpha_mismatches\":%zu,"
      "\"finite\":%s,\"reference_median\":%.9g,\"floor\":%.9g,\"max_rel\":%.9g,\"max_abs\":%.9g,"
      "\"max_at\":[%zu,%zu],\"pixels_differing\":%zu,\"tolerance\":%.9g}\n",
      ok ? "true" : "false", a.width, a.height, rays, alpha_mismatch, finite ? "true" : "false", median, floor,
      max_rel, max_abs, max_i % static_cast<std::size_t>(a.width), max_i / static_cast<std::size_t>(a.width),
      differing, tolerance);
  return ok ? 0 : 1;
}
