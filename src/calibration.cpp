#include "compass/calibration.h"

#include "compass/fixed_point.h"
#include "compass/trig.h"

namespace compass {

constexpr SensorCalibration kUncalibrated = make_uncalibrated();
namespace {

using conic::kSampleLimit;

// sin(60 deg) in Q30: a skew beyond 60 deg is no pair of crossed sensors,
// and cos(beta) would vanish from the paper's equation (4c).
constexpr int64_t kMaxSinBetaQ30 = 929887697;
// Spans under 16 counts are noise, not a field.
constexpr int32_t kMinSpan = 16;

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
  // Field by field: assigning a fresh session would build a large
  // temporary on the stack.
  n_ = 0;
  shift_ = 0;
  for (uint8_t k = 0; k < conic::kSums; ++k) fit_.sums[k] = 0;
  Shared::Collect& c = shared_.collect;
  for (uint8_t s = 0; s < kSectors; ++s) {
    c.sector_u[s] = 0;
    c.sector_v[s] = 0;
    c.sector_n[s] = 0;
  }
  deviation_.start();
  state_ = State::kCollecting;
}

uint8_t CalibrationSession::sectors_covered() const {
  uint8_t covered = 0;
  for (uint8_t s = 0; s < kSectors; ++s) covered = static_cast<uint8_t>(covered + (shared_.collect.sector_n[s] != 0));
  return covered;
}

uint8_t CalibrationSession::sectors_covered_with(uint16_t bearing_tenths) const {
  const uint16_t sector = bearing_tenths < 3600u ? bearing_tenths / 200u : 0u;
  const bool adds = state_ == State::kCollecting && n_ < kMaxSamples && shared_.collect.sector_n[sector] == 0;
  return static_cast<uint8_t>(sectors_covered() + adds);
}

void CalibrationSession::rescale() {
  ++shift_;
  for (uint8_t k = 0; k < conic::kSums; ++k) {
    fit_.sums[k] = round_shift64(fit_.sums[k], static_cast<uint8_t>(conic::degree_a(k) + conic::degree_b(k)));
  }
  Shared::Collect& c = shared_.collect;
  for (uint8_t s = 0; s < kSectors; ++s) {
    c.sector_u[s] = static_cast<int16_t>(round_shift(c.sector_u[s], 1));
    c.sector_v[s] = static_cast<int16_t>(round_shift(c.sector_v[s], 1));
  }
}

void CalibrationSession::to_samples(int16_t s1, int16_t s2, int32_t& u, int32_t& v) {
  const int32_t du = int32_t{s1} - first1_, dv = int32_t{s2} - first2_;
  u = round_shift(du, shift_);
  v = round_shift(dv, shift_);
  while (u >= kSampleLimit || u <= -kSampleLimit || v >= kSampleLimit || v <= -kSampleLimit) {
    rescale();
    u = round_shift(du, shift_);
    v = round_shift(dv, shift_);
  }
}

void CalibrationSession::add(int16_t s1, int16_t s2, uint16_t bearing_tenths) {
  if (state_ != State::kCollecting || n_ >= kMaxSamples) return;
  Shared::Collect& c = shared_.collect;
  if (n_ == 0) {
    first1_ = c.min1 = c.max1 = s1;
    first2_ = c.min2 = c.max2 = s2;
    c.s2_sum_at_max1 = c.s2_sum_at_min1 = 0;
    c.ties_at_max1 = c.ties_at_min1 = 0;
  }
  // Sensor 2 where sensor 1 peaks: sensor 1 is flat at its peak (a count
  // spans +/-2.5 deg at 1000 counts), so average sensor 2 over every sample
  // that ties the peak, which centres it on the peak.
  if (s1 > c.max1) { c.max1 = s1; c.s2_sum_at_max1 = 0; c.ties_at_max1 = 0; }
  if (s1 == c.max1 && c.ties_at_max1 < 0xFFFF) { c.s2_sum_at_max1 += s2; ++c.ties_at_max1; }
  if (s1 < c.min1) { c.min1 = s1; c.s2_sum_at_min1 = 0; c.ties_at_min1 = 0; }
  if (s1 == c.min1 && c.ties_at_min1 < 0xFFFF) { c.s2_sum_at_min1 += s2; ++c.ties_at_min1; }
  if (s2 > c.max2) c.max2 = s2;
  if (s2 < c.min2) c.min2 = s2;

  int32_t u = 0, v = 0;
  to_samples(s1, s2, u, v);
  conic::add_sample(fit_.sums, u, v);
  const uint16_t sector = bearing_tenths < 3600u ? bearing_tenths / 200u : 0u;
  if (c.sector_n[sector] < kSectorSamples) {
    c.sector_u[sector] = static_cast<int16_t>(c.sector_u[sector] + u);
    c.sector_v[sector] = static_cast<int16_t>(c.sector_v[sector] + v);
    ++c.sector_n[sector];
  }
  ++n_;
}

SensorCalibration CalibrationSession::fit_paper() const {
  SensorCalibration c = kUncalibrated;
  const Shared::Collect& e = shared_.collect;
  const int32_t span1 = int32_t{e.max1} - e.min1, span2 = int32_t{e.max2} - e.min2;
  if (span1 < kMinSpan || span2 < kMinSpan) return c;
  // (2a) as printed gives (max - min) / 2, the amplitude; the offset that
  // (2b) subtracts is the midpoint, (max + min) / 2.
  c.offset1 = static_cast<int16_t>((int32_t{e.max1} + e.min1) / 2);
  c.offset2 = static_cast<int16_t>((int32_t{e.max2} + e.min2) / 2);
  // (4a)-(4b): where sensor 1 peaks (alpha = 0 and 180 deg), sensor 2 reads
  // +/- V sin(beta), scaled by (3)'s ratio S = span2 / span1; so
  // sin(beta) = (mean s2 at max1 - mean s2 at min1) / span2, offset-free,
  // in Q30. The sums are below 2^31 and the ties at least 1: below 2^61.
  const int64_t diff_q30 = div_round64(int64_t{e.s2_sum_at_max1} * (int64_t{1} << 30), e.ties_at_max1) -
                           div_round64(int64_t{e.s2_sum_at_min1} * (int64_t{1} << 30), e.ties_at_min1);
  const int64_t sin_b = div_round64(diff_q30, span2);
  if (sin_b > kMaxSinBetaQ30 || sin_b < -kMaxSinBetaQ30) return c;  // cos(beta) < 0.5
  const int32_t sin32 = static_cast<int32_t>(sin_b);
  const int32_t cos_b = static_cast<int32_t>(isqrt64(static_cast<uint64_t>((int64_t{1} << 60) - mul_wide(sin32, sin32))));
  // (4c), with cos(beta) where the paper prints cos(alpha): from (4b),
  // V sin(alpha) = V_y / cos(beta) - V_x tan(beta). Scaled so the level
  // radius becomes kCalibratedField:
  //   x = K/R1 (s1 - o1),  y = K/R1 (y' / cos b - x' tan b),  y' = (s2 - o2) / S.
  // With spans of 16 or more and cos(beta) >= 0.5 every quotient below is
  // under 2^31.
  const int64_t k_q16 = int64_t{kCalibratedField} << 16;
  c.g11_q16 = static_cast<int32_t>(div_round64(2 * k_q16, span1));
  c.g21_q16 = static_cast<int32_t>(-div_round64(mul_wide(c.g11_q16, sin32), cos_b));
  c.g22_q16 = static_cast<int32_t>(div_round64(2 * k_q16 * (int64_t{1} << 30), mul_wide(static_cast<int32_t>(span2), cos_b)));
  c.field = kCalibratedField;
  return c;
}

int64_t CalibrationSession::sector_misfit(uint8_t s, const SensorCalibration& cal) const {
  const Shared::Collect& c = shared_.collect;
  if (c.sector_n[s] == 0) return -1;
  const Vec2 v = apply_calibration_to_mean(cal, c.sector_u[s], c.sector_v[s], c.sector_n[s], first1_, first2_, shift_);
  // The mean of points spread evenly over a 20-degree arc lies inside the
  // circle, at sin(10 deg) / (10 deg in radians) = 0.994931 of its radius;
  // undo that, 65536 / 0.994931 = 65870. A plausible calibration keeps |v|
  // below 2^24.
  const uint32_t radius = isqrt64(static_cast<uint64_t>(mul_wide(v.x, v.x) + mul_wide(v.y, v.y)));
  const int32_t rho = static_cast<int32_t>(round_shift64(mul_wide(65870, static_cast<int32_t>(radius)), 16));
  const int32_t dev_permille = mul_div(rho - kCalibratedField, 1000, kCalibratedField);
  return mul_wide(dev_permille, dev_permille);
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

// Out of line: built for each of the deviation fit's steps.
COMPASS_NOINLINE DeviationSwing::Lent CalibrationSession::lent() {
  return DeviationSwing::Lent{&result_.fitted,    &fit_.system,      &shared_.deviation, &result_.deviation,
                              variation_tenths_, solve_k_, solve_i_};
}

void CalibrationSession::done(CalibrationVerdict v) {
  result_.verdict = v;
  state_ = State::kIdle;
}

uint8_t CalibrationSession::next_step_weight() const {
  switch (stage_) {
    case Stage::kNormal: return 4;       // the five rows: 37 000 cycles
    case Stage::kConic: return 4;        // 32 000
    case Stage::kShift: return 2;        // 20 moves of a sum
    case Stage::kSolve: return 2;        // a pivot or an elimination: up to 12 000
    case Stage::kPaper: return 2;
    case Stage::kDeviation: return deviation_.next_step_weight();
    default: return 1;                   // the checks, the gates, a sector's misfit
  }
}

bool CalibrationSession::step() {
  if (state_ != State::kFinishing) return true;
  Shared::Collect& e = shared_.collect;
  switch (stage_) {
    case Stage::kCheck:
      if (n_ < kMinSamples) {
        done(CalibrationVerdict::kTooFewSamples);
      } else if (result_.quality.sectors_covered < kMinSectors) {
        done(CalibrationVerdict::kPoorCoverage);
      } else if (method_ == CalibrationMethod::kPaperMinMax) {
        stage_ = Stage::kPaper;
      } else {
        // Origin at the paper's centre estimate: the fit is then well
        // conditioned. The extremes lie within the samples, so |c| < 2^11.
        e.c1 = round_shift((int32_t{e.max1} + e.min1) / 2 - first1_, shift_);
        e.c2 = round_shift((int32_t{e.max2} + e.min2) / 2 - first2_, shift_);
        stage_ = Stage::kShift;
        index_ = 0;
      }
      break;
    case Stage::kPaper: {
      const SensorCalibration cal = fit_paper();
      if (cal.field == 0) {
        done(CalibrationVerdict::kNotAnEllipse);
        break;
      }
      result_.fitted = cal;
      stage_ = Stage::kGates;
      break;
    }
    case Stage::kShift:  // along u, then along v
      conic::shift_sums(fit_.sums, index_ != 0, index_ != 0 ? e.c2 : e.c1);
      if (++index_ == 2) stage_ = Stage::kNormal;
      break;
    case Stage::kNormal:  // the sums are spent: the system takes their place
      conic::normal_equations(fit_.sums, fit_.system);
      stage_ = Stage::kSolve;
      solve_k_ = solve_i_ = 0;
      break;
    case Stage::kSolve:
      switch (fit_.system.step(solve_k_, solve_i_)) {
        case LinearSystem5::Progress::kBusy: break;
        case LinearSystem5::Progress::kSolved: stage_ = Stage::kConic; break;
        case LinearSystem5::Progress::kFailed: done(CalibrationVerdict::kNotAnEllipse); break;
      }
      break;
    case Stage::kConic: {
      int64_t p[5];
      for (uint8_t i = 0; i < 5; ++i) p[i] = fit_.system.x(i);
      SensorCalibration cal = kUncalibrated;
      if (!conic::to_calibration(p, e.c1, e.c2, first1_, first2_, shift_, cal)) {
        done(CalibrationVerdict::kNotAnEllipse);
        break;
      }
      result_.fitted = cal;
      stage_ = Stage::kGates;
      break;
    }
    case Stage::kGates:
      // The gates first: the residual applies the calibration, whose
      // products the gates bound.
      if (!sensor_calibration_plausible(result_.fitted)) {
        done(CalibrationVerdict::kImplausible);
        break;
      }
      stage_ = Stage::kResidual;
      index_ = 0;
      e.misfit_sum = 0;
      e.misfit_sectors = 0;
      break;
    case Stage::kResidual: {  // a sector a step
      const int64_t m = sector_misfit(index_, result_.fitted);
      if (m >= 0) {
        e.misfit_sum += m;
        ++e.misfit_sectors;
      }
      if (++index_ < kSectors) break;
      const uint32_t rms = isqrt64(static_cast<uint64_t>(div_round64(e.misfit_sum, e.misfit_sectors)));
      result_.quality.residual_permille = static_cast<uint16_t>(rms > 0xFFFE ? 0xFFFE : rms);
      result_.quality.residual_known = true;
      if (result_.quality.residual_permille > kMaxResidualPermille) {
        done(CalibrationVerdict::kPoorFit);
      } else if (deviation_.fixes() > 0) {
        result_.deviation_fitted = true;
        deviation_.begin_finish(lent());
        stage_ = Stage::kDeviation;
      } else {
        done(CalibrationVerdict::kOk);
      }
      break;
    }
    case Stage::kDeviation:
      if (deviation_.step(lent())) done(CalibrationVerdict::kOk);
      break;
  }
  return state_ != State::kFinishing;
}

}  // namespace compass
