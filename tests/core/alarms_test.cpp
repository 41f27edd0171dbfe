// The alarms' conditions and their ALR announcements.
#include "compass/alarms.h"

#include <gtest/gtest.h>

#include <vector>

#include "compass/heading_chain.h"

namespace compass {
namespace {

struct Step {
  bool front_ok = true, fresh = true;
  uint16_t x = 492 * 16, y = 492 * 16;
  int32_t field_permille = 1000;
};

class AlarmsTest : public ::testing::Test {
 protected:
  void run(uint32_t from_ms, uint32_t to_ms, const Step& st, const Settings& s = kDefaultSettings) {
    for (uint32_t t = from_ms; t < to_ms; t += 20) {
      ChainOutput out{};
      out.heading_valid = true;
      out.field_permille = st.field_permille;
      monitor.update(alarms, s, st.front_ok, st.fresh, st.x, st.y, out, t);
      // Vary the pot a little unless a test wants it stuck.
      if (!stuck) {
        monitor.update(alarms, s, st.front_ok, st.fresh, static_cast<uint16_t>(st.x + (t / 20) % 2),
                       st.y, out, t);
      }
    }
  }
  AlarmSet alarms;
  AlarmMonitor monitor;
  bool stuck = false;
};

Settings calibrated() {
  Settings s = kDefaultSettings;
  s.sensor.field = static_cast<uint16_t>(kCalibratedField);
  return s;
}

TEST_F(AlarmsTest, FrontEndLostAfterASecondAndClearedOnItsReturn) {
  run(0, 1000, Step{});
  EXPECT_FALSE(alarms.active(Alarm::kFrontEndLost));
  Step silent;
  silent.front_ok = false;
  run(1000, 1980, silent);
  EXPECT_FALSE(alarms.active(Alarm::kFrontEndLost));  // not yet a second
  run(1980, 2100, silent);
  EXPECT_TRUE(alarms.active(Alarm::kFrontEndLost));
  run(2100, 2120, Step{});
  EXPECT_FALSE(alarms.active(Alarm::kFrontEndLost));
}

// The monitor keeps its times as the low 16 bits of the ms clock: a
// condition that lasts past 65.536 s, the clock's wrap, must not read young
// again.
TEST_F(AlarmsTest, AConditionLastingLongerThanTheClocksWrapStaysRaisedUntilItEnds) {
  run(0, 1000, Step{});
  Step silent;
  silent.front_ok = false;
  silent.fresh = false;
  for (uint32_t t = 1000; t < 200000; t += 1000) {
    run(t, t + 1000, silent);
    if (t + 1000 >= 2100) {
      ASSERT_TRUE(alarms.active(Alarm::kFrontEndLost)) << "at " << t + 1000 << " ms";
      ASSERT_TRUE(alarms.active(Alarm::kPendulumFault)) << "at " << t + 1000 << " ms";
    }
  }
  run(200000, 200040, Step{});  // the pot moves again
  EXPECT_FALSE(alarms.active(Alarm::kFrontEndLost));
  EXPECT_FALSE(alarms.active(Alarm::kPendulumFault));
  stuck = true;
  run(200020, 400000, Step{});
  EXPECT_TRUE(alarms.active(Alarm::kPendulumFault));  // stuck for 200 s, three wraps
  stuck = false;
  run(400000, 400040, Step{});
  EXPECT_FALSE(alarms.active(Alarm::kPendulumFault));
}

TEST_F(AlarmsTest, AnnouncedAtOnceOnChangeThenEveryThirtySecondsAndOnceCleared) {
  Alarm a;
  alarms.set(Alarm::kMagneticDisturbance, true, 0);
  ASSERT_TRUE(alarms.due(0, a));
  EXPECT_EQ(a, Alarm::kMagneticDisturbance);
  alarms.announced(a, 0);
  EXPECT_FALSE(alarms.due(29999, a));
  EXPECT_TRUE(alarms.due(30000, a));  // repeated while active
  alarms.announced(a, 30000);
  alarms.set(Alarm::kMagneticDisturbance, false, 0);
  ASSERT_TRUE(alarms.due(30020, a));  // the clearing announcement, once
  EXPECT_FALSE(alarms.active(a));
  alarms.announced(a, 30020);
  EXPECT_FALSE(alarms.due(120000, a));  // and no more
}

TEST_F(AlarmsTest, PendulumAtARailOrStuckOrSilent) {
  Step rail;
  rail.x = 1022 * 16;
  run(0, 40, rail);
  EXPECT_TRUE(alarms.active(Alarm::kPendulumFault));
  run(40, 100, Step{});
  EXPECT_FALSE(alarms.active(Alarm::kPendulumFault));
  stuck = true;
  run(100, 10200, Step{});
  EXPECT_TRUE(alarms.active(Alarm::kPendulumFault));  // bit-identical for 10 s
  stuck = false;
  run(10200, 10300, Step{});
  EXPECT_FALSE(alarms.active(Alarm::kPendulumFault));
  Step none;
  none.fresh = false;
  run(10300, 10500, none);
  EXPECT_TRUE(alarms.active(Alarm::kPendulumFault));  // no reading for 100 ms
}

TEST_F(AlarmsTest, MagneticDisturbanceWhenTheFieldIsOffItsCalibratedStrength) {
  Step strong;
  strong.field_permille = 1200;
  run(0, 900, strong, calibrated());
  EXPECT_FALSE(alarms.active(Alarm::kMagneticDisturbance));
  run(900, 1100, strong, calibrated());
  EXPECT_TRUE(alarms.active(Alarm::kMagneticDisturbance));
  run(1100, 1200, Step{}, calibrated());
  EXPECT_FALSE(alarms.active(Alarm::kMagneticDisturbance));
}

TEST_F(AlarmsTest, CalibrationMissingInVectorModeOnly) {
  run(0, 40, Step{});
  EXPECT_TRUE(alarms.active(Alarm::kCalibration));
  run(40, 80, Step{}, calibrated());
  EXPECT_FALSE(alarms.active(Alarm::kCalibration));
  run(80, 120, Step{}, kPaperSettings);
  EXPECT_FALSE(alarms.active(Alarm::kCalibration));
}

// A unit whose storage held no valid copy runs on the defaults until a
// SAVE: its calibration alarm stays on, even once a swing has calibrated
// it, and with one owner it never flips (the ALR flood).
TEST_F(AlarmsTest, UnsavedDefaultsKeepTheCalibrationAlarmOnWithoutAFlip) {
  for (uint32_t t = 0; t < 2000; t += 20) {
    ChainOutput out{};
    out.heading_valid = true;
    out.field_permille = 1000;
    monitor.update(alarms, calibrated(), true, true, static_cast<uint16_t>(492 * 16 + (t / 20) % 2), 492 * 16,
                   out, t, /*settings_unsaved=*/true);
    EXPECT_TRUE(alarms.active(Alarm::kCalibration)) << t;
    EXPECT_EQ(alarms.changed_ms(Alarm::kCalibration), 0u) << t;  // set once, at the first cycle
  }
}

// A condition that flips every cycle is announced once a second, with the
// state it has then; the first announcement is at once.
TEST_F(AlarmsTest, AConditionFlippingEveryCycleIsAnnouncedOnceASecond) {
  std::vector<uint32_t> sent;
  for (uint32_t t = 0; t < 5000; t += 20) {
    alarms.set(Alarm::kMagneticDisturbance, (t / 20) % 2 == 0, t);
    Alarm a;
    if (alarms.due(t, a)) {
      EXPECT_EQ(a, Alarm::kMagneticDisturbance);
      alarms.announced(a, t);
      sent.push_back(t);
    }
  }
  ASSERT_FALSE(sent.empty());
  EXPECT_EQ(sent.front(), 0u);
  // Once a second (README): a second apart to the cycle, neither sooner
  // nor a cycle later, so that a change is never held longer than a second.
  for (size_t i = 1; i < sent.size(); ++i) EXPECT_EQ(sent[i] - sent[i - 1], 1000u) << i;
  EXPECT_EQ(sent.size(), 5u);  // 0, 1, 2, 3 and 4 s: the change is not lost
}

}  // namespace
}  // namespace compass
