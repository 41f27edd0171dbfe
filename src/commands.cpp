#include "compass/commands.h"

#include "compass/alarms.h"
#include "compass/fixed_point.h"
#include "compass/nmea_fields.h"
#include "compass/persistence.h"
#include "compass/setting_table.h"
#include "compass/version.h"
#include "compass/words.h"

namespace compass {
namespace {

using nmea::Field;
using nmea::parse_fixed;
using nmea::Sentence;

void reply_start(nmea::SentenceBuilder& r) { r.start(word::kPkmzr, word::kPkmzr + 2); }

// MODE's words, a run from RAW in HeadingMode's order (validate holds the mode to it).
static_assert(uint8_t(HeadingMode::kRaw) == 0 && uint8_t(HeadingMode::kVector) == 2, "RAW, PAPER, VECTOR");
const char* mode_name(HeadingMode m) { return word::word_after(word::kRaw, static_cast<uint8_t>(m)); }
// ALERTS' words, ALR then BAM, in AlertLanguage's order (validate holds it to them).
static_assert(uint8_t(word::Id::kBam) == uint8_t(word::Id::kAlr) + 1 && uint8_t(AlertLanguage::kBam) == 1,
              "ALR, BAM");


const char* variation_source(Variation::Source s) {
  return s == Variation::Source::kRmc ? word::kRmc : (s == Variation::Source::kHand ? word::kHand : word::kNone);
}

// The sources' words, a run from NONE in ShipSpeed::Source's order.
static_assert(uint8_t(ShipSpeed::Source::kNone) == 0 && uint8_t(ShipSpeed::Source::kHand) == 4,
              "NONE, VHW, RMC, VTG, HAND");
const char* speed_source(ShipSpeed::Source s) { return word::word_after(word::kNone, static_cast<uint8_t>(s)); }

// Why, for the error reply: the line or the slots cannot carry the
// sentences, or a value is out of its range.
const char* settings_reason(SettingsError e) {
  return e == SettingsError::kBandwidth ? word::kBandwidth : (e == SettingsError::kSlots ? word::kSlots : word::kRange);
}

// A command answered OK restarts the window: out of line, for its two callers.
COMPASS_NOINLINE void restart_window(CommandContext& c) { c.protection.restart(c.now_ms); }

// ---- GET

// `stored`: VAR as the settings hold it (GET,ALL), not the value in use.
void get_value(const SettingRow& row, uint8_t which, const CommandContext& c, bool stored,
               nmea::SentenceBuilder& r) {
  const Settings& s = c.settings;
  switch (row.kind) {
    case ValueKind::kInteger:
      r.fixed_field(read_field(s, row, which), row.decimals);
      return;
    case ValueKind::kMode:
      r.text_field(mode_name(s.mode));
      return;
    case ValueKind::kAlerts:
      r.text_field(word::word_after(word::kAlr, static_cast<uint8_t>(s.alerts)));
      return;
    case ValueKind::kVariation: {
      const Variation::Value v =
          stored ? Variation::Value{s.manual_variation_set, false, s.manual_variation_tenths,
                                    s.manual_variation_set ? Variation::Source::kHand : Variation::Source::kNone}
                 : c.variation.in_use(c.now_ms, s);
      r.fixed_or_null_field(v.valid, v.tenths, 1);
      r.text_field(variation_source(v.source));
      return;
    }
    case ValueKind::kBaud:
      r.fixed_field(static_cast<int32_t>(s.baud), 0);
      return;
    case ValueKind::kSpeed: {
      const ShipSpeed::Value v = c.speed.in_use(c.now_ms, s);
      r.fixed_or_null_field(v.valid, ShipSpeed::cm_s_to_tenths_knot(v.cm_s), 1);
      r.text_field(speed_source(v.source));
      return;
    }
    case ValueKind::kCalData:
      if (s.sensor.field == 0) {
        r.text_field(word::kNone);
        return;
      }
      r.fixed_field(s.sensor.offset1, 0);
      r.fixed_field(s.sensor.offset2, 0);
      r.fixed_field(s.sensor.g11_q16, 0);
      r.fixed_field(s.sensor.g21_q16, 0);
      r.fixed_field(s.sensor.g22_q16, 0);
      return;
    case ValueKind::kCalStatus:
      r.text_field(c.calibrating ? word::kRunning : (s.sensor.field != 0 ? word::kCalibrated : word::kNone));
      return;
    case ValueKind::kResetCause:
      r.text_field(reset_name(c.reset_cause));
      if (port::is_trap(c.reset_cause)) r.text_field(trap_name(c.reset_cause));
      return;
    case ValueKind::kVersion:
      r.text_field(kFirmwareVersion);
      r.digits_field(kSettingsLayoutVersion, 1);
      return;
    case ValueKind::kAlarms: {
      if (c.active_alarms == 0) r.text_field(word::kNone);
      uint8_t active = c.active_alarms;  // bit 0: Alarm i's, shifted down as i goes up
      for (uint8_t i = 0; i < kAlarmCount; ++i, active = static_cast<uint8_t>(active >> 1)) {
        if (active & 1u) r.digits_field(alarm_number(static_cast<Alarm>(i)), 3);
      }
      return;
    }
    case ValueKind::kAccuracy:
      // The largest error's figure, then the fast part's: k_max = 1 makes
      // them one (docs/accuracy.md §4). Null while there is no estimate.
      for (uint8_t k = 0; k < 2; ++k) r.fixed_or_null_field(c.accuracy_tenths != 0, c.accuracy_tenths, 1);
      return;
  }
}

// CALDATA's five numbers, checked as a whole, written in place (handle_set
// puts the bytes back if refused). Out of line, so that its values are not
// on the stack under every other SET.
COMPASS_NOINLINE bool set_calibration(const SettingRow& row, const Sentence& in, uint8_t first, Settings& copy,
                                      nmea::SentenceBuilder& r) {
  SensorCalibration& cal = copy.sensor;
  bool offsets_fit = true;
  for (uint8_t k = 0; k < 5; ++k) {
    int32_t x = 0;
    if (!parse_fixed(in, static_cast<uint8_t>(first + k), 0, x)) {
      error_reply(r, word::kValue, word::kRange);
      return false;
    }
    if (k < 2) {
      offsets_fit = offsets_fit && static_cast<int16_t>(x) == x;  // -32768..32767
      (k == 0 ? cal.offset1 : cal.offset2) = static_cast<int16_t>(x);
    } else {
      (k == 2 ? cal.g11_q16 : (k == 3 ? cal.g21_q16 : cal.g22_q16)) = x;
    }
  }
  cal.field = static_cast<uint16_t>(kCalibratedField);
  if (!offsets_fit || !sensor_calibration_plausible(cal)) {
    error_reply(r, row.name, word::kImplausible);
    return false;
  }
  return true;
}

// ---- SET: the value, parsed into a copy of the settings. Refused after
// an error reply.

// The value of a row, its fields checked; for CALDATA only the checks, and
// then kCalData: its five numbers are the caller's to parse
// (set_calibration), beside this frame, not beneath it, on the firmware's
// deepest stack path.
enum class SetOutcome : uint8_t { kRefused, kSet, kCalData };
COMPASS_NOINLINE SetOutcome set_value(const SettingRow& row, uint8_t which, const Sentence& in, uint8_t first,
                                      CommandContext& c, Settings& copy, nmea::SentenceBuilder& r) {
  const Field value = in.field(static_cast<uint8_t>(first & (nmea::kMaxFields - 1u)));  // first: 3 or 4
  const uint8_t values = static_cast<uint8_t>(in.count - first);
  const uint8_t wanted = row.kind == ValueKind::kCalData ? 5 : 1;
  // FIELDS
  if (values > wanted || in.too_many) {
    error_reply(r, word::kFields, word::kTooMany);
    return SetOutcome::kRefused;
  }
  if (values < wanted) {
    error_reply(r, word::kValue, word::kMissing);
    return SetOutcome::kRefused;
  }
  // VALUE
  for (uint8_t k = first; k < in.count; ++k) {  // count: kMaxFields at most
    if (in.length[k] == 0) {
      error_reply(r, word::kValue, word::kEmpty);
      return SetOutcome::kRefused;
    }
  }
  // A number, at the row's decimals; MODE's and ALERTS' word as its index
  // among the row's words (none of them: one past, out of the row's range).
  int32_t v = 0;
  bool number = parse_fixed(value, row.decimals, v);
  switch (row.kind) {
    case ValueKind::kMode:    // RAW, PAPER, VECTOR: 0..2
    case ValueKind::kAlerts:  // ALR, BAM: 0..1
      v = value.among(row.kind == ValueKind::kMode ? word::kRaw : word::kAlr, static_cast<uint8_t>(row.hi + 1u));
      number = true;
      break;
    case ValueKind::kVariation:
      if (value.is(word::kNone)) {
        copy.manual_variation_set = false;
        return SetOutcome::kSet;
      }
      break;
    case ValueKind::kSpeed:
      // Runtime: applied here, since nothing in the settings can refuse it.
      if (value.is(word::kAuto)) {
        c.speed.automatic();
        return SetOutcome::kSet;
      }
      break;
    case ValueKind::kCalData:
      return SetOutcome::kCalData;
    default:
      break;
  }
  if (!number) {
    error_reply(r, word::kValue, word::kRange);  // a value that does not parse
    return SetOutcome::kRefused;
  }
  // Within the row's range; BAUD's (4800..38400) only at its ends: there
  // v fits 16 bits, so its low half is v.
  if (v < row.lo || v > row.hi ||
      (row.kind == ValueKind::kBaud && static_cast<uint16_t>(v) != row.hi &&
       static_cast<uint16_t>(v) != static_cast<uint16_t>(row.lo))) {
    error_reply(r, row.name, word::kRange);
    return SetOutcome::kRefused;
  }
  switch (row.kind) {
    case ValueKind::kBaud:
      copy.baud = static_cast<uint32_t>(v);
      break;
    case ValueKind::kSpeed:
      c.speed.by_hand(static_cast<uint16_t>(v));
      break;
    case ValueKind::kVariation:
      copy.manual_variation_set = true;  // and the value's field:
      // fall through
    default:  // an integer, MODE's or ALERTS' byte
      write_field(copy, row, which, v);
      break;
  }
  return SetOutcome::kSet;
}

// ---- Dispatch

// NAME/WHICH for GET and SET: the row and the field it selects; false
// after an error reply.
bool find(const Sentence& in, const SettingRow*& row, uint8_t& which, uint8_t& next,
          nmea::SentenceBuilder& r) {
  which = 0;  // set first: the callers need not
  next = 3;
  if (in.empty(2)) {
    error_reply(r, word::kName, word::kMissing);
    return false;
  }
  row = find_setting(in.field(2).p, in.field(2).n);
  if (row == nullptr) {
    error_reply(r, word::kName, word::kUnknown);
    return false;
  }
  if (row->selector == Selector::kNone) return true;
  if (in.count < 4) {
    error_reply(r, word::kWhich, word::kMissing);
    return false;
  }
  const int8_t k = select(row->selector, in.field(3).p, in.field(3).n);
  if (k < 0) {
    error_reply(r, selector_error(row->selector), word::kUnknown);
    return false;
  }
  which = static_cast<uint8_t>(k);
  next = 4;
  return true;
}

// GET's answer for (row, which): the name, the selector's word (an index
// in `index_digits` digits, as it was asked: 5 or 05), the value.
void get_reply(const SettingRow& row, uint8_t which, uint8_t index_digits, const CommandContext& c, bool stored,
               nmea::SentenceBuilder& r) {
  reply_start(r);
  r.text_field(row.name);
  if (row.selector == Selector::kIndex36) {
    r.digits_field(which, index_digits);
  } else if (row.selector != Selector::kNone) {
    r.text_field(selector_word(row.selector, which));
  }
  get_value(row, which, c, stored, r);
  r.finish();
}

COMPASS_NOINLINE CommandAction handle_get(const Sentence& in, CommandContext& c, nmea::SentenceBuilder& r) {
  const SettingRow* row = nullptr;
  uint8_t which, next = 3;  // which: find's; next: GET,ALL's too
  const bool all = in.is(2, word::kAll);
  if (!all && !find(in, row, which, next, r)) return CommandAction::kNone;
  if (in.count > next || in.too_many) {
    error_reply(r, word::kFields, word::kTooMany);
    return CommandAction::kNone;
  }
  if (all) return CommandAction::kGetAll;
  // A selector's word is the one asked (select matched it whole).
  get_reply(*row, which, in.length[3], c, false, r);
  return CommandAction::kNone;
}

// LOCKED, then CALIBRATING (for what a calibration refuses): false after
// an error reply naming `what`.
bool allowed(CommandContext& c, const char* what, bool refused_while_calibrating,
             nmea::SentenceBuilder& r) {
  if (!c.protection.unlocked(c.now_ms)) {
    error_reply(r, what, word::kLocked);
    return false;
  }
  if (refused_while_calibrating && c.calibrating) {
    error_reply(r, what, word::kCalibrating);
    return false;
  }
  return true;
}

COMPASS_NOINLINE CommandAction handle_set(const Sentence& in, CommandContext& c, nmea::SentenceBuilder& r) {
  const SettingRow* row = nullptr;
  uint8_t which, next;  // find's
  if (!find(in, row, which, next, r)) return CommandAction::kNone;
  if (row->flags & kGetOnly) {
    error_reply(r, row->name, word::kReadOnly);
    return CommandAction::kNone;
  }
  if (!allowed(c, row->name, (row->flags & kRefusedWhileCalibrating) != 0, r)) {
    return CommandAction::kNone;
  }
  // Changed in place, the bytes it may change kept to put back if refused.
  const FieldSpan span = field_span(*row, which);
  uint8_t kept[kMaxSpan];
  uint8_t* bytes = reinterpret_cast<uint8_t*>(&c.settings) + span.offset;
  for (uint8_t k = 0; k < span.size; ++k) kept[k] = bytes[k];
  const SetOutcome set = set_value(*row, which, in, next, c, c.settings, r);
  bool ok = set == SetOutcome::kSet || (set == SetOutcome::kCalData && set_calibration(*row, in, next, c.settings, r));
  if (ok) {
    // The sentences must fit the line now as well as after the next start.
    SettingsError e = validate(c.settings);
    if (e == SettingsError::kNone && c.line_baud != c.settings.baud) e = sentences_fit(c.settings, c.line_baud);
    if (e != SettingsError::kNone) {
      error_reply(r, refused_setting_name(e), settings_reason(e));
      ok = false;
    }
  }
  if (!ok) {
    for (uint8_t k = 0; k < span.size; ++k) bytes[k] = kept[k];
    return CommandAction::kNone;
  }
  restart_window(c);
  ok_reply(r, row->name);
  return (row->flags & kRuntime) ? CommandAction::kNone : CommandAction::kSettingsChanged;
}

// The commands, in the order of their run of words from GET (words.h).
enum Command : uint8_t { kGetCommand, kSetCommand, kUnlockCommand, kLockCommand, kCalCommand, kSaveCommand,
                         kDefaultsCommand, kRebootCommand, kCommandCount };

// CAL, SAVE, DEFAULTS, REBOOT (`command`): the word after the command (or
// none), then LOCKED, CALIBRATING and FIELDS.
COMPASS_NOINLINE CommandAction handle_protected(const Sentence& in, uint8_t command, CommandContext& c,
                                                nmea::SentenceBuilder& r) {
  const char* what = word::word_after(word::kGet, command);
  const bool has_sub = in.count > 2;
  CommandAction action = CommandAction::kReboot;
  bool calibration_refuses = true;
  uint8_t fields = 2;
  switch (command) {
    case kCalCommand: {
      fields = 3;
      if (in.empty(2)) {  // none, or an empty one
        error_reply(r, word::kCal, word::kMissing);
        return CommandAction::kNone;
      }
      // START, ABORT, FINISH: their actions in that order.
      const uint8_t step = in.among(2, word::kStart, 3);
      bool known = step < 3;
      action = static_cast<CommandAction>(static_cast<uint8_t>(CommandAction::kCalibrationStart) + step);
      calibration_refuses = step == 0;
      if (step == 2 && in.count > 3) {
        fields = 4;
        if (in.is(3, word::kPaper)) {
          action = CommandAction::kCalibrationFinishPaper;
        } else if (!in.is(3, word::kFit)) {
          known = false;
        }
      }
      if (!known) {
        error_reply(r, word::kCal, word::kUnknown);
        return CommandAction::kNone;
      }
      break;
    }
    case kSaveCommand:
      action = CommandAction::kSave;
      break;
    case kDefaultsCommand:
      action = CommandAction::kDefaults;
      if (has_sub) {
        fields = 3;
        if (!in.is(2, word::kAll)) {
          error_reply(r, word::kDefaults, word::kUnknown);
          return CommandAction::kNone;
        }
        action = CommandAction::kDefaultsAll;
      }
      break;
    default:  // REBOOT
      calibration_refuses = false;
      break;
  }
  if (!allowed(c, what, calibration_refuses, r)) return CommandAction::kNone;
  if (in.count > fields || in.too_many) {
    error_reply(r, word::kFields, word::kTooMany);
    return CommandAction::kNone;
  }
  restart_window(c);
  return action;
}

}  // namespace

void ok_reply(nmea::SentenceBuilder& r, const char* what) {
  reply_start(r);
  r.text_field(word::kOk);
  r.text_field(what);
  r.finish();
}

void error_reply(nmea::SentenceBuilder& r, const char* field, const char* reason) {
  reply_start(r);
  r.text_field(word::kErr);
  r.text_field(field);
  r.text_field(reason);
  r.finish();
}

namespace {

// $PKMZR,CAL,<what>,<sectors>: both calibration replies' start.
COMPASS_NOINLINE void calibration_reply_start(nmea::SentenceBuilder& r, const char* what, uint8_t sectors) {
  reply_start(r);
  r.text_field(word::kCal);
  r.text_field(what);
  r.fixed_field(sectors, 0);
}

}  // namespace

void calibration_reply(nmea::SentenceBuilder& r, CalibrationVerdict verdict, uint8_t sectors,
                       bool residual_known, uint16_t residual_permille) {
  calibration_reply_start(r, verdict_name(verdict), sectors);
  r.fixed_or_null_field(residual_known, residual_permille, 0);
  r.finish();
}

void calibration_progress_reply(nmea::SentenceBuilder& r, uint8_t sectors, int32_t rate_tenths_per_s,
                                const char* hint) {
  calibration_reply_start(r, word::kProgress, sectors);
  r.fixed_field(rate_tenths_per_s, 1);
  r.text_field(hint);
  r.finish();
}

bool all_reply(nmea::SentenceBuilder& r, uint8_t line, const CommandContext& c) {
  const SettingRow* row = nullptr;
  for (uint8_t i = 0; (row = setting_row(i)) != nullptr; ++i) {
    if (row->flags & (kGetOnly | kRuntime)) continue;
    const uint8_t n = selector_size(row->selector);
    if (line < n) break;
    line = static_cast<uint8_t>(line - n);
  }
  if (row == nullptr) {
    ok_reply(r, word::kAll);
    return false;
  }
  get_reply(*row, line, 1, c, true, r);
  return true;
}

// The causes' words, a run from POR in ResetCause's order (a trap's kind
// from OTHER, kTrap's).
static_assert(uint8_t(port::ResetCause::kPowerOn) == 0 && uint8_t(port::ResetCause::kTrapMath) == 10,
              "POR, BOR, IOPUW, SWR, MCLR, WDT, OTHER, OSC, ADDRESS, STACK, MATH");
const char* reset_name(port::ResetCause c) { return port::is_trap(c) ? word::kTrap : trap_name(c); }
const char* trap_name(port::ResetCause c) { return word::word_after(word::kPor, static_cast<uint8_t>(c)); }

CommandAction handle_line(const char* line, uint8_t length, CommandContext& c,
                          nmea::SentenceBuilder& reply) {
  reply.clear();  // no reply unless one is built
  Sentence in;
  const nmea::Framing framing = nmea::split(line, length, in);
  if (framing == nmea::Framing::kNotASentence) return CommandAction::kNone;
  // Ours when it starts $PKMZC (split saw 6 characters or more): only ours
  // are answered, the rest read or ignored.
  bool ours = in.line[0] == '$';
  for (uint8_t i = 0; i < 5; ++i) ours = ours && in.line[1 + i] == word::kPkmzc[i];
  if (framing != nmea::Framing::kOk) {
    if (ours) {
      error_reply(reply, word::kChecksum,
                  framing == nmea::Framing::kChecksumMissing
                      ? word::kMissing
                      : (framing == nmea::Framing::kChecksumMalformed ? word::kMalformed : word::kMismatch));
    }
    return CommandAction::kNone;
  }
  // Field 0 starts at line[1], whose 5 characters `ours` matched: it is
  // PKMZC when it has 5 characters.
  if (!ours || in.length[0] != 5) {
    read_ship_sentence(in, c.line_start_ms, c.variation, c.speed, c.utc, c.ship);
    return c.ship.fix || c.ship.acknowledged != 0 || c.ship.alert_command != 0 ? CommandAction::kShipSentence
                                                  : CommandAction::kNone;
  }
  // COMMAND
  if (in.empty(1)) {
    error_reply(reply, word::kCommand, word::kMissing);
    return CommandAction::kNone;
  }
  const uint8_t command = in.among(1, word::kGet, kCommandCount);
  switch (command) {
    case kGetCommand:
      return handle_get(in, c, reply);
    case kSetCommand:
      return handle_set(in, c, reply);
    case kUnlockCommand:
    case kLockCommand:
      if (in.count > 2 || in.too_many) {
        error_reply(reply, word::kFields, word::kTooMany);
      } else if (command == kUnlockCommand) {
        c.protection.unlock(c.now_ms);
        ok_reply(reply, word::kUnlock);
      } else {
        c.protection.lock();
        ok_reply(reply, word::kLock);
      }
      return CommandAction::kNone;
    case kCommandCount:
      break;
    default:
      return handle_protected(in, command, c, reply);
  }
  error_reply(reply, word::kCommand, word::kUnknown);
  return CommandAction::kNone;
}

}  // namespace compass
