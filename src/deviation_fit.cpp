#include "compass/deviation_fit.h"

#include "compass/angle.h"
#include "compass/fixed_point.h"
#include "compass/trig.h"
#include "compass/vector_heading.h"

namespace compass {
namespace {

constexpr int32_t kMinSpeedCmS = 51;  // 1 kn

int32_t clamp_speed(int32_t v) {
  return clamp32(v, -DeviationSwing::kMaxSpeedCmS, DeviationSwing::kMaxSpeedCmS);
}

}  // namespace

const char* deviation_status_name(DeviationStatus s) {
  switch (s) {
    case DeviationStatus::kOk: return "OK";
    case DeviationStatus::kTurn: return "TURN";
    case DeviationStatus::kSlow: return "SLOW";
    case DeviationStatus::kSpeedVar: return "SPEEDVAR";
    case DeviationStatus::kNoFix: return "NOFIX";
    case DeviationStatus::kLarge: return "LARGE";
    case DeviationStatus::kStorage: return "STORAGE";
  }
  return "?";
}

void DeviationSwing::start() {
  // The records in storage are not cleared: a sector's is read only once
  // this swing has kept a fix in it.
  fixes_ = 0;
  fixed_ = SectorSet{};
  held_ = 0;
  unwritten_ = 0;
  storage_fault_ = false;
}

int8_t DeviationSwing::sector_for_fix(uint16_t bearing_tenths) {
  if (bearing_tenths >= 3600u) return -1;
  const uint8_t k = static_cast<uint8_t>(bearing_tenths / 200u);
  if (held_ == k + 1u) return static_cast<int8_t>(k);
  if (unwritten_ != 0) return -1;
  held_ = static_cast<uint8_t>(k + 1u);
  if (fixed_.has(k)) return static_cast<int8_t>(k | kLoad);
  slot_ = FixRecord{};  // its words in storage are another swing's
  fixed_.add(k);        // the fix that follows is kept: the record is empty
  return static_cast<int8_t>(k);
}

void DeviationSwing::add_fix(int16_t s1, int16_t s2, int32_t vn_cm_s, int32_t ve_cm_s) {
  FixRecord& r = slot_;
  if (r.fixes >= kPerSector) return;
  // 16 fixes of |s| <= 2^15 fit 20 bits; of |v| <= 2000 cm/s, 16 bits.
  r.s1 += s1;
  r.s2 += s2;
  r.vn = static_cast<int16_t>(r.vn + clamp_speed(vn_cm_s));
  r.ve = static_cast<int16_t>(r.ve + clamp_speed(ve_cm_s));
  ++r.fixes;
  unwritten_ = kFixRecordWords;
  ++fixes_;  // at most 16 a sector
}

int8_t DeviationSwing::record_to_load() {
  if (stage_ > 1) return -1;
  if (unwritten_ != 0) return -2;
  held_ = 0;  // the slot is the finish's now; a sector without fixes is not read
  return fixed_.has(index_) ? static_cast<int8_t>(index_) : int8_t{-1};
}

void DeviationSwing::begin_finish(const Lent& l) {
  l.f->sum_n = l.f->sum_e = 0;
  l.f->covered = l.f->paired = 0;
  l.f->missing = -1;
  l.f->speed_sum = 0;
  l.f->speed_lo = 0x7FFF;
  l.f->speed_hi = 0;
  l.f->delta_sum = 0;
  *l.result = DeviationResult{};
  stage_ = 0;
  index_ = 0;
}

bool DeviationSwing::finish_with(const Lent& l, DeviationStatus s) {
  l.result->status = s;
  stage_ = 0xFF;
  return true;
}

void DeviationSwing::add_current(const Lent& l, uint8_t k, const FixRecord& r) {
  if (!has_fixes(k)) {
    l.f->missing = static_cast<int8_t>(k);
    return;
  }
  ++l.f->covered;
  // The current from opposite pairs of sectors only: over a pair, 180 deg
  // apart, the ship's own velocity cancels, so a sector without fixes,
  // taken out with its opposite, leaves no bias (over 17 of 18 the mean
  // would be off by the ship's velocity over 17).
  if (!has_fixes(static_cast<uint8_t>(k < kSectors / 2 ? k + kSectors / 2 : k - kSectors / 2))) return;
  ++l.f->paired;
  l.f->sum_n += div_round(r.vn, r.fixes);
  l.f->sum_e += div_round(r.ve, r.fixes);
}

void DeviationSwing::reduce_sector(const Lent& l, uint8_t k, const FixRecord& r) {
  if (!has_fixes(k)) return;
  const int32_t n = r.fixes;
  // The heading of the sector's mean signals, calibrated, level.
  const Vec2 b = apply_calibration_to_mean(*l.cal, r.s1, r.s2, n);
  const int32_t heading_cdeg = div_round(atan2_mdeg(-b.y, b.x), 10);
  // Through the water: the sum of ground velocities less n currents.
  const int32_t wn = r.vn - n * l.result->current_cm_s[0], we = r.ve - n * l.result->current_cm_s[1];
  const int32_t course_mdeg = atan2_mdeg(we, wn);
  const int32_t reference_cdeg = div_round(course_mdeg, 10) - int32_t{l.variation_tenths} * 10;
  Finish::Sector& s = l.f->sector[k];
  s.heading = static_cast<int16_t>(heading_cdeg);
  s.delta = static_cast<int16_t>(diff_cdeg(reference_cdeg, heading_cdeg));
  l.f->delta_sum += s.delta;
  const int16_t speed = static_cast<int16_t>(
      static_cast<uint32_t>(field_magnitude(wn, we)) / static_cast<uint32_t>(n));  // its bits: the root's
  l.f->speed_sum += speed;
  l.f->speed_lo = speed < l.f->speed_lo ? speed : l.f->speed_lo;
  l.f->speed_hi = speed > l.f->speed_hi ? speed : l.f->speed_hi;
}

bool DeviationSwing::check_speed(const Lent& l) {
  const int32_t covered = l.f->covered;
  const int32_t mean = div_round(l.f->speed_sum, covered);  // covered >= kMinSectors
  if (mean < kMinSpeedCmS) return !finish_with(l, DeviationStatus::kSlow);
  if ((int32_t{l.f->speed_hi} - l.f->speed_lo) * 5 > mean) return !finish_with(l, DeviationStatus::kSpeedVar);
  return true;
}

uint8_t DeviationSwing::next_step_weight() const {
  switch (stage_) {
    case 0: return index_ == 0 ? 5 : 0;  // 18 records read, 46 000 cycles: in one pass, as one step
    case 1: return 4;  // a sector: two arctangents, 38 000
    default: return 2;  // a sector of a pass: a sine, 16 000 to 20 000
  }
}

// The fit. With h_k the sectors' headings, N = 18 of them evenly spaced,
// the basis 1, sin h, cos h, sin 2h, cos 2h is orthogonal over them
// (sum phi_i phi_j = N/2 for i = j > 0, N for the constant, else 0), so
// least squares is the discrete Fourier transform: A the mean of delta, and
// each of B..E, 2/N sum delta phi_j. The sectors' headings are the
// calibrated headings of their mean signals, near, not on, the even grid;
// the sums are taken of delta less A, so that the mean does not leak into
// the harmonics through that unevenness.
//
// The model A + B sin h' + ... at a heading (cdeg), h' = heading + A but in
// pass 1 (below), and the basis there in Q12; |c| <= 9000 and |phi| <=
// 2^12 keep the sum below 2^28.
int32_t DeviationSwing::model_at(const Lent& l, int32_t heading_cdeg, int32_t phi[5]) const {
  const int16_t* c = l.result->fit_cdeg;
  const SinCos t = sin_cos_q30((heading_cdeg + (stage_ == 3 ? 0 : c[0])) * 10);
  const int32_t s = round_shift(t.sin_q30, 18), co = round_shift(t.cos_q30, 18);
  phi[0] = int32_t{1} << 12;
  phi[1] = s;
  phi[2] = co;
  phi[3] = round_shift(2 * s * co, 12);
  phi[4] = round_shift(co * co - s * s, 12);
  int32_t sum = 0;
  for (uint8_t j = 0; j < 5; ++j) sum += c[j] * phi[j];
  return round_shift(sum, 12);
}

// A pass (stages 3 to 6) walks the sectors, a step each, taking r = delta -
// model: the Fourier sums of r phi_j (passes 1 and 2) and the residual's
// sum of squares over the sectors with fixes.
//   pass 1, a sector missing: model the mean of the 17, h' = h: the
//           harmonics for its value (fill_missing);
//   pass 2: model A: B..E;
//   pass 3: the five terms: the residual for the pruning rule;
//   pass 4: the terms kept: the rms that DEV reports.
void DeviationSwing::pass_sector(const Lent& l, uint8_t k) {
  Finish& f = *l.f;
  const bool fixed = has_fixes(k);
  if (!fixed && (stage_ != 4 || f.missing < 0)) return;  // the filled sector counts in pass 2 only
  int32_t phi[5];
  const int32_t r = f.sector[k].delta - model_at(l, f.sector[k].heading, phi);
  // In passes 1 and 2 the model is a mean within 9000 cdeg and |delta| <=
  // 18000: |r| <= 27000, and 18 products with phi below 2^31.
  if (stage_ <= 4) {
    for (uint8_t j = 1; j < 5; ++j) f.harmonic[j] += r * phi[j];
  }
  // The residual held to 2^12 cdeg (41 deg, past any card's fit), so that
  // 18 squares fit 32 bits.
  const int32_t held = clamp32(r, -4096, 4096);
  if (fixed) f.rss += static_cast<uint32_t>(held * held);
}

// The missing sector m's value. Least squares over the 17 is the Fourier
// transform of the 18 with m's value y filled by the fit's own value there
// (the fit over 17 then leaves m no residual, so it is also the fit over
// 18). With S_j the sums over the 17 of delta less their mean a, and
// sum_j phi_j(h_m)^2 = sin^2 + cos^2 + sin^2 2h + cos^2 2h = 2, the 18's
// transform at h_m is
//   y - a = (y - a) / 18 + 2 (sum_j S_j phi_j(h_m) + 2 (y - a)) / 18,
//   (y - a) (18 - 1 - 4) / 18 = sum_j c_j phi_j(h_m),  c_j = 2 S_j / 18:
// the harmonics as pass 2 takes them, from the 17, at h_m; so y = a + 18/13
// (model(h_m) - a) = (18 model(h_m) - 5 a) / 13. h_m is midway between its
// neighbours', which have fixes.
void DeviationSwing::fill_missing(const Lent& l) {
  Finish& f = *l.f;
  const uint8_t m = static_cast<uint8_t>(f.missing);
  const int32_t before = f.sector[m == 0 ? kSectors - 1 : m - 1].heading;
  const int32_t after = f.sector[m == kSectors - 1 ? 0 : m + 1].heading;
  const int32_t h = before + diff_cdeg(after, before) / 2;
  int32_t phi[5];
  // |model| < 2^18 (each harmonic held to 16 bits): 18 of it fits.
  const int32_t y = div_round(18 * model_at(l, h, phi) - 5 * int32_t{l.result->fit_cdeg[0]}, 13);
  f.sector[m].heading = static_cast<int16_t>(h);
  f.sector[m].delta = static_cast<int16_t>(clamp32(y, -18000, 18000));  // a delta's range
  f.delta_sum += f.sector[m].delta;
}

bool DeviationSwing::step(const Lent& l) {
  Finish& f = *l.f;
  int16_t* c = l.result->fit_cdeg;
  // A sector a step: its record (stage 0), its reduction (1) or a pass (3
  // to 6); after the last, what the stage ends with.
  if (stage_ == 0) {
    if (storage_fault_) return finish_with(l, DeviationStatus::kStorage);
    add_current(l, index_, slot_);
  } else if (stage_ == 1) {
    reduce_sector(l, index_, slot_);
  } else {
    pass_sector(l, index_);
  }
  if (++index_ < kSectors) return false;
  switch (stage_) {
    case 0:  // coverage, and the current
      if (fixes_ < kSectors) return finish_with(l, DeviationStatus::kNoFix);
      if (f.covered < kMinSectors) return finish_with(l, DeviationStatus::kTurn);
      // Each sector's mean is within kMaxSpeedCmS, and so their mean.
      l.result->current_cm_s[0] = static_cast<int16_t>(div_round(f.sum_n, f.paired));  // 16 or 18 of them
      l.result->current_cm_s[1] = static_cast<int16_t>(div_round(f.sum_e, f.paired));
      stage_ = 1;
      index_ = 0;
      return false;
    case 1:  // heading, course through water, delta: the speed, and A
      if (!check_speed(l)) return true;
      c[0] = static_cast<int16_t>(div_round(f.delta_sum, f.covered));  // the mean: A, or pass 1's model
      break;
    default: {  // a pass
      if (stage_ <= 4) {  // B..E = 2/18 sum r phi_j, phi in Q12
        for (uint8_t j = 1; j < 5; ++j) c[j] = static_cast<int16_t>(clamp32(div_round(f.harmonic[j], int32_t{9} << 12), -32768, 32767));
      }
      if (stage_ == 3) {  // the 17's harmonics fill the missing sector; pass 2 takes them anew
        fill_missing(l);
        for (uint8_t j = 0; j < 5; ++j) c[j] = 0;
        c[0] = static_cast<int16_t>(div_round(f.delta_sum, kSectors));
      } else if (stage_ == 5) {
        // s^2 = RSS / (N - 5) with all five; each of B..E is kept only
        // beyond twice its standard error s sqrt(2 / N) (sectors spread
        // round the circle), i.e. when c^2 N >= 8 s^2. After the ellipse
        // fit a level swing leaves little but A: GNSS noise fitted as B..E
        // would add error at every heading, not remove it.
        // c^2 N < 2^31 for |c| <= 9000; 8 s^2 < 2^31 for the held residual.
        const int32_t s2 = static_cast<int32_t>(f.rss / (f.covered - 5u));  // covered >= kMinSectors
        for (uint8_t j = 1; j < 5; ++j) {
          if (int32_t{c[j]} * c[j] * f.covered < 8 * s2) c[j] = 0;
        }
      } else if (stage_ == 6) {
        c[kDeviationRms] = static_cast<int16_t>(isqrt64(f.rss / f.covered));
        return finish_with(l, DeviationStatus::kOk);
      }
      break;
    }
  }
  // On to the next pass: past a coefficient beyond 90 degrees, none.
  for (uint8_t j = 0; j < 5; ++j) {
    if (c[j] > kMaxCoefficientCdeg || c[j] < -kMaxCoefficientCdeg) return finish_with(l, DeviationStatus::kLarge);
  }
  stage_ = stage_ == 1 ? (f.missing >= 0 ? 3 : 4) : static_cast<uint8_t>(stage_ + 1);
  index_ = 0;
  for (int32_t& h : f.harmonic) h = 0;
  f.rss = 0;
  return false;
}

}  // namespace compass
