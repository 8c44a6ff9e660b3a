// The parameter block for engines without C++: the manifest's `params` (every SkylutParams
// member by its GLSL name) and `params_std140_base64` (its bytes) equal what the engine-table
// loader computes, and `skylut info --params` prints the same (docs/lut_format.md "Manifest").
// Labels "cli;opencl": the tests that bake skip without an OpenCL device.
#include <cstring>
#include <regex>

#include <nlohmann/json.hpp>

#include "cli_harness.hpp"
#include "skylut/runtime_cpp/params_export.hpp"

namespace {
using namespace skylut;
using namespace skylut::test;
using Json = nlohmann::ordered_json;

// The members of `struct SkylutParams` as the GLSL file declares them: (name, floats).
std::vector<std::pair<std::string, int>> glsl_members() {
  const std::string text = slurp(fs::path(SKYLUT_SOURCE_DIR) / "runtime_glsl/skylut_params.glsl");
  const auto begin = text.find("struct SkylutParams {"), end = text.find("};", begin);
  const std::string body = text.substr(begin, end - begin);
  std::vector<std::pair<std::string, int>> out;
  const std::regex member(R"((float|vec3)\s+(\w+)\s*;)");
  for (auto it = std::sregex_iterator(body.begin(), body.end(), member); it != std::sregex_iterator(); ++it)
    out.emplace_back((*it)[2].str(), (*it)[1].str() == "vec3" ? 3 : 1);
  return out;
}

TEST(ParamsExport, LayoutIsTheGlslStructMemberForMember) {
  const auto glsl = glsl_members();
  const auto& layout = runtime_cpp::params_layout();
  ASSERT_EQ(glsl.size(), layout.size());
  int offset = 0;
  for (std::size_t i = 0; i < layout.size(); ++i) {
    EXPECT_EQ(glsl[i].first, layout[i].name) << "member " << i;
    EXPECT_EQ(glsl[i].second, layout[i].floats) << layout[i].name;
    EXPECT_EQ(layout[i].offset_floats, offset) << layout[i].name;
    // std140: a vec3 starts on 16 bytes (4 floats).
    if (layout[i].floats == 3) EXPECT_EQ(offset % 4, 0) << layout[i].name;
    offset += layout[i].floats;
  }
  EXPECT_EQ(offset * 4, int(sizeof(runtime_cpp::SkylutParamsBlock)));
  EXPECT_EQ(offset % 4, 0);  // std140 rounds a struct up to 16 bytes
}

TEST(ParamsExport, Base64IsRfc4648) {
  // RFC 4648 section 10 test vectors.
  const std::pair<const char*, const char*> vectors[] = {{"", ""},         {"f", "Zg=="},         {"fo", "Zm8="},
                                                         {"foo", "Zm9v"},   {"foob", "Zm9vYg=="},   {"fooba", "Zm9vYmE="},
                                                         {"foobar", "Zm9vYmFy"}};
  for (const auto& [plain, coded] : vectors) {
    const std::vector<std::uint8_t> bytes(plain, plain + std::strlen(plain));
    EXPECT_EQ(runtime_cpp::base64_encode(bytes), coded);
    EXPECT_EQ(runtime_cpp::base64_decode(coded), bytes);
  }
  EXPECT_THROW(runtime_cpp::base64_decode("Zm9"), std::invalid_argument);
  EXPECT_THROW(runtime_cpp::base64_decode("Zm*v"), std::invalid_argument);
  EXPECT_THROW(runtime_cpp::base64_decode("Zg==Zm9v"), std::invalid_argument);
}

struct CliRun {
  int code;
  std::string out, err;
};
CliRun run(const fs::path& tmp, const std::string& args) {
  const int code = shell(std::string("'") + SKYLUT_EXE + "' " + args, tmp / "out.txt", tmp / "err.txt");
  return {code, slurp(tmp / "out.txt"), slurp(tmp / "err.txt")};
}

class ParamsBake : public ::testing::Test {
 protected:
  void SetUp() override {
    tmp_ = fs::temp_directory_path() / ("skylut_params_" + std::to_string(::getpid()));
    fs::remove_all(tmp_);
    fs::create_directories(tmp_);
  }
  void TearDown() override { fs::remove_all(tmp_); }
  fs::path tmp_;
};

TEST_F(ParamsBake, ManifestCarriesTheLoadersBlock) {
  REQUIRE_OPENCL();
  for (const std::string profile : {"", " --profile ground"}) {
    const fs::path dir = tmp_ / ("lut" + std::to_string(profile.size()));
    const CliRun bake = run(tmp_, "bake --preset earth --out '" + dir.string() + "'" + kSmallBake + profile);
    ASSERT_EQ(bake.code, 0) << bake.err;
    const Json manifest = Json::parse(slurp(dir / "skylut.json"));
    const runtime_cpp::EngineTables tables = runtime_cpp::load_engine_tables(dir);

    // The bytes: exactly the loader's block.
    const auto bytes = runtime_cpp::base64_decode(manifest.at("params_std140_base64").get<std::string>());
    ASSERT_EQ(bytes.size(), sizeof tables.params);
    EXPECT_EQ(std::memcmp(bytes.data(), &tables.params, bytes.size()), 0) << profile;

    // The members: every GLSL member by name, in block order, each value the block's float.
    const Json& params = manifest.at("params");
    float floats[sizeof tables.params / 4];
    std::memcpy(floats, &tables.params, sizeof floats);
    const auto glsl = glsl_members();
    ASSERT_EQ(params.size(), glsl.size());
    std::size_t i = 0, offset = 0;
    for (auto it = params.begin(); it != params.end(); ++it, ++i) {
      EXPECT_EQ(it.key(), glsl[i].first);
      if (glsl[i].second == 3) {
        ASSERT_TRUE(it->is_array() && it->size() == 3) << it.key();
        for (int c = 0; c < 3; ++c) EXPECT_EQ(float((*it)[c].get<double>()), floats[offset + c]) << it.key();
      } else {
        EXPECT_EQ(float(it->get<double>()), floats[offset]) << it.key();
      }
      offset += glsl[i].second;
    }
    // A value the loader derives (the sun axis's crop), not a copy of a table attribute.
    EXPECT_EQ(float(params.at("scattering_x_mu_s_hi").get<double>()), tables.params.scattering_x_mu_s_hi);

    // `info --params --json` prints the same; the text form names every member.
    const CliRun info = run(tmp_, "info '" + dir.string() + "' --params --json");
    ASSERT_EQ(info.code, 0) << info.err;
    const Json printed = Json::parse(info.out);
    EXPECT_EQ(printed.at("params"), params);
    EXPECT_EQ(printed.at("params_std140_base64"), manifest.at("params_std140_base64"));
    const CliRun text = run(tmp_, "info '" + dir.string() + "' --params");
    ASSERT_EQ(text.code, 0) << text.err;
    for (const auto& [name, floats_count] : glsl) EXPECT_TRUE(contains(text.out, name)) << name;
    EXPECT_TRUE(contains(text.out, manifest.at("params_std140_base64").get<std::string>()));
  }
}

TEST_F(ParamsBake, ManifestWhoseBlockDisagreesIsRefused) {
  REQUIRE_OPENCL();
  const fs::path dir = tmp_ / "lut";
  ASSERT_EQ(run(tmp_, "bake --preset earth --out '" + dir.string() + "'" + kSmallBake).code, 0);
  Json manifest = Json::parse(slurp(dir / "skylut.json"));
  std::string b = manifest["params_std140_base64"].get<std::string>();
  b[0] = b[0] == 'A' ? 'B' : 'A';  // the first float's bytes changed
  manifest["params_std140_base64"] = b;
  std::ofstream(dir / "skylut.json") << manifest.dump(2);
  const CliRun info = run(tmp_, "info '" + dir.string() + "' --params");
  EXPECT_NE(info.code, 0);
  EXPECT_TRUE(contains(info.err, "params_std140_base64: differs")) << info.err;

  manifest.erase("params_std140_base64");
  std::ofstream(dir / "skylut.json") << manifest.dump(2);
  const CliRun check = run(tmp_, "check '" + dir.string() + "'");
  EXPECT_NE(check.code, 0);
  EXPECT_TRUE(contains(check.err, "params_std140_base64: missing")) << check.err;
}

}  // namespace
