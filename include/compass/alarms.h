// The compass's alarms and when each is announced with ALR: at once when it
// changes or is acknowledged, but a change no sooner than kAlarmChangeMinMs
// after the last change announced (a condition that flips faster goes out
// once a second, as it then is), and every kAlarmRepeatMs while it stays
// active. A cleared alarm is
// announced once, with condition V, and then no more (IEC 61162-1). Each
// alarm's condition has one owner, AlarmMonitor, so that it cannot flip
// within a cycle.
#pragma once

#include <stdint.h>

#include "compass/settings.h"

namespace compass {

enum class Alarm : uint8_t {
  kFrontEndLost = 0,        // the KMZ51 module does not answer
  kPendulumFault = 1,       // a pot at its rail, stuck, or not read
  kMagneticDisturbance = 2, // the field's strength is away from its calibrated value
  kCalibration = 3,         // vector mode without a valid calibration, or settings never saved
  kAccuracy = 4,            // the estimated dynamic error exceeds MSC.116 4.3.2.3 (docs/accuracy.md)
};

// ALR's alarm number and description for each.
inline uint16_t alarm_number(Alarm a) { return static_cast<uint16_t>(static_cast<uint8_t>(a) + 1u); }
const char* alarm_text(Alarm a);

class AlarmSet {
 public:
  // Out of line (alarms.cpp): the monitor sets each alarm every cycle. A
  // warning (BAM) left unacknowledged kWarningRepeatMs after its last
  // announcement is repeated here: its escalation counter + 1, a change.
  void set(Alarm a, bool active, uint32_t now_ms);
  bool active(Alarm a) const { return (active_ & mask(a)) != 0; }
  uint8_t active_mask() const { return active_; }  // bit i: Alarm i
  bool acknowledged(Alarm a) const { return (acknowledged_ & mask(a)) != 0; }
  uint32_t changed_ms(Alarm a) const { return changed_ms_[static_cast<uint8_t>(a)]; }

  // ACK with an alarm's number: an active alarm is then acknowledged, and
  // announced again at once with A in the acknowledged field.
  void acknowledge(uint16_t number) {
    for (uint8_t i = 0; i < kAlarmCount; ++i) {
      const Alarm a = static_cast<Alarm>(i);
      if (alarm_number(a) == number && active(a) && !acknowledged(a)) {
        acknowledged_ = static_cast<uint8_t>(acknowledged_ | mask(a));
        changed_ = static_cast<uint8_t>(changed_ | mask(a));
      }
    }
  }

  // The next alarm to announce, if one is due: changes (and, with BAM, a
  // requested repeat, or an alert not yet announced in BAM) first; then,
  // with ALR, the 30 s repeat of an active one.
  bool due(uint32_t now_ms, Alarm& which, bool bam = false) const {
    const uint8_t want = static_cast<uint8_t>(changed_ | (bam ? requested_ | unannounced() : 0));
    for (uint8_t i = 0; i < kAlarmCount; ++i) {
      if ((want & (1u << i)) && (!(change_sent_ & (1u << i)) || sent_age_ms(i, now_ms) >= kAlarmChangeMinMs)) {
        which = static_cast<Alarm>(i);
        return true;
      }
    }
    if (bam) return false;
    for (uint8_t i = 0; i < kAlarmCount; ++i) {
      if ((active_ & (1u << i)) && sent_age_ms(i, now_ms) >= kAlarmRepeatMs) {
        which = static_cast<Alarm>(i);
        return true;
      }
    }
    return false;
  }
  // Out of line: with BAM a change announced takes the next revision.
  void announced(Alarm a, uint32_t now_ms, bool bam = false);
  static constexpr uint32_t kAlarmChangeMinMs = 1000;

  // ---- BAM (docs/alerts.md §3)
  // The alert's state: V active-unacknowledged, S silenced, A acknowledged
  // (a caution: active), O responsibility transferred, U rectified-
  // unacknowledged, N normal.
  char state(Alarm a) const;
  uint8_t revision(Alarm a) const { return revision_[static_cast<uint8_t>(a)]; }
  uint8_t escalation(Alarm a) const {
    const uint8_t i = static_cast<uint8_t>(a);
    return i < kWarningCount ? static_cast<uint8_t>((escalation_ >> (4 * i)) & 0xFu) : uint8_t{0};
  }
  // The alerts not normal (active, or rectified and not acknowledged): ALC's.
  uint8_t listed_mask() const { return static_cast<uint8_t>(active_ | (warning_bits_ >> 4)); }
  // A change or a requested repeat waits to be announced: ALC waits for it,
  // so that it lists what the ALFs last said.
  bool announcing() const { return (changed_ | requested_ | unannounced()) != 0; }
  // An ACN's command (A, S, O, Q) for alarm a, as §3's table allows it;
  // false: refused (ARC).
  bool command(Alarm a, char command, uint32_t now_ms);
  // ALF's message identifier, HBT's sequence (0-9 each), ALC's (0-99):
  // each the next, at its sentence.
  uint8_t next_alf_sequence() { return next_decimal(0); }
  uint8_t next_hbt_sequence() { return next_decimal(4); }
  // ALC's: a new message's (the next), or the last one's again (its second sentence).
  uint8_t alc_sequence(bool new_message) {
    const uint8_t s = alc_sequence_;
    if (!new_message) return static_cast<uint8_t>(s == 0 ? 99 : s - 1);
    alc_sequence_ = static_cast<uint8_t>(s >= 99 ? 0 : s + 1);
    return s;
  }
  const uint8_t* revisions() const { return revision_; }

 private:
  static uint8_t mask(Alarm a) { return static_cast<uint8_t>(1u << static_cast<uint8_t>(a)); }
  // warning_bits_: for the warnings (alarms 0 and 1, their bits in
  // kWarningMask), the bits of those silenced (S), those whose
  // responsibility was transferred (O, << 2) and those latched (rectified,
  // not yet acknowledged: U, << 4). A caution's bit masked by kWarningMask
  // is 0: none of them.
  static constexpr uint8_t kWarningMask = (1u << kWarningCount) - 1u;
  static constexpr uint8_t kTransferred = 2, kLatched = 4;
  static_assert(kWarningCount == 2, "two bits a kind in warning_bits_");
  uint8_t warning_bits(uint8_t bit, uint8_t shift) const {
    return static_cast<uint8_t>(warning_bits_ & ((bit & kWarningMask) << shift));
  }
  void set_escalation(uint8_t i, uint8_t e) {
    const uint8_t at = static_cast<uint8_t>(4u * i);
    escalation_ = static_cast<uint8_t>((escalation_ & ~(0xFu << at)) | (e << at));
  }
  // Listed, and never announced since power-up (ALR was in force).
  uint8_t unannounced() const;
  uint8_t next_decimal(uint8_t shift) {
    const uint8_t s = static_cast<uint8_t>((sequence_ >> shift) & 0xFu);
    sequence_ = static_cast<uint8_t>((sequence_ & ~(0xFu << shift)) | ((s >= 9 ? 0u : s + 1u) << shift));
    return s;
  }
  uint8_t active_ = 0;
  uint8_t changed_ = 0;
  uint8_t acknowledged_ = 0;
  // The time since an alarm's last announcement, modulo 65.536 s: an active
  // alarm is announced every kAlarmRepeatMs (ALR) or, a warning not
  // acknowledged, kWarningRepeatMs (BAM), and set(), each cycle, forgets a
  // change announced more than kAlarmChangeMinMs ago, so neither compare
  // ever sees an age that wrapped (10 B of RAM saved over 32-bit times).
  uint16_t sent_age_ms(uint8_t i, uint32_t now_ms) const {
    return static_cast<uint16_t>(static_cast<uint16_t>(now_ms) - last_sent_ms_[i]);
  }
  static_assert(kAlarmRepeatMs <= 60000u && kWarningRepeatMs <= 60000u, "an active alarm's age stays short of the wrap");
  uint8_t change_sent_ = 0;  // the last announcement (at last_sent_ms_) was of a change
  // BAM's state beside ALR's bits (acknowledged_ is BAM's A).
  uint8_t warning_bits_ = 0;
  uint8_t requested_ = 0;    // ACN Q: announce again, unchanged
  uint8_t escalation_ = 0;   // two 4-bit counters, 0-9: alarm 0's low, alarm 1's high
  uint8_t sequence_ = 0;     // ALF's message identifier (low 4 bits) and HBT's (high)
  uint8_t alc_sequence_ = 0;
  uint8_t revision_[kAlarmCount] = {};  // 1-99 at the last ALF; 0: none since power-up
  uint16_t last_sent_ms_[kAlarmCount] = {};  // the low 16 bits of the ms clock
  uint32_t changed_ms_[kAlarmCount] = {};
};

}  // namespace compass

namespace compass {

struct ChainOutput;

// Decides each alarm's condition, cycle by cycle, from what the chain saw.
class AlarmMonitor {
 public:
  static constexpr uint16_t kFrontEndLostAfterMs = 1000;
  static constexpr uint16_t kPendulumStuckAfterMs = 10000;  // bit-identical 16-sample sums
  static constexpr uint16_t kPendulumSilentAfterMs = 100;
  static constexpr uint16_t kDisturbedAfterMs = 1000;
  static constexpr int32_t kDisturbancePermille = 150;  // +/-15 % of the calibrated field
  static constexpr uint16_t kRailLowSum = 3 * 16;        // within 3 counts of 0 ...
  static constexpr uint16_t kRailHighSum = 1020 * 16;    // ... or of 1023

  // True when the pot reading is at a rail: no tilt can be taken from it.
  static bool at_rail(uint16_t x_sum, uint16_t y_sum);  // alarms.cpp

  // settings_unsaved: the defaults stand because storage held no valid
  // copy, and nothing has been saved since: the calibration alarm is on.
  // accuracy_caution: the accuracy estimate's caution, held and cleared
  // with its hysteresis where it is made (sea_compensation.h).
  void update(AlarmSet& alarms, const Settings& s, bool frontend_ok, bool pendulum_fresh,
              uint16_t x_sum, uint16_t y_sum, const ChainOutput& out, uint32_t now_ms,
              bool settings_unsaved = false, bool accuracy_caution = false);

 private:
  // Whether the condition has lasted `after_ms` since `since` (the low 16
  // bits of the ms clock), its age read modulo 65.536 s. Once it has, the
  // stamp is held `after_ms` behind the clock, so that a condition that
  // lasts for hours never wraps back to young; update runs every cycle.
  static bool lasted(uint16_t& since, uint16_t now, uint16_t after_ms);
  static_assert(kPendulumStuckAfterMs < 60000u, "the longest wait stays short of the wrap");

  uint16_t front_ok_ms_ = 0;  // the low 16 bits of the ms clock, as each below
  uint16_t pendulum_fresh_ms_ = 0;
  uint16_t pendulum_changed_ms_ = 0;
  uint16_t field_ok_ms_ = 0;
  uint16_t last_x_ = 0, last_y_ = 0;
  bool have_reading_ = false;
  bool started_ = false;
};

}  // namespace compass
