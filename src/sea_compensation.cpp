#include "compass/sea_compensation.h"

#include "compass/angle.h"
#include "compass/fixed_point.h"
#include "compass/trig.h"
#include "compass/vector_heading.h"

namespace compass {
namespace sea {
namespace {

// pi / 18000 x 2^40 and 18000 / pi x 2^16.
constexpr int32_t kRadFromCdegQ40 = 191900981;
constexpr int32_t kCdegFromRadQ40 = 375493621;

constexpr int32_t kLoopGainLimit = 11744051;      // 0.7: the arm's h w0^2 / g at most
constexpr int32_t kLoopGainG = static_cast<int32_t>((int64_t{kLoopGainLimit} * kG + (int64_t{1} << 23)) >> 24);  // 0.7 g
constexpr int32_t kMaxCorrection = 5855680;       // 20 deg: no arm reads more
constexpr int32_t kWdSq = 9 * kOne;               // L at wd = 3 rad/s ...
constexpr int32_t kTwoZdOverWd = 8947849;         // ... zd = 0.8: 2 zd / wd
constexpr int32_t kOneOverWdSq = 1864135;         // 1 / wd^2
constexpr int32_t kTwoZdWd = 80530637;            // 2 zd wd = 4.8
constexpr int32_t kW0SqDefault = 4599569;         // a 12 s period until measured
constexpr int32_t kW0SqMin = 413961;              // 40 s
constexpr int32_t kW0SqMax = 41396121;            // 4 s
constexpr int32_t kAmplitudeGateQ30 = 81770;      // (0.5 deg)^2: below, keep the default
constexpr uint8_t kMeanShift = 10;                // two stages of 1024 cycles (20 s each)
// w0^2 moves at most 1/64 of itself an update (16 cycles): an e-fold in
// 20 s, no faster than the averages it comes from, so a transient of a few
// seconds (a slam, a sudden surge) cannot throw it to its limit.
constexpr uint8_t kW0SlewShift = 6;
constexpr uint8_t kTurnShift = 4;                 // the turn rate's alpha-beta tracker
// What a ship does at most, so that every product below stays in range for
// any input (a pot off its scale, a speed or a rate of garbage): tilt
// 90 deg, angular rate 0.5 rad/s (29 deg/s), angular acceleration 1 rad/s^2,
// speed 40 m/s, and the arm's acceleration 2 g (beyond, no pendulum reads
// anything but the acceleration).
constexpr int32_t kMaxTilt = 26353589;            // pi / 2
constexpr int32_t kMaxRate = kOne / 2;
constexpr int32_t kMaxAngularAcceleration = kOne;
constexpr int32_t kMaxSpeed = 40 * kOne;
constexpr int32_t kMaxArmAcceleration = 2 * kG;
constexpr uint8_t kSubsteps = 2;                  // L's integration steps a cycle

// Out of line: a hundred products inline would cost the flash more than the calls cost time.
COMPASS_NOINLINE int32_t mul(int32_t a, int32_t b) { return mul_shift<kQ>(a, b); }
// Out of line: a dozen of them inline, each with both limits, cost 50 words.
COMPASS_NOINLINE int32_t clamp_q(int32_t v, int32_t limit) { return clamp32(v, -limit, limit); }
// atan(x) for |x| <= 0.6, x in Q24: x (1 - x^2/3 + x^4/5 - x^6/7) in Horner
// form, whose first term left out, x^9 / 9, is under 2e-5 rad up to
// tan 20 deg; held to the largest correction (20 deg: no arm reads more).
constexpr int32_t kAtan1 = -5592405, kAtan2 = 3355443, kAtan3 = -2396745;  // -1/3, 1/5, -1/7
COMPASS_NOINLINE int32_t atan_small(int32_t x) {
  x = clamp_q(x, 10066330);  // 0.6
  const int32_t x2 = mul(x, x);
  return clamp_q(mul(x, kOne + mul(x2, kAtan1 + mul(x2, kAtan2 + mul(x2, kAtan3)))), kMaxCorrection);
}

// 1 / x in Q24 for x >= 1/4 (below, as for 1/4): one 64-bit division,
// which the ratios of a cycle then share as products.
COMPASS_NOINLINE int32_t reciprocal(int32_t x) { return mul_div(kOne, kOne, x < kOne / 4 ? kOne / 4 : x); }

// Beyond 2^20 counts there is no field; below it the model's output with
// its 8 more bits stays under 2^30 for any overshoot of a damped biquad.
int32_t clamp_field(int32_t x) { return clamp32(x, -(int32_t{1} << 20), int32_t{1} << 20); }

// The Taylor coefficients of sin x / x and cos x in x^2, Q24:
// -1/6, 1/120, -1/5040 and -1/2, 1/24, -1/720, 1/40320.
constexpr int32_t kSin1 = -2796203, kSin2 = 139810, kSin3 = -3329;
constexpr int32_t kCos1 = -8388608, kCos2 = 699051, kCos3 = -23302, kCos4 = 416;

// Decimetres to Q22 metres (Arm), truncated towards zero: |dm| 2^22 / 10
// = |dm| 2^21 / 5, in 32 bits for |dm| < 512 (ARM is at most 500).
COMPASS_NOINLINE int32_t arm_q22(int16_t dm) { return quotient(clamp32(dm, -511, 511) * (int32_t{1} << 21), 5); }

// A first-order stage y += (x - y) / 2^k. Out of line: the seven stages share it.
COMPASS_NOINLINE void follow(int32_t& y, int32_t x, uint8_t k) { y += round_shift(x - y, k); }

// Two stages, one after the other: the narrow band's averages. Out of
// line: six stages inline cost 60 words.
COMPASS_NOINLINE void average(int32_t y[2], int32_t x, uint8_t k) {
  follow(y[0], x, k);
  follow(y[1], y[0], k);
}

// The average of v^2, v held to limit first, Q24 to Q30.
COMPASS_NOINLINE void average_square(int32_t y[2], int32_t v, int32_t limit) {
  v = clamp_q(v, limit);
  average(y, mul_shift<18>(v, v), kMeanShift);
}

// The mean of a sample and the one before it, in place of the sample,
// which becomes the one before. Out of line: both components call it.
COMPASS_NOINLINE void half_back(int32_t& now, int32_t& before) {
  const int32_t x = now;
  now = round_shift(x + before, 1);
  before = x;
}

// Whether n bytes at a and b are the same, read to the first that differs
// (clear_state.h's same_bytes, which folds all of them, is the longer code).
bool same_block(const void* a, const void* b, uint8_t n) {
  const unsigned char* x = static_cast<const unsigned char*>(a);
  const unsigned char* y = static_cast<const unsigned char*>(b);
  uint8_t i = 0;
  while (i < n && x[i] == y[i]) ++i;
  return i == n;
}

}  // namespace

int32_t rad_from_cdeg(int32_t cdeg) { return mul_shift<16>(cdeg, kRadFromCdegQ40); }
int32_t cdeg_from_rad(int32_t rad) { return mul_shift<40>(rad, kCdegFromRadQ40); }

SmallSinCos small_sin_cos(int32_t x) {
  // Taylor series to x^7 and x^8, in Horner form; for |x| <= 1 (clamped:
  // no pendulum tilts further) the first term left out is below 3e-6.
  x = clamp_q(x, kOne);
  const int32_t x2 = mul(x, x);
  const int32_t s = kOne + mul(x2, kSin1 + mul(x2, kSin2 + mul(x2, kSin3)));
  const int32_t c = kOne + mul(x2, kCos1 + mul(x2, kCos2 + mul(x2, kCos3 + mul(x2, kCos4))));
  return SmallSinCos{mul(x, s), c};
}

int32_t heading_cos(int32_t cdeg) {
  // The nearest multiple of 90 degrees, then the series on what is left
  // (at most 45 degrees): cos(r + q 90) is cos r, -sin r, -cos r, sin r.
  // The quadrant by a 16-bit division (the part's one instruction; LLVM
  // made the subtractions that were here a 32-bit library division):
  // c + 4500 is under 40500.
  const uint16_t c = static_cast<uint16_t>(wrap_cdeg(cdeg) + 4500);
  const uint8_t quadrant = static_cast<uint8_t>(c / 9000u);  // 0..4
  const SmallSinCos r = small_sin_cos(rad_from_cdeg(int32_t{static_cast<uint16_t>(c % 9000u)} - 4500));
  const int32_t v = (quadrant & 1) ? r.sin : r.cos;
  return ((quadrant + 1) & 2) ? -v : v;
}

// Out of line: its series' temporaries stay off the deepest path's stack.
COMPASS_NOINLINE void trig_of(int32_t theta, int32_t phi, Trig& t) {
  const SmallSinCos a = small_sin_cos(theta), b = small_sin_cos(phi);
  t = Trig{{a.sin, a.cos, b.sin, b.cos}};
}

namespace {

// The body rates from the Euler rates (header), the turn's own
// acceleration left out (psi'' = 0), as sums of products read from a
// table (a hundred products written out cost the flash 200 words):
//   p  = phi' - psi' st                 q = th' cp + psi' sp ct
//   r  = -th' sp + psi' cp ct
//   p' = phi'' - (psi' th') ct
//   q' = th'' cp - (th' phi') sp + (psi' phi') cp ct - (psi' th') sp st
//   r' = -th'' sp - (th' phi') cp - (psi' phi') sp ct - (psi' th') cp st
// Operands: the Motion's eight words, then the Trig's four, then the
// results so far (p q r p' q' r', then psi' th', psi' phi', th' phi').
// A term adds or takes away a, a b or a b c, each product shifted back
// as it is taken: mul(mul(a, b), c).
enum Operand : uint8_t {
  kOpSt = kMotionWords + kSt, kOpCt, kOpSp, kOpCp,
  kRates = kMotionWords + kTrigWords, kYt = kRates + 6, kYp, kTp,
  kNone = 0xFF
};
struct Term {
  uint8_t out;  // the result's index; kMinus: taken away
  uint8_t a;
  uint8_t factor[2];  // b and c, or kNone
};
constexpr uint8_t kMinus = 0x80;
constexpr Term kBodyRateTerms[] = {
    {0, kDPhi, {kNone, kNone}}, {0 | kMinus, kDPsi, {kOpSt, kNone}},
    {1, kDTheta, {kOpCp, kNone}}, {1, kDPsi, {kOpSp, kOpCt}},
    {2 | kMinus, kDTheta, {kOpSp, kNone}}, {2, kDPsi, {kOpCp, kOpCt}},
    {6, kDPsi, {kDTheta, kNone}}, {7, kDPsi, {kDPhi, kNone}}, {8, kDTheta, {kDPhi, kNone}},
    {3, kDdPhi, {kNone, kNone}}, {3 | kMinus, kYt, {kOpCt, kNone}},
    {4, kDdTheta, {kOpCp, kNone}}, {4 | kMinus, kTp, {kOpSp, kNone}}, {4, kYp, {kOpCp, kOpCt}},
    {4 | kMinus, kYt, {kOpSp, kOpSt}},
    {5 | kMinus, kDdTheta, {kOpSp, kNone}}, {5 | kMinus, kTp, {kOpCp, kNone}}, {5 | kMinus, kYp, {kOpSp, kOpCt}},
    {5 | kMinus, kYt, {kOpCp, kOpSt}},
};

struct Operands {
  const Motion& motion;
  const Trig& trig;
  const int32_t* results;
  COMPASS_NOINLINE int32_t operator[](uint8_t k) const {
    return k < kOpSt ? motion.w[k] : k < kRates ? trig.w[k - kOpSt] : results[k - kRates];
  }
};

// w[0..5] = (p, q, r) and their derivatives; w[6..8] the products they share.
void body_rates(const Motion& m, const Trig& t, int32_t w[9]) {
  const Operands operand{m, t, w};
  for (uint8_t i = 0; i < 9; ++i) w[i] = 0;
  for (const Term& term : kBodyRateTerms) {
    int32_t x = operand[term.a];
    for (const uint8_t f : term.factor) {
      if (f != kNone) x = mul(x, operand[f]);
    }
    int32_t& y = w[term.out & ~kMinus];
    y = (term.out & kMinus) ? y - x : y + x;
  }
}

// w' x r + w x (w x r): the arm's acceleration in the body frame, a
// component at a time (i, then j and k after it round the axes). With the
// motion held to a ship's (kMaxRate, kMaxAngularAcceleration), |w| <= 1 and
// |w'| <= 1.75 a component; the arm, in Q22 (at most 51.1 m a component),
// gives the products in Q22: each under 103 m/s^2 and their sum of four
// under 400, inside Q22's 512 without a check. The sum is held to 2 g,
// then taken to Q24.

// Component i of u x v: one out-of-line pair of products for both cross
// products (inline, their six pairs cost 29 words more).
COMPASS_NOINLINE int32_t cross(const int32_t* u, const int32_t* v, uint8_t i) {
  static constexpr uint8_t kJ[3] = {1, 2, 0}, kK[3] = {2, 0, 1};
  const uint8_t j = kJ[i], k = kK[i];
  return mul(u[j], v[k]) - mul(u[k], v[j]);
}
}  // namespace

COMPASS_NOINLINE void arm_acceleration(const Motion& m, const Trig& t, const Arm& arm, Vec3& a) {
  int32_t w[9];
  body_rates(m, t, w);
  const int32_t* dw = w + 3;
  const int32_t* r = arm.xyz;
  int32_t* wr = w + 6;  // w x r, where the shared products were
  for (uint8_t i = 0; i < 3; ++i) wr[i] = cross(w, r, i);
  // (dw x r) + (w x wr) summed as the two differences: each under 206, no
  // partial sum out of range, the same sum as term by term.
  for (uint8_t i = 0; i < 3; ++i) a.xyz[i] = 4 * clamp_q(cross(dw, r, i) + cross(w, wr, i), kMaxArmAcceleration / 4);
}

Correction acceleration_tilt(const Motion& m, const Trig& t, const Arm& r) {
  Vec3 a;
  arm_acceleration(m, t, r, a);
  Correction c;
  tilt_of_acceleration(m, t, a, c);
  return c;
}

COMPASS_NOINLINE void tilt_of_acceleration(const Motion& m, const Trig& t, const Vec3& a, Correction& out) {
  const int32_t ax = a.xyz[0], ay = a.xyz[1], az = a.xyz[2];
  const int32_t st = t.w[kSt], ct = t.w[kCt], sp = t.w[kSp], cp = t.w[kCp];
  // The turn's v psi', starboard in the level frame, is (0, v psi' cos phi,
  // -v psi' sin phi) in the body frame: it adds v psi' to w below and
  // nothing to u.
  const int32_t turn = mul(m.w[kSpeed], m.w[kDPsi]);
  // The tilts g - a adds (header); D to second order in the acceleration:
  // D = (A - u) + w^2 / (2 (A - u)), A = g cos theta.
  const int32_t u = mul(ay, sp) + mul(az, cp);
  const int32_t w = mul(ay, cp) - mul(az, sp);
  const int32_t w_turn = w + turn;
  const int32_t base = mul(kG, ct) - u;
  if (base < kOne) {
    // Upside down or in free fall: no pendulum reads it; the most a
    // correction may be, with the sign of the lateral term.
    out.w[kPitch] = 0;
    out.w[kRoll] = w_turn >= 0 ? -kMaxCorrection : kMaxCorrection;
    out.w[kRollNoTurn] = w >= 0 ? -kMaxCorrection : kMaxCorrection;
    return;
  }
  const int32_t inverse = reciprocal(base);
  // w^2 / (2 (A - u)) as (w / (A - u))^2 (A - u) / 2, the ratio held to 1
  // (45 deg, past any pendulum): w^2 itself would leave Q24 above 11 m/s^2.
  const int32_t ratio = clamp_q(mul(w_turn, inverse), kOne);
  const int32_t d = base + mul(mul(ratio, ratio) / 2, base);
  const int32_t gs = mul(kG, st) + ax;
  out.w[kRollNoTurn] = atan_small(mul(-w, inverse));
  out.w[kRoll] = atan_small(-ratio);
  // The pitch's denominator g (sin^2 + cos^2) + ... stays near g: from its
  // own reciprocal.
  const int32_t pitch_den = mul(gs, st) + mul(d, ct);
  out.w[kPitch] = pitch_den < kOne ? 0 : atan_small(mul(mul(gs, ct) - mul(d, st), reciprocal(pitch_den)));
}

// ---------------------------------------------------------------- the model

// The prewarp's half-angle at the settings' extremes: tan_q30 holds tan
// below 2 (63.4 deg); 45 deg leaves the bilinear map well clear of its pole
// at 90 (fn at the Nyquist frequency).
static_assert(uint32_t{kMaxPendFnChz} * kMaxControlPeriodMs * 18u / 10u <= 45000u,
              "PEND FN x the control period: the prewarp within 45 deg");

void PendulumModel::design(uint16_t fn_chz, uint16_t zeta_pct, uint16_t period_ms, Response& r) {
  if (fn_chz == 0) {
    r = Response{0, 0, 0};
    return;
  }
  // Bilinear, prewarped: s = K (z - 1) / (z + 1) with K = wn / tan(h),
  // h = wn T / 2. Over K^2, then times cos^2 h (s, c the sine and cosine
  // of h), the denominator (z^2, z, 1) is (1 + 2 zeta s c, 2 s^2 - 2 c^2,
  // 1 - 2 zeta s c) and the numerator s^2 (z + 1)^2; so with
  // a0 = 1 + 2 zeta s c, u = 2 zeta s c:
  //   a1 = -2 (1 - 2 s^2) / a0,  a2 = (1 - u) / a0,  b0 = (1 + a1 + a2) / 4
  // (= s^2 / a0: unit gain at DC, whatever the rounding of a1 and a2).
  // The half angle's sine, not 1 - cos(wn T), keeps b0's precision at
  // 0.20 Hz and 5 ms (s = 0.003). h in millidegrees:
  // 2 pi fn / 100 x T / 1000 / 2 x 180000 / pi = 1.8 fn_chz T.
  const SinCos half = sin_cos_q30(static_cast<int32_t>((int32_t{fn_chz} * period_ms * 18 + 5) / 10));
  constexpr int32_t kOne28 = int32_t{1} << 28;
  // s^2 <= 1/2 and s c <= 1/2 (h <= 45 deg): u <= 2 zeta s c <= 2 in Q28.
  const int32_t s2 = round_shift(mul_div(half.sin_q30, half.sin_q30, int32_t{1} << 30), 2);  // Q28
  const int32_t u = mul_div(mul_div(half.sin_q30, half.cos_q30, int32_t{1} << 30), zeta_pct, 200);
  const int32_t a0 = kOne28 + u;
  const int32_t a1 = mul_div(4 * s2 - 2 * kOne28, kOne28, a0);
  const int32_t a2 = mul_div(kOne28 - u, kOne28, a0);
  r = Response{round_shift(kOne28 + a1 + a2, 2), a1, a2};
}

void PendulumModel::reset(const Vec2& x) {
  seed(x_, x.x);
  seed(y_, x.y);
}

void PendulumModel::seed(Channel& c, int32_t x) {
  x = clamp_field(x);
  c = Channel{x, x, x * 256, x * 256};
}

void PendulumModel::filter(Vec2& x, const Response& r) {
  if (r.b0 == 0) return;
  x.x = step(x_, x.x, r);
  x.y = step(y_, x.y, r);
}

int32_t PendulumModel::step(Channel& c, int32_t x, const Response& r) {
  x = clamp_field(x);
  // y = b0 (x + 2 x1 + x2) - a1 y1 - a2 y2, Q28 coefficients, y with 8
  // more fraction bits: each product rounded to y's unit (1/256 count, so
  // their three roundings stay far below a count), the sum taken modulo
  // 2^32, exact for an output in 32 bits whatever the partial sums.
  const uint32_t acc = static_cast<uint32_t>(mul_shift<20>(r.b0, x + 2 * c.x1 + c.x2)) -
                       static_cast<uint32_t>(mul_shift<28>(r.a1, c.y1)) -
                       static_cast<uint32_t>(mul_shift<28>(r.a2, c.y2));
  const int32_t y = static_cast<int32_t>(acc);
  c.x2 = c.x1;
  c.x1 = x;
  c.y2 = c.y1;
  c.y1 = y;
  return round_shift(y, 8);
}

// ---------------------------------------------------------- narrow band

void NarrowBand::shape(int32_t w0_max_sq, int32_t h_over_g, uint16_t period_ms, Shape& s) {
  // L's substep in s, floor(T 2^24 / 2000) = floor(T 2^20 / 125): in 32
  // unsigned bits for any period the settings accept.
  static_assert(kSubsteps == 2 && kMaxControlPeriodMs < 2048, "the substep's quotient");
  s = Shape{clamp32(w0_max_sq, kW0SqMin, kW0SqMax), h_over_g,
            static_cast<int32_t>((uint32_t{period_ms} << 20) / 125u)};
}

void NarrowBand::reset(int32_t x, const Shape& shape, uint8_t phase) {
  for (uint8_t i = 0; i < 2; ++i) {
    mean_[i] = x;
    dev_sq_[i] = der_sq_[i] = 0;
  }
  y_ = v_ = correction_ = miss_sq_ = 0;
  age_ = 1;
  age_cycles_ = 0;
  set_w0_sq(kW0SqDefault, shape);
  countdown_ = phase;
}

void NarrowBand::set_w0_sq(int32_t w0_sq, const Shape& shape) {
  w0_sq_ = clamp32(w0_sq, kW0SqMin, shape.w0_max_sq);
  // 1 / (1 + k), k = w0^2 h / g, |k| <= 0.7 (configure): 1 + k >= 0.3.
  newton_gain_ = reciprocal(kOne + mul(w0_sq_, shape.h_over_g));
}

int32_t NarrowBand::rate() const {
  // y' (1 - w0^2 / wd^2) - y 2 zd w0^2 / wd (header).
  return v_ - mul(v_, mul(w0_sq_, kOneOverWdSq)) - mul(y_, mul(w0_sq_, kTwoZdOverWd));
}

int32_t NarrowBand::acceleration(int32_t x) const { return -mul(w0_sq_, x - mean_[1]); }

void NarrowBand::predict(int32_t reading, int32_t* w) const {
  const int32_t guess = reading - correction_;
  w[kTheta] = guess;
  w[kDTheta] = clamp_q(rate(), kMaxRate);
  w[kDdTheta] = clamp_q(acceleration(guess), kMaxAngularAcceleration);
}

int32_t NarrowBand::newton(int32_t reading, int32_t correction) const {
  const int32_t guess = reading - correction_;
  return guess + mul(newton_gain_, reading - correction - guess);
}

int32_t NarrowBand::finish(int32_t reading, int32_t correction, const Shape& shape) {
  const int32_t tilt = newton(reading, correction);
  // No more than the accelerations can add (Correction's bound), so that a
  // Newton step of garbage cannot carry over.
  correction_ = clamp_q(reading - tilt, kMaxCorrection);
  update(tilt, shape);
  return tilt;
}

void NarrowBand::update(int32_t x, const Shape& shape) {
  // From a reset the averages widen as samples come, 2, 4, ... 1024
  // cycles: each starts as the mean of what there is, not of one sample.
  if (age_ < kMeanShift && ++age_cycles_ >= (1u << age_)) {
    age_cycles_ = 0;
    ++age_;
  }
  average(mean_, x, age_);
  const int32_t dev = x - mean_[1];
  // L: y'' = wd^2 (dev - y) - 2 zd wd y', semi-implicit Euler in
  // kSubsteps steps (wd h = 0.03 at 50 Hz: its phase at w0 within 0.1 deg).
  // The accuracy estimate's miss u = y'' + w0^2 y (docs/accuracy.md): y''
  // over the cycle, the substeps' mean acceleration (= dv / dt), not at its
  // end, which jumps with each sample (a sawtooth as large as the miss).
  int32_t acc_sum = 0;
  for (uint8_t k = 0; k < kSubsteps; ++k) {
    const int32_t acc = mul(kWdSq, dev - y_) - mul(kTwoZdWd, v_);
    acc_sum += acc;
    v_ += mul(acc, shape.h);
    y_ += mul(v_, shape.h);
  }
  static_assert(kSubsteps == 2, "the mean of the substeps' accelerations is their sum / 2");
  // |u| held to 2.5 rad/s^2 (past any sea), so that u^2 stays in Q28; one
  // stage of 1024 cycles, the 20 s of <y^2>'s first stage.
  const int32_t miss = clamp_q(acc_sum / 2 + mul(w0_sq_, y_), 41943040);
  follow(miss_sq_, mul_shift<20>(miss, miss), kMeanShift);
  // <y'^2> / <y^2>, each two stages, in Q30 (|y| < 0.8, |y'| < 1.4).
  average_square(dev_sq_, y_, 13421773);
  average_square(der_sq_, v_, 23488102);
  // The averages move over tens of seconds: w0 follows them every
  // kW0Every cycles, and its division with them.
  if (countdown_ != 0) {
    --countdown_;
    return;
  }
  countdown_ = kW0Every - 1;
  // w0 from averages that span several periods only.
  const int32_t dev_sq = dev_sq_[1], der_sq = der_sq_[1];
  if (age_ == kMeanShift && dev_sq > kAmplitudeGateQ30) {
    // The ratio above 8 (rad/s)^2 is past any w0^2 the slew can reach
    // (kW0SqMax, 2.5): held there, its quotient stays in 32 bits.
    const int32_t w = (der_sq >> 3) >= dev_sq ? 8 * kOne : mul_div(der_sq, kOne, dev_sq);
    const int32_t slew = w0_sq_ >> kW0SlewShift;
    set_w0_sq(clamp32(w, w0_sq_ - slew, w0_sq_ + slew), shape);
  }
}

// ------------------------------------------------------------------ the whole

void SeaCompensation::configure(const Settings& s) {
  // A new calibration, ALIGN or speed source leaves the motion as it was:
  // only a change of what the estimate is made of starts it again, read
  // from what the settings make rather than from copies of them (settings
  // that make the same run the same).
  const Made before = made_;
  const bool was_active = active_;
  period_ms_ = s.control_period_ms;
  PendulumModel::design(s.pend_fn_chz, s.pend_zeta_pct, s.control_period_ms, made_.model);
  turn_.set_shift(kTurnShift);
  // ARM in dm: x forward, y starboard, Z a height above the roll axis.
  Arm& arm = made_.arm;
  arm = Arm{arm_q22(s.arm_dm[0]), arm_q22(s.arm_dm[1]), -arm_q22(s.arm_dm[2])};
  // The arm's loop gain (h / g) w0^2 held to 0.7: w0^2 <= 0.7 g / h, for
  // h above 0.1 m (Q22, so the Q24 quotient takes 2^22).
  const int32_t h = arm.xyz[2] < 0 ? -arm.xyz[2] : arm.xyz[2];
  const int32_t w0_max_sq = h > kOne / 40 ? mul_div(kLoopGainG, kOne / 4, h) : kW0SqMax;
  // The slope of the correction in the tilt is w0^2 h / g, h = -z (Q22 to Q24: x 4).
  NarrowBand::shape(w0_max_sq, mul_div(-arm.xyz[2], 4 * kOne, kG), s.control_period_ms, made_.shape);
  // tan(dip) as the vertical field of a horizontal one of 1 (Q24), the
  // same product and quotient: sin x 2^24 / cos.
  tan_dip_ = vertical_field(kOne, s.dip_cdeg);
  // The matched frame's delay: the model's 2 zeta / wn at low frequency,
  // zeta_pct / (pi fn_chz) s, and the pot's 10 ms, in 2^-8 cycle:
  // zeta_pct 256000 / (pi fn_chz T) = zeta_pct 8148733 / (100 fn_chz T),
  // 100 fn_chz T at most 100 x 500 x 1000 < 2^31.
  const int32_t age_q8 = (int32_t{10} << 8) / s.control_period_ms;
  made_.delay_q8 = age_q8 + (s.pend_fn_chz == 0 ? 0
                                                : mul_div(s.pend_zeta_pct, 8148733,
                                                          int32_t{100} * s.pend_fn_chz * s.control_period_ms));
  active_ = s.mode == HeadingMode::kVector;
  static_assert(sizeof(Made) == 10 * sizeof(int32_t), "words only: no padding among its bytes");
  if (active_ != was_active || !same_block(&before, &made_, sizeof(Made))) reset();
}

void SeaCompensation::reset() {
  seeded_ = false;
  turn_.clear();
  turn_rate_ = 0;
  accuracy_ = Accuracy{};
}

// ------------------------------------------------------- the accuracy estimate

namespace {
// The constants fitted on the fit seas (docs/accuracy.md §4, Q24): heave's
// share, the turn with the arm's correction, the floor's square in rad^2
// (0.199 deg); c_miss is the physics' 1 and c_turn 0 (no products).
constexpr int32_t kAccuracyHeave = -213071;     // -0.0127
constexpr int32_t kAccuracyCrossOverG = 82118;  // 0.0480 / 9.80665 s^2/m
constexpr int32_t kAccuracyFloorSq = 202;       // (0.199 pi / 180)^2
constexpr int32_t kRadSqToTenthsSq4 = 1313123;  // 4 (1800 / pi)^2: rad^2 to 4 x tenths^2
// The bounds as 4 x tenths^2: over 0.5 deg, under 0.45 deg (§6).
constexpr int32_t kOverSquare4 = 4 * 5 * 5, kUnderSquare4 = 9 * 9;
}  // namespace

int32_t SeaCompensation::accuracy_square4(int32_t speed, int32_t heading_cdeg) const {
  const NarrowBand::Shape& shape = made_.shape;
  // Per axis: the miss's tilt variance ((h / g) / (1 + k))^2 <u^2>, and
  // heave's share of the arm's correction, k^2 <y^2>.
  int32_t d[2], heave_roll = 0;
  for (uint8_t i = 0; i < 2; ++i) {
    const NarrowBand& a = axis_[i];
    // x held to 3 s^2 (an arm of 40 m is 2.4): x^2 <u^2> under 57, so that
    // the axes' difference below stays in Q24.
    const int32_t x = clamp_q(mul(shape.h_over_g, a.newton_gain()), 3 * kOne);
    const int32_t k = mul(a.w0_sq(), shape.h_over_g);
    const int32_t heave = mul(mul(k, k), a.dev_sq_first() >> 6);
    d[i] = mul(mul(x, x), a.miss_sq() >> 4) + mul(kAccuracyHeave, heave);
    heave_roll = heave;  // the roll's, the last
  }
  // The turn with the arm's correction, on roll: c_cross |v psi' / g| k
  // sqrt<y^2> (sqrt(heave) is k sqrt<y^2>), c_cross / g one constant.
  const int32_t turn = mul(clamp32(speed, 0, kMaxSpeed), clamp_q(turn_rate_, kMaxRate));
  const int32_t root = static_cast<int32_t>(isqrt64(static_cast<uint64_t>(mul_wide(heave_roll, kOne))));
  d[kRoll] += mul(kAccuracyCrossOverG, mul(turn < 0 ? -turn : turn, root));
  // Roll counts heading north or south, pitch east or west (docs/accuracy.md
  // §1): cos^2 D_roll + sin^2 D_pitch = cos^2 (D_roll - D_pitch) + D_pitch.
  const int32_t c = heading_cos(heading_cdeg);
  // D held to 3 rad^2 (past any figure worth telling), so that tan^2(dip) D
  // stays in Q24 at the dip's limit (tan^2 80 deg = 32).
  const int32_t d_heading = clamp32(mul(mul(c, c), d[kRoll] - d[kPitch]) + d[kPitch], 0, 3 * kOne);
  return mul(mul(mul(tan_dip_, tan_dip_), d_heading) + kAccuracyFloorSq, kRadSqToTenthsSq4);
}

void SeaCompensation::accuracy_cycle(bool heading_valid, uint8_t& tenths) {
  Accuracy& a = accuracy_;
  if (!heading_valid || !seeded_) {
    tenths = 0;  // no heading, no figure; the caution's run waits
    a.due = false;
    return;
  }
  // 0 after a reset: a second of averages first, then a figure each second.
  const bool started = a.countdown != 0;
  if (started && --a.countdown != 0) return;
  a.countdown = static_cast<uint8_t>(1000u / period_ms_);  // 20 .. 200 cycles a second
  a.due = started;
}

void SeaCompensation::accuracy_second(int32_t speed, int32_t heading_cdeg, uint8_t& tenths) {
  Accuracy& a = accuracy_;
  a.due = false;
  const int32_t s4 = accuracy_square4(speed, heading_cdeg);
  // The nearest tenth: sqrt(4 S) / 2, rounded; at most 25.5 deg.
  const uint32_t twice = isqrt64(static_cast<uint64_t>(s4));
  tenths = static_cast<uint8_t>(twice >= 510u ? 255u : (twice + 1u) / 2u);
  // The caution without a root; k_max = 1, so the 1.5 deg bound on the
  // largest error adds nothing to the 0.5 deg bound on the fast part. The
  // runs count to their thresholds and stay there.
  if (s4 > kOverSquare4) {
    if (a.run < 0) a.run = 0;
    if (a.run < kAccuracyHoldS) ++a.run;
    if (a.run == kAccuracyHoldS) a.raised = true;
  } else if (s4 < kUnderSquare4) {
    if (a.run > 0) a.run = 0;
    if (a.run > -kAccuracyClearS) --a.run;
    if (a.run == -kAccuracyClearS) a.raised = false;
  } else {
    a.run = 0;
  }
}

void SeaCompensation::step(int32_t speed, Output& io) {
  int32_t* const p = io.tilt.axis;  // the reading, then the tilt found
  for (uint8_t i = 0; i < 2; ++i) p[i] = clamp_q(p[i], kMaxTilt);
  Vec2& field = io.field;
  if (!seeded_) {
    seeded_ = true;
    previous_field_ = field;
    model_.reset(field);
    for (uint8_t i = 0; i < 2; ++i) axis_[i].reset(p[i], made_.shape, static_cast<uint8_t>(i * (NarrowBand::kW0Every / 2)));
  }
  // Half a sample back: the pot's reading is 10 ms old; then through the
  // model.
  half_back(field.x, previous_field_.x);
  half_back(field.y, previous_field_.y);
  model_.filter(field, made_.model);
  // tilt = p - Delta(tilt), solved by one Newton step a cycle from the
  // guess, the reading less the last cycle's correction (NarrowBand::finish).
  Motion m;
  for (uint8_t i = 0; i < 2; ++i) axis_[i].predict(p[i], m.w + i);
  // The turn's terms once its rate is known; with no speed, v psi' is 0.
  m.w[kDPsi] = m.w[kSpeed] = 0;
  if (turn_.seeded()) {
    m.w[kDPsi] = clamp_q(turn_rate_, kMaxRate);
    m.w[kSpeed] = clamp32(speed, 0, kMaxSpeed);
  }
  Trig t;
  trig_of(m.w[kTheta], m.w[kPhi], t);
  // The arm's acceleration, then its tilt: one after the other, so that
  // their frames are not on the stack together (the firmware's deepest path).
  // Into the caller's structs, not returned: no copies of them.
  Vec3 a;
  arm_acceleration(m, t, made_.arm, a);
  Correction c;
  tilt_of_acceleration(m, t, a, c);
  io.roll_no_turn = axis_[kRoll].newton(p[kRoll], c.w[kRollNoTurn]);
  for (uint8_t i = 0; i < 2; ++i) p[i] = axis_[i].finish(p[i], c.w[i], made_.shape);
}

void SeaCompensation::update_turn(int32_t heading_cdeg, const Output& out) {
  // The heading without the turn's terms, to first order in their tilt:
  // dpsi = tan(dip) (cos psi dphi - sin psi dtheta), dtheta = 0.
  const int32_t d_psi = mul(tan_dip_, mul(heading_cos(heading_cdeg), out.roll_no_turn - out.tilt.axis[kRoll]));
  turn_.update(heading_cdeg + cdeg_from_rad(d_psi));
  // cdeg a cycle (x 2^12) to rad/s.
  turn_rate_ = mul_div(rad_from_cdeg(round_shift(turn_.rate_scaled(), 4)), 1000, int32_t{period_ms_} << 8);
}

}  // namespace sea
}  // namespace compass
