#include "compass/settings.h"

#include "compass/fixed_point.h"
#include "compass/lowpass.h"
#include "compass/sentences.h"

namespace compass {
namespace {

bool level_ok(const PotAxisCalibration& c) { return c.level_counts <= kAdcFullScale; }
bool gain_ok(const PotAxisCalibration& c) {
  const int16_t g = c.gain_counts_per_deg_x10;
  const int16_t magnitude = static_cast<int16_t>(g < 0 ? -g : g);
  return magnitude >= kPotGainMin && magnitude <= kPotGainMax;
}

bool period_ok(uint16_t period, uint16_t control) {
  return period == 0 || (period >= control && period <= 60000 && period % control == 0);
}

// Bytes a second of one sentence of `length` every `period` ms, x1000.
// Out of line: nine calls, each a 32-bit product and division inline.
COMPASS_NOINLINE uint32_t rate_x1000(uint8_t length, uint16_t period) {
  return period == 0 ? 0 : uint32_t{length} * 1000000u / period;
}

}  // namespace

constexpr Settings kDefaultSettings = make_default_settings();

SettingsError validate(const Settings& s) {
  if (s.mode != HeadingMode::kRaw && s.mode != HeadingMode::kPaper &&
      s.mode != HeadingMode::kVector) {
    return SettingsError::kMode;
  }
  if (!level_ok(s.pitch)) return SettingsError::kPitchLevel;
  if (!gain_ok(s.pitch)) return SettingsError::kPitchGain;
  if (!level_ok(s.roll)) return SettingsError::kRollLevel;
  if (!gain_ok(s.roll)) return SettingsError::kRollGain;
  if (s.pot_filter_shift > kLowPassMaxShift) return SettingsError::kPotFilter;
  if (s.heading_filter_shift > kLowPassMaxShift) return SettingsError::kHeadingFilter;
  // 5 ms is the fastest an I2C read and a sentence fit in; 1 s the slowest
  // that still keeps the heading fresh.
  if (s.control_period_ms < 5 || s.control_period_ms > 1000) return SettingsError::kControlPeriod;
  if (s.hdg_period_ms < s.control_period_ms || s.hdg_period_ms > 10000 ||
      s.hdg_period_ms % s.control_period_ms != 0) {
    return SettingsError::kHdgPeriod;
  }
  if (s.vector_pot_filter_shift > kLowPassMaxShift) return SettingsError::kVectorPotFilter;
  if (s.vector_heading_shift < 1 || s.vector_heading_shift > 6) {
    return SettingsError::kVectorHeadingFilter;
  }
  if (s.dip_cdeg < -kMaxDipCdeg || s.dip_cdeg > kMaxDipCdeg) return SettingsError::kDip;
  // A calibration either is the identity of an uncalibrated unit or is one
  // the calibration's plausibility gates accept (calibration.h).
  if (!sensor_calibration_plausible(s.sensor)) return SettingsError::kSensorCalibration;
  for (uint8_t i = 1; i < kSentenceKinds; ++i) {
    if (!period_ok(sentence_periods(s)[i], s.control_period_ms)) return SettingsError::kSentencePeriod;
  }
  for (uint8_t i = 0; i < kDeviationPoints; ++i) {
    if (s.deviation_tenths[i] < -kMaxDeviationTenths || s.deviation_tenths[i] > kMaxDeviationTenths) {
      return SettingsError::kDeviation;
    }
  }
  if (s.manual_variation_tenths < -kMaxVariationTenths ||
      s.manual_variation_tenths > kMaxVariationTenths) {
    return SettingsError::kVariation;
  }
  if (s.rmc_lapse_s < 1 || s.rmc_lapse_s > 3600) return SettingsError::kRmcLapse;
  for (uint8_t i = 0; i < 3; ++i) {
    if (s.arm_dm[i] < -kMaxArmDm || s.arm_dm[i] > kMaxArmDm) return SettingsError::kArm;
  }
  if ((s.pend_fn_chz != 0 && (s.pend_fn_chz < kMinPendFnChz || s.pend_fn_chz > kMaxPendFnChz)) ||
      s.pend_zeta_pct < kMinPendZetaPct || s.pend_zeta_pct > kMaxPendZetaPct) {
    return SettingsError::kPendulum;
  }
  if (s.align_tenths < -kMaxAlignTenths || s.align_tenths > kMaxAlignTenths) {
    return SettingsError::kAlign;
  }
  if (s.rot_damping_ds < kMinRotDampingDs || s.rot_damping_ds > kMaxRotDampingDs) {
    return SettingsError::kRotDamping;
  }
  if (s.speed_lapse_s < 1 || s.speed_lapse_s > 60) return SettingsError::kSpeedLapse;
  if (s.baud != 4800 && s.baud != 38400) return SettingsError::kBaud;
  return sentences_fit(s, s.baud);
}

SettingsError sentences_fit(const Settings& s, uint32_t baud) {
  // 8N1: ten bits a byte; keep 20 % of the line free.
  if (sentence_bytes_per_second(s) * 10u > baud * 8u / 10u) return SettingsError::kBandwidth;
  // Each sentence besides HDG needs a slot (slots_every_cycle): per
  // second, no more of them due than slots come, or one would wait and be
  // merged with its next, going out slower than set.
  uint32_t due_x1000 = 0;
  for (uint8_t i = 1; i < kSentenceKinds; ++i) due_x1000 += rate_x1000(1, sentence_periods(s)[i]);
  if (due_x1000 > rate_x1000(1, slots_every_cycle(baud) ? s.control_period_ms : s.hdg_period_ms)) {
    return SettingsError::kSlots;
  }
  return SettingsError::kNone;
}

uint32_t sentence_bytes_per_second(const Settings& s) {
  static constexpr uint8_t kLengths[kSentenceKinds] = {kMaxHdgLength, kMaxHdmLength, kMaxHdtLength,
                                                       kMaxThsLength, kMaxRotLength, kMaxXdrLength};
  uint32_t x1000 = kAlarmCount * rate_x1000(kMaxAlrLength, kAlarmRepeatMs);
  for (uint8_t i = 0; i < kSentenceKinds; ++i) x1000 += rate_x1000(kLengths[i], sentence_periods(s)[i]);
  return (x1000 + 999u) / 1000u;
}

}  // namespace compass
