#include "compass/trig.h"

#include "compass/fixed_point.h"

namespace compass {
namespace {

constexpr uint8_t kSteps = 27;
constexpr int32_t kUdegPerMdeg = 1000;
constexpr int32_t kUdegHalfTurn = 180000000;
constexpr int32_t kUdegQuarterTurn = 90000000;

// atan(2^-i) in micro-degrees, rounded, for i < 10. From i = 10 on,
// atan(x) = x - x^3/3 + ... differs from x by under 3e-7 of itself, so the
// entry is one radian in micro-degrees (57 295 779.5) shifted right by i:
// no table is kept for it (the AVR proxy holds const tables in RAM).
constexpr uint8_t kTabled = 10;
constexpr int32_t kAtanUdeg[kTabled] = {45000000, 26565051, 14036243, 7125016, 3576334,
                                        1789911,  895174,   447614,   223811,  111906};
constexpr int32_t kRadianUdegX2 = 114591559;  // 2 x 57 295 779.5

int32_t atan_step_udeg(uint8_t i) {
  return i < kTabled ? kAtanUdeg[i] : round_shift(kRadianUdegX2, static_cast<uint8_t>(i + 1u));
}

// The CORDIC gain's inverse, prod 1/sqrt(1 + 2^-2i), in Q30.
constexpr int32_t kInverseGainQ30 = 652032874;

constexpr uint32_t magnitude(int32_t v) {
  return v < 0 ? 0u - static_cast<uint32_t>(v) : static_cast<uint32_t>(v);
}

// The CORDIC steps, both modes in one loop (one copy in the flash):
// vectoring turns (x, y) onto the x axis, adding the angles turned to z;
// rotating turns it by z, taking them from z. Each step turns
// anticlockwise (x - y 2^-i, y + x 2^-i, z - atan 2^-i) or clockwise.
struct Cordic {
  int32_t x, y, z;
};
COMPASS_NOINLINE void cordic(Cordic& c, bool vectoring) {
  // In locals, not through the reference: the AVR keeps them in registers
  // (through it, 8 000 cycles more a vector cycle).
  int32_t x = c.x, y = c.y, z = c.z;
  for (uint8_t i = 0; i < kSteps; ++i) {
    const int32_t xs = floor_shift(x, i);
    const int32_t ys = floor_shift(y, i);
    const int32_t step = atan_step_udeg(i);
    if (vectoring ? y <= 0 : z >= 0) {
      x -= ys;
      y += xs;
      z -= step;
    } else {
      x += ys;
      y -= xs;
      z += step;
    }
  }
  c = Cordic{x, y, z};
}

}  // namespace

int32_t atan2_mdeg(int32_t y, int32_t x) {
  if (x == 0 && y == 0) return 0;
  // Scale so the larger component lies in [2^28, 2^29): full resolution,
  // and room for the CORDIC gain (1.65) and the additions below 2^31.
  uint32_t m = magnitude(x) > magnitude(y) ? magnitude(x) : magnitude(y);
  while (m >= (uint32_t{1} << 29)) {
    x = floor_shift(x, 1);
    y = floor_shift(y, 1);
    m >>= 1;
  }
  while (m < (uint32_t{1} << 28)) {
    x *= 2;
    y *= 2;
    m <<= 1;
  }
  // Bring the vector into the right half-plane, where vectoring converges.
  int32_t z = 0;
  if (x < 0) {
    x = -x;
    y = -y;
    z = kUdegHalfTurn;
  }
  Cordic c{x, y, z};
  cordic(c, true);
  z = c.z;
  if (z > kUdegHalfTurn) z -= 2 * kUdegHalfTurn;
  int32_t mdeg = div_round(z, kUdegPerMdeg);
  if (mdeg <= -kMdegHalfTurn) mdeg += kMdegPerTurn;
  return mdeg;
}

SinCos sin_cos_q30(int32_t angle_mdeg) {
  // Reduce to (-180, 180] deg, then to [-90, 90] by a half turn, which only
  // flips both signs.
  int32_t a = remainder(angle_mdeg, kMdegPerTurn);
  if (a > kMdegHalfTurn) a -= kMdegPerTurn;
  if (a <= -kMdegHalfTurn) a += kMdegPerTurn;
  int32_t z = a * kUdegPerMdeg;  // |a| <= 180000: fits
  bool flip = false;
  if (z > kUdegQuarterTurn) {
    z -= kUdegHalfTurn;
    flip = true;
  } else if (z < -kUdegQuarterTurn) {
    z += kUdegHalfTurn;
    flip = true;
  }
  Cordic c{kInverseGainQ30, 0, z};
  cordic(c, false);
  return flip ? SinCos{-c.y, -c.x} : SinCos{c.y, c.x};
}

uint32_t isqrt64(uint64_t n) {
  // Two bits of n a step, from the top, in 32 bits: with root =
  // floor(sqrt(m)) of the bits m taken so far and rem = m - root^2 (0 <=
  // rem <= 2 root), the next two bits d make m' = 4m + d, and root' = 2 root
  // + 1 when (2 root + 1)^2 <= m', i.e. 4 rem + d >= 4 root + 1: rem > root,
  // or rem == root and d != 0. Then rem' = 4 (rem - root) + d - 1, else 4
  // rem + d. root < 2^31 before the last step, so every rem' <= 2 root' fits
  // 32 bits but the last's, which is not used (unsigned: it wraps harmlessly).
  uint32_t root = 0, rem = 0;
  uint32_t w = static_cast<uint32_t>(n >> 32);
  for (uint8_t i = 0; i < 32; ++i) {
    if (i == 16) w = static_cast<uint32_t>(n);
    const uint32_t d = w >> 30;
    w <<= 2;
    if (rem > root || (rem == root && d != 0)) {
      rem = 4u * (rem - root) + d - 1u;
      root = 2u * root + 1u;
    } else {
      rem = 4u * rem + d;
      root = 2u * root;
    }
  }
  return root;
}

}  // namespace compass
