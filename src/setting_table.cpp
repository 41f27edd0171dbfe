#include "compass/setting_table.h"

#include <stddef.h>

#include "compass/nmea_fields.h"
#include "compass/ship_inputs.h"
#include "compass/words.h"

namespace compass {
namespace {

constexpr uint8_t off(size_t o) { return static_cast<uint8_t>(o); }
static_assert(sizeof(Settings) < 256, "offsets fit a byte");
static_assert(kGetOnly < (1u << 5), "the flags fit their 5 bits");

// Refused while a swing runs: what its samples and its gates depend on
// (MODE, DIP, POTREF, POTGAIN, FILTER); everything else is taken (issue 13).
constexpr uint8_t kCal = kRefusedWhileCalibrating;
constexpr uint8_t kInst = kInstallation;

// name, selector, kind, first field, stride, width, signed, flags, decimals, lo, hi
constexpr SettingRow kRows[] = {
    {word::kMode, Selector::kNone, ValueKind::kMode, off(offsetof(Settings, mode)), 0, 1, false, kCal, 0, 0, 2},
    {word::kPotRef, Selector::kAxisXY, ValueKind::kInteger, off(offsetof(Settings, pitch.level_counts)),
     sizeof(PotAxisCalibration), 2, false, kCal | kInst, 0, 0, 1023},
    {word::kPotGain, Selector::kAxisXY, ValueKind::kInteger,
     off(offsetof(Settings, pitch.gain_counts_per_deg_x10)), sizeof(PotAxisCalibration), 2, true, kCal | kInst,
     0, -kPotGainMax, kPotGainMax},
    {word::kFilter, Selector::kFilter, ValueKind::kInteger, off(offsetof(Settings, pot_filter_shift)), 1, 1,
     false, kCal, 0, 0, 8},
    {word::kDip, Selector::kNone, ValueKind::kInteger, off(offsetof(Settings, dip_cdeg)), 0, 2, true, kCal | kInst,
     2, -kMaxDipCdeg, kMaxDipCdeg},
    {word::kDev, Selector::kIndex36, ValueKind::kInteger, off(offsetof(Settings, deviation_tenths)), 2, 2, true,
     kInst, 1, -kMaxDeviationTenths, kMaxDeviationTenths},
    {word::kAlign, Selector::kNone, ValueKind::kInteger, off(offsetof(Settings, align_tenths)), 0, 2, true, kInst,
     1, -kMaxAlignTenths, kMaxAlignTenths},
    {word::kVar, Selector::kNone, ValueKind::kVariation, off(offsetof(Settings, manual_variation_tenths)), 0, 2,
     true, 0, 1, -kMaxVariationTenths, kMaxVariationTenths},
    {word::kRmcLapse, Selector::kNone, ValueKind::kInteger, off(offsetof(Settings, rmc_lapse_s)), 0, 2, false, 0,
     0, 1, 3600},
    {word::kSent, Selector::kSentence, ValueKind::kInteger, off(offsetof(Settings, sentence_period_ms)), 2, 2, false,
     0, 0, 0, 60000},
    {word::kBaud, Selector::kNone, ValueKind::kBaud, off(offsetof(Settings, baud)), 0, 4, false, kInst, 0, 4800, 38400},
    {word::kArm, Selector::kAxisXYZ, ValueKind::kInteger, off(offsetof(Settings, arm_dm)), 2, 2, true, kInst, 1,
     -kMaxArmDm, kMaxArmDm},
    {word::kPend, Selector::kPendulum, ValueKind::kInteger, off(offsetof(Settings, pend_fn_chz)), 2, 2, false, kInst,
     2, 0, kMaxPendFnChz},
    {word::kSpeed, Selector::kNone, ValueKind::kSpeed, 0, 0, 0, false, kRuntime, 2, 0, ShipSpeed::kMaxKnotsX100},
    {word::kSpeedLapse, Selector::kNone, ValueKind::kInteger, off(offsetof(Settings, speed_lapse_s)), 0, 2, false,
     0, 0, 1, 60},
    {word::kRotDamp, Selector::kNone, ValueKind::kInteger, off(offsetof(Settings, rot_damping_ds)), 0, 2, false,
     0, 1, kMinRotDampingDs, kMaxRotDampingDs},
    {word::kCalData, Selector::kNone, ValueKind::kCalData, off(offsetof(Settings, sensor)), 0,
     sizeof(SensorCalibration), false, kInst, 0, 0, 0},
    {word::kCal, Selector::kNone, ValueKind::kCalStatus, 0, 0, 0, false, kGetOnly, 0, 0, 0},
    {word::kReset, Selector::kNone, ValueKind::kResetCause, 0, 0, 0, false, kGetOnly, 0, 0, 0},
    {word::kVersion, Selector::kNone, ValueKind::kVersion, 0, 0, 0, false, kGetOnly, 0, 0, 0},
    {word::kAlarms, Selector::kNone, ValueKind::kAlarms, 0, 0, 0, false, kGetOnly, 0, 0, 0},
    {word::kAccuracy, Selector::kNone, ValueKind::kAccuracy, 0, 0, 0, false, kGetOnly, 0, 0, 0},
    {word::kAlerts, Selector::kNone, ValueKind::kAlerts, off(offsetof(Settings, alerts)), 0, 1, false, kInst, 0, 0, 1},
    {word::kHbt, Selector::kNone, ValueKind::kInteger, off(offsetof(Settings, hbt_s)), 0, 1, false, kInst, 0, 1, 255},
};
constexpr uint8_t kRowCount = sizeof kRows / sizeof kRows[0];

// read_field and write_field access a 2-byte field as one word: at an odd
// address that is an address error trap on the dsPIC. Every such field, at
// every selection, starts at an even offset of the word-aligned Settings.
constexpr bool word_fields_aligned() {
  for (uint8_t i = 0; i < kRowCount; ++i) {
    if (kRows[i].width == 2 && (kRows[i].offset % 2 != 0 || kRows[i].stride % 2 != 0)) return false;
  }
  return true;
}
// (Where words need no alignment, as on the 8-bit AVR proxy, nothing to check.)
static_assert(alignof(uint16_t) < 2 || (alignof(Settings) >= 2 && word_fields_aligned()),
              "a 2-byte setting at an odd offset: an address trap on the dsPIC");

// SPEED (runtime state) and the GET-only rows change no byte of the
// settings: their offset, stride and width are 0, so a SET's span
// (field_span) is {0, 0}.
constexpr bool no_bytes_of_their_own() {
  for (uint8_t i = 0; i < kRowCount; ++i) {
    const ValueKind k = kRows[i].kind;
    const bool none = k == ValueKind::kSpeed || k == ValueKind::kCalStatus || k == ValueKind::kResetCause ||
                      k == ValueKind::kVersion || k == ValueKind::kAlarms || k == ValueKind::kAccuracy;
    if (none && (kRows[i].offset != 0 || kRows[i].stride != 0 || kRows[i].width != 0)) return false;
  }
  return true;
}
static_assert(no_bytes_of_their_own(), "a row that changes no settings byte spans none");

// Each selector's first word, in Selector's order (none for kNone and
// kIndex36): its words are a run of the table (words.h), X|Y|Z, POT|HDG|
// VPOT|VHDG, HDG|HDM|HDT|THS|ROT|XDR|RAW, FN|ZETA.
constexpr const char* kFirstWord[] = {nullptr, word::kX, word::kX, word::kPot, word::kHdg, word::kFn, nullptr};

const char* first_word(Selector s) {
  const uint8_t i = static_cast<uint8_t>(s);
  return i < sizeof kFirstWord / sizeof kFirstWord[0] ? kFirstWord[i] : nullptr;
}

uint8_t* field_at(Settings& s, const SettingRow& row, uint8_t which) {
  return reinterpret_cast<uint8_t*>(&s) + row.offset + uint16_t{which} * row.stride;
}
const uint8_t* field_at(const Settings& s, const SettingRow& row, uint8_t which) {
  return reinterpret_cast<const uint8_t*>(&s) + row.offset + uint16_t{which} * row.stride;
}

}  // namespace

const SettingRow* find_setting(const char* name, uint8_t length) {
  for (uint8_t i = 0; i < kRowCount; ++i) {
    if (nmea::Field{name, length}.is(kRows[i].name)) return &kRows[i];
  }
  return nullptr;
}

const SettingRow* setting_row(uint8_t i) { return i < kRowCount ? &kRows[i] : nullptr; }

uint8_t selector_size(Selector s) {
  // In Selector's order: none, X|Y, X|Y|Z, the filters, the sentences, FN|ZETA, 0..35.
  static constexpr uint8_t kSizes[] = {1, 2, 3, 4, kSentenceKinds, 2, kDeviationPoints};
  const uint8_t i = static_cast<uint8_t>(s);
  return i < sizeof kSizes ? kSizes[i] : 1;
}

int8_t select(Selector s, const char* which, uint8_t length) {
  if (s == Selector::kIndex36) {
    if (length == 0 || length > 2) return -1;
    uint8_t v = 0;
    for (uint8_t i = 0; i < length; ++i) {
      if (which[i] < '0' || which[i] > '9') return -1;
      v = static_cast<uint8_t>(v * 10u + static_cast<uint8_t>(which[i] - '0'));
    }
    return v < kDeviationPoints ? static_cast<int8_t>(v) : -1;
  }
  const char* first = first_word(s);
  if (first == nullptr) return -1;
  const uint8_t n = selector_size(s);
  const uint8_t i = nmea::Field{which, length}.among(first, n);
  return i < n ? static_cast<int8_t>(i) : int8_t{-1};
}

const char* selector_error(Selector s) {
  switch (s) {
    case Selector::kAxisXY:
    case Selector::kAxisXYZ: return word::kAxis;
    case Selector::kSentence: return word::kSentence;
    case Selector::kIndex36: return word::kIndex;
    default: return word::kWhich;
  }
}

const char* selector_word(Selector s, uint8_t i) {
  const char* first = first_word(s);
  return first != nullptr && i < selector_size(s) ? word::word_after(first, i) : nullptr;
}

int32_t read_field(const Settings& s, const SettingRow& row, uint8_t which) {
  const uint8_t* p = field_at(s, row, which);
  if (row.width == 1) return row.is_signed ? int32_t{static_cast<int8_t>(*p)} : int32_t{*p};
  // Fields are read and written in place, in the platform's byte order.
  const uint16_t v = static_cast<uint16_t>(*reinterpret_cast<const uint16_t*>(p));
  return row.is_signed ? int32_t{static_cast<int16_t>(v)} : int32_t{v};
}

void write_field(Settings& s, const SettingRow& row, uint8_t which, int32_t value) {
  uint8_t* p = field_at(s, row, which);
  if (row.width == 1) {
    *p = static_cast<uint8_t>(value);
  } else {
    *reinterpret_cast<uint16_t*>(p) = static_cast<uint16_t>(value);
  }
}

FieldSpan field_span(const SettingRow& row, uint8_t which) {
  if (row.kind == ValueKind::kVariation) {  // the flag, then the value
    return FieldSpan{off(offsetof(Settings, manual_variation_set)),
                     off(offsetof(Settings, manual_variation_tenths) + sizeof(int16_t) -
                         offsetof(Settings, manual_variation_set))};
  }
  // SPEED's and the GET-only rows' are {0, 0} (no_bytes_of_their_own).
  return FieldSpan{static_cast<uint8_t>(row.offset + which * row.stride), row.width};
}
static_assert(offsetof(Settings, manual_variation_set) < offsetof(Settings, manual_variation_tenths),
              "VAR's flag comes before its value");

void restore_processing_defaults(Settings& s) {
  // Mark the installation rows' bytes, then take every other byte (the
  // processing rows and what no row names) from the factory settings: in
  // place, so that no second Settings goes on the stack.
  uint8_t keep[(sizeof(Settings) + 7) / 8] = {};
  for (uint8_t i = 0; i < kRowCount; ++i) {
    const SettingRow& row = kRows[i];
    if ((row.flags & kInstallation) == 0) continue;
    const uint8_t n = selector_size(row.selector);
    for (uint8_t k = 0; k < n; ++k) {
      const uint16_t at = static_cast<uint16_t>(row.offset + uint16_t{k} * row.stride);
      for (uint8_t b = 0; b < row.width; ++b) {
        const uint16_t byte = static_cast<uint16_t>(at + b);
        keep[byte / 8] = static_cast<uint8_t>(keep[byte / 8] | (1u << (byte % 8)));
      }
    }
  }
  const uint8_t* from = reinterpret_cast<const uint8_t*>(&kDefaultSettings);
  uint8_t* to = reinterpret_cast<uint8_t*>(&s);
  for (uint16_t byte = 0; byte < sizeof(Settings); ++byte) {
    if ((keep[byte / 8] & (1u << (byte % 8))) == 0) to[byte] = from[byte];
  }
}

namespace {

// The row of each SettingsError, in its order; kNoRow for none.
constexpr uint8_t kNoRow = 0xFF;
constexpr uint8_t kRowOf[] = {
    kNoRow,  // kNone
    0,       // kMode: MODE
    1, 2,    // kPitchLevel, kPitchGain: POTREF, POTGAIN
    1, 2,    // kRollLevel, kRollGain
    3, 3,    // kPotFilter, kHeadingFilter: FILTER
    kNoRow,  // kControlPeriod
    9,       // kHdgPeriod: SENT
    3, 3,    // kVectorPotFilter, kVectorHeadingFilter
    4,       // kDip: DIP
    16,      // kSensorCalibration: CALDATA
    9,       // kSentencePeriod
    5,       // kDeviation: DEV
    7,       // kVariation: VAR
    8,       // kRmcLapse: RMCLAPSE
    10,      // kBaud: BAUD
    9,       // kBandwidth
    11,      // kArm: ARM
    12,      // kPendulum: PEND
    6,       // kAlign: ALIGN
    15,      // kRotDamping: ROTDAMP
    14,      // kSpeedLapse: SPEEDLAPSE
    9,       // kSlots
    22,      // kAlerts: ALERTS
    23,      // kHbt: HBT
};

}  // namespace

SettingsError range_error(const Settings& s) {
  for (uint8_t i = 0; i < kRowCount; ++i) {
    const SettingRow& row = kRows[i];
    if (row.kind != ValueKind::kInteger && row.kind != ValueKind::kVariation) continue;
    for (uint8_t k = 0; k < selector_size(row.selector); ++k) {
      const int32_t v = read_field(s, row, k);
      if (v >= row.lo && v <= row.hi) continue;
      // The first error that names this row.
      uint8_t e = 1;
      while (kRowOf[e] != i) ++e;  // every such row has one (static_assert below)
      return static_cast<SettingsError>(e);
    }
  }
  return SettingsError::kNone;
}

constexpr bool every_ranged_row_named() {
  for (uint8_t i = 0; i < kRowCount; ++i) {
    if (kRows[i].kind != ValueKind::kInteger && kRows[i].kind != ValueKind::kVariation) continue;
    bool named = false;
    for (uint8_t e = 1; e < sizeof kRowOf; ++e) named = named || kRowOf[e] == i;
    if (!named) return false;
  }
  return true;
}
static_assert(every_ranged_row_named(), "range_error names every row it checks");

const char* refused_setting_name(SettingsError e) {
  const uint8_t i = static_cast<uint8_t>(e);
  const uint8_t row = i < sizeof kRowOf ? kRowOf[i] : kNoRow;
  return row < kRowCount ? kRows[row].name : word::kSettings;
}

const SettingRow* setting_rows(uint8_t& count) {
  count = kRowCount;
  return kRows;
}

}  // namespace compass
