#include "compass/calibration.h"

#include "compass/fixed_point.h"
#include "compass/trig.h"

namespace compass {

constexpr SensorCalibration kUncalibrated = make_uncalibrated();
namespace {

// sin(60 deg) in Q20: a skew beyond 60 deg is no pair of crossed sensors,
// and cos(beta) would vanish from the paper's equation (4c).
constexpr int32_t kMaxSinBetaQ20 = 908093;
constexpr uint16_t kNoBearing = 0xFFFF;  // a swing's last bearing before its first sample
// Spans under 16 counts are noise, not a field.
constexpr int32_t kMinSpan = 16;

// Out of line: add and sectors_covered_with take it.
COMPASS_NOINLINE uint8_t sector_of(uint16_t bearing_tenths) {
  return static_cast<uint8_t>(bearing_tenths < 3600u ? bearing_tenths / 200u : 0u);
}

// A 24-bit sum kept as a 16-bit high part and an 8-bit low part:
// sum = high 2^8 + low, low in [0, 255]. Out of line: add takes two.
COMPASS_NOINLINE void add24(int16_t& high, uint8_t& low, int16_t v) {
  const int32_t t = int32_t{low} + v;
  high = static_cast<int16_t>(high + floor_shift(t, 8));
  low = static_cast<uint8_t>(static_cast<uint32_t>(t) & 0xFFu);
}

}  // namespace

const char* verdict_name(CalibrationVerdict v) {
  switch (v) {
    case CalibrationVerdict::kOk: return "OK";
    case CalibrationVerdict::kNotStarted: return "NOTSTARTED";
    case CalibrationVerdict::kTooFewSamples: return "FEWSAMPLES";
    case CalibrationVerdict::kPoorCoverage: return "COVERAGE";
    case CalibrationVerdict::kNotAnEllipse: return "NOTELLIPSE";
    case CalibrationVerdict::kPoorFit: return "POORFIT";
    case CalibrationVerdict::kImplausible: return "IMPLAUSIBLE";
  }
  return "?";
}

void CalibrationSession::start() {
  // The swing's memory only: a fresh session would be a larger temporary.
  n_ = 0;
  shared_.level = Shared::Level{};
  // Extremes the first sample passes (or ties, which it adds to).
  Extremes& e = shared_.level.e;
  e.min1 = e.min2 = 32767;
  e.max1 = e.max2 = -32768;
  shared_.level.u.collect.bearing = kNoBearing;
  deviation_.start();
  state_ = State::kCollecting;
}

// Out of line: begin_finish and sectors_covered_with count too.
COMPASS_NOINLINE uint8_t CalibrationSession::sectors_covered() const {
  uint8_t covered = 0;
  for (uint8_t s = 0; s < kSectors; ++s) covered = static_cast<uint8_t>(covered + (shared_.level.u.collect.n[s] != 0));
  return covered;
}

uint8_t CalibrationSession::sectors_covered_with(uint16_t bearing_tenths) const {
  int16_t turn;
  const bool adds = state_ == State::kCollecting && n_ < kMaxSamples && takes(bearing_tenths, turn) &&
                    shared_.level.u.collect.n[sector_of(bearing_tenths)] == 0;
  return static_cast<uint8_t>(sectors_covered() + adds);
}

void CalibrationSession::add(int16_t s1, int16_t s2, uint16_t bearing_tenths) {
  if (state_ != State::kCollecting || n_ >= kMaxSamples) return;
  Shared::Level& l = shared_.level;
  Extremes& e = l.e;
  // Sensor 2 where sensor 1 peaks: sensor 1 is flat at its peak (a count
  // spans +/-2.5 deg at 1000 counts), so average sensor 2 over every sample
  // that ties the peak, which centres it on the peak.
  if (s1 > e.max1) { e.max1 = s1; e.s2_sum_at_max1 = 0; e.ties_at_max1 = 0; }
  if (s1 == e.max1 && e.ties_at_max1 < 0xFFFF) { e.s2_sum_at_max1 += s2; ++e.ties_at_max1; }
  if (s1 < e.min1) { e.min1 = s1; e.s2_sum_at_min1 = 0; e.ties_at_min1 = 0; }
  if (s1 == e.min1 && e.ties_at_min1 < 0xFFFF) { e.s2_sum_at_min1 += s2; ++e.ties_at_min1; }
  if (s2 > e.max2) e.max2 = s2;
  if (s2 < e.min2) e.min2 = s2;

  const bool taken = takes(bearing_tenths, l.u.collect.turn);
  const uint8_t k = sector_of(bearing_tenths);
  uint8_t& n = l.u.collect.n[k];
  if (bearing_tenths < 3600u) l.u.collect.bearing = bearing_tenths;
  if (taken && n < kSectorSamples) {
    add24(l.high[0][k], l.u.collect.low[0][k], s1);
    add24(l.high[1][k], l.u.collect.low[1][k], s2);
    ++n;
  }
  ++n_;
}

// Whether the sectors take a sample at this bearing, and the turn then.
// Each sector's mean is put on the ellipse shrunk by sinc(10 deg)
// (conic_fit.h), which holds for samples spread evenly over the sector:
// one sweep of it at an even rate. A swing past one turn sweeps some
// sectors again in part (400 deg: three of them 1.4 to 2 times), and
// their means leave the ellipse, which skews the fit (the GNSS swing's
// 2.6e-4 in g21/g22, a 0.007 deg rotation, where every sample's least
// squares had 1.3e-4). So the sectors take the first full turn only:
// from the first bearing to 360 deg, which sweeps the first sector too
// once, its two parts at the start and the end. The turn is the sum of
// the bearing's steps, each wrapped to +/-180 deg (a ship turns less
// between two samples), held once it reaches 3600.
bool CalibrationSession::takes(uint16_t bearing_tenths, int16_t& turn) const {
  const auto& c = shared_.level.u.collect;
  turn = c.turn;
  if (turn >= 3600 || turn <= -3600) return false;
  if (bearing_tenths < 3600u && c.bearing < 3600u) {
    int16_t d = static_cast<int16_t>(bearing_tenths - c.bearing);
    if (d > 1800) d = static_cast<int16_t>(d - 3600);
    if (d < -1800) d = static_cast<int16_t>(d + 3600);
    turn = static_cast<int16_t>(turn + d);
  }
  return turn < 3600 && turn > -3600;
}

// Out of line: its four sums stood in each of its callers.
COMPASS_NOINLINE void CalibrationSession::frame(conic::Frame& f) const {
  const Extremes& e = shared_.level.e;
  f = conic::Frame{{int32_t{e.max1} + e.min1, int32_t{e.max2} + e.min2},
                   {int32_t{e.max1} - e.min1, int32_t{e.max2} - e.min2}};
}

void CalibrationSession::to_mean(uint8_t k) {
  // Sector k's sums become its mean in the frame, 2 (mean - centre) /
  // span in Q13: |2 sum - n mid2x| <= n span < 2^24, and the mean lies
  // within its samples' extremes, so within +/-2^13.
  Shared::Level& l = shared_.level;
  conic::Frame f;
  frame(f);
  const int32_t n = l.u.collect.n[k];
  for (uint8_t a = 0; a < 2; ++a) {
    const int32_t sum = int32_t{l.high[a][k]} * 256 + l.u.collect.low[a][k];
    l.high[a][k] = n == 0 ? conic::kNoMean
                          : static_cast<int16_t>(mul_div(2 * sum - n * f.mid2x[a], int32_t{1} << conic::kMeanBits, n * f.span[a]));
  }
}

bool CalibrationSession::paper_conic() {
  const Extremes& e = shared_.level.e;
  // (4a)-(4b): where sensor 1 peaks (alpha = 0 and 180 deg), sensor 2 reads
  // +/- V sin(beta), scaled by (3)'s ratio S = span2 / span1; so
  // sin(beta) = (mean s2 at max1 - mean s2 at min1) / span2, offset-free:
  // the means in sixteenths of a count (the ties are at least 1), their
  // difference at most 16 span2, so sin(beta) in Q20 is within 2^20.
  const int32_t diff_q4 = mul_div(e.s2_sum_at_max1, 16, e.ties_at_max1) - mul_div(e.s2_sum_at_min1, 16, e.ties_at_min1);
  const int32_t s = mul_div(diff_q4, int32_t{1} << 16, int32_t{e.max2} - e.min2);
  if (s > kMaxSinBetaQ20 || s < -kMaxSinBetaQ20) return false;  // cos(beta) < 0.5
  // (2a) as printed gives (max - min) / 2, the amplitude; the offset that
  // (2b) subtracts is the midpoint, (max + min) / 2: the frame's centre, so
  // that in the frame x = cos(alpha) and, by (3) and (4b), y = sin(alpha +
  // beta). (4c), with cos(beta) where the paper prints cos(alpha), is
  // sin(alpha) = (y - x sin b) / cos b; with cos^2 + sin^2 = 1 the model
  // is the conic (x^2 - 2 sin b xy + y^2) / cos^2 b = 1, whose calibration
  // (to_calibration) is the paper's: x, and (y - x sin b) / cos b, scaled
  // to kCalibratedField. cos^2 b >= 1/4: A, C <= 4, |B| < 7.
  const int32_t cos2 = (int32_t{1} << 20) - mul_shift<20>(s, s);
  conic::Gram& g = shared_.level.u.gram;
  g.at(0, conic::kTerms) = g.at(2, conic::kTerms) = mul_div(int32_t{1} << 20, int32_t{1} << 20, cos2);
  g.at(1, conic::kTerms) = mul_div(s, -(int32_t{1} << 21), cos2);  // -2 s, exactly the same product
  g.at(3, conic::kTerms) = g.at(4, conic::kTerms) = 0;
  return true;
}

void CalibrationSession::begin_finish(CalibrationMethod method, int16_t variation_tenths) {
  result_ = CalibrationResult{};
  result_.fitted = kUncalibrated;
  result_.quality.samples = n_;
  result_.quality.sectors_covered = sectors_covered();
  if (state_ != State::kCollecting) {
    result_.verdict = CalibrationVerdict::kNotStarted;
    state_ = State::kIdle;
    return;
  }
  method_ = method;
  variation_tenths_ = variation_tenths;
  stage_ = Stage::kCheck;
  state_ = State::kFinishing;
}

// The deviation fit's first step, or its next, lent what it needs: out of
// line, the loan built once.
COMPASS_NOINLINE bool CalibrationSession::deviation_step(bool first) {
  const DeviationSwing::Lent l{&result_.fitted, &shared_.deviation, &result_.deviation, variation_tenths_};
  if (!first) return deviation_.step(l);
  deviation_.begin_finish(l);
  return false;
}

void CalibrationSession::done(CalibrationVerdict v) {
  result_.verdict = v;
  state_ = State::kIdle;
}

uint8_t CalibrationSession::next_step_weight() const {
  switch (stage_) {  // measured on the AVR at -Os (tools/bench/finish_steps_avr.sh)
    case Stage::kGram: return 7;      // 18 means into the system: 66 000 cycles
    case Stage::kSolve: return 3;     // a column's elimination: up to 21 000
    case Stage::kConic: return 4;     // 33 000
    case Stage::kResidual: return 7;  // 18 means' misfit: 63 000
    case Stage::kDeviation: return deviation_.next_step_weight();
    default: return 1;  // the checks, a sector's mean: 3 500
  }
}

bool CalibrationSession::step() {
  if (state_ != State::kFinishing) return true;
  Shared::Level& l = shared_.level;
  const bool ellipse = method_ == CalibrationMethod::kEllipseFit;
  switch (stage_) {
    case Stage::kCheck: {
      const Extremes& e = l.e;  // the frame's spans
      if (n_ < kMinSamples) {
        done(CalibrationVerdict::kTooFewSamples);
      } else if (result_.quality.sectors_covered < kMinSectors) {
        done(CalibrationVerdict::kPoorCoverage);
      } else if (int32_t{e.max1} - e.min1 < kMinSpan || int32_t{e.max2} - e.min2 < kMinSpan) {
        done(CalibrationVerdict::kNotAnEllipse);
      } else {
        stage_ = Stage::kMeans;
        index_ = 0;
      }
      break;
    }
    case Stage::kMeans:  // a sector a step; the paper's conic after the last
      to_mean(index_);
      if (++index_ < kSectors) break;
      if (ellipse) {
        l.u.gram.clear();  // the sums' low parts and counts are spent
        stage_ = Stage::kGram;
      } else if (paper_conic()) {
        stage_ = Stage::kConic;
      } else {
        done(CalibrationVerdict::kNotAnEllipse);
      }
      break;
    case Stage::kGram:
      for (uint8_t k = 0; k < kSectors; ++k) {
        if (l.high[0][k] != conic::kNoMean) l.u.gram.add(l.high[0][k], l.high[1][k]);
      }
      stage_ = Stage::kSolve;
      index_ = 0;
      break;
    case Stage::kSolve: {  // a column a step, then the back substitution
      const bool ok = index_ < conic::kTerms ? l.u.gram.eliminate(index_) : l.u.gram.back_substitute();
      if (!ok) {
        done(CalibrationVerdict::kNotAnEllipse);
      } else if (++index_ > conic::kTerms) {
        stage_ = Stage::kConic;
      }
      break;
    }
    case Stage::kConic: {  // the calibration, and its gates
      conic::Frame f;
      frame(f);
      if (!conic::to_calibration(l.u.gram, f, ellipse, result_.fitted)) {
        done(CalibrationVerdict::kNotAnEllipse);
      } else if (!sensor_calibration_plausible(result_.fitted)) {
        done(CalibrationVerdict::kImplausible);
      } else {
        stage_ = Stage::kResidual;
      }
      break;
    }
    case Stage::kResidual:
      result_.quality.residual_permille =
          conic::misfit_permille(l.u.gram, l.high, ellipse);
      result_.quality.residual_known = true;
      if (result_.quality.residual_permille > kMaxResidualPermille) {
        done(CalibrationVerdict::kPoorFit);
      } else if (deviation_.fixes() > 0) {
        result_.deviation_fitted = true;
        deviation_step(true);
        stage_ = Stage::kDeviation;
      } else {
        done(CalibrationVerdict::kOk);
      }
      break;
    case Stage::kDeviation:
      if (deviation_step(false)) done(CalibrationVerdict::kOk);
      break;
  }
  return state_ != State::kFinishing;
}

}  // namespace compass
