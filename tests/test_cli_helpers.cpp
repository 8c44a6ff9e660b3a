// The command line's small helpers, without the executable: the suggestion's edit distance,
// the progress reporter (terminal and log forms), and the size and range parsers shared with
// the viewer (scene_profiles/include/skylut/scene_profiles/option_text.hpp).
#include <algorithm>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "skylut/cli/did_you_mean.hpp"
#include "skylut/scene_profiles/option_text.hpp"
#include "skylut/cli/progress_reporter.hpp"

namespace {

using skylut::cli::closest_word;
using skylut::cli::edit_distance;
using skylut::cli::ProgressReporter;

std::size_t count(const std::string& s, char c) { return static_cast<std::size_t>(std::count(s.begin(), s.end(), c)); }

TEST(DidYouMean, EditDistanceCountsEditsAndAdjacentSwaps) {
  EXPECT_EQ(edit_distance("", ""), 0u);
  EXPECT_EQ(edit_distance("abc", ""), 3u);
  EXPECT_EQ(edit_distance("", "abc"), 3u);
  EXPECT_EQ(edit_distance("render", "render"), 0u);
  EXPECT_EQ(edit_distance("rendr", "render"), 1u);          // an insertion
  EXPECT_EQ(edit_distance("--view-zenit", "--view-zenith"), 1u);
  EXPECT_EQ(edit_distance("sampels", "samples"), 1u);      // a swap, not two substitutions
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);       // Levenshtein's classic
  EXPECT_EQ(edit_distance("ca", "abc"), 3u);               // optimal string alignment: no edit twice
  EXPECT_EQ(edit_distance("abcd", "badc"), 2u);
  // Symmetric.
  EXPECT_EQ(edit_distance("profile", "profiles"), edit_distance("profiles", "profile"));
}

TEST(DidYouMean, ClosestWordOnlyWhenClose) {
  const std::vector<std::string> commands = {"presets", "preset", "eval", "geometry-set", "bake", "profiles",
                                             "profile", "devices", "info", "check", "accuracy", "render", "bench"};
  EXPECT_EQ(closest_word("rendr", commands), "render");
  EXPECT_EQ(closest_word("bnech", commands), "bench");
  EXPECT_EQ(closest_word("prest", commands), "preset");    // ties: preset (1) before presets (2)
  EXPECT_EQ(closest_word("accurracy", commands), "accuracy");
  EXPECT_EQ(closest_word("xyzzy", commands), std::nullopt);
  EXPECT_EQ(closest_word("go", commands), std::nullopt);
  EXPECT_EQ(closest_word("anything", {}), std::nullopt);
  const std::vector<std::string> options = {"--help", "--samples", "--transmittance-samples", "--size-scattering"};
  EXPECT_EQ(closest_word("--sampels", options), "--samples");
  EXPECT_EQ(closest_word("--size-scatering", options), "--size-scattering");
  EXPECT_EQ(closest_word("--colour", options), std::nullopt);
}

TEST(ProgressReporter, LogGetsOneLinePerTenth) {
  std::ostringstream err;
  {
    ProgressReporter p(err, "bake: ", true, false);
    for (int i = 1; i <= 1000; ++i) p.update(i / 1000.0, "scattering " + std::to_string(i));
  }
  const std::string text = err.str();
  EXPECT_EQ(count(text, '\n'), 10u) << text;  // 10 %, 20 %, ..., 100 %
  EXPECT_EQ(count(text, '\r'), 0u);
  EXPECT_EQ(text.substr(0, 20), "bake: scattering 100") << text;  // the first that reaches 10 %
  EXPECT_NE(text.find("bake: scattering 1000\n"), std::string::npos) << text;
}

TEST(ProgressReporter, ItemsRestartAndLines) {
  std::ostringstream err;
  ProgressReporter p(err, "eval: ", true, false);
  for (std::size_t d = 0; d <= 7; ++d) p.items(d, 7, "geometries");
  EXPECT_EQ(count(err.str(), '\n'), 7u) << err.str();  // each of 1..7 of 7 passes another tenth
  EXPECT_NE(err.str().find("eval: geometries 7/7 (100 %)\n"), std::string::npos) << err.str();
  p.restart();
  p.update(0.05, "second phase");
  p.update(0.15, "second phase");
  p.line("a step");
  EXPECT_NE(err.str().find("eval: second phase\neval: a step\n"), std::string::npos) << err.str();
}

TEST(ProgressReporter, TerminalRewritesOneLine) {
  std::ostringstream err;
  {
    ProgressReporter p(err, "bake: ", true, true);
    p.update(0.1, "scattering  10 %");
    p.update(0.5, "ok");  // shorter: padded over the longer text
    p.update(1.0, "scattering 100 %");
    p.line("wrote DIR");
  }
  EXPECT_EQ(err.str(), "\rbake: scattering  10 %\rbake: ok" + std::string(14, ' ') +
                           "\rbake: scattering 100 %\nbake: wrote DIR\n");
}

TEST(ProgressReporter, DisabledPrintsNothing) {
  std::ostringstream err;
  {
    ProgressReporter p(err, "bake: ", false, true);
    p.update(1.0, "x");
    p.line("y");
  }
  EXPECT_TRUE(err.str().empty());
}

TEST(OptionText, SizesAreExactlyTheIntegersAsked) {
  EXPECT_EQ(skylut::scene_profiles::parse_size("--size-scattering", "32x80x40x13", 4, "RxMUxMU_SxNU"),
            (std::vector<int>{32, 80, 40, 13}));
  EXPECT_EQ(skylut::scene_profiles::parse_size("--size-transmittance", "256x64", 2, "MUxR"), (std::vector<int>{256, 64}));
  for (const char* bad : {"", "64", "64x", "x64", "64x16x", "64xab", "64x1.5", "64x16x2", "99999999999x2"}) {
    try {
      (void)skylut::scene_profiles::parse_size("--size-transmittance", bad, 2, "MUxR");
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()).rfind("--size-transmittance = '" + std::string(bad) + "' is not MUxR", 0), 0u)
          << e.what();
    }
  }
}

TEST(OptionText, RangesAreTwoOrderedNumbers) {
  EXPECT_EQ(skylut::scene_profiles::parse_range("--altitude-range", "0,2000", "0,2000"), (std::pair{0.0, 2000.0}));
  EXPECT_EQ(skylut::scene_profiles::parse_range("--altitude-range", "5,5", "0,2000"), (std::pair{5.0, 5.0}));
  EXPECT_EQ(skylut::scene_profiles::parse_range("--sun-zenith-range", "1e1,9.5e1", "0,90"), (std::pair{10.0, 95.0}));
  for (const char* bad : {"", "5", "5,", ",5", "a,5", "5,6,7", "6,5", "nan,5"}) {
    EXPECT_THROW((void)skylut::scene_profiles::parse_range("--altitude-range", bad, "0,2000"), std::invalid_argument) << bad;
  }
  try {
    (void)skylut::scene_profiles::parse_range("--altitude-range", "6,5", "0,2000");
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "--altitude-range = '6,5': MIN > MAX; expected MIN,MAX, e.g. 0,2000");
  }
}

}  // namespace
