#include "compass/heading_chain.h"

#include <gtest/gtest.h>

#include <cstdlib>

namespace compass {
namespace {

ChainInput sample(uint32_t t, uint16_t bearing_tenths, uint16_t pot_x_counts,
                  bool frontend_ok = true) {
  return ChainInput{t, frontend_ok, bearing_tenths, 0, 0, true,
                    static_cast<uint16_t>(pot_x_counts * 16), 492 * 16, 0};
}

TEST(PaperCorrection, IsEquation5cWrappedOntoTheCard) {
  EXPECT_EQ(paper_corrected_cdeg(22480, 300), 22180);
  EXPECT_EQ(paper_corrected_cdeg(100, 300), 35800);  // 1.0 - 3.0 = 358.0
  EXPECT_EQ(paper_corrected_cdeg(35900, -300), 200);
}

TEST(HeadingChain, CorrectsThePapersThreeDegreeReading) {
  // At 3 deg the module reads 222.1 + 2.7 = 224.8 and the pot 492 + 33.
  HeadingChain chain(kPaperSettings);
  ChainOutput out{};
  for (uint32_t t = 0; t < 2000; t += 20) out = chain.step(sample(t, 2248, 525));
  ASSERT_TRUE(out.heading_valid);
  EXPECT_EQ(out.pitch_cdeg, 300);
  EXPECT_EQ(out.roll_cdeg, 0);
  EXPECT_EQ(out.heading_cdeg, 22180);  // 224.8 - 3.0
}

TEST(HeadingChain, RawModeLeavesTheBearingUncorrected) {
  Settings s = kPaperSettings;
  s.mode = HeadingMode::kRaw;
  HeadingChain chain(s);
  ChainOutput out{};
  for (uint32_t t = 0; t < 2000; t += 20) out = chain.step(sample(t, 2248, 525));
  EXPECT_EQ(out.heading_cdeg, 22480);
}

TEST(HeadingChain, AFailedReadGivesNoHeadingThatCycle) {
  HeadingChain chain(kPaperSettings);
  chain.step(sample(0, 2221, 492));
  EXPECT_TRUE(chain.output().heading_valid);
  chain.step(sample(20, 2221, 492, false));
  EXPECT_FALSE(chain.output().heading_valid);
  chain.step(sample(40, 2221, 492));
  EXPECT_TRUE(chain.output().heading_valid);
}

TEST(HeadingChain, AnOutOfRangeBearingIsNotAHeading) {
  HeadingChain chain(kPaperSettings);
  chain.step(sample(0, 3600, 492));
  EXPECT_FALSE(chain.output().heading_valid);
}

TEST(HeadingChain, PaperModeNeedsThePendulum) {
  HeadingChain chain(kPaperSettings);
  ChainInput in = sample(0, 2221, 492);
  in.pendulum_ok = false;
  chain.step(in);
  EXPECT_FALSE(chain.output().heading_valid);
  EXPECT_FALSE(chain.output().tilt_valid);
}

TEST(HeadingChain, RestartsTheFilterAfterAnOutageInsteadOfSlewingFromOldData) {
  HeadingChain chain(kPaperSettings);
  for (uint32_t t = 0; t < 2000; t += 20) chain.step(sample(t, 900, 492));
  // A short miss keeps the memory: the next heading is still near 90.
  chain.step(sample(2100, 2700, 492));
  EXPECT_LT(chain.output().heading_cdeg, 9000 + 2000);
  for (uint32_t t = 2120; t < 4000; t += 20) chain.step(sample(t, 900, 492));
  // A long outage: the first heading after it is the new sample itself.
  chain.step(sample(4000 + HeadingChain::kReseedAfterMs + 1, 2700, 492));
  EXPECT_EQ(chain.output().heading_cdeg, 27000);
}

TEST(HeadingChain, VectorModeSurvivesReadingsNoShipGives) {
  // Found by fuzz_chain: a pot that jumps 80 deg every cycle, a 50 m
  // arm, a speed of 655 m/s and sensor words at their limits overflowed the
  // arm's acceleration, the field's permille and, past 45 deg, the heading's
  // own vertical term. Under UBSan (no recovery) any of them ends the test.
  Settings s = kDefaultSettings;
  s.mode = HeadingMode::kVector;
  s.arm_dm[0] = 500;
  s.arm_dm[1] = -500;
  s.arm_dm[2] = 500;
  s.pend_fn_chz = 20;
  s.pend_zeta_pct = 200;
  s.sensor = SensorCalibration{0, 0, kGainOne, 0, kGainOne, static_cast<uint16_t>(kCalibratedField)};
  ASSERT_EQ(validate(s), SettingsError::kNone);
  HeadingChain chain(s);
  uint32_t seed = 1;
  const auto next = [&seed] { return seed = seed * 1103515245u + 12345u; };
  int headings = 0;
  for (uint32_t k = 0; k < 5000; ++k) {
    const uint32_t r = next();
    const bool wild = (k / 500) % 2 == 1;
    // Wild: +-40 deg of pot (within the 45 deg the heading allows), swapped every cycle.
    const uint16_t pot = static_cast<uint16_t>(wild ? ((k & 1) ? (492 + 440) * 16 : (492 - 440) * 16) : 492 * 16 + (r & 255));
    const ChainInput in{k * 20, true, static_cast<uint16_t>(r % 3600),
                        static_cast<int16_t>(wild ? ((r & 2) ? 32767 : -32768) : 600),
                        static_cast<int16_t>(wild ? ((r & 4) ? 32767 : -32768) : -300), true, pot,
                        static_cast<uint16_t>(wild ? 984 * 16 - pot : 492 * 16), static_cast<uint16_t>(wild ? 65535 : 700)};
    const ChainOutput& out = chain.step(in);
    if (out.heading_valid) {
      ++headings;
      EXPECT_GE(out.heading_cdeg, 0);
      EXPECT_LT(out.heading_cdeg, 36000);
      EXPECT_LE(std::abs(out.pitch_cdeg), kMaxTiltCdeg);
      EXPECT_LE(std::abs(out.roll_cdeg), kMaxTiltCdeg);
    }
  }
  EXPECT_GT(headings, 1000);  // the calm stretches between still give headings
}

}  // namespace
}  // namespace compass
