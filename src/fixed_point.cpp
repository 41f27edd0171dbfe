#include "compass/fixed_point.h"

namespace compass {

// floor((v + 2^(k-1)) / 2^k) = floor((q + 1) / 2) with q = floor(v / 2^(k-1)):
// v = q 2^(k-1) + r, 0 <= r < 2^(k-1), and r adds less than a half. One
// shift by a variable, no constant of k.
int32_t round_shift(int32_t v, uint8_t k) {
  return k == 0 ? v : floor_shift(floor_shift(v, static_cast<uint8_t>(k - 1u)) + 1, 1);
}

int64_t round_shift64(int64_t v, uint8_t k) {
  return k == 0 ? v : floor_shift64(floor_shift64(v, static_cast<uint8_t>(k - 1u)) + 1, 1);
}

namespace {
uint32_t magnitude(int32_t n) { return n < 0 ? 0u - static_cast<uint32_t>(n) : static_cast<uint32_t>(n); }
int32_t with_sign_of(int32_t n, uint32_t m) { return n < 0 ? -static_cast<int32_t>(m) : static_cast<int32_t>(m); }
}  // namespace

int32_t div_round(int32_t n, int32_t d) {
  const uint32_t ud = static_cast<uint32_t>(d);
  return with_sign_of(n, (magnitude(n) + ud / 2u) / ud);
}

int32_t quotient(int32_t n, int32_t d) { return with_sign_of(n, magnitude(n) / static_cast<uint32_t>(d)); }

int32_t remainder(int32_t n, int32_t d) { return with_sign_of(n, magnitude(n) % static_cast<uint32_t>(d)); }

int64_t mul_wide(int32_t a, int32_t b) { return int64_t{a} * b; }

// The magnitude divided unsigned: the signs are known, and a signed 64-bit
// division is a second runtime helper beside the unsigned one.
COMPASS_NOINLINE int64_t div_round64(int64_t n, int64_t d) {
  const bool negative = n < 0;
  const uint64_t m = negative ? 0u - static_cast<uint64_t>(n) : static_cast<uint64_t>(n);
  const uint64_t q = (m + static_cast<uint64_t>(d) / 2u) / static_cast<uint64_t>(d);
  return negative ? -static_cast<int64_t>(q) : static_cast<int64_t>(q);
}

int64_t div_round64_signed(int64_t n, int64_t d) {
  // One call, its arguments' signs chosen first.
  const bool flip = d < 0;
  return div_round64(flip ? -n : n, flip ? -d : d);
}

int64_t div_floor64(int64_t n, int64_t d) {
  return static_cast<int64_t>(static_cast<uint64_t>(n) / static_cast<uint64_t>(d));
}

int32_t clamp32(int32_t v, int32_t lo, int32_t hi) { return v < lo ? lo : (v > hi ? hi : v); }

int32_t mul_div(int32_t a, int32_t b, int32_t d) { return static_cast<int32_t>(div_round64(mul_wide(a, b), d)); }

}  // namespace compass
