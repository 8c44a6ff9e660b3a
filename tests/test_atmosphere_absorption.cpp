// The atmosphere format's absorbing layer (`absorption`, with the `tent` density) and
// `ground_albedo` (docs/atmosphere_format.md): parsing, defaults, round trip, and every
// rejection with a message naming the source, the field path and the offending value.
#include <string>
#include <string_view>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "skylut/atmosphere/atmosphere.hpp"
#include "skylut_math/shared_math.hpp"

namespace {

using nlohmann::json;
using skylut::atmosphere::Atmosphere;
using skylut::atmosphere::AtmosphereError;
using skylut::atmosphere::DensityType;
using skylut::atmosphere::Rgb;

// The message of the AtmosphereError that parsing `doc` throws ("" and a failure if none).
std::string rejection(const json& doc) {
  try {
    skylut::atmosphere::parse_atmosphere_json(doc.dump(), "atm.json");
  } catch (const AtmosphereError& e) {
    return e.what();
  }
  ADD_FAILURE() << "accepted: " << doc.dump();
  return {};
}

testing::AssertionResult has_all(const std::string& message, std::initializer_list<std::string_view> parts) {
  for (std::string_view part : parts)
    if (message.find(part) == std::string::npos)
      return testing::AssertionFailure() << "message lacks \"" << part << "\":\n  " << message;
  return testing::AssertionSuccess();
}

json single() { return json::parse(skylut::atmosphere::preset_json("earth-single")); }

// The ozone layer of Bruneton 2017 and Hillaire 2020 as the format writes it.
json ozone() {
  return {{"extinction_per_m", {0.650e-6, 1.881e-6, 0.085e-6}},
          {"density", {{"type", "tent"}, {"center_altitude_m", 25000}, {"half_width_m", 15000}}}};
}

TEST(AtmosphereAbsorption, TentLayerAndAlbedoAreRead) {
  json doc = single();
  doc["absorption"] = ozone();
  doc["ground_albedo"] = {0.1, 0.2, 0.3};
  const Atmosphere a = skylut::atmosphere::parse_atmosphere_json(doc.dump(), "atm.json");
  ASSERT_TRUE(a.absorption.present);
  EXPECT_EQ(a.absorption.extinction_per_m, (Rgb{0.650e-6, 1.881e-6, 0.085e-6}));
  EXPECT_EQ(a.absorption.density.type, DensityType::tent);
  EXPECT_EQ(a.absorption.density.center_altitude_m, 25000.0);
  EXPECT_EQ(a.absorption.density.half_width_m, 15000.0);
  EXPECT_EQ(a.ground_albedo, (Rgb{0.1, 0.2, 0.3}));
  EXPECT_EQ(a.absorption.density.kink_altitudes_m(), (std::vector<double>{10000, 25000, 40000}));
}

TEST(AtmosphereAbsorption, AbsentFieldsMeanNoLayerAndABlackGround) {
  const Atmosphere a = skylut::atmosphere::preset_atmosphere("earth-single");
  EXPECT_FALSE(a.absorption.present);
  EXPECT_EQ(a.ground_albedo, (Rgb{0, 0, 0}));
  // A black ground and no layer are not written: older files keep their canonical text.
  const std::string text = skylut::atmosphere::atmosphere_to_json(a);
  EXPECT_EQ(text.find("absorption"), std::string::npos) << text;
  EXPECT_EQ(text.find("ground_albedo"), std::string::npos) << text;
}

TEST(AtmosphereAbsorption, EveryDensityTypeRoundTrips) {
  for (const json& density :
       {json{{"type", "tent"}, {"center_altitude_m", -12.5}, {"half_width_m", 1e-3}},
        json{{"type", "exponential"}, {"scale_height_m", 6000.5}}, json{{"type", "constant"}}}) {
    SCOPED_TRACE(density.dump());
    json doc = single();
    doc["absorption"] = {{"extinction_per_m", {1e-7, 0, 3e-6}}, {"density", density}};
    doc["ground_albedo"] = {1, 0, 0.3};
    const Atmosphere a = skylut::atmosphere::parse_atmosphere_json(doc.dump(), "atm.json");
    const std::string text = skylut::atmosphere::atmosphere_to_json(a);
    const Atmosphere b = skylut::atmosphere::parse_atmosphere_json(text, "round trip");
    EXPECT_EQ(b, a) << text;
    EXPECT_EQ(skylut::atmosphere::atmosphere_to_json(b), text);
  }
}

TEST(AtmosphereAbsorption, TentProfileIsTheSharedFormula) {
  namespace sm = skylut::shared_math::f64;
  const double c = 25000, inv_w = 1.0 / 15000;
  EXPECT_EQ(sm::skylut_profile_density(0, c, inv_w, 25000), 1.0);     // the peak
  EXPECT_EQ(sm::skylut_profile_density(0, c, inv_w, 10000), 0.0);     // the feet
  EXPECT_EQ(sm::skylut_profile_density(0, c, inv_w, 40000), 0.0);
  EXPECT_EQ(sm::skylut_profile_density(0, c, inv_w, 0), 0.0);         // zero outside
  EXPECT_EQ(sm::skylut_profile_density(0, c, inv_w, 90000), 0.0);
  // Linear on each side: 1 - 7500 / 15000 = 0.5, to rounding (a few ulp).
  EXPECT_NEAR(sm::skylut_profile_density(0, c, inv_w, 17500), 0.5, 1e-15);
  EXPECT_NEAR(sm::skylut_profile_density(0, c, inv_w, 32500), 0.5, 1e-15);
  // With 1/w = 0 it is the exponential (or, with 1/H = 0 too, the constant) profile.
  EXPECT_EQ(sm::skylut_profile_density(1.0 / 8000, c, 0, 8000), sm::skylut_density(1.0 / 8000, 8000));
  EXPECT_EQ(sm::skylut_profile_density(0, c, 0, 8000), 1.0);
}

TEST(AtmosphereAbsorption, BadLayerNamesTheFieldAndValue) {
  json doc = single();
  doc["absorption"] = ozone();
  doc["absorption"]["extinction_per_m"][1] = -1e-6;
  EXPECT_TRUE(has_all(rejection(doc), {"atm.json: absorption.extinction_per_m[1] = -1e-06 is out of range",
                                       ">= 0"}));
  doc = single();
  doc["absorption"] = ozone();
  doc["absorption"]["density"]["half_width_m"] = 0;
  EXPECT_TRUE(has_all(rejection(doc), {"absorption.density.half_width_m = 0 is out of range", "> 0"}));
  doc = single();
  doc["absorption"] = ozone();
  doc["absorption"]["density"]["center_altitude_m"] = 1e30;
  EXPECT_TRUE(has_all(rejection(doc), {"absorption.density.center_altitude_m = 1e+30 is out of range", "2^60"}));
  doc = single();
  doc["absorption"] = ozone();
  doc["absorption"]["density"].erase("center_altitude_m");
  EXPECT_TRUE(has_all(rejection(doc), {"absorption.density.center_altitude_m is missing"}));
  doc = single();
  doc["absorption"] = ozone();
  doc["absorption"].erase("extinction_per_m");
  EXPECT_TRUE(has_all(rejection(doc), {"absorption.extinction_per_m is missing"}));
  doc = single();
  doc["absorption"] = ozone();
  doc["absorption"]["scattering_per_m"] = {1, 1, 1};  // absorbing only
  EXPECT_TRUE(has_all(rejection(doc), {"absorption.scattering_per_m is not a known field",
                                       "allowed fields in absorption: extinction_per_m, density"}));
  doc = single();
  doc["absorption"] = ozone();
  doc["absorption"]["density"]["scale_height_m"] = 8000;  // not a tent field
  EXPECT_TRUE(has_all(rejection(doc), {"absorption.density.scale_height_m is not a known field for density type \"tent\"",
                                       "center_altitude_m, half_width_m"}));
  doc = single();
  doc["absorption"] = ozone();
  doc["absorption"]["density"]["type"] = "triangle";
  EXPECT_TRUE(has_all(rejection(doc), {"absorption.density.type = \"triangle\" is not a known density type",
                                       "\"tent\""}));
  doc = single();
  // 2^64 / (2 sqrt(6460000^2 - 6360000^2) m) = 8.1e12 /m is the float32 bound.
  doc["absorption"] = {{"extinction_per_m", {1e14, 1, 1}}, {"density", {{"type", "constant"}}}};
  EXPECT_TRUE(has_all(rejection(doc), {"absorption.extinction_per_m[0] = 100000000000000 is out of range",
                                       "optical depth <= 2^64"}));
  doc = single();
  doc["absorption"] = 3;
  EXPECT_TRUE(has_all(rejection(doc), {"absorption = 3 has the wrong type (a number); expected an object"}));
}

TEST(AtmosphereAbsorption, TentIsForTheAbsorbingLayerOnly) {
  json doc = single();
  doc["rayleigh"]["density"] = {{"type", "tent"}, {"center_altitude_m", 1}, {"half_width_m", 1}};
  EXPECT_TRUE(has_all(rejection(doc), {"atm.json: rayleigh.density.type = \"tent\" is not allowed here",
                                       "absorption.density only"}));
  Atmosphere a = skylut::atmosphere::preset_atmosphere("earth-single");
  a.mie.density.type = DensityType::tent;
  try {
    skylut::atmosphere::validate_atmosphere(a, "code");
    ADD_FAILURE() << "a tent Mie density was accepted";
  } catch (const AtmosphereError& e) {
    EXPECT_TRUE(has_all(e.what(), {"code: mie.density.type = \"tent\"", "absorption.density only"}));
  }
}

TEST(AtmosphereAbsorption, GroundAlbedoOutsideZeroToOneIsRefused) {
  for (const auto& [value, shown] : {std::pair{1.5, "= 1.5 "}, std::pair{-0.1, "= -0.1 "}}) {
    json doc = single();
    doc["ground_albedo"] = {0.1, value, 0.1};
    EXPECT_TRUE(has_all(rejection(doc), {"atm.json: ground_albedo[1] ", shown, "is out of range",
                                         "0 <= ground_albedo <= 1"}));
  }
  json doc = single();
  doc["ground_albedo"] = {0.1, 0.1};
  EXPECT_TRUE(has_all(rejection(doc), {"ground_albedo = [0.1,0.1] has 2 elements; expected an array of 3 numbers"}));
  doc = single();
  doc["ground_albedo"] = "grey";
  EXPECT_TRUE(has_all(rejection(doc), {"ground_albedo = \"grey\" has the wrong type (a string)"}));
}

}  // namespace
