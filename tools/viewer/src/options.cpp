// Options of `skylut view` (viewer.hpp): validation and the default log path, without a
// display, so the tests check them directly.
#include <cstdlib>
#include <sstream>
#include <iomanip>

#include "skylut/viewer/viewer.hpp"

#include "skylut/scene_profiles/scene_profile.hpp"
#include "skylut/viewer/viewer_params.hpp"

namespace skylut::viewer {
namespace {

constexpr int kMaxSize = 8192;  // per side, as `skylut render`

std::string fmt(double v, int precision) {
  std::ostringstream s;
  s << std::setprecision(precision) << v;
  return s.str();
}

}  // namespace

std::filesystem::path default_log_path() {
  if (const char* state = std::getenv("XDG_STATE_HOME"); state && *state)
    return std::filesystem::path(state) / "skylut" / "view.log";
  if (const char* home = std::getenv("HOME"); home && *home)
    return std::filesystem::path(home) / ".local" / "state" / "skylut" / "view.log";
  return "skylut-view.log";
}

void validate_viewer_options(const ViewerOptions& o) {
  const int sources = int(!o.preset.empty()) + int(!o.atmosphere.empty()) + int(!o.lut_dir.empty());
  if (sources > 1) throw ViewerInputError("--preset, --atmosphere and --lut exclude each other; give at most one");
  auto range = [](const std::string& name, double v, double lo, double hi) {
    if (!(v >= lo && v <= hi))
      throw ViewerInputError(name + " = " + fmt(v, 8) + " is out of range; allowed: " + fmt(lo, 8) + " <= value <= " + fmt(hi, 8));
  };
  range("--width", o.width, 16, kMaxSize);
  range("--height", o.height, 16, kMaxSize);
  range("--frames", o.frames, 0, 1e8);
  range("--sun-elevation", o.sun_elevation_deg, -90, 90);
  range("--sun-azimuth", o.sun_azimuth_deg, -360, 360);
  range("--exposure", o.exposure_ev, -16, 16);
  if (!o.profile.empty()) {
    try {
      (void)scene_profiles::load_profile(o.profile);
    } catch (const scene_profiles::ProfileError& e) {
      throw ViewerInputError(std::string("--profile: ") + e.what());
    }
  }
  if (!render_mode_index(o.mode)) throw ViewerInputError("--mode = '" + o.mode + "' is not one of lut, raymarch, error, skyview");
  if (!o.screenshot.empty() && o.frames == 0)
    throw ViewerInputError("--screenshot needs --frames N (it is written after the last frame)");
  if (!o.screenshot.empty() && o.screenshot.extension() != ".png")
    throw ViewerInputError("--screenshot = '" + o.screenshot.string() + "' must end in .png");
  if (!o.lut_dir.empty() && !std::filesystem::is_directory(o.lut_dir))
    throw ViewerInputError("--lut = '" + o.lut_dir.string() + "' is not a directory");
  if (!o.screenshot_dir.empty() && !std::filesystem::is_directory(o.screenshot_dir))
    throw ViewerInputError("--screenshot-dir = '" + o.screenshot_dir.string() + "' is not a directory");
}

}  // namespace skylut::viewer
