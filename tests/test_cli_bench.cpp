// `skylut bench` as users and scripts see it: --help and --list, every rejected option as
// message + exit code 2 with nothing written, and one small run (the default tables and the
// 16 x 8 ray-march over the full 10,000-geometry set, one dispatch, a loose reference) whose
// results.json, CSV, SVG plots, summary and rewritten document are checked for their fields
// and finite values, never for timings. The run skips where `skylut bench` reports no Vulkan
// or no OpenCL device. The analysis (Pareto front, dominance, growth fits, knees) and the
// document splice are pure functions, tested on made-up results without any device.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_harness.hpp"
#include "skylut/bench/bench_suite.hpp"
#include "skylut/bench/multiple_scattering_bench.hpp"
#include "skylut/bench/profile_bench.hpp"

namespace {
namespace fs = std::filesystem;
using skylut::test::CmdResult;
using skylut::test::slurp;

using skylut::test::contains;

std::set<std::string> outputs(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string n = e.path().filename().string();
    if (n != "stdout" && n != "stderr") names.insert(n);
  }
  return names;
}

const std::string kDoc =
    "# Benchmarks\n\nHand-written text before.\n\n<!-- skylut bench begin -->\nold generated text\n"
    "<!-- skylut bench end -->\n\nHand-written text after.\n";

class CliBench : public skylut::test::CliTest {};

TEST_F(CliBench, HelpListsEveryOption) {
  const CmdResult r = run("bench --help");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* option : {"--out", "--quick", "--configs", "--list", "--repetitions", "--bake-runs", "--device",
                             "--tolerance", "--threads", "--no-cache", "--plot-dir", "--docs", "--json", "--quiet",
                             "--preset", "--atmosphere"})
    EXPECT_TRUE(contains(r.out, option)) << option;
}

// --list needs no device: every id once; --quick lists a subset with the default and the 16 x 8 ray-march.
TEST_F(CliBench, ListPrintsTheConfigurations) {
  const CmdResult all = run("bench --list");
  ASSERT_EQ(all.exit_code, 0) << all.err;
  const CmdResult quick = run("bench --quick --list");
  ASSERT_EQ(quick.exit_code, 0) << quick.err;
  auto ids = [](const std::string& text) {
    std::vector<std::string> out;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) out.push_back(line.substr(0, line.find(' ')));
    return out;
  };
  const auto a = ids(all.out), q = ids(quick.out);
  EXPECT_EQ(std::set<std::string>(a.begin(), a.end()).size(), a.size());
  EXPECT_LT(q.size(), a.size());
  for (const char* id : {"default", "half", "samples-8", "samples-32", "rm-16x8", "rm-256x64"}) {
    EXPECT_NE(std::find(a.begin(), a.end(), id), a.end()) << id;
    EXPECT_NE(std::find(q.begin(), q.end(), id), q.end()) << id;
  }
  for (const std::string& id : q) EXPECT_NE(std::find(a.begin(), a.end(), id), a.end()) << id;
  for (const char* id : {"t-mu-256", "t-mu-1024", "s-r-20", "s-r-80", "s-mu-56", "s-mu-224", "s-mu_s-20",
                         "s-mu_s-80", "s-nu-6", "s-nu-19", "s-x0.5", "s-x2", "rm-8x4", "rm-512x64"})
    EXPECT_NE(std::find(a.begin(), a.end(), id), a.end()) << id;
  const CmdResult some = run("bench --list --configs rm-16x8,default");
  ASSERT_EQ(some.exit_code, 0) << some.err;
  EXPECT_EQ(ids(some.out), (std::vector<std::string>{"default", "rm-16x8"}));  // sweep order
}

// Every rejected value: exit 2, the option named, nothing written (validation runs before any
// device is opened, so these need none).
TEST_F(CliBench, BadInputExits2NamingTheOptionAndWritesNothing) {
  const fs::path out = dir_ / "out";
  const std::string o = " --out '" + out.string() + "'";
  const fs::path file = write("a_file", "x");
  const fs::path no_markers = write("plain.md", "# no markers here\n");
  const fs::path twice = write("twice.md", kDoc + kDoc);
  struct Case {
    std::string args, expected;
  };
  const std::vector<Case> cases = {
      {o + " --configs nope", "--configs: unknown configuration 'nope'"},
      {o + " --configs ,", "--configs"},
      {o + " --repetitions 0", "--repetitions 0: must be in [1, 100]"},
      {o + " --repetitions 101", "--repetitions 101: must be in [1, 100]"},
      {o + " --bake-runs 0", "--bake-runs 0: must be in [1, 10]"},
      {o + " --bake-runs 11", "--bake-runs 11: must be in [1, 10]"},
      {o + " --tolerance 1", "--tolerance 1: must be in [1e-12, 0.1]"},
      {o + " --tolerance 0", "--tolerance 0: must be in [1e-12, 0.1]"},
      {"", "--out DIR is required"},
      {" --out '" + file.string() + "'", "--out = '" + file.string() + "' exists and is not a directory"},
      {o + " --plot-dir '" + file.string() + "'", "--plot-dir"},
      {o + " --docs '" + (dir_ / "missing.md").string() + "'", "--docs = "},
      {o + " --docs '" + no_markers.string() + "'", "<!-- skylut bench begin -->"},
      {o + " --docs '" + twice.string() + "'", "more than once"},
      {o + " --preset venus", "venus"},
      {o + " --multiple-scattering --paths 100", "--paths 100: must be in [256, 16777216]"},
      {o + " --multiple-scattering --docs '" + no_markers.string() + "'", "<!-- skylut bench multiple-scattering begin -->"},
      {o + " --atmosphere '" + (dir_ / "nowhere.json").string() + "'", "nowhere.json"},
  };
  const auto before = outputs(dir_);
  for (const Case& k : cases) {
    const CmdResult r = run("bench -q" + k.args);
    EXPECT_EQ(r.exit_code, 2) << k.args << "\n" << r.err;
    EXPECT_TRUE(contains(r.err, "skylut: error: ")) << r.err;
    EXPECT_TRUE(contains(r.err, k.expected)) << "expected '" << k.expected << "' in: " << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
    EXPECT_EQ(outputs(dir_), before) << k.args;
  }
  EXPECT_EQ(slurp(no_markers), "# no markers here\n");
}

void expect_finite(const nlohmann::json& row, const char* key) {
  ASSERT_TRUE(row.contains(key)) << key;
  ASSERT_TRUE(row[key].is_number()) << key << " = " << row[key];
  EXPECT_TRUE(std::isfinite(row[key].get<double>())) << key;
}

// One small run: every file, every field, finite values, the document's generated section
// replaced and the text around it kept; a second run reads the reference from the cache.
TEST_F(CliBench, SmallRunWritesEveryFileWithFiniteFields) {
  const fs::path out = dir_ / "out", plots = dir_ / "plots", doc = write("bench.md", kDoc);
  const CmdResult r = run("bench --configs default,rm-16x8 --repetitions 1 --bake-runs 1 --tolerance 1e-4 --json"
                          " --out '" + out.string() + "' --plot-dir '" + plots.string() + "' --docs '" + doc.string() + "'");
  if (r.exit_code == 1 && (contains(r.err, "no Vulkan device") || contains(r.err, "skylut: OpenCL: ")))
    GTEST_SKIP() << "skylut bench reports a missing device: " << r.err;
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(contains(r.err, "bench: [1/2] default")) << r.err;  // progress on stderr

  const auto rows = nlohmann::json::parse(slurp(out / "results.json"));
  ASSERT_TRUE(rows.is_array());
  ASSERT_EQ(rows.size(), 3u);
  std::set<std::string> methods;
  for (const auto& row : rows) {
    methods.insert(row["method"].get<std::string>());
    for (const char* k : {"method", "config", "label", "family"}) EXPECT_TRUE(row[k].is_string()) << k;
    for (const char* k : {"bake_kernel_s", "bake_wall_s", "table_bytes", "gpu_bytes", "ns_per_pixel", "rel_err_median",
                          "rel_err_p99", "rel_err_max", "all_suns_median", "all_suns_p99", "all_suns_max",
                          "transmittance_median", "transmittance_p99", "transmittance_max", "rays_per_dispatch"})
      expect_finite(row, k);
    for (const char* k : {"altitude_m", "view_zenith_deg", "sun_zenith_deg", "azimuth_deg"}) {
      ASSERT_TRUE(row["rel_err_max_at"][k].is_number()) << k;
      EXPECT_TRUE(std::isfinite(row["rel_err_max_at"][k].get<double>())) << k;
    }
    EXPECT_LE(row["rel_err_max_at"]["sun_zenith_deg"].get<double>(), 90.0);
    EXPECT_GT(row["rel_err_count"].get<int>(), 5000);  // of the 10,000: the sun up and lit
    EXPECT_LE(row["rel_err_median"].get<double>(), row["rel_err_p99"].get<double>());
    EXPECT_LE(row["rel_err_p99"].get<double>(), row["rel_err_max"].get<double>());
    EXPECT_GT(row["ns_per_pixel"].get<double>(), 0.0);
    EXPECT_GE(row["rays_per_dispatch"].get<int>(), 10000);
    EXPECT_EQ(row["dispatches"], 1);
    if (row["method"] == "raymarch") {
      EXPECT_EQ(row["config"], "rm-16x8");
      EXPECT_EQ(row["view_steps"], 16);
      EXPECT_EQ(row["light_steps"], 8);
      EXPECT_EQ(row["table_bytes"], 0);
      EXPECT_EQ(row["bake_kernel_s"], 0.0);
    } else {
      EXPECT_EQ(row["config"], "default");
      EXPECT_EQ(row["is_default"], true);
      EXPECT_EQ(row["scattering_size"], "40x112x40x10");
      EXPECT_EQ(row["table_bytes"], 12 * 512 * 128 + 24 * 40 * 112 * 40 * 10);  // 41.8 MiB of texels
      EXPECT_GT(row["bake_kernel_s"].get<double>(), 0.0);
      EXPECT_LT(row["rel_err_p99"].get<double>(), 0.05);  // docs/accuracy.md: 0.47 % (sun up)
    }
    // Every row is measured on the twilight set too, with finite errors. The tables with the
    // twilight march meet the 2 % p99 of docs/accuracy.md "Twilight" (0.50 % measured at the
    // reference tolerance 1e-8; this run's 1e-4 adds at most 1e-4 relative); 10 % for max.
    EXPECT_EQ(row["twilight_count"], 10000) << row.dump();
    EXPECT_EQ(row["twilight_non_finite"], 0) << row.dump();
    ASSERT_TRUE(row["twilight_p99"].is_number()) << row.dump();
    if (row["method"] != "raymarch") {
      EXPECT_LT(row["twilight_p99"].get<double>(), 0.02) << row.dump();
      EXPECT_LT(row["twilight_max"].get<double>(), 0.10) << row.dump();
    }
  }
  EXPECT_EQ(methods, (std::set<std::string>{"lut", "lut-manual", "raymarch"}));

  const std::string csv = slurp(out / "results.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 4);
  EXPECT_EQ(csv.rfind("method,config,", 0), 0u);
  for (const char* col : {"bake_kernel_s", "table_bytes", "ns_per_pixel", "rel_err_median", "rel_err_p99", "rel_err_max",
                          "twilight_p99", "twilight_max"})
    EXPECT_TRUE(contains(csv.substr(0, csv.find('\n')), col)) << col;
  for (const char* svg : {"bench_pareto.svg", "bench_table_sizes.svg"}) {
    const std::string text = slurp(plots / svg);
    EXPECT_EQ(text.rfind("<svg ", 0), 0u) << svg;
    EXPECT_TRUE(contains(text, "</svg>")) << svg;
  }
  EXPECT_TRUE(contains(slurp(plots / "bench_pareto.svg"), "Pareto front"));

  const auto summary = nlohmann::json::parse(r.out);  // --json: the summary on stdout
  EXPECT_EQ(summary, nlohmann::json::parse(slurp(out / "summary.json")));
  EXPECT_EQ(summary["geometries"], 10000);
  EXPECT_EQ(summary["twilight_geometries"], 10000);
  EXPECT_TRUE(summary["default"]["twilight_p99"].is_number());
  EXPECT_EQ(summary["dominance"].size(), 1u);
  EXPECT_TRUE(summary["all_raymarch_dominated"].is_boolean());
  EXPECT_FALSE(summary["reference_from_cache"].get<bool>());

  const std::string text = slurp(doc);
  EXPECT_EQ(text.rfind("# Benchmarks\n\nHand-written text before.\n\n<!-- skylut bench begin -->\n", 0), 0u) << text;
  EXPECT_TRUE(contains(text, "<!-- skylut bench end -->\n\nHand-written text after.\n")) << text;
  EXPECT_FALSE(contains(text, "old generated text"));
  EXPECT_TRUE(contains(text, "**1. Is every ray-march setting dominated"));
  EXPECT_TRUE(contains(text, "plots/bench_pareto.svg"));  // linked relative to the document
  EXPECT_EQ(outputs(out).count("benchmarks_section.md"), 1u);
  std::size_t caches = 0, temporaries = 0;
  for (const auto& n : outputs(out)) {
    caches += n.rfind("reference-", 0) == 0 ? 1 : 0;
    temporaries += n.find(".tmp-") != std::string::npos ? 1 : 0;
  }
  EXPECT_EQ(caches, 2u);  // one reference per geometry set: the fixed set and the twilight set
  EXPECT_EQ(temporaries, 0u);

  // Again (the ray-march alone: no bake): the reference comes from the cache.
  const CmdResult again = run("bench --configs rm-8x4 --repetitions 1 --tolerance 1e-4 --out '" + out.string() + "'");
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_TRUE(contains(again.err, "from the cache")) << again.err;
  EXPECT_EQ(nlohmann::json::parse(slurp(out / "results.json")).size(), 1u);
}

// --- the analysis, on made-up results (no device) ------------------------------------------

using skylut::bench::Result;

Result row(const std::string& method, const std::string& id, const char* family, double ns, double p99) {
  Result r;
  r.method = method;
  r.config.id = id;
  r.config.family = family;
  r.config.tables = method != "raymarch";
  r.ns_per_pixel = ns;
  r.errors.sun_up.p99 = p99;
  r.errors.sun_up.median = p99 / 10;
  r.errors.sun_up.max = p99 * 5;
  return r;
}

TEST(BenchAnalysis, ParetoFrontAndDominance) {
  using namespace skylut::bench;
  const std::vector<Result> rs = {
      row("lut", "default", kFamilyDefault, 600, 0.0085),
      row("lut-manual", "default", kFamilyDefault, 1000, 0.0085),
      row("raymarch", "rm-8x4", kFamilyRaymarch, 200, 0.5),     // cheaper than any table
      row("raymarch", "rm-16x8", kFamilyRaymarch, 610, 0.19),   // dominated by the default
      row("raymarch", "rm-256x64", kFamilyRaymarch, 50000, 0.002),  // more accurate than any table
  };
  const Analysis a = analyse(rs);
  ASSERT_TRUE(a.default_row);
  EXPECT_EQ(*a.default_row, 0u);
  EXPECT_EQ(a.pareto, (std::vector<std::string>{"raymarch rm-8x4", "lut default", "raymarch rm-256x64"}));
  ASSERT_EQ(a.dominance.size(), 3u);
  EXPECT_FALSE(a.dominance[0].dominated);
  EXPECT_TRUE(a.dominance[1].dominated);
  EXPECT_EQ(a.dominance[1].by, "lut default");
  EXPECT_FALSE(a.dominance[2].dominated);
  EXPECT_EQ(a.dominance[2].best_table, "lut default");
  EXPECT_FALSE(a.all_raymarch_dominated);
  const std::string md = markdown_section(RunInfo{}, rs, a, ReportLinks{});
  EXPECT_TRUE(contains(md, "dominated by a table setting (lower p99 at lower cost)? No**: 1 of 3")) << md;
  EXPECT_TRUE(contains(md, "cheaper than every table setting")) << md;
  EXPECT_TRUE(contains(md, "more accurate than every table setting")) << md;
  EXPECT_TRUE(analyse({rs[0], rs[3]}).all_raymarch_dominated);
}

// Bake time exactly proportional to texels x nodes: both exponents 1; bytes by the formula.
TEST(BenchAnalysis, GrowthFitRecoversLinearCost) {
  using namespace skylut::bench;
  std::vector<Result> rs;
  const std::pair<std::uint64_t, int> sizes[] = {{100000, 16}, {200000, 16}, {400000, 16}, {200000, 8}, {200000, 32}};
  for (const auto& [texels, nodes] : sizes) {
    Result r = row("lut", "c" + std::to_string(texels) + "-" + std::to_string(nodes), kFamilyScatteringAxis, 600, 0.01);
    r.scattering_texels = texels;
    r.transmittance_texels = 65536;
    r.config.bake.scattering_samples = nodes;
    r.bake_scattering_kernel_s = 3e-8 * static_cast<double>(texels) * nodes;
    r.bake_transmittance_kernel_s = 0.01;
    r.bake_wall_s = r.bake_scattering_kernel_s + 0.1;
    r.table_bytes = 12 * 65536 + 24 * texels;
    rs.push_back(r);
  }
  const Analysis a = analyse(rs);
  ASSERT_TRUE(a.scattering_kernel.exponent_work);
  EXPECT_NEAR(*a.scattering_kernel.exponent_work, 1.0, 1e-9);
  ASSERT_TRUE(a.scattering_kernel.exponent_texels && a.scattering_kernel.exponent_samples);
  EXPECT_NEAR(*a.scattering_kernel.exponent_texels, 1.0, 1e-9);
  EXPECT_NEAR(*a.scattering_kernel.exponent_samples, 1.0, 1e-9);
  EXPECT_NEAR(a.scattering_kernel.ns_per_unit_median, 30.0, 1e-6);
  EXPECT_NEAR(a.scattering_kernel.r2, 1.0, 1e-12);
  EXPECT_FALSE(a.transmittance_kernel.exponent_work);  // it does not vary
  EXPECT_TRUE(a.bytes_linear);
  rs[0].table_bytes += 1;
  EXPECT_FALSE(analyse(rs).bytes_linear);
}

// Diminishing returns: the knee is where the curve bends; a straight line in log-log has none.
TEST(BenchAnalysis, KneeOfDiminishingReturns) {
  using namespace skylut::bench;
  std::vector<Result> rs;
  const double bytes[] = {1e6, 2e6, 4e6, 8e6, 16e6}, p99[] = {0.08, 0.02, 0.010, 0.009, 0.0085};
  const char* ids[] = {"s-x0.25", "s-x0.5", "default", "s-x2", "s-x4"};
  for (int i = 0; i < 5; ++i) {
    Result r = row("lut", ids[i], i == 2 ? kFamilyDefault : kFamilyScatteringScale, 600, p99[i]);
    r.table_bytes = static_cast<std::uint64_t>(bytes[i]);
    rs.push_back(r);
  }
  Analysis a = analyse(rs);
  ASSERT_TRUE(a.size_knee.found);
  EXPECT_EQ(a.size_knee.curve[a.size_knee.index], "lut default");
  for (int i = 0; i < 5; ++i) rs[static_cast<std::size_t>(i)].errors.sun_up.p99 = 0.08 / std::pow(2.0, i);
  a = analyse(rs);
  EXPECT_FALSE(a.size_knee.found);
}

TEST(BenchReport, ReplaceGeneratedSectionKeepsTheRestAndIsIdempotent) {
  using skylut::bench::replace_generated_section;
  const std::string once = replace_generated_section(kDoc, "new section\n");
  EXPECT_EQ(once,
            "# Benchmarks\n\nHand-written text before.\n\n<!-- skylut bench begin -->\n\nnew section\n"
            "<!-- skylut bench end -->\n\nHand-written text after.\n");
  EXPECT_EQ(replace_generated_section(once, "new section\n"), once);
  EXPECT_THROW(replace_generated_section("no markers", "x"), std::invalid_argument);
  EXPECT_THROW(replace_generated_section("<!-- skylut bench end -->\n<!-- skylut bench begin -->\n", "x"),
               std::invalid_argument);
}

// `skylut bench --profiles` reports (pure functions of the results; no device).
// `skylut bench --multiple-scattering` as users run it, small: every method's row, the orders
// counted, both multiple-scattering methods closer to the full sky than single scattering at the
// median (single scattering misses a third of it, docs/accuracy.md), the files written.
TEST_F(CliBench, MultipleScatteringRunHasEveryMethod) {
  const fs::path out = dir_ / "ms";
  const CmdResult r = run("bench --multiple-scattering --paths 256 --bake-runs 1 --json -q --out '" + out.string() + "'");
  if (r.exit_code == 1 && contains(r.err, "OpenCL")) GTEST_SKIP() << "no OpenCL device: " << r.err;
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j, nlohmann::json::parse(slurp(out / "multiple_scattering.json")));
  EXPECT_TRUE(fs::exists(out / "multiple_scattering_section.md"));
  ASSERT_EQ(j["rows"].size(), 3u);
  EXPECT_EQ(j["rows"][0]["method"], "none");
  EXPECT_EQ(j["rows"][1]["method"], "approx");
  EXPECT_EQ(j["rows"][2]["method"], "orders");
  EXPECT_EQ(j["rows"][0]["orders"], 0);
  EXPECT_GE(j["rows"][2]["orders"].get<int>(), 4);
  EXPECT_EQ(j["sun_up_geometries"], 96);
  EXPECT_EQ(j["twilight_geometries"], 48);
  const double none = j["rows"][0]["sun_up"]["median"].get<double>();
  for (int i : {1, 2}) {
    EXPECT_LT(j["rows"][i]["sun_up"]["median"].get<double>(), 0.25 * none) << j["rows"][i]["method"];
    EXPECT_GT(j["rows"][i]["multiple_scattering_kernel_s"].get<double>(), 0.0) << j["rows"][i]["method"];
  }
  EXPECT_EQ(j["rows"][0]["multiple_scattering_kernel_s"].get<double>(), 0.0);
}

TEST(BenchMultipleScatteringReport, JsonAndSectionHoldEveryRowAndTheRatio) {
  skylut::bench::MultipleScatteringBench b;
  b.paths = 1024;
  b.info.bake_runs = 2;
  skylut::bench::MultipleScatteringRow none, orders;
  none.method = "none";
  none.bake_kernel_s = 2.0;
  orders.method = "orders";
  orders.orders = 11;
  orders.bake_kernel_s = 30.0;
  orders.sun_up.median = 0.007;
  b.rows = {none, orders};
  const auto j = nlohmann::json::parse(skylut::bench::multiple_scattering_json(b));
  ASSERT_EQ(j["rows"].size(), 2u);
  EXPECT_DOUBLE_EQ(j["rows"][1]["bake_kernel_ratio"].get<double>(), 15.0);
  EXPECT_EQ(j["rows"][1]["orders"], 11);
  EXPECT_DOUBLE_EQ(j["rows"][1]["sun_up"]["median"].get<double>(), 0.007);
  const std::string md = skylut::bench::multiple_scattering_markdown(b);
  EXPECT_NE(md.find("| `orders` | 11 | 30.00 s | 15.00x | 0.7 % /"), std::string::npos) << md;
  EXPECT_NE(md.find("| `none` | — | 2.00 s | 1.00x |"), std::string::npos) << md;
  const std::string doc = std::string("a\n") + skylut::bench::kMultipleScatteringBeginMarker + "\nOLD\n" +
                          skylut::bench::kMultipleScatteringEndMarker + "\nb\n";
  const std::string once = skylut::bench::replace_multiple_scattering_section(doc, md);
  EXPECT_EQ(once.find("OLD"), std::string::npos);
  EXPECT_EQ(skylut::bench::replace_multiple_scattering_section(once, md), once);
}

TEST(BenchProfilesReport, JsonCsvAndSectionHoldEveryRowAndTheRatios) {
  skylut::bench::ProfileBench b;
  b.info.geometries = 10000;
  b.info.repetitions = 3;
  b.info.bake_runs = 2;
  skylut::bench::ProfileRow ground;
  ground.profile = "ground";
  ground.sizes = "T 512x128, S 8x80x36x13";
  ground.components = "rayleigh,mie";
  ground.table_bytes = 1000;
  ground.full_table_bytes = 4100;
  ground.ns_per_pixel = 900;
  ground.full_ns_per_pixel = 1000;
  ground.sun_up.median = 0.0005;
  ground.full_sun_up.median = 0.0015;
  skylut::bench::ProfileRow only_t;
  only_t.profile = "transmittance-only";
  only_t.scattering = false;
  only_t.table_bytes = 100;
  only_t.full_table_bytes = 4100;
  b.rows = {ground, only_t};
  const auto j = nlohmann::json::parse(skylut::bench::profiles_json(b));
  ASSERT_EQ(j["rows"].size(), 2u);
  EXPECT_EQ(j["rows"][0]["profile"], "ground");
  EXPECT_DOUBLE_EQ(j["rows"][0]["bytes_ratio_full_over_profile"].get<double>(), 4.1);
  EXPECT_DOUBLE_EQ(j["rows"][0]["rel_err_median"].get<double>(), 0.0005);
  EXPECT_FALSE(j["rows"][1].contains("ns_per_pixel"));  // no sky table: no sky cost or error
  const std::string csv = skylut::bench::profiles_csv(b);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 3);  // header + 2 rows
  const std::string md = skylut::bench::profiles_markdown(b);
  EXPECT_NE(md.find("| `ground` |"), std::string::npos) << md;
  EXPECT_NE(md.find("(4.10x fewer)"), std::string::npos) << md;
  EXPECT_NE(md.find("900 vs 1000 (0.90x)"), std::string::npos) << md;
  EXPECT_NE(md.find("| `transmittance-only` | (no sky table)"), std::string::npos) << md;
  const std::string doc = std::string("a\n") + skylut::bench::kProfilesBeginMarker + "\nOLD-SECTION-TEXT\n" +
                          skylut::bench::kProfilesEndMarker + "\nb\n";
  const std::string once = skylut::bench::replace_profiles_section(doc, md);
  EXPECT_NE(once.find(md), std::string::npos);
  EXPECT_EQ(once.find("OLD-SECTION-TEXT"), std::string::npos);
  EXPECT_EQ(skylut::bench::replace_profiles_section(once, md), once);  // idempotent
  EXPECT_THROW(skylut::bench::replace_profiles_section("no markers", md), std::invalid_argument);
}

}  // namespace
