// `skylut bake --error-budget PCT`: the smallest candidate sizes whose verified p99 meets the
// budget are baked; a budget no candidate meets exits 4 and writes nothing; sizes given by hand
// and --verify 0 contradict it (exit 2). Small profile sizes keep every candidate fast.
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_harness.hpp"

namespace {
namespace fs = std::filesystem;
using skylut::test::CmdResult;
using skylut::test::contains;
using skylut::test::entries;
using skylut::test::slurp;

class CliBakeBudget : public skylut::test::CliTest {
 protected:
  // A profile whose sizes are the small test tables' (cli_harness.hpp kSmallBake).
  fs::path small_profile() {
    const fs::path p = dir_ / "small_profile.json";
    std::ofstream(p) << R"({"name": "small", "sizes": {"transmittance_mu": 64, "transmittance_r": 16,
      "scattering_r": 8, "scattering_mu": 16, "scattering_mu_s": 8, "scattering_nu": 4}})";
    return p;
  }
  CmdResult bake(const fs::path& out, const std::string& args) {
    return run("bake --preset earth --profile '" + small_profile().string() + "' --out '" + out.string() +
               "' --verify 100 " + args);
  }
};

// A budget every candidate meets walks down to the smallest; the manifest is the chosen size's
// and its verification repeats the figure that chose it (same seed, same sample).
TEST_F(CliBakeBudget, AGenerousBudgetChoosesTheSmallestCandidate) {
  REQUIRE_OPENCL();
  const fs::path out = dir_ / "lut";
  const CmdResult r = bake(out, "--error-budget 100000 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const auto& b = j.at("error_budget");
  EXPECT_DOUBLE_EQ(b.at("p99_pct").get<double>(), 100000.0);
  const auto& tried = b.at("tried");
  ASSERT_GE(tried.size(), 2u);
  EXPECT_DOUBLE_EQ(tried.front().at("factor").get<double>(), 1.0);  // starts at the sizes given
  for (std::size_t i = 1; i < tried.size(); ++i)  // then down, each smaller than the last
    EXPECT_LT(tried[i].at("texel_bytes").get<double>(), tried[i - 1].at("texel_bytes").get<double>());
  for (const auto& t : tried) EXPECT_TRUE(t.at("meets").get<bool>()) << t.dump();
  EXPECT_EQ(b.at("chosen"), tried.back().at("size_scattering"));
  const auto manifest = nlohmann::json::parse(slurp(out / "skylut.json"));
  EXPECT_DOUBLE_EQ(manifest.at("verification").at("radiance").at("p99").get<double>(),
                   tried.back().at("p99").get<double>());
  EXPECT_TRUE(contains(r.err, "chose " + b.at("chosen").get<std::string>())) << r.err;
}

// A budget between two candidates' figures chooses the smaller one that meets it: the choice
// is the boundary the search claims, measured on this machine's own bake.
TEST_F(CliBakeBudget, TheChoiceIsTheSmallestCandidateThatMeetsTheBudget) {
  REQUIRE_OPENCL();
  const CmdResult probe = bake(dir_ / "probe", "--error-budget 100000 --json");
  ASSERT_EQ(probe.exit_code, 0) << probe.err;
  const auto tried = nlohmann::json::parse(probe.out).at("error_budget").at("tried");
  ASSERT_GE(tried.size(), 2u);
  const double at_one = tried[0].at("p99").get<double>(), below = tried[1].at("p99").get<double>();
  if (!(below > at_one)) GTEST_SKIP() << "the smaller candidate is not less accurate here: " << tried.dump();
  const double budget_pct = 100.0 * 0.5 * (at_one + below);  // met at factor 1, not below it
  const CmdResult r = bake(dir_ / "lut", "--error-budget " + std::to_string(budget_pct) + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const auto& b = j.at("error_budget");
  EXPECT_EQ(b.at("chosen"), tried[0].at("size_scattering")) << b.dump();
  EXPECT_EQ(b.at("tried").size(), 2u);
}

// No candidate meets 1e-6 %: exit 4 naming the best measured p99, and nothing written.
TEST_F(CliBakeBudget, AnUnreachableBudgetExitsFourAndWritesNothing) {
  REQUIRE_OPENCL();
  const fs::path out = dir_ / "lut";
  const auto before = entries(dir_);
  const CmdResult r = bake(out, "--error-budget 0.000001");
  EXPECT_EQ(r.exit_code, 4) << r.err;
  EXPECT_TRUE(contains(r.err, "--error-budget 1e-06 %")) << r.err;
  EXPECT_TRUE(contains(r.err, "measured p99")) << r.err;
  EXPECT_TRUE(contains(r.err, "nothing was written")) << r.err;
  EXPECT_FALSE(fs::exists(out));
  auto after = entries(dir_);
  for (const char* f : {"stdout", "stderr", "small_profile.json"}) after.erase(f);
  auto expected = before;
  for (const char* f : {"stdout", "stderr", "small_profile.json"}) expected.erase(f);
  EXPECT_EQ(after, expected);
}

TEST_F(CliBakeBudget, SizesByHandAndNoVerificationContradictIt) {
  for (const char* flag : {"--size-scattering 8x16x8x4", "--size-transmittance 64x16", "--samples 16",
                           "--transmittance-samples 32", "--verify 0"}) {
    const CmdResult r = bake(dir_ / "x", std::string("--error-budget 5 ") + flag);
    EXPECT_EQ(r.exit_code, 2) << flag << ": " << r.err;
    EXPECT_TRUE(contains(r.err, "--error-budget")) << r.err;
    EXPECT_TRUE(contains(r.err, std::string(flag).substr(0, std::string(flag).find(' ')))) << r.err;
  }
}

}  // namespace
