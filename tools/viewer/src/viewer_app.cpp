// `skylut view` (viewer.hpp): window, OpenGL 3.3 sky pass, Dear ImGui panel, input, script,
// background bakes, screenshots, metrics and the log. The pieces that need no display
// (parameters, script, camera, baker) are in their own files and unit-tested.
#define GL_GLEXT_PROTOTYPES 1
#include <GL/glcorearb.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <unistd.h>

#include "bake_worker.hpp"
#include "skyview_pass.hpp"
#include "skylut/lut_formats/atomic_file.hpp"
#include "skylut/render/gpu_sky.hpp"
#include "skylut/render/raymarch_limits.hpp"
#include "skylut/accuracy/median.hpp"
#include "skylut/atmosphere/atmosphere.hpp"
#include "skylut/runtime_cpp/cpu_sampler.hpp"
#include "skylut/runtime_cpp/engine_tables.hpp"
#include "skylut/generator/generator.hpp"
#include "skylut/render/image_output.hpp"
#include "skylut/lut_formats/lut_file.hpp"
#include "skylut/scene_profiles/option_text.hpp"
#include "skylut/scene_profiles/scene_profile.hpp"
#include "skylut/viewer/viewer.hpp"
#include "skylut/viewer/viewer_camera.hpp"
#include "skylut/viewer/viewer_params.hpp"
#include "skylut/viewer/viewer_script.hpp"
#include "viewer_shaders.hpp"

namespace skylut::viewer {
namespace {

constexpr double kScriptDt = 1.0 / 60.0;     // simulated seconds per frame of a scripted run
constexpr double kBakeWaitTimeoutS = 300.0;  // wait_bake / the first tables: 100x a bake here

// ---- log ---------------------------------------------------------------------------------

class Log {
 public:
  explicit Log(const std::filesystem::path& path) : path_(path) {
    std::error_code ec;
    if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path(), ec);
    out_.open(path, std::ios::app);
    if (!out_) std::cerr << "skylut view: warning: cannot write the log " << path << "; logging to stderr only\n";
  }
  void info(const std::string& m) { write("info", m, false); }
  void warn(const std::string& m) { write("warn", m, true); }
  void error(const std::string& m) { write("error", m, true); }
  const std::filesystem::path& path() const { return path_; }

 private:
  void write(const char* level, const std::string& m, bool to_stderr) {
    const auto now = std::chrono::system_clock::now();
    const std::time_t t = std::chrono::system_clock::to_time_t(now);
    std::tm tm{};
    localtime_r(&t, &tm);
    const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() % 1000;
    std::ostringstream line;
    line << std::put_time(&tm, "%Y-%m-%d %H:%M:%S") << '.' << std::setw(3) << std::setfill('0') << ms << " ["
         << level << "] " << m;
    if (out_) out_ << line.str() << std::endl;  // flushed: the log must survive a crash
    if (to_stderr) std::cerr << "skylut view: " << level << ": " << m << '\n';
  }
  std::filesystem::path path_;
  std::ofstream out_;
};

// ---- small helpers -----------------------------------------------------------------------

std::string fmt(double v, int precision = 3) {
  std::ostringstream s;
  s << std::setprecision(precision) << v;
  return s.str();
}

// Milliseconds with one decimal (fmt's 3 significant digits would print 1.1e+03).
std::string ms(double v) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(1) << v;
  return s.str();
}


// Parses "AxB" / "AxBxCxD" as `skylut bake` takes them (skylut::scene_profiles::parse_size, option_text.hpp).
std::vector<int> table_size_option(const std::string& text, std::size_t parts, const std::string& option) {
  try {
    return skylut::scene_profiles::parse_size(option, text, parts, parts == 2 ? "MUxR (integers joined by 'x', e.g. 256x64)"
                                                              : "RxMUxMU_SxNU (integers joined by 'x', e.g. 40x112x40x10)");
  } catch (const std::invalid_argument& e) {
    throw ViewerInputError(e.what());
  }
}

// ---- GL ----------------------------------------------------------------------------------

GLuint compile_shader(GLenum type, const std::string& source, const char* what) {
  const GLuint s = glCreateShader(type);
  const char* text = source.c_str();
  glShaderSource(s, 1, &text, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    GLint n = 0;
    glGetShaderiv(s, GL_INFO_LOG_LENGTH, &n);
    std::string log(static_cast<std::size_t>(std::max(n, 1)), '\0');
    glGetShaderInfoLog(s, n, nullptr, log.data());
    glDeleteShader(s);
    throw ViewerError(std::string(what) + " does not compile: " + log);
  }
  return s;
}

struct SkyProgram {
  GLuint program = 0;
  GLint u_forward = -1, u_right = -1, u_up = -1, u_tan = -1, u_alt = -1, u_local_up = -1, u_sun = -1,
        u_mode = -1, u_have = -1, u_vsteps = -1, u_lsteps = -1, u_exposure = -1, u_albedo = -1,
        u_ground_sky = -1, u_ground_sky_count = -1, u_ground_sky_mu_lo = -1;
};

// `defines`: EngineTables::glsl_define_lines() of the tables on screen (the runtime's switches
// for a scene profile's tables, e.g. SKYLUT_NO_MIE), placed before the runtime as it requires.
SkyProgram build_sky_program(const std::string& defines) {
  std::string flat, vert, frag;
  for (const auto& [name, text] : detail::embedded_viewer_shaders()) {
    if (name == "skylut_glsl330.glsl") flat = text;
    if (name == "sky_view.vert") vert = text;
    if (name == "sky_view.frag") frag = text;
  }
  const GLuint vs = compile_shader(GL_VERTEX_SHADER, "#version 330 core\n" + vert, "the viewer's vertex shader");
  const GLuint fs = compile_shader(GL_FRAGMENT_SHADER, "#version 330 core\n" + defines + flat + "\n" + frag,
                                   "the viewer's fragment shader (skylut_glsl330.glsl + sky_view.frag)");
  SkyProgram p;
  p.program = glCreateProgram();
  glAttachShader(p.program, vs);
  glAttachShader(p.program, fs);
  glLinkProgram(p.program);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = 0;
  glGetProgramiv(p.program, GL_LINK_STATUS, &ok);
  if (!ok) {
    GLint n = 0;
    glGetProgramiv(p.program, GL_INFO_LOG_LENGTH, &n);
    std::string log(static_cast<std::size_t>(std::max(n, 1)), '\0');
    glGetProgramInfoLog(p.program, n, nullptr, log.data());
    throw ViewerError("the viewer's sky program does not link: " + log);
  }
  const GLuint prog = p.program;
  auto loc = [prog](const char* n) { return glGetUniformLocation(prog, n); };
  p.u_forward = loc("camera_forward");
  p.u_right = loc("camera_right");
  p.u_up = loc("camera_up");
  p.u_tan = loc("tan_half_fov");
  p.u_alt = loc("camera_altitude_m");
  p.u_local_up = loc("local_up");
  p.u_sun = loc("sun_dir");
  p.u_mode = loc("mode");
  p.u_have = loc("have_tables");
  p.u_vsteps = loc("view_steps");
  p.u_lsteps = loc("light_steps");
  p.u_exposure = loc("exposure_scale");
  p.u_albedo = loc("ground_albedo");
  p.u_ground_sky = loc("ground_sky");
  p.u_ground_sky_count = loc("ground_sky_count");
  p.u_ground_sky_mu_lo = loc("ground_sky_mu_lo");
  // Binding points 0 (tables) and 1 (ray-march); texture units 0, 1, 2 (docs/integrating.md).
  glUniformBlockBinding(prog, glGetUniformBlockIndex(prog, "SkylutBlock"), 0);
  glUniformBlockBinding(prog, glGetUniformBlockIndex(prog, "SkylutMarchBlock"), 1);
  glUseProgram(prog);
  glUniform1i(loc("transmittance_texture"), 0);
  glUniform1i(loc("rayleigh_texture"), 1);
  glUniform1i(loc("mie_texture"), 2);
  glUniform1i(loc("skyview_texture"), 3);
  glUseProgram(0);
  return p;
}

// The three textures of docs/integrating.md: RGBA32F, linear, clamp to edge, no mipmaps.
struct GpuTables {
  GLuint tex[3] = {0, 0, 0};
  bool present = false;
  std::size_t bytes = 0;

  void upload(const runtime_cpp::EngineTables& t) {
    if (!tex[0]) glGenTextures(3, tex);
    bytes = 0;
    // A scene profile may leave a component out (glsl_defines then has SKYLUT_NO_MIE or
    // SKYLUT_NO_RAYLEIGH and the shader never samples its unit).
    present = t.transmittance && (t.scattering_rayleigh || t.scattering_mie);
    if (!present) return;
    const auto& T = *t.transmittance;
    glBindTexture(GL_TEXTURE_2D, tex[0]);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, T.width, T.height, 0, GL_RGBA, GL_FLOAT, T.rgba.data());
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);  // the default needs mipmaps
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    bytes += T.bytes();
    for (int i : {1, 2}) {
      const auto& slot = i == 1 ? t.scattering_rayleigh : t.scattering_mie;
      if (!slot) continue;
      const auto& S = *slot;
      glBindTexture(GL_TEXTURE_3D, tex[i]);
      glTexImage3D(GL_TEXTURE_3D, 0, GL_RGBA32F, S.width, S.height, S.depth, 0, GL_RGBA, GL_FLOAT, S.rgba.data());
      glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
      glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
      for (GLenum w : {GL_TEXTURE_WRAP_S, GL_TEXTURE_WRAP_T, GL_TEXTURE_WRAP_R})
        glTexParameteri(GL_TEXTURE_3D, w, GL_CLAMP_TO_EDGE);
      bytes += S.bytes();
    }
    glBindTexture(GL_TEXTURE_3D, 0);
    glBindTexture(GL_TEXTURE_2D, 0);
  }
};

struct KeyBinding {
  const char* name;  // as in script_key_names()
  int glfw_key;
};
const KeyBinding kKeys[] = {{"W", GLFW_KEY_W},   {"A", GLFW_KEY_A},         {"S", GLFW_KEY_S},
                            {"D", GLFW_KEY_D},   {"Q", GLFW_KEY_Q},         {"E", GLFW_KEY_E},
                            {"LeftShift", GLFW_KEY_LEFT_SHIFT},             {"F12", GLFW_KEY_F12},
                            {"P", GLFW_KEY_P},   {"G", GLFW_KEY_G},         {"O", GLFW_KEY_O},
                            {"F1", GLFW_KEY_F1}, {"Escape", GLFW_KEY_ESCAPE}, {"M", GLFW_KEY_M},
                            {"Space", GLFW_KEY_SPACE}};

struct Dialog {
  char text[512] = {};
  void set(const std::string& s) { std::snprintf(text, sizeof text, "%s", s.c_str()); }
};

// ---- the app -----------------------------------------------------------------------------

class App {
 public:
  App(const ViewerOptions& options, Log& log) : opt_(options), log_(log) {}
  int run();

 private:
  // start-up
  void load_start_state();
  generator::BakeOptions bake_options() const;
  // per frame
  void apply_script(int frame);
  bool apply_set(const std::string& id, double value, const std::string& origin);
  void apply_action(const std::string& action, const std::string& path);
  void press_key(const std::string& name);
  void handle_input(double dt);
  void poll_bakes();
  void wait_for_bakes();
  void animate_sun(double dt);
  void draw_ui();
  void draw_sky(int fb_w, int fb_h);
  void screenshot(const std::filesystem::path& path, int fb_w, int fb_h);
  std::filesystem::path next_screenshot_path();
  // edits
  void edit_accepted(const EditResult& r, const std::string& what);
  void request_bake();
  // A new scene profile for every bake from now on (the panel's combo, the script's
  // profile:NAME): refused with a message if it contradicts the atmosphere or the sizes.
  void switch_profile(const scene_profiles::SceneProfile& profile);
  // The panel's switches (the script's ozone:on|off, multiple:approx|orders|none): the atmosphere's
  // absorbing layer removed or restored, the bake's multiple-scattering method; both re-bake.
  void set_absorption(bool on);
  void set_multiple_scattering(generator::MultipleScattering method);
  void upload_params();
  void match_program_to_tables();
  void build_skyview_program(const std::string& defines);
  void save_atmosphere(const std::filesystem::path& path);
  void bake_directory(const std::filesystem::path& path);

  const ViewerOptions& opt_;
  Log& log_;
  GLFWwindow* window_ = nullptr;
  Script script_;

  atmosphere::Atmosphere defaults_, atm_;        // the start atmosphere, the current (valid) one
  atmosphere::Atmosphere tables_atm_;            // what the tables on screen were baked with
  // The absorbing layer (ozone) while it is switched off, to restore it.
  std::optional<atmosphere::AbsorptionComponent> removed_absorption_;
  generator::MultipleScattering multiple_scattering_ = generator::MultipleScattering::none;
  double exposure_reference_ = 1.0;  // mean E of the start atmosphere (see draw_sky)
  std::unique_ptr<BakeWorker> worker_;
  std::string bake_error_;           // the last failed bake's message
  std::uint64_t pending_tables_ = 0; // id of the newest table request
  std::string refusal_;              // the last refused edit's message
  std::vector<std::string> warnings_;

  SkyProgram prog_;
  SkyViewPass skyview_;              // mode "skyview": the per-frame sky-view texture
  std::string program_defines_;      // the switches prog_ was compiled with
  GpuTables gpu_;
  GLuint ubo_[2] = {0, 0};
  GLuint vao_ = 0;
  runtime_cpp::EngineTables tables_;         // params of the tables on screen (the textures are on the GPU)
  std::vector<atmosphere::Rgb> ground_sky_;  // their sky light on the ground (BakeResult::ground_sky)

  FpsCamera camera_;
  double sun_elevation_deg_ = 10.0, sun_azimuth_deg_ = 0.0;
  bool animate_ = false;
  double animation_speed_deg_per_s_ = 5.0;
  double sun_path_deg_ = 10.0;       // position along the sunrise-to-sunset arc, [-6, 186]
  double animation_azimuth_deg_ = 0; // the arc's rising-side azimuth
  bool was_animating_ = false;
  double exposure_ev_ = 0.0;
  int mode_ = 0;
  int view_steps_ = 16, light_steps_ = 8;
  bool ui_visible_ = true;
  bool mouse_captured_ = false;
  double last_cursor_x_ = 0, last_cursor_y_ = 0;
  bool have_cursor_ = false;
  scene_profiles::SceneProfile profile_;         // the scene profile of the bakes (docs/profiles.md)
  bool profile_is_luts_ = false;      // it is the --lut directory's own (its sizes apply)

  // keys: held by the window or by the script (frames left)
  std::map<std::string, int> script_held_;
  std::map<int, bool> was_down_;
  std::vector<std::string> pressed_;  // edges this frame

  std::vector<std::filesystem::path> screenshot_requests_;
  int screenshot_counter_ = 0;
  bool quit_ = false;

  // metrics
  std::vector<double> frame_ms_, gpu_ms_, build_ms_;  // build: the sky-view pass (mode skyview)
  double last_frame_ms_ = 0, last_gpu_ms_ = 0, last_build_ms_ = 0, last_bake_s_ = 0;
  int bakes_done_ = 0;

  Dialog save_path_, bake_path_;
};

generator::BakeOptions App::bake_options() const {
  generator::BakeOptions b;
  try {
    b = generator::apply_profile(b, profile_, atm_);
  } catch (const scene_profiles::ProfileError& e) {
    throw ViewerInputError(e.what());
  }
  if (!opt_.lut_dir.empty() && profile_is_luts_) {
    // Re-bakes keep the sizes of the tables the viewer started with.
    const lut_formats::Manifest m = lut_formats::read_manifest(opt_.lut_dir);
    for (const auto& e : m.tables) {
      if (e.kind == lut_formats::TableKind::transmittance) {
        b.transmittance_size_mu = e.meta.size_mu;
        b.transmittance_size_r = e.meta.size_r;
      } else {
        b.scattering_size_r = e.meta.size_r;
        b.scattering_size_mu = e.meta.size_mu;
        b.scattering_size_mu_s = e.meta.size_mu_s;
        b.scattering_size_nu = e.meta.size_nu;
      }
    }
    if (m.transmittance_samples > 0) b.transmittance_samples = m.transmittance_samples;
    if (m.scattering_samples > 0) b.scattering_samples = m.scattering_samples;
  }
  if (!opt_.size_transmittance.empty()) {
    const auto s = table_size_option(opt_.size_transmittance, 2, "--size-transmittance");
    b.transmittance_size_mu = s[0];
    b.transmittance_size_r = s[1];
  }
  if (!opt_.size_scattering.empty()) {
    const auto s = table_size_option(opt_.size_scattering, 4, "--size-scattering");
    b.scattering_size_r = s[0];
    b.scattering_size_mu = s[1];
    b.scattering_size_mu_s = s[2];
    b.scattering_size_nu = s[3];
  }
  b.device = opt_.device;
  b.multiple_scattering = multiple_scattering_;
  try {
    generator::validate_bake_options(b);
  } catch (const std::invalid_argument& e) {
    throw ViewerInputError(e.what());
  }
  return b;
}

void App::load_start_state() {
  if (!opt_.lut_dir.empty()) {
    const lut_formats::Manifest m = lut_formats::read_manifest(opt_.lut_dir);
    defaults_ = atmosphere::parse_atmosphere_json(m.atmosphere_json, opt_.lut_dir.string() + "/skylut.json");
    // Re-bakes keep the directory's multiple-scattering method (the Scattering switch shows it),
    // which its multiple-scattering file records.
    for (const lut_formats::ManifestEntry& e : m.tables)
      if (e.meta.multiple)
        if (const auto method = generator::parse_multiple_scattering(e.meta.multiple_scattering))
          multiple_scattering_ = *method;
  } else if (!opt_.atmosphere.empty()) {
    defaults_ = atmosphere::load_atmosphere_file(opt_.atmosphere);
  } else {
    defaults_ = atmosphere::preset_atmosphere(opt_.preset.empty() ? "earth" : opt_.preset);
  }
  atm_ = defaults_;
  // The scene profile: --profile, else the --lut directory's own, else "full".
  if (!opt_.profile.empty()) {
    profile_ = scene_profiles::load_profile(opt_.profile);
  } else if (!opt_.lut_dir.empty()) {
    const std::string json = lut_formats::read_manifest(opt_.lut_dir).profile_json;
    profile_ = json.empty() ? scene_profiles::builtin_profile("full") : scene_profiles::parse_profile_json(json, opt_.lut_dir.string() + "/skylut.json");
    profile_is_luts_ = true;
  } else {
    profile_ = scene_profiles::builtin_profile("full");
  }
  const auto& E = defaults_.solar_irradiance;
  exposure_reference_ = (E[0] + E[1] + E[2]) / 3.0;
  if (!(exposure_reference_ > 0)) exposure_reference_ = 1.0;  // black sun: any scale shows black
  if (!opt_.script.empty()) script_ = load_script(opt_.script);
  sun_elevation_deg_ = opt_.sun_elevation_deg;
  sun_azimuth_deg_ = opt_.sun_azimuth_deg;
  sun_path_deg_ = sun_elevation_deg_;
  exposure_ev_ = opt_.exposure_ev;
  mode_ = *render_mode_index(opt_.mode);
  ui_visible_ = !opt_.hide_ui;
  camera_.set_planet_radius(atm_.bottom_radius_m);
  // Smutny 2021's start: on the ground, looking at the horizon towards the sun.
  camera_.jump_to_ground(2.0, sun_azimuth_deg_);
  camera_.set_orientation(sun_azimuth_deg_, 5.0);
  save_path_.set("atmosphere.json");
  bake_path_.set("skylut_view_bake");
}

int App::run() {
  load_start_state();
  const generator::BakeOptions bake = bake_options();
  log_.info("skylut view: atmosphere '" + atm_.name + "', bake sizes transmittance " +
            std::to_string(bake.transmittance_size_mu) + "x" + std::to_string(bake.transmittance_size_r) +
            ", scattering " + std::to_string(bake.scattering_size_r) + "x" + std::to_string(bake.scattering_size_mu) +
            "x" + std::to_string(bake.scattering_size_mu_s) + "x" + std::to_string(bake.scattering_size_nu));

  if (!glfwInit()) throw ViewerError("no display: GLFW cannot initialise (is DISPLAY set and an X server running?)");
  struct GlfwGuard {
    ~GlfwGuard() { glfwTerminate(); }
  } glfw_guard;
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  window_ = glfwCreateWindow(opt_.width, opt_.height, "skylut view", nullptr, nullptr);
  if (!window_) throw ViewerError("no display: cannot open an OpenGL 3.3 core window");
  glfwMakeContextCurrent(window_);
  glfwSwapInterval(opt_.vsync ? 1 : 0);
  log_.info(std::string("OpenGL ") + reinterpret_cast<const char*>(glGetString(GL_VERSION)) + ", renderer " +
            reinterpret_cast<const char*>(glGetString(GL_RENDERER)));

  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  // Window positions persist next to the log in interactive use (Smutny 2021's imgui.ini);
  // scripted runs use none, so every run starts from the same layout.
  static std::string ini_path;
  ini_path = (log_.path().has_parent_path() ? log_.path().parent_path() : std::filesystem::path(".")) / "view_imgui.ini";
  ImGui::GetIO().IniFilename = (opt_.frames > 0 || !opt_.script.empty()) ? nullptr : ini_path.c_str();
  ImGui::StyleColorsDark();
  ImGui_ImplGlfw_InitForOpenGL(window_, true);
  ImGui_ImplOpenGL3_Init("#version 330 core");
  struct ImGuiGuard {
    ~ImGuiGuard() {
      ImGui_ImplOpenGL3_Shutdown();
      ImGui_ImplGlfw_Shutdown();
      ImGui::DestroyContext();
    }
  } imgui_guard;

  prog_ = build_sky_program(program_defines_);
  build_skyview_program(program_defines_);
  glGenVertexArrays(1, &vao_);
  glGenBuffers(2, ubo_);

  // The first tables: from --lut at once, else baked in the background. Until they arrive the
  // sky is ray-marched (the shader falls back); scripted runs wait so frame 0 has tables.
  if (!opt_.lut_dir.empty()) {
    const auto t0 = std::chrono::steady_clock::now();
    tables_ = runtime_cpp::load_engine_tables(opt_.lut_dir);
    if (tables_.transmittance && (tables_.scattering_rayleigh || tables_.scattering_mie))
      ground_sky_ = runtime_cpp::ground_sky_irradiance(runtime_cpp::CpuSampler::load(opt_.lut_dir), kGroundSkyMuLo,
                                                       kGroundSkySamples);
    tables_atm_ = atm_;
    gpu_.upload(tables_);
    match_program_to_tables();
    last_bake_s_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    log_.info("loaded tables from " + opt_.lut_dir.string() + " in " + fmt(last_bake_s_) + " s, " +
              std::to_string(gpu_.bytes) + " bytes");
  }
  worker_ = std::make_unique<BakeWorker>(bake);
  if (opt_.lut_dir.empty()) {
    pending_tables_ = worker_->request_tables(atm_);
    log_.info("baking the first tables in the background");
    if (opt_.frames > 0 || !opt_.script.empty()) wait_for_bakes();
  }
  upload_params();

  const int frame_limit = opt_.frames;
  int frame = 0;
  double last_time = glfwGetTime();
  while (!glfwWindowShouldClose(window_) && !quit_) {
    glfwPollEvents();
    const double now = glfwGetTime();
    const double real_dt = now - last_time;
    last_time = now;
    const bool scripted = frame_limit > 0 || !opt_.script.empty();
    const double dt = scripted ? kScriptDt : std::min(real_dt, 0.25);

    poll_bakes();
    pressed_.clear();
    apply_script(frame);
    handle_input(dt);
    animate_sun(dt);

    int fb_w = 0, fb_h = 0;
    glfwGetFramebufferSize(window_, &fb_w, &fb_h);
    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    if (ui_visible_) draw_ui();
    ImGui::Render();

    draw_sky(fb_w, fb_h);
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());

    for (const auto& path : screenshot_requests_) screenshot(path, fb_w, fb_h);
    screenshot_requests_.clear();
    const bool last = frame_limit > 0 && frame + 1 >= frame_limit;
    if (last && !opt_.screenshot.empty()) screenshot(opt_.screenshot, fb_w, fb_h);

    glfwSwapBuffers(window_);
    const double frame_ms = (glfwGetTime() - now) * 1e3;
    last_frame_ms_ = frame_ms;
    frame_ms_.push_back(frame_ms);
    ++frame;
    if (last) break;
  }

  // Let a bake to a directory finish: it is the user's file. A table bake nobody will see is
  // dropped if it has not started (the generator cannot stop one in flight).
  worker_->drop_queued_tables();
  if (worker_->busy()) log_.info("waiting for the bake in flight before exiting");
  worker_->wait_idle(kBakeWaitTimeoutS);
  poll_bakes();
  worker_.reset();

  // Frame 0 includes shader compilation in the driver: left out of the statistics.
  std::vector<double> steady(frame_ms_.size() > 1 ? frame_ms_.begin() + 1 : frame_ms_.begin(), frame_ms_.end());
  std::ostringstream summary;
  summary << frame << " frames at " << opt_.width << "x" << opt_.height << ", mode " << render_mode_names()[mode_]
          << ": median frame " << ms(accuracy::median(steady)) << " ms, median sky pass " << ms(accuracy::median(gpu_ms_))
          << " ms (draw + glFinish)";
  if (!build_ms_.empty()) summary << ", median sky-view build " << ms(accuracy::median(build_ms_)) << " ms";
  summary << ", " << bakes_done_ << " bakes, last bake " << fmt(last_bake_s_) << " s";
  log_.info("exit: " + summary.str());
  std::cerr << "skylut view: " << summary.str() << '\n';

  glDeleteBuffers(2, ubo_);
  glDeleteVertexArrays(1, &vao_);
  if (gpu_.tex[0]) glDeleteTextures(3, gpu_.tex);
  glDeleteProgram(prog_.program);
  skyview_.release();
  glfwDestroyWindow(window_);
  return kViewerExitOk;
}

void App::wait_for_bakes() {
  if (!worker_) return;
  if (!worker_->wait_idle(kBakeWaitTimeoutS)) log_.warn("a bake is still running after " + fmt(kBakeWaitTimeoutS) + " s");
  poll_bakes();
}

void App::poll_bakes() {
  while (auto r = worker_ ? worker_->poll() : std::nullopt) {
    if (!r->ok) {
      bake_error_ = r->error;
      log_.error("bake failed: " + r->error + (gpu_.present ? " (the previous tables stay on screen)" : ""));
      continue;
    }
    bake_error_.clear();
    for (const auto& w : r->warnings) log_.warn("bake: " + w);
    warnings_ = r->warnings;
    if (!r->directory.empty()) {
      log_.info("baked to " + r->directory.string() + " in " + fmt(r->wall_s) + " s");
      continue;
    }
    if (r->id != pending_tables_) continue;  // superseded by a newer request: never shown
    tables_ = std::move(r->tables);
    ground_sky_ = std::move(r->ground_sky);
    tables_atm_ = r->atmosphere;
    gpu_.upload(tables_);
    match_program_to_tables();
    last_bake_s_ = r->wall_s;
    ++bakes_done_;
    log_.info("new tables on screen: bake " + fmt(r->wall_s) + " s, " + std::to_string(gpu_.bytes) + " bytes");
    upload_params();
  }
}

void App::match_program_to_tables() {
  const std::string defines = tables_.glsl_define_lines();
  if (defines == program_defines_) return;
  SkyProgram p = build_sky_program(defines);  // throws before the old program is dropped
  build_skyview_program(defines);
  glDeleteProgram(prog_.program);
  prog_ = p;
  program_defines_ = defines;
  log_.info("sky program rebuilt for the tables' runtime switches: " + (defines.empty() ? "none" : defines));
}

void App::build_skyview_program(const std::string& defines) {
  std::string flat, vert, frag;
  for (const auto& [name, text] : detail::embedded_viewer_shaders()) {
    if (name == "skylut_glsl330.glsl") flat = text;
    if (name == "sky_view.vert") vert = text;
    if (name == "skyview_build.frag") frag = text;
  }
  skyview_.build_program(flat, vert, frag, defines);
}

void App::upload_params() {
  // The tables' block: the baked atmosphere, with the render-time values (E, Mie g and phase)
  // of the current one, which the tables do not hold.
  atmosphere::Atmosphere render_atm = tables_atm_;
  render_atm.solar_irradiance = atm_.solar_irradiance;
  render_atm.mie_phase = atm_.mie_phase;
  runtime_cpp::SkylutParamsBlock table_block = tables_.params;
  if (gpu_.present) {
    const runtime_cpp::SkylutParamsBlock fresh = runtime_cpp::make_params_block(render_atm, nullptr, nullptr);
    for (int c = 0; c < 3; ++c) table_block.solar_irradiance[c] = fresh.solar_irradiance[c];
    table_block.mie_g = fresh.mie_g;
    table_block.mie_phase_model = fresh.mie_phase_model;
  }
  const runtime_cpp::SkylutParamsBlock march_block = runtime_cpp::make_params_block(atm_, nullptr, nullptr);
  glBindBuffer(GL_UNIFORM_BUFFER, ubo_[0]);
  glBufferData(GL_UNIFORM_BUFFER, sizeof table_block, &table_block, GL_DYNAMIC_DRAW);
  glBindBuffer(GL_UNIFORM_BUFFER, ubo_[1]);
  glBufferData(GL_UNIFORM_BUFFER, sizeof march_block, &march_block, GL_DYNAMIC_DRAW);
  glBindBuffer(GL_UNIFORM_BUFFER, 0);
}

void App::switch_profile(const scene_profiles::SceneProfile& profile) {
  const scene_profiles::SceneProfile old = profile_;
  const bool old_is_luts = profile_is_luts_;
  profile_ = profile;
  profile_is_luts_ = false;
  try {
    const generator::BakeOptions b = bake_options();
    if (worker_) worker_->set_options(b);
  } catch (const std::exception& e) {
    profile_ = old;
    profile_is_luts_ = old_is_luts;
    refusal_ = "scene profile \"" + profile.name + "\" refused: " + e.what();
    log_.warn(refusal_);
    return;
  }
  refusal_.clear();
  log_.info("scene profile " + profile.name + " (re-bake)");
  request_bake();
}

void App::set_absorption(bool on) {
  if (on == atm_.absorption.present) return;
  if (on && !removed_absorption_) {
    refusal_ = "ozone on refused: this atmosphere has no absorbing layer to restore";
    log_.warn(refusal_);
    return;
  }
  atmosphere::Atmosphere edited = atm_;
  edited.absorption = on ? *removed_absorption_ : atmosphere::AbsorptionComponent{};
  const EditResult r = validate_edit(atm_, edited);
  if (r.accepted) {
    if (on)
      removed_absorption_.reset();
    else
      removed_absorption_ = atm_.absorption;
    atm_ = edited;
  }
  edit_accepted(r, on ? "ozone on" : "ozone off");
}

void App::set_multiple_scattering(generator::MultipleScattering method) {
  if (method == multiple_scattering_) return;
  const generator::MultipleScattering old = multiple_scattering_;
  multiple_scattering_ = method;
  try {
    if (worker_) worker_->set_options(bake_options());
  } catch (const std::exception& e) {
    multiple_scattering_ = old;
    refusal_ = std::string("multiple scattering refused: ") + e.what();
    log_.warn(refusal_);
    return;
  }
  refusal_.clear();
  log_.info(std::string("multiple scattering ") + generator::to_string(method) + " (re-bake)");
  request_bake();
}

void App::request_bake() {
  if (!worker_) return;
  pending_tables_ = worker_->request_tables(atm_);
  log_.info("re-bake requested (" + std::to_string(pending_tables_) + ")");
}

void App::edit_accepted(const EditResult& r, const std::string& what) {
  if (!r.accepted) {
    refusal_ = r.message;
    log_.warn(what + ": " + r.message);
    return;
  }
  refusal_.clear();
  log_.info(what + (r.rebake ? " (re-bake)" : " (parameter block only)"));
  camera_.set_planet_radius(atm_.bottom_radius_m);
  if (r.rebake) request_bake();
  upload_params();
}

bool App::apply_set(const std::string& id, double value, const std::string& origin) {
  if (find_atmosphere_parameter(id)) {
    const EditResult r = apply_parameter(atm_, id, value);
    edit_accepted(r, origin + ": " + id + " = " + fmt(value, 8));
    return r.accepted;
  }
  const ViewParameter* p = find_view_parameter(id);
  if (!p) {
    refusal_ = "refused: " + id + " is not a parameter";
    log_.warn(origin + ": " + refusal_);
    return false;
  }
  const bool integral = id == "view.mode" || id == "sun.animate" || id == "ui.visible" ||
                        id == "raymarch.view_steps" || id == "raymarch.light_steps";
  if (!(value >= p->min && value <= p->max) || (integral && value != std::floor(value))) {
    refusal_ = "refused: " + id + " = " + fmt(value, 8) + " is out of range; allowed: " + fmt(p->min, 8) +
               " <= value <= " + fmt(p->max, 8) + (integral ? ", an integer" : "");
    log_.warn(origin + ": " + refusal_);
    return false;
  }
  if (id == "raymarch.view_steps" || id == "raymarch.light_steps") {
    // The ray-march's loop-pass bound on llvmpipe (skylut/render/raymarch_limits.hpp).
    const int v = id == "raymarch.view_steps" ? static_cast<int>(value) : view_steps_;
    const int l = id == "raymarch.light_steps" ? static_cast<int>(value) : light_steps_;
    if (const std::string why = render::raymarch_steps_problem(v, l); !why.empty()) {
      refusal_ = "refused: " + id + " = " + fmt(value, 8) + ": " + why;
      log_.warn(origin + ": " + refusal_);
      return false;
    }
  }
  if (id == "sun.elevation_deg") {
    sun_elevation_deg_ = value;
    was_animating_ = false;  // the animation restarts from here
  } else if (id == "sun.azimuth_deg") {
    sun_azimuth_deg_ = value;
    was_animating_ = false;
  } else if (id == "sun.animate") animate_ = value != 0;
  else if (id == "sun.animation_speed") animation_speed_deg_per_s_ = value;
  else if (id == "exposure.ev") exposure_ev_ = value;
  else if (id == "camera.altitude_m") {
    const double r0 = atm_.bottom_radius_m;
    // Along the local zenith of the current position: keeps the camera above the same spot.
    const auto up = camera_.local_up();
    const double r1 = r0 + value;
    camera_.set_position({up[0] * r1, up[1] * r1, up[2] * r1 - r0});
  } else if (id == "camera.yaw_deg") camera_.set_orientation(value, camera_.pitch_deg());
  else if (id == "camera.pitch_deg") camera_.set_orientation(camera_.yaw_deg(), value);
  else if (id == "camera.speed_m_per_s") camera_.speed_m_per_s = value;
  else if (id == "camera.fov_deg") camera_.fov_deg = value;
  else if (id == "view.mode") mode_ = static_cast<int>(value);
  else if (id == "raymarch.view_steps") view_steps_ = static_cast<int>(value);
  else if (id == "raymarch.light_steps") light_steps_ = static_cast<int>(value);
  else if (id == "ui.visible") ui_visible_ = value != 0;
  log_.info(origin + ": " + id + " = " + fmt(value, 8));
  return true;
}

void App::apply_action(const std::string& action, const std::string& path) {
  log_.info("action " + action + (path.empty() ? "" : " " + path));
  if (action == "ground") {
    camera_.jump_to_ground(2.0, camera_.yaw_deg());
  } else if (action == "space") {
    camera_.jump_to_space(space_view_altitude_m(atm_.bottom_radius_m, atm_.top_radius_m));
  } else if (action == "screenshot") {
    screenshot_requests_.push_back(path.empty() ? next_screenshot_path() : std::filesystem::path(path));
  } else if (action == "save_atmosphere") {
    save_atmosphere(path);
  } else if (action == "bake_directory") {
    bake_directory(path);
  } else if (action == "wait_bake") {
    wait_for_bakes();
  } else if (action == "quit") {
    quit_ = true;
  } else if (action == "toggle_ui") {
    ui_visible_ = !ui_visible_;
  } else if (action.rfind("profile:", 0) == 0) {
    try {
      switch_profile(scene_profiles::builtin_profile(action.substr(8)));
    } catch (const scene_profiles::ProfileError& e) {
      refusal_ = e.what();
      log_.warn(refusal_);
    }
  } else if (action == "ozone:on" || action == "ozone:off") {
    set_absorption(action == "ozone:on");
  } else if (action.rfind("multiple:", 0) == 0) {
    if (const auto m = generator::parse_multiple_scattering(action.substr(9))) set_multiple_scattering(*m);
  } else if (action.rfind("defaults:", 0) == 0) {
    const std::string group = action.substr(9);
    edit_accepted(reset_group(atm_, defaults_, group), "defaults " + group);
  }
}

void App::apply_script(int frame) {
  for (auto& [name, left] : script_held_) left = std::max(0, left - 1);
  for (const ScriptEvent* e : script_.events_at(frame)) {
    switch (e->kind) {
      case EventKind::set:
        apply_set(e->name, e->value, "script frame " + std::to_string(frame));
        break;
      case EventKind::key:
        press_key(e->name);
        script_held_[e->name] = e->hold_frames;
        break;
      case EventKind::action:
        apply_action(e->name, e->path);
        break;
    }
  }
}

void App::press_key(const std::string& name) { pressed_.push_back(name); }

void App::handle_input(double dt) {
  ImGuiIO& io = ImGui::GetIO();
  const bool keyboard_free = !io.WantCaptureKeyboard || mouse_captured_;
  auto held = [&](const std::string& name) {
    auto it = script_held_.find(name);
    if (it != script_held_.end() && it->second > 0) return true;
    if (!keyboard_free) return false;
    for (const auto& k : kKeys)
      if (name == k.name) return glfwGetKey(window_, k.glfw_key) == GLFW_PRESS;
    return false;
  };
  // Window key edges (pressed this frame).
  for (const auto& k : kKeys) {
    const bool down = glfwGetKey(window_, k.glfw_key) == GLFW_PRESS;
    if (down && !was_down_[k.glfw_key] && keyboard_free) pressed_.push_back(k.name);
    was_down_[k.glfw_key] = down;
  }
  if (glfwGetKey(window_, GLFW_KEY_Q) == GLFW_PRESS &&
      (glfwGetKey(window_, GLFW_KEY_LEFT_CONTROL) == GLFW_PRESS || glfwGetKey(window_, GLFW_KEY_RIGHT_CONTROL) == GLFW_PRESS))
    quit_ = true;

  for (const auto& name : pressed_) {
    if (name == "F12" || name == "P") screenshot_requests_.push_back(next_screenshot_path());
    else if (name == "G") apply_action("ground", "");
    else if (name == "O") apply_action("space", "");
    else if (name == "F1") ui_visible_ = !ui_visible_;
    else if (name == "M") mode_ = (mode_ + 1) % static_cast<int>(render_mode_names().size());
    else if (name == "Space") animate_ = !animate_;
    else if (name == "Escape") {
      // Smutny 2021's ESC: toggles between the panel and camera control (mouse look).
      mouse_captured_ = !mouse_captured_;
      glfwSetInputMode(window_, GLFW_CURSOR, mouse_captured_ ? GLFW_CURSOR_DISABLED : GLFW_CURSOR_NORMAL);
      have_cursor_ = false;
    }
  }

  // Mouse look: while captured, or while the right button is held outside the panel.
  const bool right_drag = glfwGetMouseButton(window_, GLFW_MOUSE_BUTTON_RIGHT) == GLFW_PRESS && !io.WantCaptureMouse;
  double cx = 0, cy = 0;
  glfwGetCursorPos(window_, &cx, &cy);
  if ((mouse_captured_ || right_drag) && have_cursor_) camera_.look(cx - last_cursor_x_, cy - last_cursor_y_);
  last_cursor_x_ = cx;
  last_cursor_y_ = cy;
  have_cursor_ = true;

  const double speed = camera_.speed_m_per_s * (held("LeftShift") ? 10.0 : 1.0) * dt;
  const double f = (held("W") ? 1.0 : 0.0) - (held("S") ? 1.0 : 0.0);
  const double r = (held("D") ? 1.0 : 0.0) - (held("A") ? 1.0 : 0.0);
  const double u = (held("E") ? 1.0 : 0.0) - (held("Q") ? 1.0 : 0.0);
  if (f != 0 || r != 0 || u != 0) camera_.move(f * speed, r * speed, u * speed);
}

void App::animate_sun(double dt) {
  if (!animate_) {
    was_animating_ = false;
    return;
  }
  if (!was_animating_) {  // starts from where the sun is, on the rising side of its arc
    animation_azimuth_deg_ = sun_azimuth_deg_;
    sun_path_deg_ = sun_elevation_deg_;
    was_animating_ = true;
  }
  sun_path_deg_ = advance_sun_path(sun_path_deg_, animation_speed_deg_per_s_ * dt);
  const SunPosition p = sun_on_path(sun_path_deg_, animation_azimuth_deg_);
  sun_elevation_deg_ = p.elevation_deg;
  sun_azimuth_deg_ = p.azimuth_deg;
}

void App::draw_sky(int fb_w, int fb_h) {
  glViewport(0, 0, fb_w, fb_h);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_BLEND);
  glDisable(GL_SCISSOR_TEST);
  // Timed on the CPU around the draw and a glFinish: GL timer queries on llvmpipe cover only
  // the command submission (measured: 4 ms of a 600 ms frame), not the deferred rasterisation.
  // The stall costs this viewer nothing (the frame is swapped right after).
  // Mode skyview: the frame's sky-view texture first (its own pass, timed on its own), for
  // the camera's altitude and the sun's zenith cosine there.
  const bool skyview = mode_ == 3 && gpu_.present;
  runtime_cpp::SkylutSkyViewBlock skyview_block{};
  if (skyview) {
    const DVec3 s = sun_direction(sun_elevation_deg_, sun_azimuth_deg_), up = camera_.local_up();
    const runtime_cpp::SkyViewSize skyview_size =
        runtime_cpp::skyview_size(tables_.params, render::kDefaultSkyViewRefinement);
    skyview_block = runtime_cpp::make_skyview_block(skyview_size, camera_.altitude_m(),
                                                    s[0] * up[0] + s[1] * up[1] + s[2] * up[2]);
    glBindBufferBase(GL_UNIFORM_BUFFER, 0, ubo_[0]);
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, gpu_.tex[0]);
    glActiveTexture(GL_TEXTURE1);
    glBindTexture(GL_TEXTURE_3D, gpu_.tex[1]);
    glActiveTexture(GL_TEXTURE2);
    glBindTexture(GL_TEXTURE_3D, gpu_.tex[2]);
    last_build_ms_ = skyview_.draw(skyview_block, skyview_size.blocks, vao_);
    build_ms_.push_back(last_build_ms_);
    glViewport(0, 0, fb_w, fb_h);
  }
  glFinish();
  const double t0 = glfwGetTime();
  glUseProgram(prog_.program);
  if (skyview) set_skyview_uniforms(prog_.program, skyview_block);
  const CameraFrame f = camera_.frame();
  auto v3 = [](GLint loc, const DVec3& v) {
    glUniform3f(loc, static_cast<float>(v[0]), static_cast<float>(v[1]), static_cast<float>(v[2]));
  };
  v3(prog_.u_forward, f.forward);
  v3(prog_.u_right, f.right);
  v3(prog_.u_up, f.up);
  const double tx = std::tan(camera_.fov_deg * 0.5 * 3.14159265358979323846 / 180.0);
  const double aspect = fb_h > 0 ? double(fb_w) / fb_h : 1.0;
  glUniform2f(prog_.u_tan, static_cast<float>(tx), static_cast<float>(tx / aspect));
  glUniform1f(prog_.u_alt, static_cast<float>(camera_.altitude_m()));
  v3(prog_.u_local_up, camera_.local_up());
  v3(prog_.u_sun, sun_direction(sun_elevation_deg_, sun_azimuth_deg_));
  glUniform1i(prog_.u_mode, mode_);
  glUniform1i(prog_.u_have, gpu_.present ? 1 : 0);
  glUniform1i(prog_.u_vsteps, view_steps_);
  glUniform1i(prog_.u_lsteps, light_steps_);
  // render's PNG exposure (image_output.hpp), normalised by the START atmosphere's mean E so
  // that the irradiance sliders brighten or dim the sky instead of being divided out.
  glUniform1f(prog_.u_exposure,
              static_cast<float>(render::kExposureScale * std::exp2(exposure_ev_) / exposure_reference_));
  glUniform3f(prog_.u_albedo, 0.1f, 0.1f, 0.08f);  // dark soil/grass: a ground, not a mirror
  {
    std::vector<float> sky(3 * kGroundSkySamples, 0.0f);
    const bool have_sky = ground_sky_.size() == static_cast<std::size_t>(kGroundSkySamples);
    for (std::size_t i = 0; have_sky && i < ground_sky_.size(); ++i)
      for (int c = 0; c < 3; ++c) sky[3 * i + c] = static_cast<float>(ground_sky_[i][c]);
    glUniform3fv(prog_.u_ground_sky, kGroundSkySamples, sky.data());
    glUniform1i(prog_.u_ground_sky_count, have_sky ? kGroundSkySamples : 0);
    glUniform1f(prog_.u_ground_sky_mu_lo, static_cast<float>(kGroundSkyMuLo));
  }
  glBindBufferBase(GL_UNIFORM_BUFFER, 0, ubo_[0]);
  glBindBufferBase(GL_UNIFORM_BUFFER, 1, ubo_[1]);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, gpu_.present ? gpu_.tex[0] : 0);
  glActiveTexture(GL_TEXTURE1);
  glBindTexture(GL_TEXTURE_3D, gpu_.present ? gpu_.tex[1] : 0);
  glActiveTexture(GL_TEXTURE2);
  glBindTexture(GL_TEXTURE_3D, gpu_.present ? gpu_.tex[2] : 0);
  glActiveTexture(GL_TEXTURE3);
  glBindTexture(GL_TEXTURE_2D, skyview ? skyview_.texture() : 0);
  glActiveTexture(GL_TEXTURE0);
  glBindVertexArray(vao_);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glBindVertexArray(0);
  glUseProgram(0);

  glFinish();
  last_gpu_ms_ = (glfwGetTime() - t0) * 1e3;
  gpu_ms_.push_back(last_gpu_ms_);
}

std::filesystem::path App::next_screenshot_path() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  localtime_r(&t, &tm);
  std::ostringstream name;
  name << "skylut-view-" << std::put_time(&tm, "%Y%m%d-%H%M%S") << "-" << screenshot_counter_++ << ".png";
  return opt_.screenshot_dir / name.str();
}

void App::screenshot(const std::filesystem::path& path, int fb_w, int fb_h) {
  render::Srgb8Image img{fb_w, fb_h, {}};
  std::vector<std::uint8_t> rows(static_cast<std::size_t>(fb_w) * static_cast<std::size_t>(fb_h) * 3);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadBuffer(GL_BACK);
  glReadPixels(0, 0, fb_w, fb_h, GL_RGB, GL_UNSIGNED_BYTE, rows.data());
  img.rgb.resize(rows.size());
  const std::size_t stride = static_cast<std::size_t>(fb_w) * 3;
  for (int y = 0; y < fb_h; ++y)  // GL's row 0 is the bottom; PNG's the top
    std::copy_n(rows.data() + static_cast<std::size_t>(fb_h - 1 - y) * stride, stride,
                img.rgb.data() + static_cast<std::size_t>(y) * stride);
  try {
    render::StagedFiles files;
    render::write_png(files.stage(path), img);
    files.commit();
    log_.info("screenshot " + path.string() + " (" + std::to_string(fb_w) + "x" + std::to_string(fb_h) + ")");
  } catch (const std::exception& e) {
    log_.error("screenshot " + path.string() + ": " + e.what());
  }
}

void App::save_atmosphere(const std::filesystem::path& path) {
  try {
    lut_formats::atomic_write_text(path, atmosphere::atmosphere_to_json(atm_));
    log_.info("saved the atmosphere to " + path.string());
    refusal_.clear();
  } catch (const std::exception& e) {
    refusal_ = std::string("save failed: ") + e.what();
    log_.error(refusal_);
  }
}

void App::bake_directory(const std::filesystem::path& path) {
  if (!worker_) return;
  worker_->request_directory(atm_, path);
  log_.info("bake to directory " + path.string() + " requested");
}

void help_marker(const std::string& text) {
  ImGui::SameLine();
  ImGui::TextDisabled("(?)");
  if (ImGui::IsItemHovered()) {
    ImGui::BeginTooltip();
    ImGui::PushTextWrapPos(ImGui::GetFontSize() * 30.0f);
    ImGui::TextUnformatted(text.c_str());
    ImGui::PopTextWrapPos();
    ImGui::EndTooltip();
  }
}

void App::draw_ui() {
  // ---- metrics (Smutny 2021's second window) ----
  ImGui::SetNextWindowPos(ImVec2(static_cast<float>(opt_.width) - 250.0f, 10.0f), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(240.0f, 0.0f), ImGuiCond_FirstUseEver);
  ImGui::Begin("Metrics");
  ImGui::Text("frame time  %.2f ms", last_frame_ms_);
  ImGui::Text("FPS         %.1f", last_frame_ms_ > 0 ? 1000.0 / last_frame_ms_ : 0.0);
  ImGui::Text("sky pass    %.2f ms", last_gpu_ms_);
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("The per-pixel sky draw call to glFinish (GPU time, any driver)");
  if (mode_ == 3) {
    ImGui::Text("LUT build   %.2f ms", last_build_ms_);
    if (ImGui::IsItemHovered())
      ImGui::SetTooltip("The sky-view texture's build pass to glFinish, once per frame (part of the frame's sky cost)");
  }
  ImGui::Text("last bake   %.2f s", last_bake_s_);
  ImGui::Text("table bytes %.1f MiB", static_cast<double>(gpu_.bytes) / (1024.0 * 1024.0));
  ImGui::Text("altitude    %.1f m", camera_.altitude_m());
  ImGui::End();

  // ---- controls ----
  ImGui::SetNextWindowPos(ImVec2(10.0f, 10.0f), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(480.0f, static_cast<float>(std::min(opt_.height - 20, 700))), ImGuiCond_FirstUseEver);
  ImGui::Begin("skylut view");

  if (worker_ && worker_->busy()) {
    ImGui::Text("Baking: %s", worker_->stage().c_str());
    ImGui::ProgressBar(static_cast<float>(worker_->fraction()), ImVec2(-1.0f, 0.0f));
    ImGui::TextDisabled("the previous tables stay on screen until the new ones are ready");
  } else {
    ImGui::TextDisabled("tables up to date");
  }
  if (!refusal_.empty()) ImGui::TextColored(ImVec4(1, 0.4f, 0.3f, 1), "%s", refusal_.c_str());
  if (!bake_error_.empty()) ImGui::TextColored(ImVec4(1, 0.4f, 0.3f, 1), "bake failed: %s", bake_error_.c_str());
  for (const auto& w : warnings_) ImGui::TextColored(ImVec4(1, 0.8f, 0.3f, 1), "warning: %s", w.c_str());

  // Render mode, exposure, scene profile.
  const char* modes[] = {"tables", "ray-march", "error: tables vs ray-march", "sky-view"};
  ImGui::Combo("Mode (M)", &mode_, modes, 4);
  help_marker("tables: the baked tables through the GLSL runtime (skylut_sky_radiance). ray-march: "
              "skylut_raymarch_radiance with the steps below, no tables (Smutny 2021's method). error: the "
              "relative difference |tables - ray-march| / ray-march in false colour, 0.01 % (blue) to "
              "10 % (red) on a log scale; with few steps it shows mostly the ray-march's own error. sky-view: "
              "the tables through a small texture built once per frame for the camera and the sun "
              "(skylut_skyview.glsl), then one lookup per pixel; the metrics show its build and the per-pixel "
              "pass apart.");
  if (mode_ == 1 || mode_ == 2) {
    ImGui::SliderInt("View steps", &view_steps_, 1, 256);
    ImGui::SliderInt("Light steps", &light_steps_, 1, 64);
  }
  float ev = static_cast<float>(exposure_ev_);
  if (ImGui::SliderFloat("Exposure (EV)", &ev, -8.0f, 8.0f, "%.1f")) exposure_ev_ = ev;
  help_marker("Each +1 doubles the displayed radiance before the tone curve 1 - exp(-x) (skylut render's PNG "
              "exposure).");
  // ---- Scene profile (docs/profiles.md): what the next bakes hold ----------------------
  {
    const auto profiles = scene_profile_names();
    if (ImGui::BeginCombo("Scene profile", profile_.name.c_str())) {
      for (const std::string& name : profiles)
        if (ImGui::Selectable(name.c_str(), name == profile_.name) && name != profile_.name)
          switch_profile(scene_profiles::builtin_profile(name));
      ImGui::EndCombo();
    }
    help_marker("What the baked tables cover (docs/profiles.md): ground 0-2 km, flight 0-15 km, one static noon "
                "scene, no Mie, ... A smaller domain means fewer bytes or lower error inside it; outside it the "
                "sky is clamped to its edge. Switching re-bakes.");
  }

  if (ImGui::CollapsingHeader("Sun", ImGuiTreeNodeFlags_DefaultOpen)) {
    float e = static_cast<float>(sun_elevation_deg_), a = static_cast<float>(sun_azimuth_deg_);
    if (ImGui::SliderFloat("Elevation (deg)", &e, -20.0f, 90.0f, "%.2f")) {
      sun_elevation_deg_ = e;
      was_animating_ = false;
    }
    help_marker("Sun height above the horizon. Below 0 the ground is in the planet's shadow; the sky still "
                "glows from the upper atmosphere (twilight).");
    if (ImGui::SliderFloat("Azimuth (deg)", &a, -180.0f, 180.0f, "%.1f")) sun_azimuth_deg_ = a;
    help_marker("Compass direction of the sun: 0 north, 90 east.");
    ImGui::Checkbox("Animate sunrise to sunset (Space)", &animate_);
    float s = static_cast<float>(animation_speed_deg_per_s_);
    if (ImGui::SliderFloat("Speed (deg/s)", &s, 0.0f, 45.0f, "%.1f")) animation_speed_deg_per_s_ = s;
    help_marker("Degrees of the sun's arc per second (a day is 192 degrees: 6 below the horizon on each side).");
  }

  if (ImGui::CollapsingHeader("Camera", ImGuiTreeNodeFlags_DefaultOpen)) {
    float speed = static_cast<float>(camera_.speed_m_per_s);
    if (ImGui::SliderFloat("Speed (m/s)", &speed, 1.0f, 1e6f, "%.0f", ImGuiSliderFlags_Logarithmic))
      camera_.speed_m_per_s = speed;
    help_marker("WASD moves along the view, Q/E down/up, Shift x10. Mouse look: hold the right button, or "
                "press Esc to capture the mouse (Esc again releases it).");
    float fov = static_cast<float>(camera_.fov_deg);
    if (ImGui::SliderFloat("Field of view (deg)", &fov, 10.0f, 150.0f, "%.0f")) camera_.fov_deg = fov;
    if (ImGui::Button("Ground (G)")) apply_action("ground", "");
    ImGui::SameLine();
    if (ImGui::Button("View from space (O)")) apply_action("space", "");
    ImGui::Text("yaw %.1f  pitch %.1f  altitude %.0f m", camera_.yaw_deg(), camera_.pitch_deg(), camera_.altitude_m());
  }

  if (ImGui::CollapsingHeader("Scattering", ImGuiTreeNodeFlags_DefaultOpen)) {
    bool ozone = atm_.absorption.present;
    ImGui::BeginDisabled(!ozone && !removed_absorption_);
    if (ImGui::Checkbox("Ozone layer", &ozone)) apply_action(ozone ? "ozone:on" : "ozone:off", "");
    ImGui::EndDisabled();
    help_marker("The atmosphere's absorbing layer (the earth preset's ozone, docs/atmosphere_format.md "
                "\"absorption\"). It gives the zenith its blue at sunset. Switching re-bakes.");
    const char* methods[] = {"none", "approx", "orders"};
    int method = static_cast<int>(multiple_scattering_);  // MultipleScattering: none, approx, orders
    if (ImGui::Combo("Multiple scattering", &method, methods, 3))
      apply_action(std::string("multiple:") + methods[method], "");
    help_marker("Light scattered more than once, baked into a table of its own (skylut bake --multiple-scattering): "
                "approx is Hillaire 2020's approximation, orders the iterated orders of Bruneton 2017 (closer to the "
                "full sky, a far longer bake: docs/benchmarks.md); about a fifth of the daylight zenith's radiance. Their errors against the full sky: "
                "docs/accuracy.md. Switching re-bakes.");
  }

  // ---- atmosphere parameters, by group, each with its Defaults button ----
  const char* titles[] = {"Planet", "Sunlight", "Rayleigh (air molecules)", "Mie (aerosols)"};
  const auto& groups = parameter_groups();
  for (std::size_t g = 0; g < groups.size(); ++g) {
    if (!ImGui::CollapsingHeader(titles[g], ImGuiTreeNodeFlags_DefaultOpen)) continue;
    ImGui::PushID(static_cast<int>(g));
    for (const auto& p : atmosphere_parameters()) {
      if (p.group != groups[g]) continue;
      double v = p.get(atm_);
      const ImGuiSliderFlags flags = p.logarithmic ? ImGuiSliderFlags_Logarithmic : 0;
      const char* format = p.slider_max <= 1.0 && !p.logarithmic ? "%.3f" : (p.slider_max > 1e3 ? "%.0f" : "%.4g");
      if (p.id.find("per_m") != std::string::npos) format = "%.4e";
      if (ImGui::SliderScalar(p.label.c_str(), ImGuiDataType_Double, &v, &p.slider_min, &p.slider_max, format, flags))
        edit_accepted(apply_parameter(atm_, p.id, v), "panel: " + p.id + " = " + fmt(v, 8));
      if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s\n(Ctrl+click to type a value)", p.id.c_str());
      help_marker(p.help);
    }
    if (ImGui::Button("Defaults")) edit_accepted(reset_group(atm_, defaults_, groups[g]), "defaults " + groups[g]);
    ImGui::PopID();
  }

  if (ImGui::CollapsingHeader("Files", ImGuiTreeNodeFlags_DefaultOpen)) {
    ImGui::InputText("JSON path", save_path_.text, sizeof save_path_.text);
    if (ImGui::Button("Save atmosphere JSON")) save_atmosphere(save_path_.text);
    help_marker("Writes the current atmosphere (docs/atmosphere_format.md) atomically; load it with "
                "skylut view --atmosphere FILE or skylut bake --atmosphere FILE.");
    ImGui::InputText("Directory", bake_path_.text, sizeof bake_path_.text);
    if (ImGui::Button("Bake to directory")) bake_directory(bake_path_.text);
    help_marker("skylut::generator::bake_to_directory in the background: transmittance.exr, scattering_rayleigh.exr, "
                "scattering_mie.exr and skylut.json, each written atomically (the manifest last), as skylut bake does.");
    ImGui::TextDisabled("F12 / P: screenshot to %s", opt_.screenshot_dir.string().c_str());
    ImGui::TextDisabled("log: %s", log_.path().string().c_str());
  }
  ImGui::End();
}

}  // namespace

int run_viewer(const ViewerOptions& options) {
  try {
    validate_viewer_options(options);
  } catch (const ViewerInputError& e) {
    std::cerr << "skylut: error: " << e.what() << '\n';
    return kViewerExitInvalidInput;
  }
  Log log(options.log_file.empty() ? default_log_path() : options.log_file);
  try {
    App app(options, log);
    return app.run();
  } catch (const ViewerInputError& e) {
    log.error(e.what());
    return kViewerExitInvalidInput;
  } catch (const atmosphere::AtmosphereError& e) {
    log.error(e.what());
    return kViewerExitInvalidInput;
  } catch (const lut_formats::LutError& e) {
    log.error(e.what());
    return kViewerExitInvalidInput;
  } catch (const ViewerError& e) {
    log.error(e.what());
    return std::string(e.what()).rfind("no display", 0) == 0 ? kViewerExitNoDisplay : kViewerExitFailure;
  } catch (const std::exception& e) {
    log.error(std::string("failed: ") + e.what());
    return kViewerExitFailure;
  }
}

}  // namespace skylut::viewer
