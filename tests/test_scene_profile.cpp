// Scene profiles (lut_formats/scene_profile.hpp, docs/profiles.md) and the domain mappings of
// mapping 3 (shared_math mapping.glsl): parsing, validation messages, built-ins, and the
// forward/inverse pairs of the domain axes. No device needed (label unit).
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "skylut/atmosphere/atmosphere.hpp"
#include "skylut/scene_profiles/scene_profile.hpp"
#include "skylut_math/shared_math.hpp"

namespace {
using namespace skylut;
using namespace skylut::lut_formats;
using namespace skylut::scene_profiles;
namespace f64 = skylut::shared_math::f64;

const atmosphere::Atmosphere& earth() {
  static const atmosphere::Atmosphere a = atmosphere::preset_atmosphere("earth");
  return a;
}

// EXPECT that validating (or parsing) throws ProfileError whose message contains every part.
template <class F>
void expect_profile_error(F&& f, std::initializer_list<std::string> parts) {
  try {
    f();
    ADD_FAILURE() << "expected ProfileError containing \"" << *parts.begin() << "\"";
  } catch (const scene_profiles::ProfileError& e) {
    for (const auto& p : parts)
      EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << "message: " << e.what() << "\nmissing: " << p;
  }
}

TEST(SceneProfile, EveryBuiltInValidatesAndRoundTripsThroughJson) {
  for (const auto& name : scene_profiles::builtin_profile_names()) {
    const scene_profiles::SceneProfile p = scene_profiles::builtin_profile(name);
    EXPECT_EQ(p.name, name);
    EXPECT_FALSE(p.description.empty()) << name;
    EXPECT_NO_THROW(scene_profiles::validate_profile(p, earth())) << name;
    const std::string json = scene_profiles::profile_to_json(p);
    const scene_profiles::SceneProfile back = scene_profiles::parse_profile_json(json, "round trip");
    EXPECT_EQ(scene_profiles::profile_to_json(back), json) << name;  // canonical: a fixed point
  }
}

TEST(SceneProfile, BuiltInDomainsAreWhatTheDocsSay) {
  const scene_profiles::SceneProfile ground = scene_profiles::builtin_profile("ground");
  ASSERT_TRUE(ground.altitude_m);
  EXPECT_EQ(ground.altitude_m->min, 0.0);
  EXPECT_EQ(ground.altitude_m->max, 2000.0);
  EXPECT_EQ(ground.sun_zenith_deg.max, 90.0);
  EXPECT_FALSE(ground.camera_leaves_atmosphere);
  const scene_profiles::SceneProfile noon = scene_profiles::builtin_profile("static-noon");
  EXPECT_TRUE(noon.altitude_m->fixed());
  EXPECT_TRUE(noon.sun_zenith_deg.fixed());
  EXPECT_TRUE(scene_profiles::builtin_profile("space").full_domain(earth()));
  EXPECT_TRUE(scene_profiles::builtin_profile("full").full_domain(earth()));
  EXPECT_FALSE(scene_profiles::builtin_profile("no-mie").mie);
  EXPECT_FALSE(scene_profiles::builtin_profile("transmittance-only").scattering);
}

TEST(SceneProfile, ParsesEveryFieldAndRejectsTyposAndBadTypes) {
  const scene_profiles::SceneProfile p = scene_profiles::parse_profile_json(
      R"({"name":"mine","altitude_m":[100,3000],"sun_zenith_deg":45,"components":["rayleigh"],
          "tables":["scattering"],"precision":"half","camera_leaves_atmosphere":false,
          "sizes":{"scattering_r":6,"scattering_mu":64}})", "mine.json");
  EXPECT_EQ(p.name, "mine");
  EXPECT_EQ(p.altitude_m->min, 100.0);
  EXPECT_EQ(p.altitude_m->max, 3000.0);
  EXPECT_TRUE(p.sun_zenith_deg.fixed());
  EXPECT_EQ(p.sun_zenith_deg.min, 45.0);
  EXPECT_TRUE(p.rayleigh);
  EXPECT_FALSE(p.mie);
  EXPECT_FALSE(p.transmittance);
  EXPECT_EQ(p.scattering_precision, Precision::float16);
  EXPECT_EQ(p.scattering_size_r, 6);
  EXPECT_EQ(p.scattering_size_mu, 64);
  expect_profile_error([] { scene_profiles::parse_profile_json(R"({"altitude":[0,1]})", "f.json"); },
                       {"f.json", "unknown field \"altitude\""});
  expect_profile_error([] { scene_profiles::parse_profile_json(R"({"altitude_m":"low"})", "f.json"); },
                       {"altitude_m", "expected a number (one fixed value) or [min, max]"});
  expect_profile_error([] { scene_profiles::parse_profile_json(R"({"components":["ozone"]})", "f.json"); },
                       {"components", "\"ozone\""});
  expect_profile_error([] { scene_profiles::parse_profile_json(R"({"sizes":{"scattering_r":0}})", "f.json"); },
                       {"sizes.scattering_r", "[1, 4096]"});
  expect_profile_error([] { scene_profiles::parse_profile_json("{", "f.json"); }, {"f.json", "not valid JSON"});
  expect_profile_error([] { scene_profiles::load_profile("no-such-profile"); }, {"unknown profile", "ground", "static-noon"});
}

TEST(SceneProfile, ContradictionsAreRejectedNamingFieldValueAndRange) {
  auto with = [](auto change) {
    scene_profiles::SceneProfile p = scene_profiles::builtin_profile("ground");
    change(p);
    return p;
  };
  expect_profile_error([&] { scene_profiles::validate_profile(with([](scene_profiles::SceneProfile& p) { p.altitude_m = Range{500, 100}; }), earth()); },
                       {"profile \"ground\"", "altitude_m [500, 100]", "empty range"});
  expect_profile_error([&] { scene_profiles::validate_profile(with([](scene_profiles::SceneProfile& p) { p.altitude_m = Range{0, 200000}; }), earth()); },
                       {"altitude_m [0, 200000]", "outside the atmosphere [0, 100000]"});
  expect_profile_error([&] { scene_profiles::validate_profile(with([](scene_profiles::SceneProfile& p) { p.sun_zenith_deg = {10, 200}; }), earth()); },
                       {"sun_zenith_deg [10, 200]", "outside [0, 180]"});
  expect_profile_error([&] { scene_profiles::validate_profile(with([](scene_profiles::SceneProfile& p) { p.camera_leaves_atmosphere = true; }), earth()); },
                       {"camera_leaves_atmosphere", "stops below the top"});
  expect_profile_error([&] { scene_profiles::validate_profile(with([](scene_profiles::SceneProfile& p) { p.rayleigh = p.mie = false; }), earth()); },
                       {"components: empty"});
  expect_profile_error([&] { scene_profiles::validate_profile(with([](scene_profiles::SceneProfile& p) { p.transmittance = p.scattering = false; }), earth()); },
                       {"tables: empty"});
  // Twilight needs the shadow's exit, anywhere up to the top: refused below it.
  expect_profile_error([&] { scene_profiles::validate_profile(with([](scene_profiles::SceneProfile& p) { p.sun_zenith_deg = {0, 100}; }), earth()); },
                       {"sun_zenith_deg [0, 100]", "shadow's exit", "lower sun_zenith_deg to 90"});
  // A fixed axis has one texel.
  expect_profile_error([&] {
    scene_profiles::SceneProfile p = scene_profiles::builtin_profile("static-noon");
    p.scattering_size_r = 4;
    scene_profiles::validate_profile(p, earth());
  }, {"sizes.scattering_r: 4", "fixed altitude has one texel"});
  // The full altitude range with twilight is fine.
  scene_profiles::SceneProfile twilight = scene_profiles::builtin_profile("full");
  twilight.sun_zenith_deg = {60, 120};
  EXPECT_NO_THROW(scene_profiles::validate_profile(twilight, earth()));
  // A camera above the ground with the sun just below the ground's horizon but above its own:
  // the lowest camera's horizon is the limit (90 + acos(R / (R + 1000)) = 91.01 deg).
  scene_profiles::SceneProfile high = with([](scene_profiles::SceneProfile& p) { p.altitude_m = Range{1000, 2000}; p.sun_zenith_deg = {0, 91.0}; });
  EXPECT_NO_THROW(scene_profiles::validate_profile(high, earth()));
}

TEST(SceneProfile, CompatibleProfilesIgnoreOnlyTablesAndSizes) {
  scene_profiles::SceneProfile a = scene_profiles::builtin_profile("ground"), b = a;
  b.transmittance = false;
  b.scattering_size_r = 12;
  EXPECT_TRUE(lut_formats::compatible_profiles(scene_profiles::profile_to_json(a), scene_profiles::profile_to_json(b)));
  b.sun_zenith_deg = {0, 80};
  EXPECT_FALSE(lut_formats::compatible_profiles(scene_profiles::profile_to_json(a), scene_profiles::profile_to_json(b)));
}

// --- mapping 3: domain axes, forward and inverse in pairs (double) --------------------------

TEST(DomainMapping, FullDomainIsExactlyTheFullAxes) {
  const double R = earth().bottom_radius_m, H = earth().thickness_m();
  for (double h : {0.0, 1.0, 850.0, 12000.0, 99999.0, H}) {
    EXPECT_EQ(f64::skylut_x_r_domain(R, h, 0.0, H), std::min(f64::skylut_x_r(R, H, h), 1.0)) << h;
    for (double mu_s : {-1.0, -0.2, 0.0, 0.3, 1.0})
      EXPECT_EQ(f64::skylut_x_mu_s_domain(R, H, h, mu_s, 0.0, 1.0), f64::skylut_x_mu_s(R, H, h, mu_s));
  }
  EXPECT_EQ(f64::skylut_sun_axis_lo(R, H, 0.0, -1.0), 0.0);  // the crop of the full domain
  EXPECT_EQ(f64::skylut_sun_axis_hi(R, H, H, 1.0), 1.0);
}

TEST(DomainMapping, AltitudeAxisForwardInverseAtCentresAndBounds) {
  const double R = earth().bottom_radius_m;
  for (auto [lo, hi] : {std::pair{0.0, 2000.0}, std::pair{0.0, 15000.0}, std::pair{500.0, 9000.0}}) {
    EXPECT_EQ(f64::skylut_altitude_from_x_r_domain(R, 0.0, lo, hi), lo);  // bounds exactly
    EXPECT_EQ(f64::skylut_altitude_from_x_r_domain(R, 1.0, lo, hi), hi);
    for (int i = 0; i <= 8; ++i) {
      const double x = i / 8.0;
      const double h = f64::skylut_altitude_from_x_r_domain(R, x, lo, hi);
      // 1e-12: double rounding of the sqrt/division chain, ~10 ulps.
      EXPECT_NEAR(f64::skylut_x_r_domain(R, h, lo, hi), x, 1e-12) << lo << " " << hi << " " << x;
    }
    EXPECT_EQ(f64::skylut_x_r_domain(R, hi + 100.0, lo, hi), 1.0);  // outside: clamped
    EXPECT_EQ(f64::skylut_x_r_domain(R, 0.0, 100.0, 200.0), 0.0);
  }
  EXPECT_EQ(f64::skylut_x_r_domain(R, 123.0, 50.0, 50.0), 0.0);  // fixed altitude: one texel
}

TEST(DomainMapping, SunAxisCropForwardInverseAtEveryAltitude) {
  const double R = earth().bottom_radius_m, H = earth().thickness_m();
  const double lo = f64::skylut_sun_axis_lo(R, H, 0.0, std::cos(75.0 * M_PI / 180.0));
  const double hi = f64::skylut_sun_axis_hi(R, H, 2000.0, std::cos(30.0 * M_PI / 180.0));
  ASSERT_LT(lo, hi);
  for (double h : {0.0, 700.0, 2000.0})
    for (int i = 0; i <= 10; ++i) {
      const double x = i / 10.0;
      const double mu_s = f64::skylut_mu_s_from_x_domain(R, H, h, x, lo, hi);
      // 1e-9: the pow(., 1/0.6) / pow(., 0.6) pair in double, measured 1e-12; the sun axis's
      // inverse solves a quadratic (cancellation near the zenith).
      EXPECT_NEAR(f64::skylut_x_mu_s_domain(R, H, h, mu_s, lo, hi), x, 1e-9) << h << " " << x;
    }
  // Every sun of the domain is inside the crop at every altitude of it.
  for (double h : {0.0, 1000.0, 2000.0})
    for (double zenith : {30.0, 50.0, 75.0}) {
      const double x = f64::skylut_x_mu_s_domain(R, H, h, std::cos(zenith * M_PI / 180.0), lo, hi);
      EXPECT_GE(x, 0.0);
      EXPECT_LE(x, 1.0);
    }
}

}  // namespace
