// The table of settings behind GET, SET and DEFAULTS: one row a setting.
// Adding a setting is one row here (and its field in Settings).
//
// A row names a setting, says how its <which> selects a field (X|Y, HDG|
// ..., 0..35), where the first field lies in Settings and how far apart
// the selected fields are, how the value is written (an integer with a
// fixed number of decimals, or one of a few special kinds), its range, and
// its flags: refused while a calibration runs, part of the installation
// (DEFAULTS keeps it), or runtime state that is not saved.
#pragma once

#include <stddef.h>
#include <stdint.h>

#include "compass/settings.h"

namespace compass {

enum class Selector : uint8_t {
  kNone,
  kAxisXY,    // X | Y
  kAxisXYZ,   // X | Y | Z
  kFilter,    // POT | HDG | VPOT | VHDG
  kSentence,  // HDG | HDM | HDT | THS | ROT | XDR | RAW
  kPendulum,  // FN | ZETA
  kIndex36,   // 0 .. 35
};

enum class ValueKind : uint8_t {
  kInteger,      // a field of `width` bytes, scaled by 10^decimals
  kMode,         // RAW | PAPER | VECTOR
  kVariation,    // degrees, or NONE; GET tells the value in use and its source
  kBaud,         // 4800 | 38400
  kSpeed,        // knots, or AUTO; runtime; GET tells the speed in use and its source
  kCalData,      // five values: offsets and Q16 gains, checked whole
  kCalStatus,    // GET only
  kResetCause,   // GET only
  kVersion,      // GET only: the firmware's version and the settings' layout
  kAlarms,       // GET only: the active alarms' numbers, or NONE
  kAccuracy,     // GET only: the accuracy estimate's largest and fast figures, tenths, or null
  kAlerts,       // ALR | BAM
};

enum SettingFlags : uint8_t {
  kRefusedWhileCalibrating = 1u << 0,
  kInstallation = 1u << 1,
  kRuntime = 1u << 2,
  kGetOnly = 1u << 3,
};

struct SettingRow {
  const char* name;
  Selector selector;
  ValueKind kind;
  uint8_t offset;   // of the first selected field in Settings
  uint8_t stride;   // bytes from one selected field to the next
  uint8_t width;    // kInteger: 1 or 2 bytes
  // One byte for the three (a sign, 0..2 decimals, SettingFlags): 12 bytes
  // a row, not 14, is 24 words of the dsPIC's flash.
  uint8_t is_signed : 1;
  uint8_t flags : 5;
  uint8_t decimals : 2;  // the top bits: read with one shift
  // The value's range, scaled: every range fits these (-8000 .. 60000),
  // 4 bytes a row, not 8.
  int16_t lo;
  uint16_t hi;
};

// The row for a name, or nullptr.
const SettingRow* find_setting(const char* name, uint8_t length);
// The i-th row, in the table's order, or nullptr past the last.
const SettingRow* setting_row(uint8_t i);
// The selector's field number for a <which> word (-1: not one of them),
// and how many fields a selector has.
int8_t select(Selector s, const char* which, uint8_t length);
uint8_t selector_size(Selector s);
// The word an unknown <which> is reported as: AXIS, WHICH, SENTENCE, INDEX.
const char* selector_error(Selector s);
// The selector's word for field `i`, for GET's echo (nullptr for indexes).
const char* selector_word(Selector s, uint8_t i);

// An integer field of the settings, read and written through its row.
int32_t read_field(const Settings& s, const SettingRow& row, uint8_t which);
void write_field(Settings& s, const SettingRow& row, uint8_t which, int32_t value);

// The bytes of the settings a SET of (row, which) may change: a SET keeps
// them, changes the settings in place, validates them whole, and puts them
// back if refused (no copy of the whole settings on the stack).
struct FieldSpan {
  uint8_t offset;
  uint8_t size;
};
constexpr uint8_t kMaxSpan = sizeof(SensorCalibration);  // the widest row (tested)
FieldSpan field_span(const SettingRow& row, uint8_t which);

// The name of the row whose field validate() refused (SETTINGS for one no
// row names), for the error reply.
const char* refused_setting_name(SettingsError e);
// The first field, in the table's order, outside the range its row's SET
// holds a value to (lo..hi), as the first SettingsError naming that row;
// kNone when every one is inside (validate asks it first).
SettingsError range_error(const Settings& s);

// DEFAULTS: the factory settings, keeping the installation rows of `s`.
void restore_processing_defaults(Settings& s);

// Every row, for tests and DEFAULTS.
const SettingRow* setting_rows(uint8_t& count);

}  // namespace compass
