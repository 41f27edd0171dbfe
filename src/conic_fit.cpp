#include "compass/conic_fit.h"

#include "compass/fixed_point.h"
#include "compass/trig.h"

namespace compass {
namespace conic {
namespace {

constexpr int32_t kOne = int32_t{1} << kQ;
constexpr int32_t kCoefficientLimit = int32_t{1} << 24;  // |A|..|E| < 16: products of two fit Q20
// A pivot below this (2^-14 of a unit in Q26) is within a few thousand
// roundings of zero: the means are nearly degenerate, and the fit means nothing.
constexpr int32_t kMinPivot = int32_t{1} << 12;

// a - b modulo 2^32: no trap whatever a matrix the roundings leave (a Gram
// matrix's eliminated entries stay below its diagonal, so a real fit
// never wraps).
int32_t wrapping_sub(int32_t a, int32_t b) {
  return static_cast<int32_t>(static_cast<uint32_t>(a) - static_cast<uint32_t>(b));
}

// a b in Q20, for a product below 2^51.
int32_t mul_q(int32_t a, int32_t b) { return mul_shift<kQ>(a, b); }

// n / d, d > 0, held to +/-2^30: a coefficient or a gain beyond that is
// refused (past kCoefficientLimit, or by the gates' kMaxGainQ16 = 2^23),
// not wrapped into range.
COMPASS_NOINLINE int32_t held_quotient(int64_t n, int32_t d) {
  const int64_t q = div_round64(n, d);
  constexpr int64_t kHold = int64_t{1} << 30;
  return static_cast<int32_t>(q > kHold ? kHold : (q < -kHold ? -kHold : q));
}
int32_t held_quotient(int32_t a, int32_t b, int32_t d) { return held_quotient(mul_wide(a, b), d); }

// acc += a b: out of line, the 64-bit sum is loaded and stored here once,
// not at each of the fit's sums.
COMPASS_NOINLINE void add_product(int64_t& acc, int32_t a, int32_t b) { acc += mul_wide(a, b); }

// psi = (x^2, xy, y^2, x, y, 1) in Q13 for a mean (x, y) in Q13.
void psi(int32_t x, int32_t y, int32_t out[kTerms + 1]) {
  out[0] = round_shift(x * x, kMeanBits);
  out[1] = round_shift(x * y, kMeanBits);
  out[2] = round_shift(y * y, kMeanBits);
  out[3] = x;
  out[4] = y;
  out[5] = int32_t{1} << kMeanBits;
}

}  // namespace

void Gram::clear() {
  for (int32_t& v : g_) v = 0;
}

void Gram::add(int32_t x, int32_t y) {
  // Each |psi| <= 2^13: the products exact in Q26, and 18 of them below
  // 2^31. Row by row, as stored.
  int32_t p[kTerms + 1];
  psi(x, y, p);
  int32_t* g = g_;
  for (uint8_t i = 0; i < kTerms; ++i) {
    for (uint8_t j = i; j <= kTerms; ++j) *g++ += p[i] * p[j];
  }
}

bool Gram::eliminate(uint8_t k) {
  // Row i less row k times G_ik / G_kk, for the entries right of k; by
  // symmetry G_ik is G_ki, which row k holds. Each quotient rounded once.
  // Row r holds its entries from column r on, 6 - r of them.
  int32_t* const row_k = &at(k, k);
  const int32_t pivot = row_k[0];
  if (pivot < kMinPivot) return false;
  int32_t* row_i = row_k + (kTerms + 1 - k);
  for (uint8_t i = static_cast<uint8_t>(k + 1); i < kTerms; ++i) {
    const int32_t f = row_k[i - k];
    for (uint8_t j = i; j <= kTerms; ++j) row_i[j - i] = wrapping_sub(row_i[j - i], mul_div(f, row_k[j - k], pivot));
    row_i += kTerms + 1 - i;
  }
  return true;
}

bool Gram::back_substitute() {
  for (int8_t ii = kTerms - 1; ii >= 0; --ii) {
    const uint8_t i = static_cast<uint8_t>(ii);
    const int32_t* const row = &at(i, i);
    // |G| < 2^31 and |x| < 2^24 (checked as each is found): four products
    // and the right side in Q46 stay under 2^58. The pivot is at least
    // kMinPivot (eliminate).
    int64_t acc = mul_wide(row[kTerms - i], kOne);
    // -x_j: |x_j| < 2^24.
    for (uint8_t j = static_cast<uint8_t>(i + 1); j < kTerms; ++j) add_product(acc, row[j - i], -coefficient(j));
    const int32_t x = held_quotient(acc, row[0]);
    if (x >= kCoefficientLimit || x <= -kCoefficientLimit) return false;
    at(i, kTerms) = x;  // row i's right side is spent: x_i takes its place
  }
  return true;
}

uint16_t misfit_permille(const Gram& g, const int16_t (&means)[2][kSectors], bool of_means) {
  // 65536 s^2 = 64873.1 (to_calibration): s^2 in Q20, 1037972.
  const int32_t target = of_means ? kOne : 1037972;
  int64_t sum_sq = 0;
  uint8_t n = 0;
  for (uint8_t k = 0; k < kSectors; ++k) {
    if (means[0][k] == kNoMean) continue;
    int32_t p[kTerms + 1];
    psi(means[0][k], means[1][k], p);
    // |A..E| < 2^24 and |psi| <= 2^13: the value in Q33 below 2^40, its
    // misfit in Q20 below 2^28, the square below 2^56, 18 of them in 64 bits.
    int64_t value = 0;
    for (uint8_t i = 0; i < kTerms; ++i) add_product(value, g.coefficient(i), p[i]);
    const int32_t r = target - static_cast<int32_t>(round_shift64(value, 13));
    add_product(sum_sq, r, r);
    ++n;
  }
  // The misfit is r / 2 of the radius: 500 r per mille. n >= 17 (the
  // coverage is checked first); the rms is below 2^28, the per mille below
  // 2^17, held to 16 bits.
  const int32_t rms = static_cast<int32_t>(isqrt64(static_cast<uint64_t>(div_floor64(sum_sq, n))));
  const int32_t permille = mul_div(rms, 500, kOne);
  return static_cast<uint16_t>(permille > 0xFFFE ? 0xFFFE : permille);
}

bool to_calibration(const Gram& g, const Frame& f, bool of_means, SensorCalibration& out) {
  // A, B, C, D, E in Q20, each below 2^24 (back_substitute).
  const int32_t A = g.coefficient(0), B = g.coefficient(1), C = g.coefficient(2), D = g.coefficient(3),
                E = g.coefficient(4);
  if (A <= 0 || C <= 0) return false;
  // Q0 = [A B/2; B/2 C]; an ellipse needs det Q0 = AC - B^2/4 > 0 (each
  // product below 2^28 in Q20).
  const int32_t det = mul_q(A, C) - mul_q(B, B) / 4;
  if (det <= 0) return false;
  // The centre p0: Q0 p0 = -[D; E] / 2, so x0 = (B E - 2C D) / (4 det) and
  // y0 = (B D - 2A E) / (4 det); 4 det < 2^30. The centre lies inside the
  // frame, or the conic is no swing's ellipse. About it, (p - p0)' Q0
  // (p - p0) = k, k = 1 + p0' Q0 p0 = 1 - (D x0 + E y0) / 2; |k| < 2^25.
  int32_t p0[2];
  int32_t k = kOne;
  for (uint8_t i = 0; i < 2; ++i) {
    const int32_t own = i == 0 ? D : E, other = i == 0 ? E : D, diagonal = i == 0 ? C : A;
    p0[i] = mul_div(mul_q(B, other) - 2 * mul_q(diagonal, own), kOne, 4 * det);
    if (p0[i] > kOne || p0[i] < -kOne) return false;
    k -= mul_q(own, p0[i]) / 2;
  }
  if (k <= 0) return false;
  // Q = Q0 / k = M'M with M = [m11 0; m21 m22] lower triangular (sensor 1
  // stays the reference axis): m22 = sqrt(C / k), m21 = (B/2) / sqrt(C k),
  // m11 = sqrt(A / k - m21^2) = sqrt(det) / sqrt(C k). With u = sqrt(C k)
  // and v = sqrt(det), both Q20 and at least 1:
  //   m11 = v / u,  m21 = (B/2) / u,  m22 = u / k.
  const int32_t u = static_cast<int32_t>(isqrt64(static_cast<uint64_t>(mul_wide(C, k))));
  const int32_t v = static_cast<int32_t>(isqrt64(static_cast<uint64_t>(mul_wide(det, kOne))));
  // In raw counts, x - x0 = 2 (s1 - o1) / span1, o1 = (mid2x1 + x0 span1) / 2:
  // G = K M diag(2 / span1, 2 / span2), K = 2^13, in Q16: with gamma =
  // 2^30 / span, the paper's gains (below 2^26),
  //   g11 = gamma1 v / u,  g21 = gamma1 (B/2) / u,  g22 = gamma2 u / k.
  // Through the means the ellipse is the samples' shrunk by s = 0.994931
  // (conic_fit.h): its M is the samples' over s, so gamma is taken times s,
  // 65204 / 65536.
  const int32_t scale = of_means ? 65204 : 65536;
  const int32_t gamma1 = mul_div(int32_t{1} << 14, scale, f.span[0]);
  out = kUncalibrated;
  out.g11_q16 = held_quotient(gamma1, v, u);
  out.g21_q16 = held_quotient(gamma1, B / 2, u);
  out.g22_q16 = held_quotient(mul_div(int32_t{1} << 14, scale, f.span[1]), u, k);
  // m11 is 1 / (the ellipse's half-extent along x), which is the frame's, 1,
  // within the samples' noise (the frame is their extremes). Means about a
  // point (noise, no turn) fit a conic far inside the samples' spread,
  // which is no ellipse of the swing.
  if (out.g11_q16 > 2 * gamma1 || out.g11_q16 < gamma1 / 2) return false;
  // Centres within the frame: offsets within the extremes,
  // (16 mid2x + 32 (o - mid)) / 32 with 32 (o - mid) = x0 span / 2^16.
  for (uint8_t i = 0; i < 2; ++i) {
    *(i == 0 ? &out.offset1 : &out.offset2) =
        static_cast<int16_t>(round_shift(16 * f.mid2x[i] + mul_shift<16>(p0[i], f.span[i]), 5));
  }
  out.field = kCalibratedField;
  return true;
}

}  // namespace conic
}  // namespace compass
