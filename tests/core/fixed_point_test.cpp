#include "compass/fixed_point.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <iterator>
#include <random>
#include <vector>

namespace compass {
namespace {

// Values that probe the sign boundary, the 16-bit boundaries and both ends.
const int32_t kEdges[] = {0,      1,       -1,      2,      -2,     255,
                          -256,   32767,   -32768,  32768,  -32769, 65535,
                          -65536, 4194303, -4194304, 1 << 30, -(1 << 30)};

TEST(FloorShift, MatchesFloorOfDivisionOverEdgesAndASweep) {
  for (uint8_t k = 0; k <= 16; ++k) {
    for (int32_t v : kEdges) {
      EXPECT_EQ(floor_shift(v, k), static_cast<int32_t>(std::floor(v / std::ldexp(1.0, k))))
          << v << " >> " << int(k);
    }
    for (int32_t v = -70000; v <= 70000; v += 7) {
      EXPECT_EQ(floor_shift(v, k), static_cast<int32_t>(std::floor(v / std::ldexp(1.0, k))));
    }
  }
}

TEST(RoundShift, RoundsToNearestWithHalvesUp) {
  for (uint8_t k = 0; k <= 12; ++k) {
    for (int32_t v = -70000; v <= 70000; ++v) {
      const double exact = v / std::ldexp(1.0, k);
      ASSERT_EQ(round_shift(v, k), static_cast<int32_t>(std::floor(exact + 0.5)))
          << v << " k=" << int(k);
    }
  }
}

// round_shift and round_shift64 shift once by k - 1 and round the last
// bit (fixed_point.cpp); here against floor((v + 2^(k-1)) / 2^k), their
// former form, for every k and sign, the edges and random values, and
// against the exact quotient rounded in long double where it is exact.
TEST(RoundShift, AgreesWithAddingTheHalfFirst) {
  std::mt19937_64 rng(3);
  for (uint8_t k = 1; k < 31; ++k) {
    std::vector<int32_t> vs(std::begin(kEdges), std::end(kEdges));
    for (int32_t v : {INT32_MIN, INT32_MIN + 1, INT32_MAX - (int32_t{1} << (k - 1))}) vs.push_back(v);
    for (int i = 0; i < 20000; ++i) {
      vs.push_back(floor_shift(static_cast<int32_t>(rng() >> 33) * ((i & 1) ? 1 : -1), static_cast<uint8_t>(i % 31)));
    }
    for (int32_t v : vs) {
      if (v > INT32_MAX - (int32_t{1} << (k - 1))) continue;  // the former form overflowed
      ASSERT_EQ(round_shift(v, k), floor_shift(v + (int32_t{1} << (k - 1)), k)) << v << " k=" << int(k);
    }
  }
  for (uint8_t k = 1; k < 63; ++k) {
    const int64_t half = int64_t{1} << (k - 1);
    std::vector<int64_t> vs = {0,           1,  -1, half, -half, half - 1, -half - 1, half | 1, -(half | 1),
                               INT64_MIN, INT64_MAX - half};
    for (int i = 0; i < 20000; ++i) {
      vs.push_back(floor_shift64(static_cast<int64_t>(rng() >> 1) * ((i & 1) ? 1 : -1), static_cast<uint8_t>(i % 63)));
    }
    for (int64_t v : vs) {
      if (v > INT64_MAX - half) continue;  // the former form overflowed
      ASSERT_EQ(round_shift64(v, k), floor_shift64(v + half, k)) << v << " k=" << int(k);
      if (v > -(int64_t{1} << 60) && v < (int64_t{1} << 60)) {
        const long double exact = static_cast<long double>(v) / std::ldexp(1.0L, k);  // 64-bit mantissa: exact
        ASSERT_EQ(round_shift64(v, k), static_cast<int64_t>(std::floor(exact + 0.5L))) << v << " k=" << int(k);
      }
    }
  }
  EXPECT_EQ(round_shift(12345, 0), 12345);
  EXPECT_EQ(round_shift64(-12345, 0), -12345);
}

TEST(DivRound, RoundsHalvesAwayFromZeroLikeStdRound) {
  const int32_t divisors[] = {1, 2, 3, 7, 10, 11, 16, 110, 1760, 32767, 65536};
  for (int32_t d : divisors) {
    for (int32_t n : kEdges) {
      if (std::abs(static_cast<double>(n)) > 2.0e9 - d) continue;
      EXPECT_EQ(div_round(n, d), static_cast<int32_t>(std::round(double(n) / d)))
          << n << "/" << d;
    }
    for (int32_t n = -20000; n <= 20000; ++n) {
      ASSERT_EQ(div_round(n, d), static_cast<int32_t>(std::round(double(n) / d)))
          << n << "/" << d;
    }
  }
}

// The 64-bit quotients against the host's own signed division and its
// remainder: the quotient truncated, then one more away from zero when the
// remainder is half the divisor or more (halves away from zero); and
// div_floor64 against the truncated quotient (n >= 0).
int64_t rounded_by_remainder(int64_t n, int64_t d) {
  const int64_t q = n / d, r = n % d;
  const uint64_t twice = 2u * static_cast<uint64_t>(r < 0 ? -r : r);
  const uint64_t divisor = static_cast<uint64_t>(d < 0 ? -d : d);
  return twice >= divisor ? q + (((n < 0) != (d < 0)) ? -1 : 1) : q;
}

TEST(DivRound64, RoundsHalvesAwayFromZeroOverTheRange) {
  const int64_t divisors[] = {1, 2, 3, 7, 10, 1024, 1000003, int64_t{1} << 31, (int64_t{1} << 40) + 7};
  const int64_t edges[] = {0, 1, -1, 2, -2, 5, -5, 999, -999, int64_t{1} << 40, -(int64_t{1} << 40),
                           (int64_t{1} << 61) + 12345, -(int64_t{1} << 61) - 12345, (int64_t{1} << 62) - 1,
                           -(int64_t{1} << 62) + 1};
  uint64_t x = 0x243F6A8885A308D3ull;
  for (int64_t d : divisors) {
    std::vector<int64_t> ns(std::begin(edges), std::end(edges));
    for (int i = 0; i < 2000; ++i) {
      x ^= x << 13, x ^= x >> 7, x ^= x << 17;
      ns.push_back(static_cast<int64_t>(x) >> (i % 40 + 2));  // magnitudes from 2^61 down
    }
    for (int64_t k = -3; k <= 3; ++k) ns.push_back(k * d + (k < 0 ? -(d / 2) : d / 2));  // the halves
    for (int64_t n : ns) {
      EXPECT_EQ(div_round64(n, d), rounded_by_remainder(n, d)) << n << "/" << d;
      EXPECT_EQ(div_round64_signed(n, -d), rounded_by_remainder(n, -d)) << n << "/-" << d;
      if (n >= 0) {
        EXPECT_EQ(div_floor64(n, d), n / d) << n << "/" << d;
      }
    }
  }
}

// quotient and remainder divide the magnitude unsigned: against the host's
// own signed / and %, which truncate towards zero (C++11 on).
TEST(QuotientRemainder, AreCppsDivisionAndRemainderForEverySign) {
  const int32_t divisors[] = {1, 3, 5, 7, 10, 1000, 9000, 36000, 360000, 8640000, INT32_MAX};
  uint32_t x = 0x9E3779B9u;
  for (int32_t d : divisors) {
    std::vector<int32_t> ns(std::begin(kEdges), std::end(kEdges));
    for (int i = 0; i < 5000; ++i) {
      x ^= x << 13, x ^= x >> 17, x ^= x << 5;
      ns.push_back(static_cast<int32_t>(x) >> (i % 28));
    }
    for (int32_t n : ns) {
      if (n == INT32_MIN) continue;  // -n does not exist: no caller passes it
      EXPECT_EQ(quotient(n, d), n / d) << n << "/" << d;
      EXPECT_EQ(remainder(n, d), n % d) << n << "%" << d;
    }
  }
}

TEST(Clamp32, ClampsAtBothEnds) {
  EXPECT_EQ(clamp32(-5, 0, 10), 0);
  EXPECT_EQ(clamp32(5, 0, 10), 5);
  EXPECT_EQ(clamp32(15, 0, 10), 10);
}

}  // namespace
}  // namespace compass
