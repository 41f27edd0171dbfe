// What the ship's other equipment tells the compass on its receive line:
// the variation and UTC from a GNSS's RMC, speed over ground (RMC, VTG) and
// through water (VHW), and the fixes a calibration swing is referenced to.
// Runtime state, never saved; each value lapses when no new one arrives.
#pragma once

#include <stdint.h>

#include "compass/fixed_point.h"

namespace compass {

struct Settings;

// Variation from the GNSS's RMC, which lapses when no new RMC arrives in
// time, falling back to the value set by hand, if there is one.
class Variation {
 public:
  enum class Source : uint8_t { kNone = 0, kRmc, kHand };
  struct Value {
    bool valid;
    bool from_rmc;
    int16_t tenths;  // easterly +
    Source source;
  };
  void from_rmc(int16_t tenths, uint32_t now_ms) {
    rmc_tenths_ = tenths;
    rmc_ms_ = now_ms;
    have_rmc_ = true;
  }
  Value at(uint32_t now_ms, uint32_t lapse_ms, bool manual_set, int16_t manual_tenths) const {
    if (have_rmc_ && now_ms - rmc_ms_ <= lapse_ms) {
      return Value{true, true, rmc_tenths_, Source::kRmc};
    }
    if (manual_set) return Value{true, false, manual_tenths, Source::kHand};
    return Value{false, false, 0, Source::kNone};
  }
  // at() under the settings' RMCLAPSE and VAR; out of line, for the
  // places that ask it (ship_sentences.cpp).
  Value in_use(uint32_t now_ms, const Settings& s) const;

 private:
  int16_t rmc_tenths_ = 0;
  uint32_t rmc_ms_ = 0;
  bool have_rmc_ = false;
};

// The ship's speed for the turn's centripetal acceleration. AUTO (the
// default) takes the speed through water from VHW while it holds, else the
// newest speed over ground from RMC or VTG, else none; a speed set by hand
// holds until AUTO again. Speeds are kept in cm/s.
class ShipSpeed {
 public:
  enum class Source : uint8_t { kNone = 0, kVhw, kRmc, kVtg, kHand };
  struct Value {
    bool valid;
    uint16_t cm_s;
    Source source;
  };
  static constexpr uint16_t kMaxKnotsX100 = 6000;  // 60 kn

  void through_water(uint16_t cm_s, uint32_t now_ms) {
    stw_ = cm_s;
    stw_ms_ = now_ms;
    have_stw_ = true;
  }
  void over_ground(uint16_t cm_s, uint32_t now_ms, Source source) {
    sog_ = cm_s;
    sog_ms_ = now_ms;
    sog_source_ = source;
  }
  // In hundredths of a knot, as the sentences give it: a speed a
  // recording carries ($PKMZD) is set again exactly (log2stream).
  void by_hand(uint16_t knots_x100) {
    hand_ = knots_x100_to_cm_s(knots_x100);
    hand_set_ = true;
  }
  void automatic() { hand_set_ = false; }
  bool automatic_mode() const { return !hand_set_; }

  Value at(uint32_t now_ms, uint32_t lapse_ms) const {
    if (hand_set_) return Value{true, hand_, Source::kHand};
    if (have_stw_ && now_ms - stw_ms_ <= lapse_ms) return Value{true, stw_, Source::kVhw};
    if (sog_source_ != Source::kNone && now_ms - sog_ms_ <= lapse_ms) {
      return Value{true, sog_, sog_source_};
    }
    return Value{false, 0, Source::kNone};
  }
  // at() under the settings' SPEEDLAPSE; out of line (ship_sentences.cpp).
  Value in_use(uint32_t now_ms, const Settings& s) const;

  // 1 kn = 1852 m / 3600 s = 51.444 cm/s; a speed is given in hundredths
  // of a knot by the sentences (up to 60 kn: 6000 x 5144 < 2^25).
  static uint16_t knots_x100_to_cm_s(int32_t knots_x100) {
    return static_cast<uint16_t>((static_cast<uint32_t>(knots_x100) * 5144u + 5000u) / 10000u);
  }
  // cm/s back to tenths of a knot, for GET.
  static uint16_t cm_s_to_tenths_knot(uint16_t cm_s) {
    return static_cast<uint16_t>((uint32_t{cm_s} * 1000u + 2572u) / 5144u);
  }
  // ... and to hundredths, for $PKMZD: within 0.26 cm/s (half a
  // hundredth), so that knots_x100_to_cm_s gives the speed back.
  static uint16_t cm_s_to_knots_x100(uint16_t cm_s) {
    return static_cast<uint16_t>((uint32_t{cm_s} * 10000u + 2572u) / 5144u);
  }

 private:
  uint16_t stw_ = 0, sog_ = 0, hand_ = 0;
  uint32_t stw_ms_ = 0, sog_ms_ = 0;
  bool have_stw_ = false, hand_set_ = false;
  Source sog_source_ = Source::kNone;
};

// UTC from the newest valid RMC, advanced by the tick since its '$'.
class Utc {
 public:
  static constexpr uint32_t kCentisecondsPerDay = 8640000;
  void set(uint32_t centiseconds_of_day, uint32_t at_ms) {
    cs_ = centiseconds_of_day;
    at_ms_ = at_ms;
    known_ = true;
  }
  bool known() const { return known_; }
  // Centiseconds of the day at `ms` (the tick), before or after the RMC.
  uint32_t at(uint32_t ms) const {
    const int32_t d = quotient(static_cast<int32_t>(ms - at_ms_), 10);  // within 248 days
    const int32_t day = static_cast<int32_t>(kCentisecondsPerDay);
    return static_cast<uint32_t>(static_cast<int32_t>(cs_) + remainder(d, day) + day) % kCentisecondsPerDay;
  }

 private:
  uint32_t cs_ = 0, at_ms_ = 0;
  bool known_ = false;
};

// A GNSS fix for a calibration swing: course and speed over ground, dated
// at the arrival of its sentence's '$'.
struct GnssFix {
  uint32_t at_ms;
  int32_t course_cdeg;  // true, [0, 36000)
  uint16_t speed_cm_s;
};

}  // namespace compass
