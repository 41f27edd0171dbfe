#include "compass/ship_sentences.h"

#include "compass/clear_state.h"
#include "compass/corrections.h"
#include "compass/fixed_point.h"
#include "compass/settings.h"
#include "compass/words.h"

namespace compass {
namespace {

using nmea::Field;
using nmea::parse_fixed;

// The formatters read, in the order of Kind: VHW, RMC, VTG, HAND and ACK
// a run of the word table (HAND, four letters, never matches a formatter),
// then ACN.
enum Kind : uint8_t { kVhw, kRmc, kVtg, kHand, kAck, kOther, kAcn };
static_assert(uint8_t(word::Id::kAck) == uint8_t(word::Id::kVhw) + kAck, "VHW, RMC, VTG, HAND, ACK");

Kind kind_of(const Field& address) {
  if (address.n != 5) return kOther;
  const Field formatter{address.p + 2, 3};
  const uint8_t k = formatter.among(word::kVhw, kOther);  // kOther: none of the run
  return k == kOther && formatter.is(word::kAcn) ? kAcn : static_cast<Kind>(k);
}

// Field k of s, one letter that is `c`.
bool letter(const nmea::Sentence& s, uint8_t k, char c) { return s.length[k] == 1 && s.line[s.at[k]] == c; }

// FAA mode (NMEA 2.3 on), field k if the sentence has it: N not valid, E
// estimated, S simulator.
COMPASS_NOINLINE bool mode_refused(const nmea::Sentence& s, uint8_t k) {
  if (k >= s.count) return false;
  const char c = s.line[s.at[k]];  // k < s.count: within the line
  return s.length[k] == 1 && (c == 'N' || c == 'E' || c == 'S');
}

// Field k with two decimals (more are rounded away) within 0..hi.
inline __attribute__((always_inline)) bool parse_x100(const nmea::Sentence& s, uint8_t k, int32_t hi, int32_t& out) {
  return parse_fixed(s, k, 2, out, true) && out >= 0 && out <= hi;
}

// A speed in knots, field k within 0..60 kn, in cm/s: RMC's, VTG's and
// VHW's.
COMPASS_NOINLINE bool knots_field(const nmea::Sentence& s, uint8_t k, uint16_t& cm_s) {
  int32_t kn_x100 = 0;
  if (!parse_x100(s, k, 6000, kn_x100)) return false;
  cm_s = ShipSpeed::knots_x100_to_cm_s(kn_x100);
  return true;
}

// hhmmss[.ss] to centiseconds of the day.
bool parse_utc(const Field& f, uint32_t& cs) {
  if (f.n < 6) return false;
  for (uint8_t i = 0; i < 6; ++i) {
    if (f.p[i] < '0' || f.p[i] > '9') return false;
  }
  const uint16_t hh = static_cast<uint16_t>((f.p[0] - '0') * 10 + (f.p[1] - '0'));
  const uint16_t mm = static_cast<uint16_t>((f.p[2] - '0') * 10 + (f.p[3] - '0'));
  const Field sec{f.p + 4, static_cast<uint8_t>(f.n - 4)};
  int32_t ss_x100 = 0;
  if (hh > 23 || mm > 59 || !parse_fixed(sec, 2, ss_x100, true) || static_cast<uint32_t>(ss_x100) > 6099u) {
    return false;  // ss 0..60.99
  }
  cs = (uint32_t{hh} * 60u + mm) * 6000u + static_cast<uint32_t>(ss_x100);
  return true;
}

// Course (degrees true) and speed (knots) over ground, fields `course`
// and `knots` of s, as a fix, which also gives the speed. The fields are
// taken here, not by the caller: each a temporary on the stack of the
// firmware's deepest path otherwise.
bool take_ground(const nmea::Sentence& s, uint8_t course, uint8_t knots, uint32_t at_ms, ShipSpeed::Source source,
                 ShipSpeed& speed, GnssFix& fix) {
  int32_t cog_x100 = 0;
  uint16_t cm_s = 0;
  if (!parse_x100(s, course, 36000, cog_x100) || !knots_field(s, knots, cm_s)) return false;
  fix = GnssFix{at_ms, cog_x100 == 36000 ? 0 : cog_x100, cm_s};
  speed.over_ground(fix.speed_cm_s, at_ms, source);
  return true;
}

// RMC's time (field 1) and variation (10, 11), in their own frame, off the
// fix's path.
COMPASS_NOINLINE void take_rmc_time_and_variation(const nmea::Sentence& s, uint32_t at_ms, Variation& variation,
                                                  Utc& utc) {
  uint32_t cs = 0;
  if (parse_utc(s.field(1), cs)) utc.set(cs, at_ms);
  int32_t var = 0;
  const char ew = s.length[11] == 1 ? s.line[s.at[11]] : '\0';  // E or W, one letter
  const bool west = ew == 'W';
  // 0..180.0 as one unsigned compare (a negative is above it).
  if (parse_fixed(s, 10, 1, var, true) && static_cast<uint32_t>(var) <= uint32_t{kMaxVariationTenths} &&
      (west || ew == 'E')) {
    variation.from_rmc(static_cast<int16_t>(west ? -var : var), at_ms);
  }
}

// ACN (docs/alerts.md §1, §3): 1 time, 2 mnemonic, 3 identifier, 4
// instance, 5 command, 6 status flag. An invalid one, or another source's
// alert, is ignored (r.alert_command stays 0). Its own frame, beside the
// other kinds'; the time is only checked (hhmmss[.ss], null allowed), by
// parse_fixed called from here, not through parse_utc: that path would be
// the firmware's deepest.
// hhmmss, or hhmmss.s[s]: hh 00-23, mm 00-59, ss 00-60.
bool acn_time_ok(const char* t, uint8_t n) {
  if (n < 6 || n == 7 || n > 9 || (n > 6 && t[6] != '.')) return false;
  for (uint8_t i = 0; i < n; ++i) {
    if (i != 6 && (t[i] < '0' || t[i] > '9')) return false;
  }
  // Each pair, its digits verified, at most its limit's: 23, 59, 60.
  static const char kLast[] = "235960";
  for (uint8_t i = 0; i < 6; i = static_cast<uint8_t>(i + 2)) {
    if (t[i] > kLast[i] || (t[i] == kLast[i] && t[i + 1] > kLast[i + 1])) return false;
  }
  return true;
}

COMPASS_NOINLINE void read_acn(const nmea::Sentence& s, ShipSentenceResult& r) {
  int32_t id = 0, instance = 0;
  const char command = s.line[s.at[5]];
  // The instance, if given, 1..999999 (as below, a range by one unsigned compare).
  if (s.count != 7 || !letter(s, 6, 'C') || s.length[5] != 1 ||
      (command != 'A' && command != 'Q' && command != 'O' && command != 'S') ||
      (!s.empty(1) && !acn_time_ok(s.line + s.at[1], s.length[1])) || !parse_fixed(s, 3, 0, id) ||
      (!s.empty(4) && (!parse_fixed(s, 4, 0, instance) || static_cast<uint32_t>(instance) - 1u >= 999999u))) {
    return;
  }
  uint8_t target = kAcnEveryAlert;
  if (s.empty(2)) {
    if (id != 0) return;  // a standardized alert: the unit has none
  } else {
    // Another source's, or not an identifier (10000..9999999).
    if (!s.is(2, word::kKmz) || static_cast<uint32_t>(id) - 10000u > 9989999u) return;
    const uint32_t k = static_cast<uint32_t>(id - 10001);
    target = k < kAlarmCount && instance == 1 ? static_cast<uint8_t>(k) : uint8_t{kAcnNotOurs};
  }
  r.alert_command = command;
  r.alert = AlertCommand{id, instance, target};
}

}  // namespace

void read_ship_sentence(const nmea::Sentence& s, uint32_t at_ms, Variation& variation, ShipSpeed& speed, Utc& utc,
                        ShipSentenceResult& r) {
  clear_state(r);  // every byte zero: ShipSentenceResult{} (its union's gnss zero, so alert's bytes too)
  const uint8_t n = s.count;
  // No fields: field(0) is empty past the last field kept (nmea_fields.h), so kOther.
  switch (kind_of(s.field(0))) {
    case kRmc: {
      // 1 UTC, 2 status, 3-6 position, 7 speed kn, 8 course true, 9 date,
      // 10 variation, 11 E/W, 12 mode (2.3), 13 navigational status (4.10).
      if (n < 12 || !letter(s, 2, 'A') || mode_refused(s, 12)) break;
      take_rmc_time_and_variation(s, at_ms, variation, utc);
      r.fix = take_ground(s, 8, 7, at_ms, ShipSpeed::Source::kRmc, speed, r.gnss);
      break;
    }
    case kVtg:
      // 1 course true, 2 T, 3 course magnetic, 4 M, 5 speed kn, 6 N, 7 km/h, 8 K, 9 mode.
      if (n < 9 || mode_refused(s, 9)) break;
      r.fix = take_ground(s, 1, 5, at_ms, ShipSpeed::Source::kVtg, speed, r.gnss);
      break;
    case kVhw: {
      // 1 heading true, 2 T, 3 heading magnetic, 4 M, 5 speed through water kn, 6 N, 7 km/h, 8 K.
      uint16_t cm_s = 0;
      if (n >= 7 && knots_field(s, 5, cm_s)) speed.through_water(cm_s, at_ms);
      break;
    }
    case kAcn:
      read_acn(s, r);
      break;
    case kAck: {
      int32_t id = 0;
      if (n >= 2 && parse_fixed(s, 1, 0, id) && static_cast<uint32_t>(id) - 1u < 999u) {  // 1..999
        r.acknowledged = static_cast<uint16_t>(id);
      }
      break;
    }
    default:
      break;
  }
}

Variation::Value Variation::in_use(uint32_t now_ms, const Settings& s) const {
  return at(now_ms, uint32_t{s.rmc_lapse_s} * 1000u, s.manual_variation_set, s.manual_variation_tenths);
}

ShipSpeed::Value ShipSpeed::in_use(uint32_t now_ms, const Settings& s) const {
  return at(now_ms, uint32_t{s.speed_lapse_s} * 1000u);
}

}  // namespace compass
