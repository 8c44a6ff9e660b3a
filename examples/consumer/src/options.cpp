#include "options.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace consumer {
namespace {

double number(const std::string& option, const std::string& text) {
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || !std::isfinite(v))
    throw std::invalid_argument(option + ": expected a number, got '" + text + "'");
  return v;
}

int pixels(const std::string& option, const std::string& text) {
  const double v = number(option, text);
  if (v != std::floor(v) || v < 1 || v > 8192)
    throw std::invalid_argument(option + ": expected an integer from 1 to 8192, got '" + text + "'");
  return static_cast<int>(v);
}

}  // namespace

std::string usage() {
  return "usage: skylut_consumer --lut DIR --out FILE.exr [--width W] [--height H]\n"
         "         [--camera-altitude M] [--view-zenith DEG] [--view-azimuth DEG] [--fov DEG]\n"
         "         [--sun-zenith DEG] [--sun-azimuth DEG] [--glsl-dir DIR] [--shader FILE]\n"
         "       skylut_consumer --version\n"
         "A perspective camera with the conventions of `skylut render --projection perspective`\n"
         "(docs/cli.md), so both render the same view.\n";
}

Options parse_options(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string name = argv[i];
    if (name == "--version") {
      o.version = true;
      continue;
    }
    if (i + 1 >= argc) throw std::invalid_argument(name + ": missing value");
    const std::string value = argv[++i];
    if (name == "--lut") o.lut_dir = value;
    else if (name == "--out") o.out_exr = value;
    else if (name == "--glsl-dir") o.glsl_dir = value;
    else if (name == "--shader") o.shader = value;
    else if (name == "--width") o.camera.width_px = pixels(name, value);
    else if (name == "--height") o.camera.height_px = pixels(name, value);
    else if (name == "--camera-altitude") o.camera.altitude_m = number(name, value);
    else if (name == "--view-zenith") o.camera.view_zenith_deg = number(name, value);
    else if (name == "--view-azimuth") o.camera.view_azimuth_deg = number(name, value);
    else if (name == "--fov") o.camera.fov_deg = number(name, value);
    else if (name == "--sun-zenith") o.sun.zenith_deg = number(name, value);
    else if (name == "--sun-azimuth") o.sun.azimuth_deg = number(name, value);
    else throw std::invalid_argument("unknown option " + name);
  }
  if (o.version) return o;
  if (o.lut_dir.empty() || o.out_exr.empty()) throw std::invalid_argument("--lut and --out are required");
  if (!(o.camera.fov_deg > 0 && o.camera.fov_deg < 180))
    throw std::invalid_argument("--fov: expected 0 < DEG < 180");
  if (!(o.camera.altitude_m >= 0)) throw std::invalid_argument("--camera-altitude: expected >= 0");
  return o;
}

}  // namespace consumer
