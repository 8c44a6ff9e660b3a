// The adaptive Gauss-Kronrod integrator on integrals with known values.
#include <cmath>

#include <gtest/gtest.h>

#include "skylut/reference/quadrature.hpp"

namespace {
using skylut::reference::quadrature::integrate;
using skylut::reference::quadrature::Tolerance;
using skylut::reference::quadrature::Vec;
using Intervals = std::vector<std::pair<double, double>>;

TEST(Quadrature, SmoothIntegrandIsExactToRoundoff) {
  auto f = [](double x) { return Vec<1>{std::exp(x)}; };
  Tolerance<1> tol;
  tol.relative = 1e-13;
  const auto r = integrate<1>(f, Intervals{{0.0, 1.0}}, tol);
  EXPECT_NEAR(r.value[0], std::exp(1.0) - 1.0, 1e-15);
  EXPECT_EQ(r.intervals, 1);  // spectral: one 15-point rule suffices
}

TEST(Quadrature, SteepExponentialMeetsToleranceWithHonestEstimate) {
  // exp(-x) over 100 e-folds: a vertical Mie column in miniature.
  auto f = [](double x) { return Vec<1>{std::exp(-x)}; };
  const double exact = -std::expm1(-100.0);
  for (double rel : {1e-3, 1e-6, 1e-9, 1e-12}) {
    Tolerance<1> tol;
    tol.relative = rel;
    const auto r = integrate<1>(f, Intervals{{0.0, 100.0}}, tol);
    const double err = std::abs(r.value[0] - exact);
    EXPECT_TRUE(r.converged);
    EXPECT_LE(err, r.error[0] + 4e-16) << rel;  // honest (plus the roundoff of `exact`)
    EXPECT_LE(r.error[0], rel * exact) << rel;  // and what was asked for
  }
}

TEST(Quadrature, KinkSplitAtBreakpointNeedsNoRefinement) {
  auto f = [](double x) { return Vec<1>{std::abs(x - 0.3)}; };
  const double exact = 0.5 * (0.3 * 0.3 + 0.7 * 0.7);
  Tolerance<1> tol;
  tol.relative = 1e-12;
  const auto split = integrate<1>(f, Intervals{{0.0, 0.3}, {0.3, 1.0}}, tol);
  EXPECT_EQ(split.intervals, 2);
  EXPECT_NEAR(split.value[0], exact, 1e-15);
  // Without the breakpoint the adaptive rule still converges, at a much higher cost.
  const auto unsplit = integrate<1>(f, Intervals{{0.0, 1.0}}, tol);
  EXPECT_NEAR(unsplit.value[0], exact, 1e-12 * exact);
  EXPECT_LE(std::abs(unsplit.value[0] - exact), unsplit.error[0] + 1e-16);
  EXPECT_GT(unsplit.evaluations, 5 * split.evaluations);
}

TEST(Quadrature, VectorComponentsEachMeetTheirTarget) {
  // A large and a tiny component: relative tolerance applies to each separately.
  auto f = [](double x) { return Vec<2>{1e6 * std::cos(x), 1e-9 * std::exp(-50.0 * x)}; };
  Tolerance<2> tol;
  tol.relative = 1e-10;
  const auto r = integrate<2>(f, Intervals{{0.0, 2.0}}, tol);
  EXPECT_NEAR(r.value[0], 1e6 * std::sin(2.0), 1e-10 * 1e6);
  const double tiny = 1e-9 * (-std::expm1(-100.0)) / 50.0;
  EXPECT_NEAR(r.value[1], tiny, 1e-10 * tiny);
}

TEST(Quadrature, IntervalCapReportsNonConvergence) {
  // A jump at 1/3, never on a bisection point, and not given as a breakpoint.
  auto f = [](double x) { return Vec<1>{x < 1.0 / 3.0 ? 0.0 : 1.0}; };
  Tolerance<1> tol;
  tol.relative = 1e-14;
  tol.max_intervals = 20;
  const auto r = integrate<1>(f, Intervals{{0.0, 1.0}}, tol);
  EXPECT_FALSE(r.converged);
  EXPECT_LE(std::abs(r.value[0] - 2.0 / 3.0), r.error[0]);  // the estimate is still honest
}

}  // namespace
