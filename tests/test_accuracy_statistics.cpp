// skylut::accuracy (accuracy/): the relative error and its floor, the statistics of a set of
// per-geometry errors (the quantile rule, the worst geometry), the splits and their floors,
// NaN and Inf as infinite errors, the JSON form and the timing median. Every expected value
// is worked out by hand from the definitions in the headers; the comparisons are exact where
// the arithmetic is (small integers, powers of two) and say their tolerance where it is not.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <limits>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include "skylut/accuracy/error_statistics.hpp"
#include "skylut/accuracy/median.hpp"
#include "skylut/accuracy/relative_error.hpp"
#include "skylut/accuracy/float_inputs.hpp"
#include "skylut/accuracy/splits.hpp"
#include "skylut/accuracy/statistics_json.hpp"
#include "skylut/bench/bench_suite.hpp"

namespace {

using namespace skylut;
using namespace skylut::accuracy;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

reference::Geometry at_sun(double sun_zenith_deg, double altitude_m = 0.0) {
  return reference::Geometry{altitude_m, 60.0, sun_zenith_deg, 30.0};
}

GeometryError error_of(double e) {
  GeometryError g;
  g.error = e;
  return g;
}

// An accumulator of `errors`, geometry i at altitude i m (so max_at names its index).
ErrorAccumulator accumulate(const std::vector<double>& errors) {
  ErrorAccumulator a;
  for (std::size_t i = 0; i < errors.size(); ++i)
    a.add(error_of(errors[i]), reference::Geometry{static_cast<double>(i), 0.0, 0.0, 0.0}, i);
  return a;
}

// --- relative error ------------------------------------------------------------------------

TEST(AccuracyRelativeError, IsTheDifferenceOverTheLargerOfReferenceAndFloor) {
  EXPECT_EQ(relative_error(1.5, 2.0, 0.0), 0.25);    // 0.5 / 2
  EXPECT_EQ(relative_error(2.5, 2.0, 0.0), 0.25);    // symmetric in the sign of the difference
  EXPECT_EQ(relative_error(-1.0, -2.0, 0.0), 0.5);   // |want| is the scale
  EXPECT_EQ(relative_error(1.0, 0.5, 4.0), 0.125);   // the floor 4 above |want| 0.5: 0.5 / 4
  EXPECT_EQ(relative_error(3.0, 2.0, 1.0), 0.5);     // the floor below |want|: not used
  EXPECT_EQ(relative_error(0.0, 0.0, 0.0), 0.0);     // zero scale, agreeing: 0
  EXPECT_EQ(relative_error(1e-9, 0.0, 0.0), 1.0);    // zero scale, disagreeing: 1
}

TEST(AccuracyRelativeError, NaNOrInfAnywhereIsAnInfiniteError) {
  for (double bad : {kNaN, kInf, -kInf}) {
    EXPECT_EQ(relative_error(bad, 1.0, 0.0), kInf) << bad;
    EXPECT_EQ(relative_error(1.0, bad, 0.0), kInf) << bad;
    EXPECT_EQ(relative_error(1.0, 1.0, bad), kInf) << bad;
    EXPECT_EQ(relative_error(bad, bad, 0.0), kInf) << bad;  // even Inf against Inf
  }
}

TEST(AccuracyRelativeError, GeometryErrorIsTheMaxOverChannelsAndKeepsNonFinite) {
  GeometryError e;
  e.add_channel(1.125, 1.0, 0.0);  // 0.125
  e.add_channel(1.5, 1.0, 0.0);  // 0.5, the max
  e.add_channel(1.0, 1.0, 0.0);  // 0
  EXPECT_EQ(e.error, 0.5);
  EXPECT_FALSE(e.non_finite);
  e.add_channel(kNaN, 1.0, 0.0);  // std::max(0.5, NaN) would have kept 0.5: this must not
  EXPECT_EQ(e.error, kInf);
  EXPECT_TRUE(e.non_finite);
  e.add_channel(1.0, 1.0, 0.0);  // a later finite channel does not undo it
  EXPECT_EQ(e.error, kInf);
  EXPECT_TRUE(e.non_finite);
}

// --- quantiles and statistics --------------------------------------------------------------

TEST(AccuracyStatistics, QuantileRankIsFloorOfQnCappedAtTheLast) {
  EXPECT_EQ(quantile_rank(1, 0.5), 0u);
  EXPECT_EQ(quantile_rank(1, 0.99), 0u);
  EXPECT_EQ(quantile_rank(2, 0.5), 1u);     // floor(1): the upper of the two
  EXPECT_EQ(quantile_rank(10, 0.5), 5u);
  EXPECT_EQ(quantile_rank(10, 0.99), 9u);   // floor(9.9)
  EXPECT_EQ(quantile_rank(100, 0.99), 99u); // floor(99): the largest
  EXPECT_EQ(quantile_rank(200, 0.99), 198u);
  EXPECT_EQ(quantile_rank(10, 1.0), 9u);    // capped at n - 1
  EXPECT_EQ(quantile_rank(10, 0.0), 0u);
  // The expression the accuracy command used before (truncating min(n - 1, q n)) and the one
  // of the bench and render (min(n - 1, floor(q n))) agree with it for every count up to 20,000
  // (the published sets have 10,000 geometries).
  for (std::size_t n = 1; n <= 20000; ++n)
    for (double q : {0.5, 0.99}) {
      const double qn = q * static_cast<double>(n);
      const auto truncated = static_cast<std::size_t>(std::min(static_cast<double>(n) - 1.0, qn));
      const auto floored = std::min(n - 1, static_cast<std::size_t>(std::floor(qn)));
      ASSERT_EQ(quantile_rank(n, q), truncated) << n << " " << q;
      ASSERT_EQ(quantile_rank(n, q), floored) << n << " " << q;
    }
}

TEST(AccuracyStatistics, MedianP99MaxOfKnownArrays) {
  // 1..10 in a shuffled order: median rank 5 -> 6, p99 rank 9 -> 10, max 10.
  const std::vector<double> ten = {7, 3, 10, 1, 6, 9, 2, 8, 5, 4};
  ErrorStatistics s = accumulate(ten).statistics();
  EXPECT_EQ(s.count, 10u);
  EXPECT_EQ(s.median, 6.0);
  EXPECT_EQ(s.p99, 10.0);
  EXPECT_EQ(s.max, 10.0);
  EXPECT_EQ(s.max_index, 2u);
  EXPECT_EQ(s.max_at.altitude_m, 2.0);
  EXPECT_EQ(s.non_finite, 0u);

  // 0..199 reversed: median rank 100 -> 100, p99 rank 198 -> 198, max 199 at index 0.
  std::vector<double> two_hundred(200);
  for (std::size_t i = 0; i < 200; ++i) two_hundred[i] = static_cast<double>(199 - i);
  s = accumulate(two_hundred).statistics();
  EXPECT_EQ(s.count, 200u);
  EXPECT_EQ(s.median, 100.0);
  EXPECT_EQ(s.p99, 198.0);
  EXPECT_EQ(s.max, 199.0);
  EXPECT_EQ(s.max_index, 0u);

  // One value: all three are it.
  s = accumulate({0.25}).statistics();
  EXPECT_EQ(s.median, 0.25);
  EXPECT_EQ(s.p99, 0.25);
  EXPECT_EQ(s.max, 0.25);

  // quantile() on a plain list agrees with the accumulator's.
  EXPECT_EQ(quantile(ten, 0.5), 6.0);
  EXPECT_EQ(quantile(ten, 0.99), 10.0);
  EXPECT_EQ(quantile({}, 0.5), 0.0);
}

TEST(AccuracyStatistics, EmptyIsAllZero) {
  const ErrorStatistics s = ErrorAccumulator{}.statistics();
  EXPECT_EQ(s.count, 0u);
  EXPECT_EQ(s.median, 0.0);
  EXPECT_EQ(s.p99, 0.0);
  EXPECT_EQ(s.max, 0.0);
  EXPECT_EQ(s.non_finite, 0u);
}

TEST(AccuracyStatistics, WorstGeometryIsTheFirstWithTheLargestError) {
  // Ties at the max: the first added is reported (as every copy before did, strict >).
  const ErrorStatistics s = accumulate({0.1, 0.3, 0.2, 0.3, 0.0}).statistics();
  EXPECT_EQ(s.max, 0.3);
  EXPECT_EQ(s.max_index, 1u);
  EXPECT_EQ(s.max_at.altitude_m, 1.0);
  // All zero: the first geometry (an error 0 beats the initial -1).
  EXPECT_EQ(accumulate({0.0, 0.0}).statistics().max_index, 0u);
}

TEST(AccuracyStatistics, WorstListsLargestFirstTiesByIndex) {
  const ErrorAccumulator a = accumulate({0.1, 0.3, 0.2, 0.3, 0.0});
  const std::vector<RankedError> w = a.worst(3);
  ASSERT_EQ(w.size(), 3u);
  EXPECT_EQ(w[0].index, 1u);
  EXPECT_EQ(w[1].index, 3u);
  EXPECT_EQ(w[2].index, 2u);
  EXPECT_EQ(w[2].error, 0.2);
  EXPECT_EQ(a.worst(10).size(), 5u);  // no more than were added
  EXPECT_TRUE(a.worst(0).empty());
}

// --- floors and splits ---------------------------------------------------------------------

TEST(AccuracySplits, FloorIsOneTenThousandthOfNoonPerChannel) {
  const atmosphere::Rgb floor = noon_floor({2.0, 4.0, 8.0});
  EXPECT_EQ(floor[0], 1e-4 * 2.0);
  EXPECT_EQ(floor[1], 1e-4 * 4.0);
  EXPECT_EQ(floor[2], 1e-4 * 8.0);
  // A dark sky (reference 1e-6, floor 2e-4) counts by its absolute error over the floor.
  const GeometryError e = floored_error({3e-6, 1e-6, 1e-6}, {1e-6, 1e-6, 1e-6}, floor);
  EXPECT_DOUBLE_EQ(e.error, 2e-6 / 2e-4);  // one rounding in each of 1e-4 * 2, 3e-6 - 1e-6, the quotient
  // Sun up and transmittance have no floor: the same values give a relative error of 2.
  EXPECT_DOUBLE_EQ(sun_up_error(at_sun(30), {3e-6, 1e-6, 1e-6}, {1e-6, 1e-6, 1e-6})->error, 2.0);
  EXPECT_DOUBLE_EQ(transmittance_error({3e-6, 1e-6, 1e-6}, {1e-6, 1e-6, 1e-6}).error, 2.0);
}

TEST(AccuracySplits, SunUpCountsOnlyLitChannelsAndSunsAtOrAboveTheHorizon) {
  // Channel 2 unlit (reference 0, sampled 5): left out of the sun-up error, in the all-suns one.
  const auto e = sun_up_error(at_sun(45), {1.25, 1.0, 5.0}, {1.0, 1.0, 0.0});
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->error, 0.25);
  EXPECT_EQ(floored_error({1.25, 1.0, 5.0}, {1.0, 1.0, 0.0}, {0.5, 0.5, 0.5}).error, 10.0);  // 5 / 0.5
  EXPECT_FALSE(sun_up_error(at_sun(45), {1, 1, 1}, {0, 0, 0}).has_value());    // nothing lit
  EXPECT_TRUE(sun_up_error(at_sun(90), {1, 1, 1}, {1, 1, 1}).has_value());     // on the horizon
  EXPECT_FALSE(sun_up_error(at_sun(90.01), {1, 1, 1}, {1, 1, 1}).has_value()); // below it
}

TEST(AccuracySplits, EachGeometryGoesToItsSplits) {
  // Sun zeniths and where each belongs: sun up <= 90, twilight [85, 100], all suns every one.
  const std::vector<double> suns = {0, 30, 84.99, 85, 90, 95, 100, 100.01, 120};
  const std::vector<bool> up = {true, true, true, true, true, false, false, false, false};
  const std::vector<bool> twilight = {false, false, false, true, true, true, true, false, false};
  SkyErrorSplits splits({1.0, 1.0, 1.0});
  for (std::size_t i = 0; i < suns.size(); ++i) {
    EXPECT_EQ(is_sun_up(at_sun(suns[i])), up[i]) << suns[i];
    EXPECT_EQ(is_twilight(at_sun(suns[i])), twilight[i]) << suns[i];
    // Error (i + 1) / 8 in channel 0, exact in binary.
    const double got = 1.0 + static_cast<double>(i + 1) / 8.0;
    splits.add_radiance(at_sun(suns[i], static_cast<double>(i)), i, {got, 1.0, 1.0}, {1.0, 1.0, 1.0});
    splits.add_transmittance(at_sun(suns[i], static_cast<double>(i)), i, {1.0, 1.0, 1.0}, {1.0, 1.0, 1.0});
  }
  const ErrorStatistics sun_up = splits.sun_up().statistics();
  const ErrorStatistics all = splits.all_suns().statistics();
  const ErrorStatistics dusk = splits.twilight().statistics();
  EXPECT_EQ(sun_up.count, 5u);
  EXPECT_EQ(all.count, 9u);
  EXPECT_EQ(dusk.count, 4u);
  EXPECT_EQ(splits.transmittance().statistics().count, 9u);
  EXPECT_EQ(splits.transmittance().statistics().max, 0.0);
  // Each split's worst is its last geometry (errors grow with i): 90, 120 and 100 deg.
  EXPECT_EQ(sun_up.max_index, 4u);
  EXPECT_EQ(sun_up.max, 5.0 / 8.0);
  EXPECT_EQ(all.max_index, 8u);
  EXPECT_EQ(all.max_at.sun_zenith_deg, 120.0);
  EXPECT_EQ(dusk.max_index, 6u);
  EXPECT_EQ(dusk.max_at.sun_zenith_deg, 100.0);
  // Twilight errors 4/8..7/8: median rank 2 -> 6/8.
  EXPECT_EQ(dusk.median, 6.0 / 8.0);
}

// --- NaN and Inf ---------------------------------------------------------------------------

// 100 geometries, sun zenith 1.25 i deg (0..123.75, exact in binary), altitude 10 i m,
// radiance error i / 1024 in channel 1 and transmittance error i / 2048 in channel 2 (both
// exact: every value below is a short binary fraction).
struct Fixture {
  std::vector<reference::Geometry> set;
  std::vector<atmosphere::Rgb> got, want, got_t, want_t;
  Fixture() {
    for (std::size_t i = 0; i < 100; ++i) {
      set.push_back(at_sun(1.25 * static_cast<double>(i), 10.0 * static_cast<double>(i)));
      want.push_back({1.0, 1.0, 1.0});
      got.push_back({1.0, 1.0 + static_cast<double>(i) / 1024.0, 1.0});
      want_t.push_back({0.5, 0.5, 0.5});
      got_t.push_back({0.5, 0.5, 0.5 + 0.5 * static_cast<double>(i) / 2048.0});
    }
  }
  SkyErrorSplits run() const {
    SkyErrorSplits s({1.0, 1.0, 1.0});
    for (std::size_t i = 0; i < set.size(); ++i) {
      s.add_radiance(set[i], i, got[i], want[i]);
      s.add_transmittance(set[i], i, got_t[i], want_t[i]);
    }
    return s;
  }
};

TEST(AccuracyNonFinite, FiniteFixtureHasTheHandWorkedStatistics) {
  const SkyErrorSplits s = Fixture{}.run();
  const ErrorStatistics all = s.all_suns().statistics();
  EXPECT_EQ(all.count, 100u);
  EXPECT_EQ(all.median, 50.0 / 1024.0);  // rank 50
  EXPECT_EQ(all.p99, 99.0 / 1024.0);     // rank 99
  EXPECT_EQ(all.max, 99.0 / 1024.0);
  EXPECT_EQ(all.max_index, 99u);
  EXPECT_EQ(all.non_finite, 0u);
  // Sun up: zeniths 0..90 deg are i = 0..72, 73 geometries, median rank 36.
  const ErrorStatistics up = s.sun_up().statistics();
  EXPECT_EQ(up.count, 73u);
  EXPECT_EQ(up.median, 36.0 / 1024.0);
  EXPECT_EQ(up.max, 72.0 / 1024.0);
  // Twilight: 85..100 deg are i = 68..80, 13 geometries, median rank 6 -> i = 74.
  const ErrorStatistics dusk = s.twilight().statistics();
  EXPECT_EQ(dusk.count, 13u);
  EXPECT_EQ(dusk.median, 74.0 / 1024.0);
  EXPECT_EQ(dusk.max_index, 80u);
  const ErrorStatistics t = s.transmittance().statistics();
  EXPECT_EQ(t.max, 99.0 / 2048.0);
  EXPECT_EQ(t.median, 50.0 / 2048.0);
}

TEST(AccuracyNonFinite, NaNInTheSampledValueIsTheWorstAndCounted) {
  Fixture f;
  f.got[37][2] = kNaN;  // sun zenith 46.25 deg: sun up, all suns
  const SkyErrorSplits s = f.run();
  for (const ErrorStatistics& st : {s.sun_up().statistics(), s.all_suns().statistics()}) {
    EXPECT_EQ(st.non_finite, 1u);
    EXPECT_EQ(st.max, kInf);
    EXPECT_EQ(st.max_index, 37u);
    EXPECT_EQ(st.max_at.altitude_m, 370.0);
    EXPECT_EQ(st.max_at.sun_zenith_deg, f.set[37].sun_zenith_deg);
  }
  // The infinite error moves the ranks up by one place: p99 (rank 99) is now +inf, the
  // median of all suns (rank 50) the value of i = 51 (i = 38..99 sit one rank lower).
  const ErrorStatistics all = s.all_suns().statistics();
  EXPECT_EQ(all.p99, kInf);
  EXPECT_EQ(all.median, 51.0 / 1024.0);
  EXPECT_EQ(s.all_suns().worst(1).front().index, 37u);
  EXPECT_EQ(s.transmittance().statistics().non_finite, 0u);  // the transmittance was finite
  EXPECT_EQ(s.twilight().statistics().non_finite, 0u);        // 46.25 deg is not twilight
}

TEST(AccuracyNonFinite, InfInTheReferenceIsTheWorstAndCounted) {
  Fixture f;
  f.want[80][0] = kInf;  // sun zenith 100 deg: all suns and twilight (inclusive), not sun up
  const SkyErrorSplits s = f.run();
  for (const ErrorStatistics& st : {s.all_suns().statistics(), s.twilight().statistics()}) {
    EXPECT_EQ(st.non_finite, 1u);
    EXPECT_EQ(st.max, kInf);
    EXPECT_EQ(st.max_index, 80u);
    EXPECT_EQ(st.max_at.altitude_m, 800.0);
  }
  EXPECT_EQ(s.sun_up().statistics().non_finite, 0u);
  EXPECT_EQ(s.sun_up().statistics().max, 72.0 / 1024.0);  // unchanged: i = 72 at 90 deg
}

TEST(AccuracyNonFinite, SunUpKeepsANonFiniteValueOfAnUnlitChannel) {
  // Reference 0 in channel 0 (unlit: left out when finite), sampled NaN there: counted.
  const auto e = sun_up_error(at_sun(10), {kNaN, 1.0, 1.0}, {0.0, 1.0, 1.0});
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->error, kInf);
  EXPECT_TRUE(e->non_finite);
  // A NaN reference is not "above 0" but must not drop the geometry either.
  const auto r = sun_up_error(at_sun(10), {1.0, 1.0, 1.0}, {kNaN, 0.0, 0.0});
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->error, kInf);
}

TEST(AccuracyNonFinite, NaNAndInfTogetherBothCountTheFirstIsWorst) {
  Fixture f;
  f.got[20][0] = kNaN;
  f.got[60][1] = -kInf;
  f.got_t[5][1] = kNaN;
  const SkyErrorSplits s = f.run();
  const ErrorStatistics all = s.all_suns().statistics();
  EXPECT_EQ(all.non_finite, 2u);
  EXPECT_EQ(all.max, kInf);
  EXPECT_EQ(all.max_index, 20u);  // the first of the two infinite errors
  const std::vector<RankedError> w = s.all_suns().worst(3);
  EXPECT_EQ(w[0].index, 20u);
  EXPECT_EQ(w[1].index, 60u);
  EXPECT_EQ(w[2].index, 99u);  // then the largest finite error
  const ErrorStatistics t = s.transmittance().statistics();
  EXPECT_EQ(t.non_finite, 1u);
  EXPECT_EQ(t.max_index, 5u);
}

TEST(AccuracyNonFinite, ANaNErrorAddedDirectlyIsStoredAsInfinite) {
  ErrorAccumulator a;
  a.add(error_of(0.5), reference::Geometry{}, 0);
  a.add(error_of(kNaN), reference::Geometry{1.0, 0, 0, 0}, 1);  // nth_element needs an order: +inf, not NaN
  const ErrorStatistics s = a.statistics();
  EXPECT_EQ(s.non_finite, 1u);
  EXPECT_EQ(s.max, kInf);
  EXPECT_EQ(s.max_index, 1u);
  EXPECT_EQ(s.median, kInf);  // rank 1 of {0.5, inf}
}

// --- JSON ----------------------------------------------------------------------------------

TEST(AccuracyJson, FieldNamesInOrderAsSkylutAccuracyPrintsThem) {
  const ErrorStatistics s = accumulate({0.5, 0.25, 0.75}).statistics();
  const nlohmann::ordered_json j = statistics_json(s);
  std::vector<std::string> keys;
  for (const auto& [k, v] : j.items()) keys.push_back(k);
  EXPECT_EQ(keys, (std::vector<std::string>{"count", "median", "p99", "max", "max_at", "non_finite"}));
  std::vector<std::string> at;
  for (const auto& [k, v] : j["max_at"].items()) at.push_back(k);
  EXPECT_EQ(at, (std::vector<std::string>{"altitude_m", "view_zenith_deg", "sun_zenith_deg", "azimuth_deg"}));
  EXPECT_EQ(j["count"], 3);
  EXPECT_EQ(j["median"], 0.5);
  EXPECT_EQ(j["p99"], 0.75);
  EXPECT_EQ(j["max"], 0.75);
  EXPECT_EQ(j["max_at"]["altitude_m"], 2.0);
  EXPECT_EQ(j["non_finite"], 0);
}

TEST(AccuracyJson, InfiniteValuesAreNullAndCounted) {
  ErrorAccumulator a;
  a.add(error_of(0.5), reference::Geometry{}, 0);
  GeometryError bad;
  bad.add_channel(kNaN, 1.0, 0.0);
  a.add(bad, reference::Geometry{7.0, 0, 0, 0}, 1);
  const nlohmann::ordered_json j = statistics_json(a.statistics());
  EXPECT_TRUE(j["max"].is_null());
  EXPECT_TRUE(j["p99"].is_null());
  EXPECT_EQ(j["non_finite"], 1);
  EXPECT_EQ(j["max_at"]["altitude_m"], 7.0);
  // The dump is valid JSON (no "inf" or "nan" tokens) and reads back as null.
  const nlohmann::json back = nlohmann::json::parse(j.dump());
  EXPECT_TRUE(back["max"].is_null());
  EXPECT_EQ(j.dump().find("inf"), std::string::npos);
}

// The float32 contract's inputs: altitude and view cosine as a float sampler receives them, the
// view angle recovered from that cosine; the sun and azimuth untouched.
TEST(FloatInputs, GeometriesCarryTheFloatAltitudeAndViewCosine) {
  const std::vector<reference::Geometry> set = {{16334.684420073, 94.10204734976509, 36.2, 243.5},
                                                {0.1, 0.0, 120.0, 0.0}};
  const auto f = skylut::accuracy::float_input_geometries(set);
  ASSERT_EQ(f.size(), set.size());
  for (std::size_t i = 0; i < set.size(); ++i) {
    EXPECT_EQ(f[i].altitude_m, double(float(set[i].altitude_m)));
    const float mu = float(std::cos(set[i].view_zenith_deg * std::numbers::pi / 180.0));
    EXPECT_NEAR(std::cos(f[i].view_zenith_deg * std::numbers::pi / 180.0), double(mu), 1e-15);  // acos/cos round trip
    EXPECT_EQ(f[i].sun_zenith_deg, set[i].sun_zenith_deg);
    EXPECT_EQ(f[i].azimuth_deg, set[i].azimuth_deg);
  }
  EXPECT_NE(f[0].altitude_m, set[0].altitude_m);  // the rounding happened
}

// --- in skylut bench's reports ------------------------------------------------------------

// The float32 contract's figure: the runtime's transmittance against the reference at its
// float inputs, a second reference beside the end-to-end one; reported in JSON and CSV.
TEST(AccuracyInBench, TransmittanceAtFloatInputsHasItsOwnReference) {
  using namespace skylut::bench;
  const std::vector<reference::Geometry> set = {at_sun(30), at_sun(95, 1.0)};
  std::vector<reference::SkySample> reference(set.size());
  std::vector<RuntimeValue> values(set.size());
  for (std::size_t i = 0; i < set.size(); ++i) {
    reference[i].radiance = {1.0, 1.0, 1.0};
    reference[i].transmittance = {0.5, 0.5, 0.5};
    values[i].radiance = {1.0, 1.0, 1.0};
    values[i].transmittance = {0.5, 0.5, 0.5};
  }
  const std::vector<atmosphere::Rgb> at_float = {{0.5, 0.5, 0.5}, {0.5, 0.5004, 0.5}};
  reference::SkySample noon;
  noon.radiance = {1.0, 1.0, 1.0};
  Result r;
  r.errors = sky_errors(set, reference, noon, values, &at_float);
  EXPECT_EQ(r.errors.transmittance.max, 0.0);
  EXPECT_EQ(r.errors.transmittance_at_float.count, 2u);
  EXPECT_NEAR(r.errors.transmittance_at_float.max, 0.0004 / 0.5004, 1e-12);  // relative to the reference
  EXPECT_EQ(r.errors.transmittance_at_float.max_at.altitude_m, 1.0);
  EXPECT_EQ(sky_errors(set, reference, noon, values).transmittance_at_float.count, 0u);  // none without it
  const Analysis a = analyse({r});
  const nlohmann::json rows = nlohmann::json::parse(results_json({r}, a));
  EXPECT_NEAR(rows[0]["transmittance_at_float_max"].get<double>(), 0.0004 / 0.5004, 1e-12);
}

TEST(AccuracyInBench, ARowWithANaNIsMarkedInEveryReport) {
  using namespace skylut::bench;
  const std::vector<reference::Geometry> set = {at_sun(30), at_sun(95, 1.0), at_sun(110, 2.0)};
  std::vector<reference::SkySample> reference(3);
  std::vector<RuntimeValue> values(3);
  for (std::size_t i = 0; i < 3; ++i) {
    reference[i].radiance = {1.0, 1.0, 1.0};
    reference[i].transmittance = {0.5, 0.5, 0.5};
    values[i].radiance = {1.5, 1.0, 1.0};  // error 0.5
    values[i].transmittance = {0.5, 0.5, 0.5};
  }
  values[1].radiance[0] = kNaN;  // sun zenith 95 deg: all suns only
  reference::SkySample noon;
  noon.radiance = {1.0, 1.0, 1.0};
  Result r;
  r.method = "lut";
  r.config.id = "default";
  r.config.family = kFamilyDefault;
  r.errors = sky_errors(set, reference, noon, values);
  EXPECT_EQ(r.errors.all_suns.non_finite, 1u);
  EXPECT_EQ(r.errors.all_suns.max, kInf);
  EXPECT_EQ(r.errors.all_suns.max_at.altitude_m, 1.0);
  EXPECT_EQ(r.errors.sun_up.non_finite, 0u);
  EXPECT_EQ(r.errors.sun_up.max, 0.5);
  EXPECT_EQ(r.errors.transmittance.non_finite, 0u);

  const Analysis a = analyse({r});
  const nlohmann::json rows = nlohmann::json::parse(results_json({r}, a));
  EXPECT_EQ(rows[0]["all_suns_non_finite"], 1);
  EXPECT_EQ(rows[0]["rel_err_non_finite"], 0);
  EXPECT_EQ(rows[0]["transmittance_non_finite"], 0);
  EXPECT_TRUE(rows[0]["all_suns_max"].is_null());
  EXPECT_EQ(rows[0]["rel_err_max"], 0.5);

  // CSV: the counts come after the columns of earlier versions (which keep their places), then
  // the twilight set's columns, then the float32-input transmittance's (empty: no such
  // reference here); an infinite error is an empty cell.
  const std::string csv = results_csv({r}, a);
  const std::string header = csv.substr(0, csv.find('\n'));
  const std::string line = csv.substr(header.size() + 1, csv.find('\n', header.size() + 1) - header.size() - 1);
  const std::string counts = ",rel_err_non_finite,all_suns_non_finite,transmittance_non_finite,";
  ASSERT_NE(header.find(counts), std::string::npos) << header;
  EXPECT_NE(header.find(",twilight_non_finite,"), std::string::npos) << header;
  EXPECT_TRUE(header.ends_with(",twilight_transmittance_at_float_max")) << header;
  // The cells in the counts' places: as many commas before them in the row as in the header.
  const auto commas_before = [](const std::string& text, std::size_t end) {
    return static_cast<std::size_t>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(end), ','));
  };
  std::size_t at = 0;
  for (std::size_t k = 0, n = commas_before(header, header.find(counts)) + 1; k < n; ++k) at = line.find(',', at) + 1;
  EXPECT_EQ(line.substr(at - 1, 7), ",0,1,0,") << line;
  EXPECT_EQ(line.find("null"), std::string::npos) << line;

  const std::string note = non_finite_note(r.errors);
  EXPECT_EQ(note, "NaN or Inf in 1 radiance and 0 transmittance values (infinite errors)");
  EXPECT_NE(markdown_section(RunInfo{}, {r}, a, ReportLinks{}).find(note), std::string::npos);
  r.errors.all_suns.non_finite = 0;
  EXPECT_EQ(non_finite_note(r.errors), "");
}

// --- timing median -------------------------------------------------------------------------

TEST(AccuracyMedian, MiddleOrMeanOfTheTwoMiddle) {
  EXPECT_EQ(median({}), 0.0);
  EXPECT_EQ(median({4.0}), 4.0);
  EXPECT_EQ(median({5.0, 1.0, 3.0}), 3.0);
  EXPECT_EQ(median({4.0, 1.0, 3.0, 2.0}), 2.5);  // (2 + 3) / 2, unlike quantile's rank rule (3)
  EXPECT_EQ(quantile({4.0, 1.0, 3.0, 2.0}, 0.5), 3.0);
}

}  // namespace
