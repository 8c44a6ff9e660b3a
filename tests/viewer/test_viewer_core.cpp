// The viewer's display-free parts (tools/viewer/): script parser, FPS camera, parameter table.
#include <gtest/gtest.h>

#include <algorithm>

#include <cmath>
#include <set>

#include "skylut/atmosphere/atmosphere.hpp"
#include "skylut/viewer/viewer.hpp"
#include "skylut/viewer/viewer_camera.hpp"
#include "skylut/viewer/viewer_params.hpp"
#include "skylut/viewer/viewer_script.hpp"

namespace sv = skylut::viewer;

namespace {

std::string parse_error(const std::string& text) {
  try {
    sv::parse_script(text, "t.json");
  } catch (const sv::ViewerInputError& e) {
    return e.what();
  }
  return "";
}

double dot(const sv::DVec3& a, const sv::DVec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

}  // namespace

// ---- script ------------------------------------------------------------------------------

TEST(ViewerScript, ParsesEveryEventKindAndSortsByFrame) {
  const sv::Script s = sv::parse_script(R"({"events":[
      {"frame":30,"key":"F12"},
      {"frame":5,"set":"rayleigh.scale_height_m","value":6000},
      {"frame":5,"action":"wait_bake"},
      {"frame":7,"key":"W","hold":10},
      {"frame":40,"action":"screenshot","path":"a.png"},
      {"frame":41,"action":"bake_directory","path":"out"},
      {"frame":42,"action":"defaults:mie"},
      {"frame":43,"action":"profile:ground"}]})",
                                        "t.json");
  ASSERT_EQ(s.events.size(), 8u);
  EXPECT_EQ(s.events[7].name, "profile:ground");
  EXPECT_THROW(sv::parse_script(R"({"events":[{"frame":1,"action":"profile:nope"}]})", "t.json"), std::exception);
  // The panel's switches are actions too; other values of them are not.
  for (const char* action : {"ozone:on", "ozone:off", "multiple:approx", "multiple:orders", "multiple:none"})
    EXPECT_NO_THROW(sv::parse_script(std::string(R"({"events":[{"frame":1,"action":")") + action + "\"}]}", "t.json"))
        << action;
  for (const char* action : {"ozone:maybe", "multiple:full"})
    EXPECT_THROW(sv::parse_script(std::string(R"({"events":[{"frame":1,"action":")") + action + "\"}]}", "t.json"),
                 std::exception)
        << action;
  EXPECT_EQ(s.events[0].frame, 5);
  EXPECT_EQ(s.events[0].kind, sv::EventKind::set);
  EXPECT_EQ(s.events[0].name, "rayleigh.scale_height_m");
  EXPECT_EQ(s.events[0].value, 6000.0);
  EXPECT_EQ(s.events[1].kind, sv::EventKind::action);  // same frame: file order kept
  EXPECT_EQ(s.events[1].name, "wait_bake");
  EXPECT_EQ(s.events[2].hold_frames, 10);
  EXPECT_EQ(s.events[3].name, "F12");
  EXPECT_EQ(s.events[4].path, "a.png");
  EXPECT_EQ(s.events_at(5).size(), 2u);
  EXPECT_EQ(s.events_at(6).size(), 0u);
  EXPECT_EQ(s.last_frame(), 43);
}

TEST(ViewerScript, KeyHoldExtendsTheLastFrame) {
  const sv::Script s = sv::parse_script(R"({"events":[{"frame":3,"key":"W","hold":10}]})", "t.json");
  EXPECT_EQ(s.last_frame(), 12);  // held on frames 3..12
  EXPECT_EQ(sv::parse_script(R"({"events":[]})", "t.json").last_frame(), -1);
}

TEST(ViewerScript, ViewParametersAreSettable) {
  const sv::Script s = sv::parse_script(
      R"({"events":[{"frame":0,"set":"sun.elevation_deg","value":45},{"frame":0,"set":"view.mode","value":2}]})",
      "t.json");
  EXPECT_EQ(s.events.size(), 2u);
}

TEST(ViewerScript, ErrorsNameTheSourceEventAndField) {
  EXPECT_NE(parse_error("{").find("t.json: malformed JSON"), std::string::npos);
  EXPECT_NE(parse_error("[]").find("must be an object"), std::string::npos);
  EXPECT_NE(parse_error(R"({"evnts":[]})").find("evnts is not a known field"), std::string::npos);
  EXPECT_NE(parse_error(R"({"events":[{"set":"x","value":1}]})").find("events[0].frame is missing"),
            std::string::npos);
  EXPECT_NE(parse_error(R"({"events":[{"frame":1.5,"key":"W"}]})").find("events[0].frame = 1.5 must be an integer"),
            std::string::npos);
  EXPECT_NE(parse_error(R"({"events":[{"frame":-1,"key":"W"}]})").find("events[0].frame = -1"), std::string::npos);
  const std::string unknown = parse_error(R"({"events":[{"frame":0,"key":"W"},{"frame":1,"set":"rayleigh.foo","value":1}]})");
  EXPECT_NE(unknown.find("events[1].set = \"rayleigh.foo\" is not a parameter; known: bottom_radius_m"), std::string::npos)
      << unknown;
  EXPECT_NE(parse_error(R"({"events":[{"frame":0,"set":"mie.phase.g"}]})").find("events[0].value is missing"),
            std::string::npos);
  EXPECT_NE(parse_error(R"({"events":[{"frame":0,"key":"F13"}]})").find("events[0].key = \"F13\" is not a key"),
            std::string::npos);
  EXPECT_NE(parse_error(R"({"events":[{"frame":0,"key":"W","hold":0}]})").find("events[0].hold = 0"), std::string::npos);
  EXPECT_NE(parse_error(R"({"events":[{"frame":0,"action":"fly"}]})").find("events[0].action = \"fly\" is not an action"),
            std::string::npos);
  EXPECT_NE(parse_error(R"({"events":[{"frame":0,"action":"bake_directory"}]})").find("events[0].path is missing"),
            std::string::npos);
  EXPECT_NE(parse_error(R"({"events":[{"frame":0,"action":"ground","path":"x"}]})").find("does not apply"),
            std::string::npos);
  EXPECT_NE(parse_error(R"({"events":[{"frame":0,"key":"W","set":"mie.phase.g","value":1}]})").find("exactly one of"),
            std::string::npos);
  EXPECT_NE(parse_error(R"({"events":[{"frame":0,"key":"W","value":1}]})").find("events[0].value does not apply"),
            std::string::npos);
  EXPECT_NE(parse_error(R"({"events":[{"frame":0,"key":"W","colour":1}]})").find("events[0].colour is not a known field"),
            std::string::npos);
}

TEST(ViewerScript, MissingFileIsNamed) {
  try {
    sv::load_script("/nonexistent/run.json");
    FAIL();
  } catch (const sv::ViewerInputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/run.json: cannot open"), std::string::npos);
  }
}

// ---- camera ------------------------------------------------------------------------------

// Tolerances: the frame is built from sin/cos of doubles; 1e-12 is ~1e4 ulp, far above the
// rounding of a few operations and far below any visible error.
TEST(ViewerCamera, FrameIsOrthonormalAndCompassOriented) {
  sv::FpsCamera cam(6360000.0);
  cam.set_orientation(0.0, 0.0);
  auto f = cam.frame();
  EXPECT_NEAR(f.forward[0], 1.0, 1e-12);  // yaw 0: north = +x
  EXPECT_NEAR(f.right[1], 1.0, 1e-12);    // looking north, east (+y) is on the right
  EXPECT_NEAR(f.up[2], 1.0, 1e-12);
  cam.set_orientation(90.0, 30.0);
  f = cam.frame();
  EXPECT_NEAR(f.forward[1], std::cos(30.0 * M_PI / 180), 1e-12);  // yaw 90: east
  EXPECT_NEAR(f.forward[2], 0.5, 1e-12);
  for (const auto* v : {&f.forward, &f.right, &f.up}) EXPECT_NEAR(dot(*v, *v), 1.0, 1e-12);
  EXPECT_NEAR(dot(f.forward, f.right), 0.0, 1e-12);
  EXPECT_NEAR(dot(f.forward, f.up), 0.0, 1e-12);
  EXPECT_NEAR(dot(f.right, f.up), 0.0, 1e-12);
  EXPECT_GT(f.up[2], 0.0);  // image up stays above the horizon
}

TEST(ViewerCamera, LookWrapsYawAndClampsPitch) {
  sv::FpsCamera cam;
  cam.set_orientation(170.0, 0.0);
  cam.look(200.0, 0.0, 0.1);  // +20 deg: past 180 wraps to -170
  EXPECT_NEAR(cam.yaw_deg(), -170.0, 1e-9);
  cam.look(0.0, -10000.0, 0.1);  // mouse up a long way: looks up, clamped short of the zenith
  EXPECT_NEAR(cam.pitch_deg(), 89.9, 1e-12);
  cam.look(0.0, 100.0, 0.1);  // mouse down 10 deg
  EXPECT_NEAR(cam.pitch_deg(), 79.9, 1e-9);
}

TEST(ViewerCamera, MovesAndStaysAboveTheGround) {
  sv::FpsCamera cam(6360000.0);
  cam.jump_to_ground(2.0, 0.0);
  EXPECT_NEAR(cam.altitude_m(), 2.0, 1e-6);  // double at 6.4e6 m: ~1e-9 m resolution
  cam.move(100.0, 0.0, 0.0);  // 100 m north, horizontally in the start frame
  EXPECT_NEAR(cam.position()[0], 100.0, 1e-9);
  // The sphere curves away: altitude grows by ~d^2 / 2R = 0.79 mm over 100 m.
  EXPECT_NEAR(cam.altitude_m(), 2.0 + 100.0 * 100.0 / (2 * 6360000.0), 1e-6);
  cam.move(0.0, 0.0, -1000.0);  // into the ground: put back at kMinAltitudeM
  EXPECT_NEAR(cam.altitude_m(), sv::FpsCamera::kMinAltitudeM, 1e-6);
  cam.set_orientation(0.0, 0.0);
  cam.move(0.0, 50.0, 0.0);  // right = east
  EXPECT_NEAR(cam.position()[1], 50.0, 1e-6);
}

TEST(ViewerCamera, LocalUpPointsAwayFromTheCentre) {
  sv::FpsCamera cam(1000.0);
  cam.set_position({1000.0, 0.0, 0.0});  // 1000 m north on a 1 km planet: 45 deg round it
  const auto up = cam.local_up();
  EXPECT_NEAR(up[0], std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(up[2], std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(cam.altitude_m(), 1000.0 * std::sqrt(2.0) - 1000.0, 1e-9);
}

TEST(ViewerCamera, SpaceJumpSeesTheWholePlanet) {
  sv::FpsCamera cam(6360000.0);
  const double h = sv::space_view_altitude_m(6360000.0, 6460000.0);
  cam.jump_to_space(h);
  EXPECT_NEAR(cam.altitude_m(), h, 1e-6);
  EXPECT_LT(cam.frame().forward[2], -0.9999);  // straight down, at the planet
  // The planet with its atmosphere fits the default 70 degree view.
  const double half_angle_deg = std::asin(6460000.0 / (6360000.0 + h)) * 180.0 / M_PI;
  EXPECT_LT(2 * half_angle_deg, cam.fov_deg);
  cam.jump_to_ground();
  EXPECT_NEAR(cam.altitude_m(), 2.0, 1e-6);
}

TEST(ViewerCamera, SunDirection) {
  const auto s = sv::sun_direction(90.0, 0.0);
  EXPECT_NEAR(s[2], 1.0, 1e-12);
  const auto e = sv::sun_direction(0.0, 90.0);
  EXPECT_NEAR(e[1], 1.0, 1e-12);  // rising in the east
}

TEST(ViewerCamera, SunAnimationRunsFromSunriseToSunsetAndAgain) {
  // Exact in binary: every value below is a small integer number of degrees.
  EXPECT_EQ(sv::advance_sun_path(10.0, 5.0), 15.0);
  EXPECT_EQ(sv::advance_sun_path(180.0, 10.0), -2.0);  // past the end: 4 deg into the next day
  EXPECT_EQ(sv::advance_sun_path(-6.0, 192.0 * 3), -6.0);
  auto p = sv::sun_on_path(30.0, 90.0);  // rising in the east
  EXPECT_EQ(p.elevation_deg, 30.0);
  EXPECT_EQ(p.azimuth_deg, 90.0);
  p = sv::sun_on_path(150.0, 90.0);  // afternoon: 30 deg up in the west
  EXPECT_EQ(p.elevation_deg, 30.0);
  EXPECT_EQ(p.azimuth_deg, -90.0);
  p = sv::sun_on_path(sv::kSunPathEndDeg, 90.0);
  EXPECT_EQ(p.elevation_deg, -6.0);  // set, in civil twilight
}

// ---- parameters --------------------------------------------------------------------------

TEST(ViewerParams, EveryParameterHasHelpRangeAndARoundTrip) {
  const skylut::atmosphere::Atmosphere earth = skylut::atmosphere::preset_atmosphere("earth");
  std::set<std::string> ids, groups;
  for (const auto& p : sv::atmosphere_parameters()) {
    EXPECT_TRUE(ids.insert(p.id).second) << "duplicate " << p.id;
    groups.insert(p.group);
    EXPECT_GT(p.help.size(), 40u) << p.id << ": a tooltip says what it does";
    EXPECT_LT(p.slider_min, p.slider_max) << p.id;
    // The Earth's value lies on the slider.
    const double v = p.get(earth);
    EXPECT_GE(v, p.slider_min) << p.id;
    EXPECT_LE(v, p.slider_max) << p.id;
    skylut::atmosphere::Atmosphere a = earth;
    p.set(a, v);
    EXPECT_EQ(a, earth) << p.id;
  }
  // Everything Smutny 2021's panel had: radii, E, Rayleigh per channel + H, Mie scattering,
  // extinction, H, g.
  for (const char* id : {"bottom_radius_m", "top_radius_m", "solar_irradiance.r", "rayleigh.scattering_per_m.b",
                         "rayleigh.scale_height_m", "mie.scattering_per_m.g", "mie.extinction_per_m.r",
                         "mie.scale_height_m", "mie.phase.g"})
    EXPECT_TRUE(ids.count(id)) << id;
  EXPECT_EQ(groups, (std::set<std::string>{"planet", "sun", "rayleigh", "mie"}));
  EXPECT_EQ(sv::parameter_groups().size(), 4u);
}

TEST(ViewerParams, AcceptedEditsSayWhetherToRebake) {
  skylut::atmosphere::Atmosphere a = skylut::atmosphere::preset_atmosphere("earth");
  auto r = sv::apply_parameter(a, "rayleigh.scale_height_m", 6000.0);
  EXPECT_TRUE(r.accepted);
  EXPECT_TRUE(r.rebake);
  EXPECT_EQ(a.rayleigh.density.scale_height_m, 6000.0);
  r = sv::apply_parameter(a, "mie.phase.g", 0.7);  // applied at render time
  EXPECT_TRUE(r.accepted);
  EXPECT_FALSE(r.rebake);
  EXPECT_EQ(a.mie_phase.g, 0.7);
  r = sv::apply_parameter(a, "solar_irradiance.g", 2.0);
  EXPECT_TRUE(r.accepted);
  EXPECT_FALSE(r.rebake);
}

TEST(ViewerParams, RayleighEditKeepsTheAbsorption) {
  skylut::atmosphere::Atmosphere a = skylut::atmosphere::preset_atmosphere("earth");
  a.rayleigh.extinction_per_m[2] = a.rayleigh.scattering_per_m[2] + 1e-6;
  ASSERT_TRUE(sv::apply_parameter(a, "rayleigh.scattering_per_m.b", 20e-6).accepted);
  EXPECT_DOUBLE_EQ(a.rayleigh.extinction_per_m[2], 21e-6);
}

TEST(ViewerParams, InvalidValuesAreRefusedWithTheValidatorsMessage) {
  const skylut::atmosphere::Atmosphere earth = skylut::atmosphere::preset_atmosphere("earth");
  skylut::atmosphere::Atmosphere a = earth;
  auto r = sv::apply_parameter(a, "top_radius_m", 6000000.0);  // below the ground
  EXPECT_FALSE(r.accepted);
  EXPECT_NE(r.message.find("top_radius_m = 6000000 is out of range; allowed: top_radius_m > bottom_radius_m"),
            std::string::npos)
      << r.message;
  EXPECT_EQ(a, earth);  // unchanged
  r = sv::apply_parameter(a, "mie.extinction_per_m.g", 1e-6);  // below the scattering 3.996e-6
  EXPECT_FALSE(r.accepted);
  EXPECT_NE(r.message.find("mie.extinction_per_m[1]"), std::string::npos) << r.message;
  r = sv::apply_parameter(a, "mie.phase.g", 1.0);
  EXPECT_FALSE(r.accepted);
  EXPECT_NE(r.message.find("-1 < g < 1"), std::string::npos);
  r = sv::apply_parameter(a, "rayleigh.scale_height_m", -5.0);
  EXPECT_FALSE(r.accepted);
  r = sv::apply_parameter(a, "rayleigh.scale_height_m", std::nan(""));
  EXPECT_FALSE(r.accepted);
  r = sv::apply_parameter(a, "no.such", 1.0);
  EXPECT_FALSE(r.accepted);
  EXPECT_EQ(a, earth);
}

TEST(ViewerParams, AMissingComponentIsNotInvented) {
  skylut::atmosphere::Atmosphere a = skylut::atmosphere::preset_atmosphere("earth");
  a.mie = {};
  const auto r = sv::apply_parameter(a, "mie.scale_height_m", 1000.0);
  EXPECT_FALSE(r.accepted);
  EXPECT_NE(r.message.find("no mie component"), std::string::npos);
}

TEST(ViewerParams, DefaultsRestoreOneGroup) {
  const skylut::atmosphere::Atmosphere earth = skylut::atmosphere::preset_atmosphere("earth");
  skylut::atmosphere::Atmosphere a = earth;
  ASSERT_TRUE(sv::apply_parameter(a, "rayleigh.scale_height_m", 5000.0).accepted);
  ASSERT_TRUE(sv::apply_parameter(a, "mie.scale_height_m", 2000.0).accepted);
  const auto r = sv::reset_group(a, earth, "rayleigh");
  EXPECT_TRUE(r.accepted);
  EXPECT_TRUE(r.rebake);
  EXPECT_EQ(a.rayleigh, earth.rayleigh);
  EXPECT_EQ(a.mie.density.scale_height_m, 2000.0);  // other groups untouched
  EXPECT_TRUE(sv::reset_group(a, earth, "mie").accepted);
  EXPECT_EQ(a, earth);
  EXPECT_THROW(sv::reset_group(a, earth, "ozone"), sv::ViewerInputError);
}

TEST(ViewerParams, ViewParametersModesAndProfiles) {
  EXPECT_NE(sv::find_view_parameter("sun.elevation_deg"), nullptr);
  EXPECT_NE(sv::find_view_parameter("exposure.ev"), nullptr);
  EXPECT_EQ(sv::find_view_parameter("rayleigh.scale_height_m"), nullptr);
  EXPECT_EQ(sv::render_mode_index("lut"), 0);
  EXPECT_EQ(sv::render_mode_index("raymarch"), 1);
  EXPECT_EQ(sv::render_mode_index("error"), 2);
  EXPECT_EQ(sv::render_mode_index("skyview"), 3);
  EXPECT_FALSE(sv::render_mode_index("fast").has_value());
  // The built-in scene profiles that bake a sky: all but transmittance-only, "full" first.
  const auto profiles = sv::scene_profile_names();
  ASSERT_FALSE(profiles.empty());
  EXPECT_EQ(profiles.front(), "full");
  for (const char* p : {"ground", "flight", "space", "static-noon", "no-mie"})
    EXPECT_NE(std::find(profiles.begin(), profiles.end(), p), profiles.end()) << p;
  EXPECT_EQ(std::find(profiles.begin(), profiles.end(), "transmittance-only"), profiles.end());
}

TEST(ViewerOptions, RejectsBadValuesByName) {
  auto message = [](const sv::ViewerOptions& o) {
    try {
      sv::validate_viewer_options(o);
    } catch (const sv::ViewerInputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  sv::ViewerOptions o;
  EXPECT_EQ(message(o), "");
  o.width = 8;
  EXPECT_NE(message(o).find("--width = 8 is out of range"), std::string::npos);
  o = {};
  o.mode = "fast";
  EXPECT_NE(message(o).find("--mode = 'fast'"), std::string::npos);
  o = {};
  o.preset = "earth";
  o.lut_dir = "x";
  EXPECT_NE(message(o).find("exclude each other"), std::string::npos);
  o = {};
  o.screenshot = "a.png";
  EXPECT_NE(message(o).find("--screenshot needs --frames"), std::string::npos);
  o.frames = 2;
  o.screenshot = "a.jpg";
  EXPECT_NE(message(o).find("must end in .png"), std::string::npos);
  o = {};
  o.sun_elevation_deg = 91;
  EXPECT_NE(message(o).find("--sun-elevation = 91"), std::string::npos);
}
