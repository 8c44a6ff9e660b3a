// The atmosphere JSON format (docs/atmosphere_format.md): presets, round trip, and every
// rejection rule, each checked for a message naming source, field path and offending value.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <iterator>
#include <limits>
#include <random>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <sys/stat.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "skylut/atmosphere/atmosphere.hpp"
#include "skylut/atmosphere/text_file.hpp"

namespace {

using nlohmann::json;
using skylut::atmosphere::Atmosphere;
using skylut::atmosphere::AtmosphereError;
using skylut::atmosphere::DensityType;
using skylut::atmosphere::PhaseType;

// Passes if parsing `text` throws AtmosphereError whose message contains every part.
testing::AssertionResult Rejected(std::string_view text,
                                  std::initializer_list<std::string_view> parts,
                                  std::string_view source = "atm.json") {
  try {
    skylut::atmosphere::parse_atmosphere_json(text, source);
  } catch (const AtmosphereError& e) {
    const std::string message = e.what();
    for (std::string_view part : parts) {
      if (message.find(part) == std::string::npos) {
        return testing::AssertionFailure()
               << "message lacks \"" << part << "\":\n  " << message << "\nfor input " << text;
      }
    }
    return testing::AssertionSuccess() << message;
  }
  return testing::AssertionFailure() << "accepted: " << text;
}

testing::AssertionResult RejectedDoc(const json& document,
                                  std::initializer_list<std::string_view> parts) {
  return Rejected(document.dump(), parts);
}

// A valid document to break one field at a time: the earth preset as a DOM.
json earth() { return json::parse(skylut::atmosphere::preset_json("earth")); }

// Message of an AtmosphereError thrown by `f`, or "" (and a test failure) if none.
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const AtmosphereError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no AtmosphereError thrown";
  return {};
}

bool contains(const std::string& text, std::string_view part) {
  return text.find(part) != std::string::npos;
}

// ---------------------------------------------------------------------------------------
// Presets

TEST(AtmospherePresets, NamesAreSorted) {
  EXPECT_EQ(skylut::atmosphere::preset_names(),
            (std::vector<std::string>{"earth", "earth-single", "mars", "seed"}));
}

TEST(AtmospherePresets, EarthHasTheDocumentedValues) {
  const Atmosphere a = skylut::atmosphere::preset_atmosphere("earth");
  EXPECT_EQ(a.name, "earth");
  EXPECT_TRUE(contains(a.description, "Hillaire 2020"));
  EXPECT_TRUE(contains(a.description, "Bruneton 2017"));
  EXPECT_EQ(a.bottom_radius_m, 6360000.0);
  EXPECT_EQ(a.top_radius_m, 6460000.0);
  EXPECT_EQ(a.solar_irradiance, (skylut::atmosphere::Rgb{1, 1, 1}));
  ASSERT_TRUE(a.rayleigh.present);
  EXPECT_EQ(a.rayleigh.scattering_per_m, (skylut::atmosphere::Rgb{5.802e-6, 13.558e-6, 33.1e-6}));
  EXPECT_EQ(a.rayleigh.extinction_per_m, a.rayleigh.scattering_per_m);
  EXPECT_EQ(a.rayleigh.density.type, DensityType::exponential);
  EXPECT_EQ(a.rayleigh.density.scale_height_m, 8000.0);
  ASSERT_TRUE(a.mie.present);
  EXPECT_EQ(a.mie.scattering_per_m, (skylut::atmosphere::Rgb{3.996e-6, 3.996e-6, 3.996e-6}));
  EXPECT_EQ(a.mie.extinction_per_m, (skylut::atmosphere::Rgb{4.440e-6, 4.440e-6, 4.440e-6}));
  EXPECT_EQ(a.mie.density.type, DensityType::exponential);
  EXPECT_EQ(a.mie.density.scale_height_m, 1200.0);
  EXPECT_EQ(a.mie_phase.type, PhaseType::cornette_shanks);
  EXPECT_EQ(a.mie_phase.g, 0.8);
  // Ozone of Bruneton 2017 / Hillaire 2020 and the ground albedo of Bruneton 2017's demo.
  ASSERT_TRUE(a.absorption.present);
  EXPECT_EQ(a.absorption.extinction_per_m, (skylut::atmosphere::Rgb{0.650e-6, 1.881e-6, 0.085e-6}));
  EXPECT_EQ(a.absorption.density.type, DensityType::tent);
  EXPECT_EQ(a.absorption.density.center_altitude_m, 25000.0);
  EXPECT_EQ(a.absorption.density.half_width_m, 15000.0);
  EXPECT_EQ(a.ground_albedo, (skylut::atmosphere::Rgb{0.1, 0.1, 0.1}));
}

// earth-single is earth without the ozone layer and with a black ground (its figures' air).
TEST(AtmospherePresets, EarthSingleIsEarthWithoutOzoneAndGround) {
  Atmosphere earth = skylut::atmosphere::preset_atmosphere("earth");
  const Atmosphere single = skylut::atmosphere::preset_atmosphere("earth-single");
  EXPECT_FALSE(single.absorption.present);
  EXPECT_EQ(single.ground_albedo, (skylut::atmosphere::Rgb{0, 0, 0}));
  earth.absorption = {};
  earth.ground_albedo = {0, 0, 0};
  earth.name = single.name;
  earth.description = single.description;
  EXPECT_EQ(earth, single);
}

TEST(AtmospherePresets, SeedHasTheDocumentedValues) {
  const Atmosphere a = skylut::atmosphere::preset_atmosphere("seed");
  EXPECT_EQ(a.name, "seed");
  // The description explains why blue Rayleigh is not the student project's 5.8e-6 (Smutny 2021).
  EXPECT_TRUE(contains(a.description, "5.8e-6"));
  EXPECT_TRUE(contains(a.description, "33.1e-6"));
  EXPECT_EQ(a.bottom_radius_m, 6360000.0);
  EXPECT_EQ(a.top_radius_m, 6420000.0);
  EXPECT_EQ(a.solar_irradiance, (skylut::atmosphere::Rgb{20, 20, 20}));
  ASSERT_TRUE(a.rayleigh.present);
  EXPECT_EQ(a.rayleigh.scattering_per_m, (skylut::atmosphere::Rgb{3.8e-6, 13.5e-6, 33.1e-6}));
  EXPECT_EQ(a.rayleigh.extinction_per_m, a.rayleigh.scattering_per_m);
  EXPECT_EQ(a.rayleigh.density.type, DensityType::exponential);
  EXPECT_EQ(a.rayleigh.density.scale_height_m, 7994.0);
  ASSERT_TRUE(a.mie.present);
  EXPECT_EQ(a.mie.scattering_per_m, (skylut::atmosphere::Rgb{21e-6, 21e-6, 21e-6}));
  EXPECT_EQ(a.mie.extinction_per_m, (skylut::atmosphere::Rgb{2.31e-5, 2.31e-5, 2.31e-5}));
  EXPECT_EQ(a.mie.density.type, DensityType::exponential);
  EXPECT_EQ(a.mie.density.scale_height_m, 1200.0);
  EXPECT_EQ(a.mie_phase.type, PhaseType::cornette_shanks);
  EXPECT_EQ(a.mie_phase.g, 0.888);
}

// mars: each coefficient is the derivation its description states (docs/atmosphere_format.md
// "mars"), recomputed here from the cited inputs. The file writes 4 significant digits
// (3 for the dust), so each value lies within half a unit of its last digit of the derivation:
// relative 0.5e-3 / 1.019 (the smallest leading digits, Rayleigh red) < 5e-4, and 0.005 / 4.50 < 1.2e-3.
TEST(AtmospherePresets, MarsIsItsDescribedDerivation) {
  const Atmosphere a = skylut::atmosphere::preset_atmosphere("mars");
  EXPECT_EQ(a.name, "mars");
  for (const char* source : {"Mars Fact Sheet", "Sneep and Ubachs 2005", "Lemmon et al. 2015", "Wolff et al. 2009",
                             "Bruneton 2017"}) {
    EXPECT_TRUE(contains(a.description, source)) << source;
  }
  // NASA NSSDCA Mars Fact Sheet: volumetric mean radius 3389.5 km, 120 km of atmosphere.
  EXPECT_EQ(a.bottom_radius_m, 3389500.0);
  EXPECT_EQ(a.top_radius_m, 3389500.0 + 120000.0);
  // 1.524 AU: irradiance 1 / 1.524^2 of the earth preset's 1, written to 3 digits.
  for (double e : a.solar_irradiance) EXPECT_NEAR(e, 1.0 / (1.524 * 1.524), 0.0005);
  EXPECT_EQ(a.ground_albedo, (skylut::atmosphere::Rgb{0.25, 0.25, 0.25}));  // Bond albedo
  EXPECT_FALSE(a.absorption.present);
  // CO2 Rayleigh: n = p / (k T) at 636 Pa and 210 K (k exact in SI 2019), sigma(532 nm) =
  // 12.4e-27 cm^2 = 12.4e-31 m^2, scaled as lambda^-4 to 680, 550, 440 nm.
  const double n_per_m3 = 636.0 / (1.380649e-23 * 210.0);
  const double beta_532_per_m = n_per_m3 * 12.4e-31;
  const double wavelength_nm[3] = {680.0, 550.0, 440.0};
  ASSERT_TRUE(a.rayleigh.present);
  EXPECT_EQ(a.rayleigh.extinction_per_m, a.rayleigh.scattering_per_m);
  EXPECT_EQ(a.rayleigh.density.type, DensityType::exponential);
  EXPECT_EQ(a.rayleigh.density.scale_height_m, 11100.0);
  // Dust: vertical optical depth 0.5 over the 11.1 km scale height, single-scattering albedo
  // 0.97, 0.93, 0.80.
  const double dust_extinction_per_m = 0.5 / 11100.0;
  const double single_scattering_albedo[3] = {0.97, 0.93, 0.80};
  ASSERT_TRUE(a.mie.present);
  EXPECT_EQ(a.mie.density.type, DensityType::exponential);
  EXPECT_EQ(a.mie.density.scale_height_m, 11100.0);
  EXPECT_EQ(a.mie_phase.type, PhaseType::henyey_greenstein);
  EXPECT_EQ(a.mie_phase.g, 0.65);
  for (int c = 0; c < 3; ++c) {
    const double rayleigh = beta_532_per_m * std::pow(532.0 / wavelength_nm[c], 4.0);
    EXPECT_NEAR(a.rayleigh.scattering_per_m[c] / rayleigh, 1.0, 5e-4) << c;
    EXPECT_NEAR(a.mie.extinction_per_m[c] / dust_extinction_per_m, 1.0, 1.2e-3) << c;
    EXPECT_NEAR(a.mie.scattering_per_m[c] / (single_scattering_albedo[c] * a.mie.extinction_per_m[c]), 1.0, 1e-12)
        << c;
  }
}

// The atmospheres of docs/accuracy.md "Dense and strange atmospheres" (examples/atmospheres/)
// are what their descriptions say, built from the earth preset. Coefficients are compared
// relative to 1e-15: the files write the products (e.g. 5.802e-4 = 100 x 5.802e-6) as decimal
// literals, which differ from the double products by at most a few ulp (2.2e-16 each).
TEST(AtmospherePresets, ExampleAtmospheresAreTheEarthScaled) {
  const std::filesystem::path dir = std::filesystem::path(SKYLUT_SOURCE_DIR) / "examples" / "atmospheres";
  if (!std::filesystem::is_directory(dir)) GTEST_SKIP() << "source tree not found at " << dir;
  const Atmosphere earth = skylut::atmosphere::preset_atmosphere("earth");
  const auto near = [](const skylut::atmosphere::Rgb& got, const skylut::atmosphere::Rgb& base, double factor) {
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(got[c] / (base[c] * factor), 1.0, 1e-15) << c;
  };
  {
    SCOPED_TRACE("earth-haze-x100");
    const Atmosphere a = skylut::atmosphere::load_atmosphere_file((dir / "earth-haze-x100.json").string());
    EXPECT_EQ(a.bottom_radius_m, earth.bottom_radius_m);
    EXPECT_EQ(a.top_radius_m, earth.top_radius_m);
    near(a.rayleigh.scattering_per_m, earth.rayleigh.scattering_per_m, 100);
    near(a.rayleigh.extinction_per_m, earth.rayleigh.extinction_per_m, 100);
    near(a.mie.scattering_per_m, earth.mie.scattering_per_m, 100);
    near(a.mie.extinction_per_m, earth.mie.extinction_per_m, 100);
    near(a.absorption.extinction_per_m, earth.absorption.extinction_per_m, 100);
    EXPECT_EQ(a.rayleigh.density, earth.rayleigh.density);
    EXPECT_EQ(a.mie.density, earth.mie.density);
    EXPECT_EQ(a.absorption.density, earth.absorption.density);
    EXPECT_EQ(a.mie_phase, earth.mie_phase);
    EXPECT_EQ(a.ground_albedo, earth.ground_albedo);
  }
  {
    // 100 km planet, 50 km of air: altitudes x 50/100, coefficients x 2 (the vertical optical
    // depths of the earth).
    SCOPED_TRACE("small-planet");
    const Atmosphere a = skylut::atmosphere::load_atmosphere_file((dir / "small-planet.json").string());
    EXPECT_EQ(a.bottom_radius_m, 100000.0);
    EXPECT_EQ(a.top_radius_m - a.bottom_radius_m, 0.5 * (earth.top_radius_m - earth.bottom_radius_m));
    near(a.rayleigh.scattering_per_m, earth.rayleigh.scattering_per_m, 2);
    near(a.mie.scattering_per_m, earth.mie.scattering_per_m, 2);
    near(a.mie.extinction_per_m, earth.mie.extinction_per_m, 2);
    near(a.absorption.extinction_per_m, earth.absorption.extinction_per_m, 2);
    EXPECT_EQ(a.rayleigh.density.scale_height_m, 0.5 * earth.rayleigh.density.scale_height_m);
    EXPECT_EQ(a.mie.density.scale_height_m, 0.5 * earth.mie.density.scale_height_m);
    EXPECT_EQ(a.absorption.density.center_altitude_m, 0.5 * earth.absorption.density.center_altitude_m);
    EXPECT_EQ(a.absorption.density.half_width_m, 0.5 * earth.absorption.density.half_width_m);
    EXPECT_EQ(a.mie_phase, earth.mie_phase);
    EXPECT_EQ(a.ground_albedo, earth.ground_albedo);
  }
}

TEST(AtmospherePresets, TextIsTheFileVerbatim) {
  // The repository root, from the build (tests/CMakeLists.txt): __FILE__ is relative under Ninja.
  const std::filesystem::path root = SKYLUT_SOURCE_DIR;
  for (const std::string& name : skylut::atmosphere::preset_names()) {
    const std::filesystem::path file = root / "atmosphere" / "presets" / (name + ".json");
    std::ifstream in(file, std::ios::binary);
    if (!in) GTEST_SKIP() << "source tree not found at " << file;
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_EQ(skylut::atmosphere::preset_json(name), text) << name;
  }
}

TEST(AtmospherePresets, UnknownPresetListsTheKnownOnes) {
  for (const std::string& message :
       {error_of([] { skylut::atmosphere::preset_json("venus"); }),
        error_of([] { skylut::atmosphere::preset_atmosphere("venus"); })}) {
    EXPECT_TRUE(contains(message, "unknown preset 'venus'")) << message;
    EXPECT_TRUE(contains(message, "earth, earth-single, mars, seed")) << message;
  }
}

// ---------------------------------------------------------------------------------------
// Round trip

// parse(to_json(a)) == a, and serialising again gives the same bytes.
void expect_round_trip(const Atmosphere& a) {
  const std::string text = skylut::atmosphere::atmosphere_to_json(a);
  const Atmosphere back = skylut::atmosphere::parse_atmosphere_json(text, "round trip");
  EXPECT_TRUE(back == a) << text;
  EXPECT_EQ(skylut::atmosphere::atmosphere_to_json(back), text);
}

Atmosphere minimal() {
  Atmosphere a;
  a.bottom_radius_m = 6360000;
  a.top_radius_m = 6460000;
  return a;
}

TEST(AtmosphereRoundTrip, Presets) {
  for (const std::string& name : skylut::atmosphere::preset_names()) {
    SCOPED_TRACE(name);
    expect_round_trip(skylut::atmosphere::preset_atmosphere(name));
  }
}

TEST(AtmosphereRoundTrip, ConstantDensityAndHenyeyGreenstein) {
  Atmosphere a = skylut::atmosphere::preset_atmosphere("earth");
  // A default-constructed profile: scale_height_m is not part of a constant density (the
  // format has no place for it), so only its default value survives the trip.
  a.rayleigh.density = {DensityType::constant};
  a.mie.density = {DensityType::constant};
  a.mie_phase = {PhaseType::henyey_greenstein, -0.3};
  expect_round_trip(a);
  const std::string text = skylut::atmosphere::atmosphere_to_json(a);
  EXPECT_TRUE(contains(text, "\"henyey-greenstein\"")) << text;
  EXPECT_FALSE(contains(text, "scale_height_m")) << text;  // not allowed for `constant`
}

TEST(AtmosphereRoundTrip, RayleighOnlyMieOnlyAndEmpty) {
  Atmosphere rayleigh_only = skylut::atmosphere::preset_atmosphere("earth");
  rayleigh_only.mie = {};
  rayleigh_only.mie_phase = {};
  expect_round_trip(rayleigh_only);
  EXPECT_FALSE(contains(skylut::atmosphere::atmosphere_to_json(rayleigh_only), "mie"));

  Atmosphere mie_only = skylut::atmosphere::preset_atmosphere("seed");
  mie_only.rayleigh = {};
  expect_round_trip(mie_only);
  EXPECT_FALSE(contains(skylut::atmosphere::atmosphere_to_json(mie_only), "rayleigh"));

  expect_round_trip(minimal());  // no scatterers at all, no name
}

TEST(AtmosphereRoundTrip, AwkwardDoublesKeepTheirBits) {
  Atmosphere a = minimal();
  a.name = "awkward \"quoted\" \u00e9";
  a.bottom_radius_m = 0.1 + 0.2;
  a.top_radius_m = std::nextafter(0x1p60, 0.0);  // just below the float32-safe largest length
  a.solar_irradiance = {1.0 / 3.0, 5e-324, 0.0};
  a.rayleigh.present = true;
  a.rayleigh.scattering_per_m = {5.802e-6, 2.0 / 3.0 * 1e-5, std::nextafter(33.1e-6, 1.0)};
  a.rayleigh.extinction_per_m = a.rayleigh.scattering_per_m;
  a.rayleigh.density.scale_height_m = 7994.000000000001;
  expect_round_trip(a);
}

TEST(AtmosphereRoundTrip, CanonicalTextIsExplicit) {
  const std::string text = skylut::atmosphere::atmosphere_to_json(skylut::atmosphere::parse_atmosphere_json(
      R"({"bottom_radius_m": 1, "top_radius_m": 2,
          "rayleigh": {"scattering_per_m": [5.802e-6, 0, 0], "density": {"type": "constant"}},
          "mie": {"scattering_per_m": [1, 1, 1], "density": {"type": "constant"},
                  "phase": {"g": 0}}})",
      "t"));
  EXPECT_EQ(text, R"({
  "bottom_radius_m": 1.0,
  "top_radius_m": 2.0,
  "solar_irradiance": [
    1.0,
    1.0,
    1.0
  ],
  "rayleigh": {
    "scattering_per_m": [
      5.802e-06,
      0.0,
      0.0
    ],
    "extinction_per_m": [
      5.802e-06,
      0.0,
      0.0
    ],
    "density": {
      "type": "constant"
    }
  },
  "mie": {
    "scattering_per_m": [
      1.0,
      1.0,
      1.0
    ],
    "extinction_per_m": [
      1.0,
      1.0,
      1.0
    ],
    "density": {
      "type": "constant"
    },
    "phase": {
      "type": "cornette-shanks",
      "g": 0.0
    }
  }
}
)");
}

TEST(AtmosphereRoundTrip, ToJsonRefusesAnInvalidStruct) {
  Atmosphere a = skylut::atmosphere::preset_atmosphere("earth");
  a.mie_phase.g = std::numeric_limits<double>::quiet_NaN();  // would be written as null
  const std::string message = error_of([&] { skylut::atmosphere::atmosphere_to_json(a); });
  EXPECT_TRUE(contains(message, "mie.phase.g = nan")) << message;
}

// ---------------------------------------------------------------------------------------
// Defaults and accepted forms

TEST(AtmosphereParse, DefaultsApply) {
  const Atmosphere a = skylut::atmosphere::parse_atmosphere_json(
      R"({"bottom_radius_m": 6360000, "top_radius_m": 6.46e6,
          "mie": {"scattering_per_m": [1e-6, 2e-6, 3e-6],
                  "density": {"type": "exponential", "scale_height_m": 1200},
                  "phase": {"g": 0.76}}})",
      "t");
  EXPECT_TRUE(a.name.empty());
  EXPECT_TRUE(a.description.empty());
  EXPECT_EQ(a.solar_irradiance, (skylut::atmosphere::Rgb{1, 1, 1}));
  EXPECT_TRUE(a.rayleigh == skylut::atmosphere::ScatteringComponent{});  // absent: not present, zeros
  EXPECT_FALSE(a.rayleigh.present);
  EXPECT_EQ(a.rayleigh.scattering_per_m, (skylut::atmosphere::Rgb{0, 0, 0}));
  EXPECT_EQ(a.mie.extinction_per_m, a.mie.scattering_per_m);  // no absorption
  EXPECT_EQ(a.mie_phase.type, PhaseType::cornette_shanks);
  EXPECT_EQ(a.mie_phase.g, 0.76);
}

TEST(AtmosphereParse, BoundaryValuesAreAccepted) {
  json doc = earth();
  doc["solar_irradiance"] = {0, 0, 0};
  doc["rayleigh"]["scattering_per_m"] = {0, 0, 0};
  doc["mie"]["phase"]["g"] = -(1.0 - 0x1p-16);  // the float32 bound on |g|, inclusive
  doc["mie"]["extinction_per_m"] = doc["mie"]["scattering_per_m"];  // equal is fine
  // The thinnest shell float32 resolves: just over its spacing at 6.36e6 m, 0.5 m.
  doc["top_radius_m"] = std::nextafter(6360000.5, 1e7);
  EXPECT_NO_THROW(skylut::atmosphere::parse_atmosphere_json(doc.dump(), "t"));
  doc["mie"]["scattering_per_m"] = {0, 0, 0};
  doc["mie"]["extinction_per_m"] = {1e-5, 0, 0};  // pure absorber
  EXPECT_NO_THROW(skylut::atmosphere::parse_atmosphere_json(doc.dump(), "t"));
}

// ---------------------------------------------------------------------------------------
// Rejections: values that do not fit float32 arithmetic (the tables are baked and sampled
// in float32; each bound is derived in atmosphere/src/validate.cpp)

TEST(AtmosphereFloat32, PhaseAsymmetryNearOneIsRefused) {
  // 0.99999999 rounds to 1.0f: the float phase function would return 0 / 0 at nu = 1.
  for (double g : {0.99999999, -0.99999999, std::nextafter(1.0 - 0x1p-16, 1.0)}) {
    json doc = earth();
    doc["mie"]["phase"]["g"] = g;
    EXPECT_TRUE(RejectedDoc(doc, {"atm.json: mie.phase.g = ", "|g| <= 1 - 2^-16",
                               "0.9999847412109375", "float32"}));
  }
}

TEST(AtmosphereFloat32, HugeSolarIrradianceIsRefused) {
  json doc = earth();
  doc["solar_irradiance"] = {1, 1e39, 1};
  EXPECT_TRUE(RejectedDoc(doc, {"atm.json: solar_irradiance[1] = 1e+39 is out of range",
                             "<= 1.888946593147858e+22", "2^74"}));
  doc["solar_irradiance"] = {0x1p74, 0x1p74, 0x1p74};  // the bound itself is allowed
  EXPECT_NO_THROW(skylut::atmosphere::parse_atmosphere_json(doc.dump(), "t"));
}

TEST(AtmosphereFloat32, LengthsOutsideFloat32RangeAreRefused) {
  json doc = earth();
  doc["bottom_radius_m"] = 1e-300;  // rounds to 0 in float32
  doc["top_radius_m"] = 100000;
  EXPECT_TRUE(RejectedDoc(doc, {"atm.json: bottom_radius_m = 1e-300 is out of range",
                             "2^-60 <= metres <= 2^60"}));
  doc = earth();
  doc["top_radius_m"] = 1e19;
  EXPECT_TRUE(RejectedDoc(doc, {"top_radius_m = 1e+19", "2^-60 <= metres <= 2^60"}));
  doc = earth();
  doc["mie"]["density"]["scale_height_m"] = 1e-30;
  EXPECT_TRUE(RejectedDoc(doc, {"mie.density.scale_height_m = 1e-30", "2^-60"}));
  doc = earth();
  doc["bottom_radius_m"] = 1;  // a 1 m planet with a 100 km atmosphere fits float32
  doc["top_radius_m"] = 100001;
  EXPECT_NO_THROW(skylut::atmosphere::parse_atmosphere_json(doc.dump(), "t"));
}

TEST(AtmosphereFloat32, ShellThinnerThanFloat32SpacingIsRefused) {
  // A 1e18 m planet: float32 spacing there is 2^(59 - 23) m = 6.9e10 m, far above 100 km
  // (a 1e20 m planet is already beyond the 2^60 m length bound).
  json doc = earth();
  doc["bottom_radius_m"] = 1e18;
  doc["top_radius_m"] = 1e18 + 1e5;
  EXPECT_TRUE(RejectedDoc(doc, {"top_radius_m = ", "float32 precision cannot resolve",
                             "68719476736 m"}));
  doc = earth();
  doc["top_radius_m"] = 6360000.5;  // spacing at 6.36e6 m is 0.5 m: not above it
  EXPECT_TRUE(RejectedDoc(doc, {"top_radius_m = 6360000.5", "> 0.5 m, the float32 spacing"}));
}

TEST(AtmosphereFloat32, OpticalDepthBeyondFloat32IsRefused) {
  json doc = earth();
  doc["rayleigh"]["scattering_per_m"] = {1e300, 1e300, 1e300};
  EXPECT_TRUE(RejectedDoc(doc, {"rayleigh.extinction_per_m[0] = 1e+300 is out of range",
                             "optical depth <= 2^64 along the longest chord"}));
  doc = earth();
  doc["mie"]["extinction_per_m"] = {1, 1, 1};  // dense fog is fine: depth 2.3e6
  EXPECT_NO_THROW(skylut::atmosphere::parse_atmosphere_json(doc.dump(), "t"));
}

// ---------------------------------------------------------------------------------------
// Rejections: required fields and ranges

TEST(AtmosphereReject, MissingRadius) {
  for (const char* field : {"bottom_radius_m", "top_radius_m"}) {
    json doc = earth();
    doc.erase(field);
    EXPECT_TRUE(RejectedDoc(doc, {"atm.json: ", field, "is missing", "required"}));
  }
}

TEST(AtmosphereReject, NonPositiveRadius) {
  json doc = earth();
  doc["bottom_radius_m"] = 0;
  EXPECT_TRUE(RejectedDoc(doc, {"atm.json: bottom_radius_m = 0 is out of range", "> 0"}));
  doc["bottom_radius_m"] = -6360000;
  EXPECT_TRUE(RejectedDoc(doc, {"bottom_radius_m = -6360000", "> 0"}));
  doc = earth();
  doc["top_radius_m"] = -1.5;
  EXPECT_TRUE(RejectedDoc(doc, {"top_radius_m = -1.5", "> 0"}));
}

TEST(AtmosphereReject, TopNotAboveBottom) {
  json doc = earth();
  doc["top_radius_m"] = 6360000;
  EXPECT_TRUE(RejectedDoc(doc, {"top_radius_m = 6360000 is out of range",
                             "top_radius_m > bottom_radius_m = 6360000"}));
  doc["top_radius_m"] = 6000000.5;
  EXPECT_TRUE(RejectedDoc(doc, {"top_radius_m = 6000000.5", "bottom_radius_m = 6360000"}));
}

TEST(AtmosphereReject, NegativeCoefficients) {
  json doc = earth();
  doc["rayleigh"]["scattering_per_m"][2] = -3.31e-5;
  EXPECT_TRUE(RejectedDoc(doc, {"rayleigh.scattering_per_m[2] = -3.31e-05", ">= 0"}));
  doc = earth();
  doc["mie"]["scattering_per_m"][0] = -1;
  EXPECT_TRUE(RejectedDoc(doc, {"mie.scattering_per_m[0] = -1", ">= 0"}));
  doc = earth();
  doc["solar_irradiance"][1] = -0.5;
  EXPECT_TRUE(RejectedDoc(doc, {"solar_irradiance[1] = -0.5", ">= 0"}));
}

TEST(AtmosphereReject, ExtinctionBelowScattering) {
  json doc = earth();
  doc["mie"]["extinction_per_m"][1] = 3e-6;
  EXPECT_TRUE(RejectedDoc(doc, {"mie.extinction_per_m[1] = 3e-06 is out of range",
                             ">= mie.scattering_per_m[1] = 3.996e-06"}));
  doc = earth();
  doc["rayleigh"]["extinction_per_m"] = {5.802e-6, 13.558e-6, 33e-6};
  EXPECT_TRUE(RejectedDoc(doc, {"rayleigh.extinction_per_m[2] = 3.3e-05", "3.31e-05"}));
}

TEST(AtmosphereReject, AsymmetryOutOfRange) {
  for (const auto& [g, text] : {std::pair{1.0, "= 1 "}, std::pair{-1.0, "= -1 "},
                                std::pair{1.2, "= 1.2 "}, std::pair{-7.0, "= -7 "}}) {
    json doc = earth();
    doc["mie"]["phase"]["g"] = g;
    EXPECT_TRUE(RejectedDoc(doc, {"atm.json: mie.phase.g ", text, "is out of range",
                               "allowed: -1 < g < 1"}));
  }
  // The documented example, character for character.
  json doc = earth();
  doc["mie"]["phase"]["g"] = 1.2;
  EXPECT_TRUE(RejectedDoc(doc, {"atm.json: mie.phase.g = 1.2 is out of range; allowed: -1 < g < 1"}));
}

TEST(AtmosphereReject, NonPositiveScaleHeight) {
  json doc = earth();
  doc["rayleigh"]["density"]["scale_height_m"] = 0;
  EXPECT_TRUE(RejectedDoc(doc, {"rayleigh.density.scale_height_m = 0", "> 0"}));
  doc = earth();
  doc["mie"]["density"]["scale_height_m"] = -1200;
  EXPECT_TRUE(RejectedDoc(doc, {"mie.density.scale_height_m = -1200", "> 0"}));
}

TEST(AtmosphereReject, MissingNestedRequiredFields) {
  struct Case {
    const char* component;
    const char* field;
  };
  for (const Case& c : {Case{"rayleigh", "scattering_per_m"}, Case{"rayleigh", "density"},
                        Case{"mie", "scattering_per_m"}, Case{"mie", "density"},
                        Case{"mie", "phase"}}) {
    json doc = earth();
    doc[c.component].erase(c.field);
    EXPECT_TRUE(RejectedDoc(doc, {std::string(c.component) + "." + c.field, "is missing"}));
  }
  json doc = earth();
  doc["mie"]["phase"].erase("g");
  EXPECT_TRUE(RejectedDoc(doc, {"mie.phase.g is missing", "-1 < g < 1"}));
  doc = earth();
  doc["rayleigh"]["density"].erase("type");
  EXPECT_TRUE(RejectedDoc(doc, {"rayleigh.density.type is missing", "exponential"}));
  doc = earth();
  doc["mie"]["density"].erase("scale_height_m");
  EXPECT_TRUE(RejectedDoc(doc, {"mie.density.scale_height_m is missing"}));
}

// ---------------------------------------------------------------------------------------
// Rejections: types and shapes

TEST(AtmosphereReject, WrongTypes) {
  struct Case {
    json::json_pointer where;
    json value;
    std::string path;
    std::string shown;
    std::string expected;
  };
  const Case cases[] = {
      {json::json_pointer("/bottom_radius_m"), "6360000", "bottom_radius_m", "\"6360000\"",
       "expected a number"},
      {json::json_pointer("/top_radius_m"), true, "top_radius_m", "true", "expected a number"},
      {json::json_pointer("/top_radius_m"), nullptr, "top_radius_m", "null", "expected a number"},
      {json::json_pointer("/name"), 5, "name", "5", "expected a string"},
      {json::json_pointer("/description"), json::array(), "description", "[]",
       "expected a string"},
      {json::json_pointer("/rayleigh"), 5, "rayleigh", "5", "expected an object"},
      {json::json_pointer("/mie/density"), "exponential", "mie.density", "\"exponential\"",
       "expected an object"},
      {json::json_pointer("/mie/phase"), 0.8, "mie.phase", "0.8", "expected an object"},
      {json::json_pointer("/mie/phase/g"), "0.8", "mie.phase.g", "\"0.8\"", "expected a number"},
      {json::json_pointer("/mie/phase/type"), 1, "mie.phase.type", "1", "expected a string"},
      {json::json_pointer("/rayleigh/density/type"), json::object(), "rayleigh.density.type",
       "{}", "expected a string"},
      {json::json_pointer("/rayleigh/scattering_per_m"), 5.8e-6, "rayleigh.scattering_per_m",
       "5.8e-06", "expected an array of 3 numbers"},
      {json::json_pointer("/rayleigh/scattering_per_m/1"), "x", "rayleigh.scattering_per_m[1]",
       "\"x\"", "expected a number"},
      {json::json_pointer("/solar_irradiance/0"), false, "solar_irradiance[0]", "false",
       "expected a number"},
  };
  for (const Case& c : cases) {
    json doc = earth();
    doc[c.where] = c.value;
    EXPECT_TRUE(RejectedDoc(doc, {"atm.json: " + c.path + " = " + c.shown + " has the wrong type",
                               c.expected}));
  }
}

TEST(AtmosphereReject, WrongArrayLength) {
  json doc = earth();
  doc["solar_irradiance"] = {1, 1};
  EXPECT_TRUE(RejectedDoc(doc, {"solar_irradiance = [1,1] has 2 elements", "3 numbers"}));
  doc = earth();
  doc["mie"]["extinction_per_m"] = {1, 2, 3, 4};
  EXPECT_TRUE(RejectedDoc(doc, {"mie.extinction_per_m = [1,2,3,4] has 4 elements", "3 numbers"}));
  doc = earth();
  doc["rayleigh"]["scattering_per_m"] = json::array();
  EXPECT_TRUE(RejectedDoc(doc, {"rayleigh.scattering_per_m = [] has 0 elements"}));
}

TEST(AtmosphereReject, DocumentNotAnObject) {
  EXPECT_TRUE(Rejected("[6360000, 6460000]", {"atm.json: ", "[6360000,6460000]", "an object"}));
  EXPECT_TRUE(Rejected("42", {"atm.json: ", "42", "an object"}));
}

// ---------------------------------------------------------------------------------------
// Rejections: unknown fields and names

TEST(AtmosphereReject, UnknownTopLevelField) {
  json doc = earth();
  doc["bottom_radius"] = 6360000;
  EXPECT_TRUE(RejectedDoc(doc, {"atm.json: bottom_radius is not a known field",
                             "allowed fields at the top level: name, description, "
                             "bottom_radius_m, top_radius_m, solar_irradiance, rayleigh, mie"}));
}

TEST(AtmosphereReject, UnknownNestedField) {
  json doc = earth();
  doc["rayleigh"]["density"]["scale_heigth_m"] = 8000;
  doc["rayleigh"]["density"].erase("scale_height_m");
  EXPECT_TRUE(RejectedDoc(doc, {"atm.json: rayleigh.density.scale_heigth_m is not a known field",
                             "allowed fields in rayleigh.density: type, scale_height_m"}));
  doc = earth();
  doc["mie"]["phase"]["asymmetry"] = 0.8;
  EXPECT_TRUE(RejectedDoc(doc, {"mie.phase.asymmetry is not a known field", "type, g"}));
  doc = earth();
  doc["mie"]["absorption_per_m"] = {0, 0, 0};
  EXPECT_TRUE(RejectedDoc(doc, {"mie.absorption_per_m is not a known field",
                             "scattering_per_m, extinction_per_m, density, phase"}));
}

TEST(AtmosphereReject, RayleighHasNoPhase) {
  json doc = earth();
  doc["rayleigh"]["phase"] = {{"type", "cornette-shanks"}, {"g", 0.0}};
  EXPECT_TRUE(RejectedDoc(doc, {"rayleigh.phase is not a known field",
                             "allowed fields in rayleigh: scattering_per_m, extinction_per_m, "
                             "density"}));
}

TEST(AtmosphereReject, ConstantDensityTakesNoScaleHeight) {
  json doc = earth();
  doc["mie"]["density"]["type"] = "constant";
  EXPECT_TRUE(RejectedDoc(doc, {"mie.density.scale_height_m is not a known field for density type "
                             "\"constant\"",
                             "allowed fields in mie.density: type"}));
}

TEST(AtmosphereReject, UnknownDensityType) {
  json doc = earth();
  doc["rayleigh"]["density"]["type"] = "linear";
  EXPECT_TRUE(RejectedDoc(doc, {"rayleigh.density.type = \"linear\" is not a known density type",
                             "\"exponential\", \"constant\""}));
}

TEST(AtmosphereReject, UnknownPhaseType) {
  json doc = earth();
  doc["mie"]["phase"]["type"] = "rayleigh";
  EXPECT_TRUE(RejectedDoc(doc, {"mie.phase.type = \"rayleigh\" is not a known phase function",
                             "\"cornette-shanks\", \"henyey-greenstein\""}));
}

TEST(AtmosphereReject, DuplicateField) {
  EXPECT_TRUE(Rejected(R"({"bottom_radius_m": 1, "top_radius_m": 2, "top_radius_m": 3})",
                       {"atm.json: top_radius_m appears twice"}));
  EXPECT_TRUE(Rejected(R"({"bottom_radius_m": 1, "top_radius_m": 2,
      "mie": {"scattering_per_m": [0,0,0], "density": {"type": "constant"},
              "phase": {"g": 0.5, "g": 1.5}}})",
                       {"mie.phase.g appears twice"}));
}

// ---------------------------------------------------------------------------------------
// Rejections: malformed JSON and numbers beyond double

TEST(AtmosphereReject, MalformedJsonGivesLineAndColumn) {
  const std::string text =
      "{\n"
      "  \"bottom_radius_m\": 6360000,\n"
      "  \"top_radius_m\": 6460000,\n"
      "  \"rayleigh\": { \"scattering_per_m\": [1e-6, 2e-6 3e-6],\n"
      "                \"density\": { \"type\": \"constant\" } }\n"
      "}\n";
  // Line 4, column 52: the `3` where `,` or `]` was expected.
  EXPECT_TRUE(Rejected(text, {"atm.json:4:52: malformed JSON: ", "expected ']'"}));
}

TEST(AtmosphereReject, MalformedJsonVariants) {
  EXPECT_TRUE(Rejected("", {"atm.json:1:1: malformed JSON: ", "end of input"}));
  EXPECT_TRUE(Rejected("{\"bottom_radius_m\": 1,}", {"atm.json:1:23: malformed JSON: "}));
  EXPECT_TRUE(Rejected("{\"bottom_radius_m\": 1", {"atm.json:1:22: malformed JSON: ",
                                                      "end of input"}));
  EXPECT_TRUE(Rejected("{}\n{}", {"atm.json:2:1: malformed JSON: ", "end of input"}));
  EXPECT_TRUE(Rejected("{\n  // a comment\n}", {"atm.json:2:3: malformed JSON: "}));
  // The column counts characters, not bytes: "é" is two bytes.
  EXPECT_TRUE(Rejected("{\"name\": \"\u00e9\", x}", {"atm.json:1:15: malformed JSON: "}));
  // Another source name appears as given.
  EXPECT_TRUE(Rejected("{", {"preset 'x':1:2: malformed JSON: "}, "preset 'x'"));
}

TEST(AtmosphereReject, NumberBeyondDouble) {
  EXPECT_TRUE(Rejected("{\"bottom_radius_m\": 1e999, \"top_radius_m\": 2}",
                       {"atm.json:1:21: bottom_radius_m = 1e999 is out of range", "finite"}));
  EXPECT_TRUE(Rejected("{\"bottom_radius_m\": 1, \"top_radius_m\": 2,\n"
                       " \"solar_irradiance\": [1, -1e999, 1]}",
                       {"atm.json:2:26: solar_irradiance[1] = -1e999 is out of range"}));
  // Underflow is not an error: 1e-999 reads as 0, a valid (if odd) coefficient.
  EXPECT_NO_THROW(skylut::atmosphere::parse_atmosphere_json(
      "{\"bottom_radius_m\": 1, \"top_radius_m\": 2, \"solar_irradiance\": [1e-999, 1, 1]}",
      "t"));
}

// ---------------------------------------------------------------------------------------
// validate_atmosphere on structs built in code

TEST(AtmosphereValidate, AcceptsPresetsAndSkipsAbsentComponents) {
  EXPECT_NO_THROW(skylut::atmosphere::validate_atmosphere(skylut::atmosphere::preset_atmosphere("earth"), "code"));
  Atmosphere a = minimal();
  a.mie.scattering_per_m = {-1, -1, -1};  // ignored: not present
  a.mie_phase.g = 5;
  EXPECT_NO_THROW(skylut::atmosphere::validate_atmosphere(a, "code"));
}

TEST(AtmosphereValidate, SameRulesAsTheParser) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  struct Case {
    void (*edit)(Atmosphere&, double, double);
    std::string expected;
  };
  const Case cases[] = {
      {[](Atmosphere& a, double, double i) { a.top_radius_m = i; }, "top_radius_m = inf"},
      {[](Atmosphere& a, double n, double) { a.bottom_radius_m = n; }, "bottom_radius_m = nan"},
      {[](Atmosphere& a, double, double) { a.top_radius_m = a.bottom_radius_m; },
       "top_radius_m = 6360000 is out of range"},
      {[](Atmosphere& a, double, double i) { a.solar_irradiance[2] = -i; },
       "solar_irradiance[2] = -inf"},
      {[](Atmosphere& a, double, double) { a.rayleigh.scattering_per_m[0] = -1e-6; },
       "rayleigh.scattering_per_m[0] = -1e-06"},
      {[](Atmosphere& a, double n, double) { a.mie.extinction_per_m[2] = n; },
       "mie.extinction_per_m[2] = nan"},
      {[](Atmosphere& a, double, double) { a.mie.density.scale_height_m = 0; },
       "mie.density.scale_height_m = 0"},
      {[](Atmosphere& a, double, double) { a.mie_phase.g = -1; }, "mie.phase.g = -1"},
      {[](Atmosphere& a, double n, double) { a.mie_phase.g = n; }, "mie.phase.g = nan"},
      {[](Atmosphere& a, double, double) { a.rayleigh.density.type = DensityType{7}; },
       "rayleigh.density.type = 7"},
      {[](Atmosphere& a, double, double) { a.mie_phase.type = PhaseType{9}; },
       "mie.phase.type = 9"},
  };
  for (const Case& c : cases) {
    Atmosphere a = skylut::atmosphere::preset_atmosphere("earth");
    c.edit(a, nan, inf);
    const std::string message = error_of([&] { skylut::atmosphere::validate_atmosphere(a, "my code"); });
    EXPECT_TRUE(contains(message, "my code: " + c.expected)) << message;
    EXPECT_TRUE(contains(message, "is out of range; allowed: ")) << message;
  }
}

// ---------------------------------------------------------------------------------------
// Files

class AtmosphereFile : public testing::Test {
 protected:
  void SetUp() override {
    // Random part: ctest may run several test processes, or several build trees, at once.
    dir_ = std::filesystem::temp_directory_path() /
           ("skylut_atmosphere_test_" + std::to_string(std::random_device{}()) + "_" +
            testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::filesystem::path write(const std::string& name, const std::string& text) {
    const std::filesystem::path path = dir_ / name;
    std::ofstream(path, std::ios::binary) << text;
    return path;
  }

  std::filesystem::path dir_;
};

TEST_F(AtmosphereFile, LoadsAPresetWrittenToDisk) {
  const auto path = write("earth.json", skylut::atmosphere::preset_json("earth"));
  EXPECT_TRUE(skylut::atmosphere::load_atmosphere_file(path) == skylut::atmosphere::preset_atmosphere("earth"));
}

TEST_F(AtmosphereFile, MissingFileNamesPathAndReason) {
  const auto path = dir_ / "nope.json";
  const std::string message = error_of([&] { skylut::atmosphere::load_atmosphere_file(path); });
  EXPECT_TRUE(contains(message, path.string() + ": ")) << message;
  EXPECT_TRUE(contains(message, "No such file or directory")) << message;
}

TEST_F(AtmosphereFile, DirectoryIsUnreadable) {
  const std::string message = error_of([&] { skylut::atmosphere::load_atmosphere_file(dir_); });
  EXPECT_TRUE(contains(message, dir_.string() + ": ")) << message;
  EXPECT_TRUE(contains(message, "Is a directory")) << message;
}

TEST_F(AtmosphereFile, ErrorsNameTheFile) {
  const auto bad = write("bad.json", "{\n  \"bottom_radius_m\": 6360000,\n  oops\n}\n");
  std::string message = error_of([&] { skylut::atmosphere::load_atmosphere_file(bad); });
  EXPECT_TRUE(contains(message, bad.string() + ":3:3: malformed JSON: ")) << message;

  json doc = earth();
  doc["mie"]["phase"]["g"] = 1.2;
  const auto out_of_range = write("g.json", doc.dump(2));
  message = error_of([&] { skylut::atmosphere::load_atmosphere_file(out_of_range); });
  EXPECT_EQ(message, out_of_range.string() +
                         ": mie.phase.g = 1.2 is out of range; allowed: -1 < g < 1 and |g| <= "
                         "1 - 2^-16 = 0.9999847412109375 (so that float32 resolves 1 - g)");
}

// nlohmann's parser ends a document at a NUL byte and ignores what follows: the reader refuses
// the byte itself, at its line and column, in text from memory as from a file.
TEST(AtmosphereReject, NulByteAnywhere) {
  const std::string text = skylut::atmosphere::preset_json("earth");
  EXPECT_TRUE(Rejected(text + std::string(1, '\0') + "junk", {"atm.json:", "a NUL byte"}));
  std::string inside = text;
  inside.insert(inside.find("\"name\""), std::string(1, '\0'));
  EXPECT_TRUE(Rejected(inside, {"atm.json:2:", "a NUL byte"}));
}

// name and description go into every table header and the manifest: at most 64 KiB each.
TEST(AtmosphereReject, OversizedNameAndDescription) {
  for (const char* field : {"name", "description"}) {
    json doc = earth();
    doc[field] = std::string(skylut::atmosphere::kMaxTextFieldBytes + 1, 'x');
    EXPECT_TRUE(RejectedDoc(doc, {field, "65537 bytes long; allowed: at most 65536"}));
    doc[field] = std::string(skylut::atmosphere::kMaxTextFieldBytes, 'x');
    EXPECT_NO_THROW(skylut::atmosphere::parse_atmosphere_json(doc.dump(), "t")) << field;
  }
}

TEST_F(AtmosphereFile, OnlyARegularFileOfAtMostOneMebibyteIsRead) {
  const std::string earth_text = skylut::atmosphere::preset_json("earth");
  const auto big = write("big.json", earth_text + std::string(skylut::atmosphere::kMaxJsonFileBytes + 1 - earth_text.size(), '\n'));
  std::string message = error_of([&] { skylut::atmosphere::load_atmosphere_file(big); });
  EXPECT_TRUE(contains(message, big.string() + ": the atmosphere file is 1048577 bytes; at most 1048576")) << message;
  message = error_of([&] { skylut::atmosphere::load_atmosphere_file("/dev/zero"); });
  EXPECT_TRUE(contains(message, "/dev/zero: the atmosphere file is a character device, not a regular file")) << message;
  const auto fifo = dir_ / "fifo.json";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  message = error_of([&] { skylut::atmosphere::load_atmosphere_file(fifo); });  // no writer: would block
  EXPECT_TRUE(contains(message, fifo.string() + ": the atmosphere file is a FIFO, not a regular file")) << message;
  const auto at_limit = write("limit.json", earth_text + std::string(skylut::atmosphere::kMaxJsonFileBytes - earth_text.size(), '\n'));
  EXPECT_NO_THROW(skylut::atmosphere::load_atmosphere_file(at_limit));
}

}  // namespace
