#include "compass/alarms.h"

#include "compass/fixed_point.h"
#include "compass/words.h"

namespace compass {

COMPASS_NOINLINE void AlarmSet::set(Alarm a, bool active, uint32_t now_ms) {
  const uint8_t bit = mask(a);
  if (sent_age_ms(static_cast<uint8_t>(a), now_ms) >= kAlarmChangeMinMs) {
    change_sent_ = static_cast<uint8_t>(change_sent_ & ~bit);  // the spacing is over: before the age can wrap
  }
  if (((active_ & bit) != 0) != active) {
    active_ = static_cast<uint8_t>(active ? active_ | bit : active_ & ~bit);
    changed_ = static_cast<uint8_t>(changed_ | bit);
    acknowledged_ = static_cast<uint8_t>(acknowledged_ & ~bit);  // a new condition
    changed_ms_[static_cast<uint8_t>(a)] = now_ms;
  }
}

uint16_t alarm_number(Alarm a) { return static_cast<uint16_t>(static_cast<uint8_t>(a) + 1u); }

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
  alarms.set(Alarm::kFrontEndLost, lasted(front_ok_ms_, now, kFrontEndLostAfterMs), now_ms);

  if (pendulum_fresh) {
    pendulum_fresh_ms_ = now;
    if (x_sum != last_x_ || y_sum != last_y_) pendulum_changed_ms_ = now;
    last_x_ = x_sum;
    last_y_ = y_sum;
    have_reading_ = true;
  }
  const bool silent = lasted(pendulum_fresh_ms_, now, kPendulumSilentAfterMs);
  const bool stuck = lasted(pendulum_changed_ms_, now, kPendulumStuckAfterMs);
  alarms.set(Alarm::kPendulumFault, silent || stuck || (have_reading_ && at_rail(last_x_, last_y_)),
             now_ms);

  const bool vector = s.mode == HeadingMode::kVector;
  const bool calibrated = s.sensor.field != 0;
  const bool field_ok = !vector || !calibrated || !out.heading_valid ||
                        (out.field_permille >= 1000 - kDisturbancePermille &&
                         out.field_permille <= 1000 + kDisturbancePermille);
  if (field_ok) field_ok_ms_ = now;
  alarms.set(Alarm::kMagneticDisturbance, lasted(field_ok_ms_, now, kDisturbedAfterMs), now_ms);
  alarms.set(Alarm::kCalibration, settings_unsaved || (vector && !calibrated), now_ms);
  alarms.set(Alarm::kAccuracy, accuracy_caution, now_ms);
}

}  // namespace compass
