// The fits' linear solver against double precision: Gaussian elimination
// with partial pivoting in 32-bit rows and 64-bit products, one bounded
// step at a time, must give what exact arithmetic gives, and refuse what
// has no solution its bounds can carry.
#include "compass/linear_solve.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace compass {
namespace {

constexpr double kQ = 1 << LinearSystem5::kSolutionBits;

// Solves A x = b in double (partial pivoting), independently of the code under test.
bool solve_double(double a[5][6], double x[5]) {
  for (int k = 0; k < 5; ++k) {
    int p = k;
    for (int i = k + 1; i < 5; ++i) if (std::fabs(a[i][k]) > std::fabs(a[p][k])) p = i;
    if (a[p][k] == 0) return false;
    for (int j = 0; j < 6; ++j) std::swap(a[k][j], a[p][j]);
    for (int i = k + 1; i < 5; ++i) {
      const double f = a[i][k] / a[k][k];
      for (int j = k; j < 6; ++j) a[i][j] -= f * a[k][j];
    }
  }
  for (int i = 4; i >= 0; --i) {
    double s = a[i][5];
    for (int j = i + 1; j < 5; ++j) s -= a[i][j] * x[j];
    x[i] = s / a[i][i];
  }
  return true;
}

TEST(LinearSolve, MatchesDoublePrecisionOnRandomWellConditionedSystems) {
  std::mt19937_64 rng(5);
  std::uniform_int_distribution<int64_t> entry(-(int64_t{1} << 40), int64_t{1} << 40);
  double worst = 0;
  int solved = 0;
  for (int trial = 0; trial < 500; ++trial) {
    int64_t wide[5][6];
    double a[5][6];
    for (int i = 0; i < 5; ++i) {
      for (int j = 0; j < 6; ++j) wide[i][j] = entry(rng);
      wide[i][i] = (int64_t{1} << 43) * (trial % 2 ? 1 : -1) + entry(rng);  // diagonally dominant
      for (int j = 0; j < 6; ++j) a[i][j] = static_cast<double>(wide[i][j]);
    }
    LinearSystem5 s;
    for (uint8_t i = 0; i < 5; ++i) s.set_row(i, wide[i]);
    double x[5];
    ASSERT_TRUE(solve_double(a, x));
    ASSERT_TRUE(s.solve()) << trial;
    ++solved;
    for (uint8_t i = 0; i < 5; ++i) worst = std::fmax(worst, std::fabs(s.x(i) / kQ - x[i]));
  }
  std::printf("linear solver, %d systems: worst |x - x_double| %.2e (Q20 step %.2e)\n", solved, worst, 1 / kQ);
  EXPECT_LT(worst, 4 / kQ);  // within a few steps of the solution's own resolution
}

TEST(LinearSolve, TheStepwiseSolveIsTheWholeSolve) {
  std::mt19937_64 rng(9);
  std::uniform_int_distribution<int64_t> entry(-(int64_t{1} << 30), int64_t{1} << 30);
  int64_t wide[5][6];
  for (auto& row : wide)
    for (auto& v : row) v = entry(rng);
  for (int i = 0; i < 5; ++i) wide[i][i] += int64_t{1} << 33;
  LinearSystem5 whole, steps;
  for (uint8_t i = 0; i < 5; ++i) {
    whole.set_row(i, wide[i]);
    steps.set_row(i, wide[i]);
  }
  ASSERT_TRUE(whole.solve());
  for (uint8_t k = 0; k < 5; ++k) {
    ASSERT_TRUE(steps.pivot(k));
    for (uint8_t i = static_cast<uint8_t>(k + 1); i < 5; ++i) steps.eliminate(k, i);
  }
  ASSERT_TRUE(steps.back_substitute());
  for (uint8_t i = 0; i < 5; ++i) EXPECT_EQ(steps.x(i), whole.x(i));
}

TEST(LinearSolve, RefusesASingularSystemAndOneWhoseSolutionIsOutOfBounds) {
  int64_t wide[5][6] = {};
  for (int i = 0; i < 5; ++i) wide[i][i] = 1000;
  for (int j = 0; j < 6; ++j) wide[4][j] = wide[3][j];  // two equal rows
  LinearSystem5 singular;
  for (uint8_t i = 0; i < 5; ++i) singular.set_row(i, wide[i]);
  EXPECT_FALSE(singular.solve());
  int64_t huge[5][6] = {};
  for (int i = 0; i < 5; ++i) {
    huge[i][i] = 1;
    huge[i][5] = int64_t{1} << 40;  // x = 2^40, beyond 2^30 in Q20
  }
  LinearSystem5 big;
  for (uint8_t i = 0; i < 5; ++i) big.set_row(i, huge[i]);
  EXPECT_FALSE(big.solve());
  // INT64_MIN anywhere: clamped, never a trap (UBSan watches).
  int64_t extreme[5][6] = {};
  for (int i = 0; i < 5; ++i) extreme[i][i] = INT64_MIN;
  LinearSystem5 e;
  for (uint8_t i = 0; i < 5; ++i) e.set_row(i, extreme[i]);
  (void)e.solve();
}

}  // namespace
}  // namespace compass
