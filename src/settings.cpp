#include "compass/settings.h"

#include "compass/fixed_point.h"
#include "compass/lowpass.h"
#include "compass/sentences.h"
#include "compass/setting_table.h"

namespace compass {
namespace {

// Its largest magnitude is the table's range (range_error).
bool gain_ok(const PotAxisCalibration& c) {
  const int16_t g = c.gain_counts_per_deg_x10;
  return g >= kPotGainMin || g <= -kPotGainMin;
}

bool period_ok(uint16_t period, uint16_t control) {
  return period == 0 || (period >= control && period % control == 0);  // at most 60 s: the table
}

// Bytes a second of one sentence of `length` every `period` ms, x1000.
// Out of line: nine calls, each a 32-bit product and division inline.
COMPASS_NOINLINE uint32_t rate_x1000(uint8_t length, uint16_t period) {
  return period == 0 ? 0 : uint32_t{length} * 1000000u / period;
}

// The alerts' periodic bytes a second, x1000 (as rate_x1000 gives them):
// ALR's five every 30 s; BAM's ALC and two warnings' repetitions, HBT apart.
constexpr uint32_t kAlrX1000 = kAlarmCount * (uint32_t{kMaxAlrLength} * 1000000u / kAlarmRepeatMs);
constexpr uint32_t kBamX1000 = uint32_t{kMaxAlcLength} * 1000000u / kAlcPeriodMs +
                               kWarningCount * (uint32_t{kMaxAlfLength} * 1000000u / kWarningRepeatMs);

// HBT's `length` bytes every HBT seconds, x1000, rounded up (HBT is held to 1..255).
uint32_t hbt_x1000(uint8_t length, const Settings& s) {
  const uint16_t t = s.hbt_s != 0 ? s.hbt_s : 1;
  return (uint32_t{length} * 1000u + t - 1u) / t;
}

}  // namespace

constexpr Settings kDefaultSettings = make_default_settings();

SettingsError validate(const Settings& s) {
  if (s.mode != HeadingMode::kRaw && s.mode != HeadingMode::kPaper &&
      s.mode != HeadingMode::kVector) {
    return SettingsError::kMode;
  }
  // The ranges SET holds each value to (the command table), then what
  // they do not say: a gain's least magnitude, the shift of the heading
  // tracker, FN's gap, ZETA's range, the periods' multiples.
  const SettingsError range = range_error(s);
  if (range != SettingsError::kNone) return range;
  if (!gain_ok(s.pitch)) return SettingsError::kPitchGain;
  if (!gain_ok(s.roll)) return SettingsError::kRollGain;
  if (s.control_period_ms < kMinControlPeriodMs || s.control_period_ms > kMaxControlPeriodMs) {
    return SettingsError::kControlPeriod;
  }
  if (s.sentence_period_ms[kHdgPeriod] < s.control_period_ms || s.sentence_period_ms[kHdgPeriod] > 10000 ||
      s.sentence_period_ms[kHdgPeriod] % s.control_period_ms != 0) {
    return SettingsError::kHdgPeriod;
  }
  if (s.vector_heading_shift < 1 || s.vector_heading_shift > 6) {
    return SettingsError::kVectorHeadingFilter;
  }
  // A calibration either is the identity of an uncalibrated unit or is one
  // the calibration's plausibility gates accept (calibration.h).
  if (!sensor_calibration_plausible(s.sensor)) return SettingsError::kSensorCalibration;
  for (uint8_t i = 1; i < kSentenceKinds; ++i) {
    if (!period_ok(s.sentence_period_ms[i], s.control_period_ms)) return SettingsError::kSentencePeriod;
  }
  if ((s.pend_fn_chz != 0 && s.pend_fn_chz < kMinPendFnChz) ||
      s.pend_zeta_pct < kMinPendZetaPct || s.pend_zeta_pct > kMaxPendZetaPct) {
    return SettingsError::kPendulum;
  }
  if (s.baud != 4800 && s.baud != 38400) return SettingsError::kBaud;
  if (s.alerts != AlertLanguage::kAlr && s.alerts != AlertLanguage::kBam) return SettingsError::kAlerts;
  return sentences_fit(s, s.baud);
}

SettingsError sentences_fit(const Settings& s, uint32_t baud) {
  // 8N1: ten bits a byte; keep 20 % of the line free.
  if (sentence_bytes_per_second(s) * 10u > baud * 8u / 10u) return SettingsError::kBandwidth;
  // Each sentence besides HDG (and RAW, in its cycle's frame) needs a slot (slots_every_cycle): per
  // second, no more of them due than slots come, or one would wait and be
  // merged with its next, going out slower than set.
  uint32_t due_x1000 = 0;
  for (uint8_t i = 1; i < kSlotKinds; ++i) due_x1000 += rate_x1000(1, s.sentence_period_ms[i]);
  // BAM: ALC's two sentences every 30 s, HBT's one (docs/alerts.md §5).
  if (s.alerts == AlertLanguage::kBam) due_x1000 += 2u * 1000000u / kAlcPeriodMs + hbt_x1000(1, s);
  if (due_x1000 > rate_x1000(1, slots_every_cycle(baud) ? s.control_period_ms : s.sentence_period_ms[kHdgPeriod])) {
    return SettingsError::kSlots;
  }
  return SettingsError::kNone;
}

uint32_t sentence_bytes_per_second(const Settings& s) {
  static constexpr uint8_t kLengths[kSentenceKinds] = {kMaxHdgLength, kMaxHdmLength, kMaxHdtLength,
                                                       kMaxThsLength, kMaxRotLength, kMaxXdrLength,
                                                       kMaxRawLength};
  // The alerts' periodic sentences at their longest: ALR's 30 s repeat of
  // every alarm, or BAM's ALC and HBT and the warnings' 60 s repetition.
  uint32_t x1000 = s.alerts == AlertLanguage::kBam ? kBamX1000 + hbt_x1000(kMaxHbtLength, s) : kAlrX1000;
  for (uint8_t i = 0; i < kSentenceKinds; ++i) x1000 += rate_x1000(kLengths[i], s.sentence_period_ms[i]);
  return (x1000 + 999u) / 1000u;
}

}  // namespace compass
