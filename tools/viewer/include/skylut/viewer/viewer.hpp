// `skylut view`: Smutny 2021's interactive sky app rebuilt on the library (docs/viewer.md). A
// GLFW window draws the sky with the GLSL 330 runtime (runtime_glsl/), a Dear ImGui panel edits
// every atmosphere parameter, and each edit re-bakes the tables in the background with the
// OpenCL generator while the old tables stay on screen. Headless runs (--frames, --script,
// --screenshot) drive the same code under Xvfb for the tests and the docs' screenshots.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>

namespace skylut::viewer {

// A rejected option, file or script: exit code 2 (the CLI's kExitInvalidInput).
class ViewerInputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};
// No display, no OpenGL 3.3 context, a shader that does not compile: exit code 1.
class ViewerError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline constexpr int kViewerExitOk = 0;
inline constexpr int kViewerExitFailure = 1;
inline constexpr int kViewerExitInvalidInput = 2;
// No window could be opened (no X server, no GLX): distinct so scripts and tests can tell
// "nothing to draw on" from a failure of the viewer itself.
inline constexpr int kViewerExitNoDisplay = 3;

struct ViewerOptions {
  // Where the atmosphere comes from: at most one of the three (none: preset "earth").
  std::string preset;                 // --preset NAME
  std::filesystem::path atmosphere;   // --atmosphere FILE
  std::filesystem::path lut_dir;      // --lut DIR: start with these tables (edits re-bake)

  int width = 1280, height = 720;     // window size, pixels, 16..8192
  int frames = 0;                     // --frames N: exit after N frames (0: run until closed)
  std::filesystem::path screenshot;   // --screenshot FILE.png: written after the last frame
  std::filesystem::path script;       // --script FILE: timed events (docs/viewer.md)
  std::filesystem::path log_file;     // --log FILE (empty: default_log_path())
  std::filesystem::path screenshot_dir = ".";  // where F12 / P screenshots go

  // Table sizes of every bake, as `skylut bake` spells them (empty: the bake defaults).
  std::string size_transmittance;     // MUxR
  std::string size_scattering;        // RxMUxMU_SxNU
  std::string device;                 // OpenCL device: index or name substring
  // The scene profile of every bake (docs/profiles.md): a built-in name or a profile file;
  // empty: the --lut directory's own profile, else "full". The panel's combo switches it.
  std::string profile;                // --profile NAME|FILE

  // Start-up state (also reachable from the panel and the script).
  double sun_elevation_deg = 10.0;    // [-90, 90]
  double sun_azimuth_deg = 0.0;       // compass bearing, [-360, 360]
  double exposure_ev = 0.0;           // [-16, 16]
  std::string mode = "lut";           // lut | raymarch | error | skyview
  bool hide_ui = false;               // --no-ui: no panels (F1 toggles)
  bool vsync = true;                  // --no-vsync: swap without waiting (frame-time numbers)
};

// Throws ViewerInputError naming the option, the value and what is allowed.
void validate_viewer_options(const ViewerOptions& options);

// ${XDG_STATE_HOME:-$HOME/.local/state}/skylut/view.log, or ./skylut-view.log without HOME.
std::filesystem::path default_log_path();

// Opens the window and runs until it is closed (or for options.frames frames). Returns the
// process exit code (kViewer*); errors are printed on stderr and written to the log.
int run_viewer(const ViewerOptions& options);

}  // namespace skylut::viewer
