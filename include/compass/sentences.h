// The sentences the compass sends, each laid out field by field as
// IEC 61162-1 defines it. Talker "HC": magnetic compass.
#pragma once

#include <stdint.h>

#include "compass/alarms.h"
#include "compass/nmea.h"

namespace compass {

// A value that may be missing: a missing value is sent as a null field.
struct Tenths {
  bool valid;
  int16_t value;  // tenths of a degree
};

// HDG - heading, deviation and variation:
//   $HCHDG,x.x,x.x,a,x.x,a*hh
//   1 magnetic sensor heading, degrees
//   2 magnetic deviation, degrees   3 E/W
//   4 magnetic variation, degrees   5 E/W
// Deviation and variation are sent as magnitudes, easterly positive.
struct HdgData {
  Tenths heading;
  Tenths deviation;
  Tenths variation;
};

bool build_hdg(nmea::SentenceBuilder& b, const HdgData& d);

// HDM - heading, magnetic:  $HCHDM,x.x,M*hh
bool build_hdm(nmea::SentenceBuilder& b, const Tenths& magnetic);
// HDT - heading, true:  $HCHDT,x.x,T*hh
bool build_hdt(nmea::SentenceBuilder& b, const Tenths& true_heading);
// THS - true heading and status:  $HCTHS,x.x,a*hh, mode A autonomous,
// E estimated, M manual input, S simulator, V data not valid.
bool build_ths(nmea::SentenceBuilder& b, const Tenths& true_heading, char mode);
// ROT - rate of turn:  $HCROT,x.x,A*hh, degrees per minute, negative to
// port; A data valid, V invalid.
bool build_rot(nmea::SentenceBuilder& b, bool valid, int32_t tenths_per_minute);
// The four's layout: $HC<formatter>,x.x,<letter>*hh, the value null when
// not valid (Outputs calls it for each, and the four above are it).
bool build_value_letter(nmea::SentenceBuilder& b, const char* formatter, bool valid, int32_t tenths, char letter);
// ALR - set alarm state:  $HCALR,hhmmss.ss,xxx,A,A,c--c*hh: UTC of the
// last change (null until a GNSS has given UTC), alarm number, condition
// (A threshold exceeded, V not), acknowledgement (A acknowledged, V not),
// description.
bool build_alr(nmea::SentenceBuilder& b, bool utc_known, uint32_t utc_cs, uint16_t number,
               bool active, bool acknowledged, const char* text);
// BAM (docs/alerts.md §1). ALF - alert sentence, one sentence of one:
//   $HCALF,1,1,x,hhmmss.ss,B,a,a,KMZ,1000n,1,x.x,x,c--c*hh
// the message identifier (0-9, the next of `alarms`), UTC of the last
// change (null before any), category B, priority (W warning, C caution),
// state (V S A O U N), the unit's mnemonic, identifier 10000 + the alarm's
// number, instance 1, the revision counter (1-99), the escalation counter
// (0-9), the title: alarm `a` as `alarms` holds it.
bool build_alf(nmea::SentenceBuilder& b, AlarmSet& alarms, Alarm a, bool utc_known, uint32_t utc_cs);
// Alarm `a` as `alarms` holds it: its ALF with BAM (build_alf), else its
// ALR (build_alr with alarm_number, active, acknowledged, alarm_text).
bool build_alert(nmea::SentenceBuilder& b, AlarmSet& alarms, Alarm a, bool bam, bool utc_known, uint32_t utc_cs);
// ALC - cyclic alert list: $HCALC,xx,xx,xx,x.x[,KMZ,1000n,1,rr]...*hh, the
// alerts of `entries` (bit i: alarm i; at most four) at `revisions`;
// sentence `number` of `total`.
bool build_alc(nmea::SentenceBuilder& b, uint8_t total, uint8_t number, uint8_t sequence, uint8_t entries,
               const uint8_t revisions[]);
// ARC - alert command refused: $HCARC,,KMZ,x.x,x.x,c*hh, no release time,
// the refused ACN's identifier and instance (0: null) and its command.
bool build_arc(nmea::SentenceBuilder& b, int32_t identifier, int32_t instance, char command);
// HBT - heartbeat supervision: $HCHBT,x.x,A,x*hh, the interval in seconds,
// A in normal operation (V while the heading is null), the sequence 0-9.
bool build_hbt(nmea::SentenceBuilder& b, uint8_t interval_s, bool normal, uint8_t sequence);

// XDR - transducer measurements: pitch and roll,
//   $HCXDR,A,x.x,D,PTCH,A,x.x,D,ROLL*hh
// angular displacement in degrees, pitch bow up positive, roll starboard
// down positive; null values when the tilt is not valid.
bool build_xdr(nmea::SentenceBuilder& b, bool valid, int32_t pitch_tenths, int32_t roll_tenths);
// TXT - text transmission, one sentence of one:  $HCTXT,01,01,01,c--c*hh
// The text is `text`, then `word` after a space if one is given.
bool build_txt(nmea::SentenceBuilder& b, const char* text, const char* word = nullptr);
// $PKMZD - what a control cycle consumed, for a recording (log2stream):
//   $PKMZD,<seq>,<bearing>,<s1>,<s2>,<x_sum>,<y_sum>,<flags>,<speed>,<variation>*hh
// Every field a hex word of 4 digits (flags one digit), so that a line is
// 53 bytes at most and one every 20 ms fits a 38400-baud line beside the
// default sentences (settings.cpp). seq: the cycle counter, wrapping;
// bearing (tenths), s1, s2: the module's words as read, null when the
// read failed; x_sum, y_sum: the pendulum's 16-sample sums, null when no
// reading came; flags: 1 the read failed, 2 no pendulum reading; speed in
// use, hundredths of a knot; variation in use, tenths of a degree,
// easterly +, as a 16-bit two's complement; each null when none. A
// pendulum reading at a rail is a reading.
// `words` in the sentence's order (seq, bearing, s1, s2, x_sum, y_sum,
// speed, variation), `missing` the RawMissing bits of those not known.
enum RawMissing : uint8_t { kRawNoFrontend = 1, kRawNoPendulum = 2, kRawNoSpeed = 4, kRawNoVariation = 8 };
bool build_raw(nmea::SentenceBuilder& b, const uint16_t words[8], uint8_t missing);

// The longest each can be, for the bandwidth check: every field at its
// widest ("359.9", a deviation of "45.0", a variation of "180.0", a rate of
// "-9999.9", the longest alarm text).
constexpr uint8_t kMaxHdgLength = 32;
constexpr uint8_t kMaxHdmLength = 19;
constexpr uint8_t kMaxHdtLength = 19;
constexpr uint8_t kMaxThsLength = 19;
constexpr uint8_t kMaxRotLength = 21;
constexpr uint8_t kMaxAlrLength = 44;
// `$HCALF,1,1,9,235959.99,B,W,V,KMZ,10004,1,99,9,NOT CALIBRATED*hh` CR LF;
// ALC's two sentences with five entries (82 + 37); HBT at 255 s.
constexpr uint8_t kMaxAlfLength = 65;
constexpr uint8_t kMaxAlcLength = 119;
constexpr uint8_t kMaxHbtLength = 19;
constexpr uint8_t kMaxXdrLength = 41;
constexpr uint8_t kMaxRawLength = 53;

}  // namespace compass
