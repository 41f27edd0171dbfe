// Every word the firmware writes into its sentences or reads from a line,
// once: one table in flash (words.cpp), each word NUL-terminated. A
// literal in each place that says it would be stored once per source,
// each padded to a word of the dsPIC's PSV; here a word shared by the
// commands, the replies and the settings' table is stored once, a word that
// ends another is that one's tail, and the words of one choice (a
// selector's, the commands, the reset causes) lie in a run, walked by
// index (word_after, nmea::Field::among) instead of through a table of
// pointers.
//
// word::kName is the word's address in the table, a constant: a call that
// passes it costs what a literal's address did.
#pragma once

#include <stdint.h>

namespace compass {
namespace word {

// In the table's order. A run's words must stay together, in the order of
// the enum or the list they stand for (the comments say which).
#define COMPASS_WORDS(X)                                                                                \
  /* The commands (handle_line's order), then CAL's words. */                                           \
  X(kGet, "GET") X(kSet, "SET") X(kUnlock, "UNLOCK") X(kLock, "LOCK") X(kCal, "CAL")                    \
  X(kSave, "SAVE") X(kDefaults, "DEFAULTS") X(kReboot, "REBOOT")                                        \
  X(kStart, "START") X(kAbort, "ABORT") X(kFinish, "FINISH") X(kFit, "FIT")                             \
  /* SENT's selector (SentencePeriod's order), the sentences' formatters; */                            \
  /* then MODE's words (HeadingMode's order), from RAW. */                                              \
  X(kHdg, "HDG") X(kHdm, "HDM") X(kHdt, "HDT") X(kThs, "THS") X(kRot, "ROT") X(kXdr, "XDR")             \
  X(kRaw, "RAW") X(kPaper, "PAPER") X(kVector, "VECTOR")                                                \
  /* FILTER's selector, the axes, PEND's selector. */                                                   \
  X(kPot, "POT") X(kFilterHdg, "HDG") X(kVpot, "VPOT") X(kVhdg, "VHDG")                                 \
  X(kX, "X") X(kY, "Y") X(kZ, "Z") X(kFn, "FN") X(kZeta, "ZETA")                                        \
  /* The speed's sources (ShipSpeed::Source's order; VHW..VTG also formatters). */                      \
  X(kNone, "NONE") X(kVhw, "VHW") X(kRmc, "RMC") X(kVtg, "VTG") X(kHand, "HAND") X(kAck, "ACK")         \
  /* The reset causes (port::ResetCause's order; a trap's kind from OTHER). */                          \
  X(kPor, "POR") X(kBor, "BOR") X(kIopuw, "IOPUW") X(kSwr, "SWR") X(kMclr, "MCLR")                      \
  X(kWdt, "WDT") X(kOther, "OTHER") X(kOsc, "OSC") X(kAddress, "ADDRESS") X(kStack, "STACK")            \
  X(kMath, "MATH")                                                                                      \
  /* ALR's descriptions (Alarm's order). */                                                             \
  X(kSensorLost, "SENSOR LOST") X(kTiltFault, "TILT FAULT") X(kMagDisturbed, "MAG DISTURBED")           \
  X(kNotCalibrated, "NOT CALIBRATED") X(kHdgAccuracy, "HDG ACCURACY")                                  \
  /* Addresses, and the replies' words. */                                                              \
  X(kPkmzr, "PKMZR") X(kPkmzc, "PKMZC") X(kPkmzd, "PKMZD") X(kHc, "HC") X(kAlr, "ALR")                  \
  /* ALERTS' words (AlertLanguage's order, from ALR); BAM's formatters and mnemonic. */             \
  X(kBam, "BAM") X(kAlf, "ALF") X(kAlc, "ALC") X(kArc, "ARC") X(kAcn, "ACN") X(kKmz, "KMZ")          \
  X(kTxt, "TXT") X(kPtch, "PTCH") X(kRoll, "ROLL") X(kOk, "OK") X(kErr, "ERR")                          \
  X(kResetTrap, "RESET TRAP") X(kAll, "ALL") X(kAuto, "AUTO") X(kRunning, "RUNNING")                    \
  X(kProgress, "PROGRESS") X(kTooFast, "TOOFAST") X(kTooSlow, "TOOSLOW") X(kTilted, "TILTED")           \
  /* Errors: the field, then the reason. */                                                             \
  X(kLine, "LINE") X(kChecksum, "CHECKSUM") X(kCommand, "COMMAND") X(kName, "NAME")                     \
  X(kWhich, "WHICH") X(kAxis, "AXIS") X(kSentence, "SENTENCE") X(kIndex, "INDEX")                       \
  X(kFields, "FIELDS") X(kValue, "VALUE") X(kSettings, "SETTINGS") X(kTooLong, "TOOLONG")               \
  X(kMissing, "MISSING") X(kMalformed, "MALFORMED") X(kMismatch, "MISMATCH")                            \
  X(kUnknown, "UNKNOWN") X(kTooMany, "TOOMANY") X(kEmpty, "EMPTY") X(kRange, "RANGE")                   \
  X(kLocked, "LOCKED") X(kCalibrating, "CALIBRATING") X(kReadOnly, "READONLY")                          \
  X(kImplausible, "IMPLAUSIBLE") X(kBandwidth, "BANDWIDTH") X(kSlots, "SLOTS")                          \
  X(kNotStarted, "NOTSTARTED") X(kStorage, "STORAGE")                                                   \
  /* The settings' names (the table's order; CAL's is the command's, ACCURACY a tail). */      \
  X(kMode, "MODE") X(kPotRef, "POTREF") X(kPotGain, "POTGAIN") X(kFilter, "FILTER")                     \
  X(kDip, "DIP") X(kDev, "DEV") X(kAlign, "ALIGN") X(kVar, "VAR") X(kRmcLapse, "RMCLAPSE")              \
  X(kSent, "SENT") X(kBaud, "BAUD") X(kArm, "ARM") X(kPend, "PEND") X(kSpeed, "SPEED")                  \
  X(kSpeedLapse, "SPEEDLAPSE") X(kRotDamp, "ROTDAMP") X(kCalData, "CALDATA") X(kReset, "RESET")         \
  X(kVersion, "VERSION") X(kAlarms, "ALARMS") X(kAlerts, "ALERTS")                                   \
  X(kHbt, "HBT")

enum class Id : uint8_t {
#define COMPASS_WORD_ID(name, text) name,
  COMPASS_WORDS(COMPASS_WORD_ID)
#undef COMPASS_WORD_ID
      kCount
};

// Each word's bytes with its NUL, and its literal (compile-time checks only).
constexpr uint8_t kBytes[] = {
#define COMPASS_WORD_BYTES(name, text) sizeof(text),
    COMPASS_WORDS(COMPASS_WORD_BYTES)
#undef COMPASS_WORD_BYTES
};
constexpr const char* kLiteral[] = {
#define COMPASS_WORD_LITERAL(name, text) text,
    COMPASS_WORDS(COMPASS_WORD_LITERAL)
#undef COMPASS_WORD_LITERAL
};

constexpr uint16_t offset(Id id) {
  uint16_t at = 0;
  for (uint8_t i = 0; i < static_cast<uint8_t>(id); ++i) at = static_cast<uint16_t>(at + kBytes[i]);
  return at;
}
constexpr uint16_t kTableBytes = offset(Id::kCount);

// The table: every word's bytes in order (and the literal's closing NUL).
extern const char kTable[kTableBytes + 1];

#define COMPASS_WORD_ADDRESS(name, text) constexpr const char* name = kTable + offset(Id::name);
COMPASS_WORDS(COMPASS_WORD_ADDRESS)
#undef COMPASS_WORD_ADDRESS

// The tail of `id` that spells `text`: no bytes of its own. A text that
// does not end the word fails to compile (fail() is not constexpr).
constexpr uint8_t length(const char* s) {
  uint8_t n = 0;
  while (s[n] != '\0') ++n;
  return n;
}
constexpr bool same(const char* a, const char* b) {
  uint8_t i = 0;
  while (a[i] != '\0' && a[i] == b[i]) ++i;
  return a[i] == b[i];
}
const char* fail();  // never defined: reached only by a wrong tail
constexpr const char* tail(Id id, const char* text) {
  return same(kLiteral[static_cast<uint8_t>(id)] + (kBytes[static_cast<uint8_t>(id)] - 1 - length(text)), text)
             ? kTable + offset(id) + (kBytes[static_cast<uint8_t>(id)] - 1 - length(text))
             : fail();
}
constexpr const char* kCalibrated = tail(Id::kNotCalibrated, "CALIBRATED");
constexpr const char* kTrap = tail(Id::kResetTrap, "TRAP");
constexpr const char* kAccuracy = tail(Id::kHdgAccuracy, "ACCURACY");  // the setting's name

// The word `n` after `w` in the table (w itself for 0): the n-th of a run.
const char* word_after(const char* w, uint8_t n);

}  // namespace word
}  // namespace compass
