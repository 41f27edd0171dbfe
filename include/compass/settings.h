// Every setting of the device, with the defaults it leaves the factory with.
// SettingsStore (persistence.h) keeps this struct in the data EEPROM; the
// command table (setting_table.h) reads and writes it field by field.
//
// Installation settings describe how the unit is fitted and corrected and
// survive DEFAULTS; processing settings (mode, filters, sentences, damping,
// the variation by hand and the lapses) are what DEFAULTS restores.
// DEFAULTS,ALL restores everything. The table marks which is which.
#pragma once

#include <stddef.h>
#include <stdint.h>

#include "compass/corrections.h"
#include "compass/pendulum.h"
#include "compass/vector_heading.h"

namespace compass {

enum class HeadingMode : uint8_t {
  kRaw = 0,    // the module's own bearing, filtered, no tilt correction
  kPaper = 1,  // Park & Lee equations (5): bearing minus pitch
  kVector = 2,  // calibrated sensor vector, tilt compensated (Cho & Park)
};

// The seven sentences' periods, in the order HDG, HDM, HDT, THS, ROT, XDR
// (Outputs' kinds, HDG and the slots' five) and RAW (the firmware's own,
// in its cycle's frame like HDG).
constexpr uint8_t kSentenceKinds = 7;
constexpr uint8_t kSlotKinds = 6;   // HDG and the five that go out in slots
enum SentencePeriod : uint8_t { kHdgPeriod, kHdmPeriod, kHdtPeriod, kThsPeriod, kRotPeriod, kXdrPeriod, kRawPeriod };

// The alerts' language (ALERTS): IEC 61162-1's ALR and ACK, or Bridge Alert
// Management's ALF, ALC, ARC, HBT and ACN (docs/alerts.md).
enum class AlertLanguage : uint8_t { kAlr = 0, kBam = 1 };

struct Settings {
  // ---- Installation
  SensorCalibration sensor;                    // CALDATA, from a calibration swing
  int16_t align_tenths;                        // ALIGN: sensor to lubber line, easterly +
  int16_t deviation_tenths[kDeviationPoints];  // DEV: the card, easterly +
  PotAxisCalibration pitch;                    // POTREF/POTGAIN X: bow up positive
  PotAxisCalibration roll;                     // POTREF/POTGAIN Y: starboard down positive
  int16_t dip_cdeg;                            // DIP
  int16_t arm_dm[3];        // ARM X forward, Y starboard, Z height above the roll axis
  uint16_t pend_fn_chz;     // PEND FN, hundredths of a Hz; 0: the tilt sensor has no lag
  uint16_t pend_zeta_pct;   // PEND ZETA, hundredths
  uint16_t spare;           // as SensorCalibration's: baud on a 4-byte boundary everywhere
  uint32_t baud;            // 4800 (IEC 61162-1) or 38400 (-2)
  // ---- Processing
  HeadingMode mode;
  uint8_t pot_filter_shift;      // paper and raw modes
  uint8_t heading_filter_shift;
  uint8_t vector_pot_filter_shift;  // vector mode
  uint8_t vector_heading_shift;     // HeadingTracker: a = 2^-k
  // Installation, in a byte the word-aligned layout had spare: HBT, BAM's
  // heartbeat interval, seconds (1..255).
  uint8_t hbt_s;
  uint16_t control_period_ms;    // how often the chain runs
  // Sentence periods, ms, multiples of the control period; 0: not sent.
  // By SentencePeriod: HDG ... XDR, and RAW ($PKMZD, what each cycle
  // consumed, for a recording).
  uint16_t sentence_period_ms[kSentenceKinds];
  uint16_t rot_damping_ds;          // ROTDAMP, tenths of a second
  bool manual_variation_set;
  AlertLanguage alerts;             // ALERTS, installation: in the byte before the next word
  int16_t manual_variation_tenths;  // VAR by hand, easterly +
  uint16_t rmc_lapse_s;             // an RMC's variation holds this long
  uint16_t speed_lapse_s;           // a received speed holds this long
};
// No padding on a 4-byte-aligned host either: one layout of the saved copy.
static_assert(sizeof(SensorCalibration) % 4 == 0 && offsetof(Settings, baud) % 4 == 0 && sizeof(Settings) % 4 == 0,
              "the settings' layout has no padding on any platform");

// ALR is repeated this often while an alarm is active, and sent at once
// when one changes; the bandwidth check counts four active alarms.
constexpr uint16_t kAlarmRepeatMs = 30000;
constexpr uint8_t kAlarmCount = 5;
// BAM (docs/alerts.md): ALC, the list of the alerts not normal, every 30 s;
// the warnings (the first kWarningCount alarms; the rest are cautions)
// repeated every 60 s while unacknowledged.
constexpr uint16_t kAlcPeriodMs = 30000;
constexpr uint16_t kWarningRepeatMs = 60000;
constexpr uint8_t kWarningCount = 2;

// Ranges the settings are held to (validate below, and the command table).
constexpr int16_t kMaxArmDm = 500;           // 50.0 m
constexpr uint16_t kMinPendFnChz = 20;       // 0.20 Hz ...
constexpr uint16_t kMaxPendFnChz = 500;      // ... 5.00 Hz: the loop runs at 50 Hz
constexpr uint16_t kMinPendZetaPct = 5;
constexpr uint16_t kMaxPendZetaPct = 200;
constexpr int16_t kMaxAlignTenths = 1800;
// The control period: 5 ms is the fastest an I2C read and a sentence fit
// in. 50 ms, the slowest, keeps the watchdog fed (it is cleared only in a
// pass that ran a cycle: boards hold its period to several of these) and
// the pendulum model's prewarp below 45 deg (sea_compensation.cpp).
constexpr uint16_t kMinControlPeriodMs = 5;
constexpr uint16_t kMaxControlPeriodMs = 50;
constexpr uint16_t kMinRotDampingDs = 1;     // 0.1 s ...
constexpr uint16_t kMaxRotDampingDs = 600;   // ... 60 s

// The factory settings. Shift 5 keeps 0.13 of white noise: the pot's 5-9
// counts peak to peak fall to under 2, as the paper's Fig. 9 shows, and the
// bearing's 0.5 deg jitter to under 0.1 deg (Fig. 8); both paper-mode
// filters share one strength so that the tilt subtracted is as old as the
// tilt error it removes. Vector mode: no pot filter beyond the ADC's 16x
// oversampling (every 10 ms of tilt lag costs about 0.1 deg of heading in
// a seaway), and the heading tracker at shift 3 (heading_tracker.h).
//
// Sentences at 4800 baud: HDG at 10 Hz, THS and HDT at 1 Hz, ROT at 0.5 Hz:
// at their longest 374 bytes a second with the alarms, inside the 384 that
// leaves 20 % of the line free. XDR is off (README says what to slow to
// make room for it).
//
// The pendulum's defaults, 1.50 Hz and 0.40, stand until the ALPS
// pendulum's own are measured (README, "Commissioning").

constexpr Settings make_default_settings() {
  Settings s{};
  s.sensor = make_uncalibrated();
  s.align_tenths = 0;
  for (uint8_t i = 0; i < kDeviationPoints; ++i) s.deviation_tenths[i] = 0;
  s.pitch = kPaperPotCalibration;
  s.roll = kPaperPotCalibration;
  s.dip_cdeg = kDefaultDipCdeg;
  s.arm_dm[0] = s.arm_dm[1] = s.arm_dm[2] = 0;
  s.pend_fn_chz = 150;
  s.pend_zeta_pct = 40;
  s.baud = 4800;
  s.mode = HeadingMode::kVector;
  s.pot_filter_shift = 5;
  s.heading_filter_shift = 5;
  s.vector_pot_filter_shift = 0;
  s.vector_heading_shift = 3;
  s.hbt_s = 60;
  s.control_period_ms = 20;
  s.sentence_period_ms[kHdgPeriod] = 100;
  s.sentence_period_ms[kHdmPeriod] = 0;
  s.sentence_period_ms[kHdtPeriod] = 1000;
  s.sentence_period_ms[kThsPeriod] = 1000;
  s.sentence_period_ms[kRotPeriod] = 2000;
  s.sentence_period_ms[kXdrPeriod] = 0;
  s.sentence_period_ms[kRawPeriod] = 0;
  s.rot_damping_ds = 10;
  s.manual_variation_set = false;
  s.alerts = AlertLanguage::kAlr;
  s.manual_variation_tenths = 0;
  s.rmc_lapse_s = 600;
  s.speed_lapse_s = 5;
  return s;
}

// The factory default is vector mode: the evaluation (README) shows it
// beating paper mode on every scenario. It needs a calibration swing; until
// one is done it assumes the unit is level for the field's strength.
// Defined once (settings.cpp): a constexpr variable here would put a copy
// in the flash of every file that uses it.
extern const Settings kDefaultSettings;

// Park & Lee's own configuration: paper mode with its filters.
constexpr Settings make_paper_settings() {
  Settings s = make_default_settings();
  s.mode = HeadingMode::kPaper;
  return s;
}
constexpr Settings kPaperSettings = make_paper_settings();

enum class SettingsError : uint8_t {
  kNone = 0,
  kMode,
  kPitchLevel,
  kPitchGain,
  kRollLevel,
  kRollGain,
  kPotFilter,
  kHeadingFilter,
  kControlPeriod,
  kHdgPeriod,
  kVectorPotFilter,
  kVectorHeadingFilter,
  kDip,
  kSensorCalibration,
  kSentencePeriod,
  kDeviation,
  kVariation,
  kRmcLapse,
  kBaud,
  kBandwidth,  // the sentences chosen need more than 80 % of the line
  kArm,
  kPendulum,
  kAlign,
  kRotDamping,
  kSpeedLapse,
  kSlots,  // the sentences besides HDG are due more often than their cycles come (Outputs)
  kAlerts,
  kHbt,
};

// Bytes a second the sentence set needs at its longest, alarms included.
uint32_t sentence_bytes_per_second(const Settings& s);

// The sentences besides HDG go out one a slot (Outputs). At 4800 baud a
// line carries 48 bytes in HDG's 100 ms, HDG and one more: the slot is one
// cycle in each HDG period. At 38400 a cycle carries 77 bytes, HDG and the
// longest other together: every cycle is a slot. sentences_fit() holds the
// sentences due to the slots there are.
constexpr bool slots_every_cycle(uint32_t baud) { return baud >= 38400; }

// The first field that is out of range, or kNone.
SettingsError validate(const Settings& s);
// Whether the sentence set fits a line at `baud` (validate() asks it of
// BAUD; a line still open at another speed, until the next start, is asked
// too): kBandwidth, kSlots or kNone.
SettingsError sentences_fit(const Settings& s, uint32_t baud);

}  // namespace compass
