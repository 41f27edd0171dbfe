// The fixed-point trigonometry against double precision over its domain.
#include "compass/trig.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>

namespace compass {
namespace {

double ref_atan2_deg(int32_t y, int32_t x) {
  return std::atan2(static_cast<double>(y), static_cast<double>(x)) * 180.0 / M_PI;
}

// Error in degrees, folded across +/-180.
double atan2_error(int32_t y, int32_t x) {
  double e = atan2_mdeg(y, x) / 1000.0 - ref_atan2_deg(y, x);
  if (e > 180) e -= 360;
  if (e < -180) e += 360;
  return std::abs(e);
}

TEST(Atan2, WithinAHundredthOfADegreeOverTheInt16PlaneAndTheInt32Edges) {
  double worst = 0;
  // Every pair on a 16-bit grid of step 31, and all small vectors.
  for (int32_t y = -32768; y <= 32767; y += 31) {
    for (int32_t x = -32768; x <= 32767; x += 31) worst = std::max(worst, atan2_error(y, x));
  }
  for (int32_t y = -100; y <= 100; ++y) {
    for (int32_t x = -100; x <= 100; ++x) {
      if (x || y) worst = std::max(worst, atan2_error(y, x));
    }
  }
  const int32_t edges[] = {INT32_MIN, INT32_MIN + 1, -65536, -32768, -1, 0,
                           1,         32767,         65536,  INT32_MAX};
  for (int32_t y : edges) {
    for (int32_t x : edges) {
      if (x || y) worst = std::max(worst, atan2_error(y, x));
    }
  }
  std::mt19937 rng(3);
  std::uniform_int_distribution<int32_t> any(INT32_MIN, INT32_MAX);
  for (int i = 0; i < 2000000; ++i) worst = std::max(worst, atan2_error(any(rng), any(rng)));
  EXPECT_LE(worst, 0.01);
  std::printf("atan2: worst error %.5f deg\n", worst);
}

TEST(Atan2, RangeAndAxes) {
  EXPECT_EQ(atan2_mdeg(0, 0), 0);
  EXPECT_EQ(atan2_mdeg(0, 5), 0);
  EXPECT_EQ(atan2_mdeg(5, 0), 90000);
  EXPECT_EQ(atan2_mdeg(0, -5), 180000);  // +180, never -180
  EXPECT_EQ(atan2_mdeg(-5, 0), -90000);
  EXPECT_EQ(atan2_mdeg(1, 1), 45000);
  EXPECT_EQ(atan2_mdeg(-1, -1), -135000);
}

TEST(SinCos, MatchDoubleOverEveryMillidegreeOfATurn) {
  double worst = 0;
  for (int32_t a = -360000; a <= 360000; ++a) {
    const SinCos sc = sin_cos_q30(a);
    const double r = a / 1000.0 * M_PI / 180.0;
    worst = std::max(worst, std::abs(sc.sin_q30 / 1073741824.0 - std::sin(r)));
    worst = std::max(worst, std::abs(sc.cos_q30 / 1073741824.0 - std::cos(r)));
  }
  for (int32_t a : {INT32_MIN, INT32_MAX, -359999999, 720000}) {
    const SinCos sc = sin_cos_q30(a);
    const double r = std::fmod(double(a), 360000.0) / 1000.0 * M_PI / 180.0;
    worst = std::max(worst, std::abs(sc.sin_q30 / 1073741824.0 - std::sin(r)));
  }
  // 14.4 micro-degrees of angle error (trig.h) is 2.52e-7, plus Q30 steps.
  EXPECT_LE(worst, 2.6e-7);
  std::printf("sin/cos: worst error %.2e\n", worst);
}

TEST(Isqrt, IsTheFloorOfTheSquareRoot) {
  for (uint64_t r = 0; r <= 65535; ++r) {
    const uint64_t sq = r * r;
    ASSERT_EQ(isqrt64(sq), r);
    if (sq > 0) {
      ASSERT_EQ(isqrt64(sq - 1), r - 1);
    }
    ASSERT_EQ(isqrt64(sq + 2 * r), r);  // (r+1)^2 - 1
  }
  EXPECT_EQ(isqrt64(UINT32_MAX), 65535u);
  std::mt19937_64 rng(5);
  for (int i = 0; i < 1000000; ++i) {
    const uint64_t n = rng() >> (rng() % 64);
    const uint64_t r = isqrt64(n);
    ASSERT_LE(r * r, n);
    ASSERT_GT((r + 1) * (r + 1), n);
  }
  EXPECT_EQ(isqrt64(UINT64_MAX), 4294967295u);
}

// The 64-bit bit-by-bit square root that isqrt64 was until its 32-bit
// form (trig.cpp): the two must agree on every input, checked here on the
// edges (squares and their neighbours at every size, powers of two, masks)
// and on millions of random values of every bit length, each also checked to
// be floor(sqrt).
uint32_t isqrt64_in_64_bits(uint64_t n) {
  uint64_t root = 0;
  uint64_t bit = uint64_t{1} << 62;
  while (bit > n) bit >>= 2;
  while (bit != 0) {
    if (n >= root + bit) {
      n -= root + bit;
      root = (root >> 1) + bit;
    } else {
      root >>= 1;
    }
    bit >>= 2;
  }
  return static_cast<uint32_t>(root);
}

// r = floor(sqrt(n)): r^2 <= n < (r + 1)^2, i.e. n - r^2 <= 2r (r < 2^32,
// so nothing overflows).
bool is_floor_sqrt(uint64_t n, uint64_t r) { return r < (uint64_t{1} << 32) && r * r <= n && n - r * r <= 2 * r; }

void expect_same_root(uint64_t n) {
  const uint32_t r = isqrt64(n);
  ASSERT_EQ(r, isqrt64_in_64_bits(n)) << n;
  ASSERT_TRUE(is_floor_sqrt(n, r)) << n;
}

TEST(Isqrt, AgreesWithTheSixtyFourBitForm) {
  for (uint64_t n = 0; n < 70000; ++n) expect_same_root(n);
  for (uint8_t k = 0; k < 64; ++k) {
    const uint64_t p = uint64_t{1} << k;
    for (uint64_t v : {p - 1, p, p + 1, ~uint64_t{0} >> k, ~uint64_t{0} << k, ~p}) expect_same_root(v);
  }
  // Squares and their neighbours, r up to 2^32 - 1 (the largest root).
  std::mt19937_64 rng(11);
  for (int i = 0; i < 200000; ++i) {
    uint64_t r = (rng() >> 32) >> (rng() % 33);
    if (i < 64) r = (uint64_t{1} << (i / 2)) - (i & 1);  // 2^j and 2^j - 1
    if (i >= 64 && i < 96) r = 0xFFFFFFFFu - static_cast<uint64_t>(i - 64);
    const uint64_t sq = r * r;
    expect_same_root(sq);
    if (sq > 0) expect_same_root(sq - 1);
    expect_same_root(sq + r);
    expect_same_root(sq + 2 * r);  // (r+1)^2 - 1
    if (r < 0xFFFFFFFFu) expect_same_root(sq + 2 * r + 1);  // (r+1)^2
  }
  for (int i = 0; i < 3000000; ++i) expect_same_root(rng() >> (rng() % 64));
  expect_same_root(UINT64_MAX);
  expect_same_root(UINT64_MAX - 1);
}

}  // namespace
}  // namespace compass
