#include "compass/alarms.h"

#include "compass/fixed_point.h"
#include "compass/words.h"

namespace compass {

COMPASS_NOINLINE void AlarmSet::set(Alarm a, bool active, uint32_t now_ms) {
  const uint8_t i = static_cast<uint8_t>(a);
  const uint8_t bit = mask(a);
  const uint8_t w = static_cast<uint8_t>(bit & kWarningMask);  // 0 for a caution
  const uint16_t age = sent_age_ms(i, now_ms);
  if (age >= kAlarmChangeMinMs) {
    change_sent_ = static_cast<uint8_t>(change_sent_ & ~bit);  // the spacing is over: before the age can wrap
  }
  if (((active_ & bit) != 0) != active) {
    // BAM: raised from normal, a fresh alert (escalation 0); from U, the
    // same one active again. Cleared: a warning neither acknowledged nor
    // taken over is latched, rectified-unacknowledged. Silence and
    // transfer end with the condition.
    const bool latch = !active && !(acknowledged_ & bit) && !warning_bits(bit, kTransferred);
    if (active && !warning_bits(bit, kLatched)) set_escalation(i, 0);
    warning_bits_ = static_cast<uint8_t>((warning_bits_ & ~(w | w << kTransferred | w << kLatched)) |
                                         (latch ? w << kLatched : 0));
    active_ = static_cast<uint8_t>(active ? active_ | bit : active_ & ~bit);
    changed_ = static_cast<uint8_t>(changed_ | bit);
    acknowledged_ = static_cast<uint8_t>(acknowledged_ & ~bit);  // a new condition
    changed_ms_[i] = now_ms;
  } else if ((w & active_ & ~(changed_ | acknowledged_)) != 0 && !warning_bits(bit, kTransferred) &&
             age >= kWarningRepeatMs) {
    // BAM's repetition of a warning left unacknowledged (V or S): V again,
    // escalation + 1, held at 9. With ALR an active alarm is announced
    // every 30 s, so its age never reaches this.
    const uint8_t e = escalation(a);
    set_escalation(i, static_cast<uint8_t>(e < 9 ? e + 1 : 9));
    warning_bits_ = static_cast<uint8_t>(warning_bits_ & ~w);
    changed_ = static_cast<uint8_t>(changed_ | bit);
    changed_ms_[i] = now_ms;
  }
}

void AlarmSet::announced(Alarm a, uint32_t now_ms, bool bam) {
  const uint8_t i = static_cast<uint8_t>(a);
  const uint8_t bit = mask(a);
  uint8_t& r = revision_[i];
  if (bam && ((changed_ & bit) || r == 0)) r = static_cast<uint8_t>(r >= 99 ? 1 : r + 1);
  change_sent_ = static_cast<uint8_t>((changed_ & bit) ? change_sent_ | bit : change_sent_ & ~bit);
  changed_ = static_cast<uint8_t>(changed_ & ~bit);
  requested_ = static_cast<uint8_t>(requested_ & ~bit);
  last_sent_ms_[i] = static_cast<uint16_t>(now_ms);
}

uint8_t AlarmSet::unannounced() const {
  uint8_t m = 0;
  for (uint8_t i = 0; i < kAlarmCount; ++i) m = static_cast<uint8_t>(m | (revision_[i] == 0 ? 1u << i : 0u));
  return static_cast<uint8_t>(m & listed_mask());
}

char AlarmSet::state(Alarm a) const {
  const uint8_t bit = mask(a);
  if (!(active_ & bit)) return warning_bits(bit, kLatched) ? 'U' : 'N';
  if (warning_bits(bit, kTransferred)) return 'O';
  if ((acknowledged_ & bit) || !(bit & kWarningMask)) return 'A';  // a caution: active
  return warning_bits(bit, 0) ? 'S' : 'V';
}

bool AlarmSet::command(Alarm a, char command, uint32_t now_ms) {
  const uint8_t bit = mask(a);
  const char s = state(a);
  if (s == 'N') return false;
  if (command == 'Q') {
    requested_ = static_cast<uint8_t>(requested_ | bit);
    return true;
  }
  // §3: A from V, S, O or U; S from V; O from V, S or A. A caution has no
  // acknowledgement, silence or transfer.
  const bool allowed = (bit & kWarningMask) != 0 &&
                       (command == 'A' ? s != 'A' : (command == 'S' ? s == 'V' : s != 'O' && s != 'U'));
  if (!allowed) return false;
  if (command == 'A' && s == 'U') {
    set_escalation(static_cast<uint8_t>(a), 0);  // rectified and acknowledged: normal
  } else if (command == 'A') {
    acknowledged_ = static_cast<uint8_t>(acknowledged_ | bit);
  }
  warning_bits_ = static_cast<uint8_t>((warning_bits_ & ~(bit | bit << kTransferred | bit << kLatched)) |
                                       (command == 'S' ? bit : (command == 'O' ? bit << kTransferred : 0)));
  changed_ = static_cast<uint8_t>(changed_ | bit);
  changed_ms_[static_cast<uint8_t>(a)] = now_ms;
  return true;
}

// Short: at 4800 baud an ALR shares a 100 ms slot with HDG. A run of
// words from SENSOR LOST in Alarm's order (words.h).
static_assert(uint8_t(Alarm::kFrontEndLost) == 0 && uint8_t(Alarm::kAccuracy) == 4,
              "SENSOR LOST, TILT FAULT, MAG DISTURBED, NOT CALIBRATED, HDG ACCURACY");
const char* alarm_text(Alarm a) { return word::word_after(word::kSensorLost, static_cast<uint8_t>(a)); }

}  // namespace compass

#include "compass/heading_chain.h"

namespace compass {

COMPASS_NOINLINE bool AlarmMonitor::at_rail(uint16_t x_sum, uint16_t y_sum) {
  return x_sum <= kRailLowSum || y_sum <= kRailLowSum || x_sum >= kRailHighSum || y_sum >= kRailHighSum;
}

COMPASS_NOINLINE bool AlarmMonitor::lasted(uint16_t& since, uint16_t now, uint16_t after_ms) {
  if (static_cast<uint16_t>(now - since) < after_ms) return false;
  since = static_cast<uint16_t>(now - after_ms);
  return true;
}

void AlarmMonitor::update(AlarmSet& alarms, const Settings& s, bool frontend_ok,
                          bool pendulum_fresh, uint16_t x_sum, uint16_t y_sum,
                          const ChainOutput& out, uint32_t now_ms, bool settings_unsaved,
                          bool accuracy_caution) {
  const uint16_t now = static_cast<uint16_t>(now_ms);
  if (!started_) {
    started_ = true;
    front_ok_ms_ = pendulum_fresh_ms_ = pendulum_changed_ms_ = field_ok_ms_ = now;
  }
  if (frontend_ok) front_ok_ms_ = now;
  // Each alarm's condition, bit i for Alarm i, then set in Alarm's order.
  uint8_t on = lasted(front_ok_ms_, now, kFrontEndLostAfterMs) ? 1u : 0u;

  if (pendulum_fresh) {
    pendulum_fresh_ms_ = now;
    if (x_sum != last_x_ || y_sum != last_y_) pendulum_changed_ms_ = now;
    last_x_ = x_sum;
    last_y_ = y_sum;
    have_reading_ = true;
  }
  const bool silent = lasted(pendulum_fresh_ms_, now, kPendulumSilentAfterMs);
  const bool stuck = lasted(pendulum_changed_ms_, now, kPendulumStuckAfterMs);
  if (silent || stuck || (have_reading_ && at_rail(last_x_, last_y_))) on |= 2u;

  const bool vector = s.mode == HeadingMode::kVector;
  const bool calibrated = s.sensor.field != 0;
  const bool field_ok = !vector || !calibrated || !out.heading_valid ||
                        (out.field_permille >= 1000 - kDisturbancePermille &&
                         out.field_permille <= 1000 + kDisturbancePermille);
  if (field_ok) field_ok_ms_ = now;
  if (lasted(field_ok_ms_, now, kDisturbedAfterMs)) on |= 4u;
  if (settings_unsaved || (vector && !calibrated)) on |= 8u;
  if (accuracy_caution) on |= 16u;
  static_assert(uint8_t(Alarm::kFrontEndLost) == 0 && uint8_t(Alarm::kPendulumFault) == 1 &&
                    uint8_t(Alarm::kMagneticDisturbance) == 2 && uint8_t(Alarm::kCalibration) == 3 &&
                    uint8_t(Alarm::kAccuracy) == 4 && kAlarmCount == 5,
                "the bits of `on`");
  for (uint8_t i = 0; i < kAlarmCount; ++i) alarms.set(static_cast<Alarm>(i), (on >> i) & 1u, now_ms);
}

}  // namespace compass
