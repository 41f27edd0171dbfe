// The sentences of the heading-transmitter interface, field by field against
// the IEC 61162-1 layouts, and the corrections they carry.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "compass/corrections.h"
#include "compass/outputs.h"
#include "compass/sentences.h"
#include "compass/settings.h"
#include "nmea_check.h"

namespace compass {
namespace {

testsupport::Sentence one(const nmea::SentenceBuilder& b) {
  const auto s = testsupport::parse_capture(std::string(b.data(), b.size()));
  EXPECT_EQ(s.size(), 1u);
  return s.empty() ? testsupport::Sentence{} : s.front();
}

TEST(Sentences, HdmHdtThsRotLayouts) {
  nmea::SentenceBuilder b;
  ASSERT_TRUE(build_hdm(b, Tenths{true, 2215}));
  auto s = one(b);
  EXPECT_EQ(s.address, "HCHDM");
  EXPECT_EQ(s.fields, (std::vector<std::string>{"221.5", "M"}));
  ASSERT_TRUE(build_hdt(b, Tenths{true, 5}));
  s = one(b);
  EXPECT_EQ(s.address, "HCHDT");
  EXPECT_EQ(s.fields, (std::vector<std::string>{"0.5", "T"}));
  ASSERT_TRUE(build_ths(b, Tenths{true, 3599}, 'A'));
  EXPECT_EQ(one(b).fields, (std::vector<std::string>{"359.9", "A"}));
  ASSERT_TRUE(build_rot(b, true, -1234));
  s = one(b);
  EXPECT_EQ(s.address, "HCROT");
  EXPECT_EQ(s.fields, (std::vector<std::string>{"-123.4", "A"}));
}

TEST(Sentences, InvalidDataIsNullNeverStale) {
  nmea::SentenceBuilder b;
  ASSERT_TRUE(build_hdt(b, Tenths{false, 1234}));
  EXPECT_EQ(one(b).fields, (std::vector<std::string>{"", "T"}));
  ASSERT_TRUE(build_ths(b, Tenths{false, 1234}, 'A'));
  EXPECT_EQ(one(b).fields, (std::vector<std::string>{"", "V"}));  // mode V: not valid
  ASSERT_TRUE(build_rot(b, false, 99));
  EXPECT_EQ(one(b).fields, (std::vector<std::string>{"", "V"}));
}

TEST(Sentences, AlrCarriesNumberConditionAcknowledgementAndText) {
  nmea::SentenceBuilder b;
  ASSERT_TRUE(build_alr(b, false, 0, 3, true, false, "MAGNETIC, DISTURBANCE*"));
  const auto s = one(b);
  EXPECT_EQ(s.address, "HCALR");
  // Reserved characters in the text become spaces.
  EXPECT_EQ(s.fields, (std::vector<std::string>{"", "003", "A", "V", "MAGNETIC  DISTURBANCE "}));
}

TEST(Sentences, LongestFormsFitTheirStatedMaxima) {
  nmea::SentenceBuilder b;
  ASSERT_TRUE(build_hdg(b, HdgData{{true, 3599}, {true, -450}, {true, -1800}}));
  EXPECT_EQ(b.size(), kMaxHdgLength);
  ASSERT_TRUE(build_rot(b, true, -99999));
  EXPECT_EQ(b.size(), kMaxRotLength);
  ASSERT_TRUE(build_ths(b, Tenths{true, 3599}, 'A'));
  EXPECT_EQ(b.size(), kMaxThsLength);
  ASSERT_TRUE(build_alr(b, false, 0, 3, true, false, "NOT CALIBRATED"));
  EXPECT_LE(b.size(), kMaxAlrLength);
}

TEST(Deviation, InterpolatesBetweenPointsAndAcrossNorth) {
  int16_t card[kDeviationPoints] = {};
  for (int i = 0; i < kDeviationPoints; ++i) {
    card[i] = static_cast<int16_t>(std::lround(30 * std::sin(i * 10.0 * M_PI / 180)));
  }
  card[35] = 50;
  card[0] = -20;
  for (int32_t h = 0; h < 36000; h += 7) {
    const int i = h / 1000, j = (i + 1) % 36;
    const double ref = card[i] + (card[j] - card[i]) * (h - i * 1000) / 1000.0;
    ASSERT_NEAR(deviation_tenths(card, h), ref, 0.5) << h;
  }
  EXPECT_EQ(deviation_tenths(card, 35500), 15);  // halfway from 5.0 to -2.0
  EXPECT_EQ(deviation_tenths(card, -500), 15);   // the same heading
}

TEST(Variation, RmcLapsesToTheHandValueOrToNothing) {
  Variation v;
  EXPECT_FALSE(v.at(0, 1000, false, 0).valid);
  EXPECT_EQ(v.at(0, 1000, true, -75).tenths, -75);
  v.from_rmc(123, 5000);
  auto x = v.at(5500, 1000, true, -75);
  EXPECT_TRUE(x.valid && x.from_rmc);
  EXPECT_EQ(x.tenths, 123);
  x = v.at(6001, 1000, true, -75);  // lapsed: the hand value
  EXPECT_FALSE(x.from_rmc);
  EXPECT_EQ(x.tenths, -75);
  EXPECT_FALSE(v.at(6001, 1000, false, 0).valid);  // lapsed, no hand value: null
}

TEST(Bandwidth, ASentenceSetThe4800BaudLineCannotCarryIsRefused) {
  Settings s = kDefaultSettings;
  EXPECT_EQ(validate(s), SettingsError::kNone);
  EXPECT_LE(sentence_bytes_per_second(s) * 10, 4800u * 8 / 10);
  s.sentence_period_ms[compass::kHdmPeriod] = s.sentence_period_ms[compass::kHdtPeriod] = s.sentence_period_ms[compass::kThsPeriod] = s.sentence_period_ms[compass::kRotPeriod] = 100;
  EXPECT_EQ(validate(s), SettingsError::kBandwidth);  // ~1100 bytes/s > 384
  s.baud = 38400;
  EXPECT_EQ(validate(s), SettingsError::kNone);  // IEC 61162-2 carries it
}

// How many of each sentence `cycles` control cycles send, no alarm due.
// line_baud: the line as it is open; 0 for the settings' own BAUD.
std::map<std::string, int> sent_in(const Settings& s, int cycles, std::vector<std::string>* order = nullptr,
                                   uint32_t line_baud = 0, int held_from = -1, int held_to = -1) {
  Outputs o;
  o.configure(s, line_baud != 0 ? line_baud : s.baud);
  AlarmSet alarms;
  ChainOutput out{};
  out.heading_valid = out.tilt_valid = true;
  std::map<std::string, int> n;
  for (int i = 0; i < cycles; ++i) {
    o.begin_cycle(out, s, Variation::Value{false, false, 0, Variation::Source::kNone});
    const uint32_t now = static_cast<uint32_t>(s.control_period_ms) * i;
    if (i >= held_from && i < held_to) o.hold_slot();
    nmea::SentenceBuilder b;
    std::string cycle;
    while (o.next(b, out, alarms, Utc{}, now, s)) {
      const std::string address = one(b).address;
      ++n[address];
      cycle += address.substr(2) + " ";
    }
    if (order != nullptr) order->push_back(cycle);
  }
  return n;
}

TEST(Slots, WhatValidateAcceptsGoesOutAtItsPeriod) {
  // Every sentence as often as it is set, for sets at the edge of the
  // slots: at 4800 one slot a HDG, at 38400 one a cycle.
  struct Case {
    uint32_t baud;
    uint16_t hdg, hdm, hdt, ths, rot, xdr;
  };
  const Case cases[] = {
      {4800, 100, 0, 1000, 1000, 2000, 0},      // the default set: 2.5 of 10 slots a second
      {4800, 200, 0, 1000, 1000, 0, 1000},      // README's 4800 set with XDR: 3 of 5
      {4800, 200, 0, 0, 0, 0, 200},             // XDR at HDG's pace: 5 of 5
      {38400, 100, 0, 0, 0, 0, 20},             // the pendulum's release test: XDR every cycle
      {38400, 100, 100, 100, 100, 100, 0},      // 40 of 50
      {38400, 40, 0, 1000, 1000, 2000, 40},     // 27.5 of 50
  };
  for (const Case& c : cases) {
    Settings s = kDefaultSettings;
    s.baud = c.baud;
    s.sentence_period_ms[compass::kHdgPeriod] = c.hdg;
    s.sentence_period_ms[compass::kHdmPeriod] = c.hdm;
    s.sentence_period_ms[compass::kHdtPeriod] = c.hdt;
    s.sentence_period_ms[compass::kThsPeriod] = c.ths;
    s.sentence_period_ms[compass::kRotPeriod] = c.rot;
    s.sentence_period_ms[compass::kXdrPeriod] = c.xdr;
    ASSERT_EQ(validate(s), SettingsError::kNone) << c.baud << " " << c.hdg << " " << c.xdr;
    const int cycles = 1000;  // 20 s
    auto n = sent_in(s, cycles);
    const auto expect = [&](uint16_t period) { return period == 0 ? 0 : cycles * 20 / period; };
    EXPECT_EQ(n["HCHDG"], expect(c.hdg));
    EXPECT_EQ(n["HCHDM"], expect(c.hdm)) << c.baud << " " << c.hdg;
    EXPECT_EQ(n["HCHDT"], expect(c.hdt)) << c.baud << " " << c.hdg;
    EXPECT_EQ(n["HCTHS"], expect(c.ths)) << c.baud << " " << c.hdg;
    EXPECT_EQ(n["HCROT"], expect(c.rot)) << c.baud << " " << c.hdg;
    EXPECT_EQ(n["HCXDR"], expect(c.xdr)) << c.baud << " " << c.hdg;
  }
}

TEST(Slots, At4800TheSlotIs40msAfterHdgAndAt38400EveryCycle) {
  Settings s = kDefaultSettings;
  s.sentence_period_ms[compass::kHdtPeriod] = s.sentence_period_ms[compass::kThsPeriod] = s.sentence_period_ms[compass::kRotPeriod] = 0;
  s.sentence_period_ms[compass::kXdrPeriod] = 100;
  std::vector<std::string> order;
  sent_in(s, 10, &order);
  EXPECT_EQ(order, (std::vector<std::string>{"HDG ", "", "XDR ", "", "", "HDG ", "", "XDR ", "", ""}));
  s.baud = 38400;
  s.sentence_period_ms[compass::kHdgPeriod] = 100;
  s.sentence_period_ms[compass::kXdrPeriod] = 20;
  order.clear();
  sent_in(s, 6, &order);
  EXPECT_EQ(order, (std::vector<std::string>{"HDG XDR ", "XDR ", "XDR ", "XDR ", "XDR ", "HDG XDR "}));
  // BAUD,38400 set, the line still at 4800 until the next start: its slots
  // are still 4800's.
  s.sentence_period_ms[compass::kXdrPeriod] = 100;
  order.clear();
  sent_in(s, 10, &order, 4800);
  EXPECT_EQ(order, (std::vector<std::string>{"HDG ", "", "XDR ", "", "", "HDG ", "", "XDR ", "", ""}));
}

// While a command's reply waits for room (Firmware::background), the
// cycles carry HDG alone; what was due waits for the next open slot.
TEST(Slots, AHeldSlotCarriesHdgAloneAndItsSentenceWaitsNotLost) {
  Settings s = kDefaultSettings;
  s.sentence_period_ms[compass::kHdtPeriod] = s.sentence_period_ms[compass::kThsPeriod] = s.sentence_period_ms[compass::kRotPeriod] = 0;
  s.sentence_period_ms[compass::kXdrPeriod] = 100;
  std::vector<std::string> order;
  sent_in(s, 15, &order, 0, 0, 8);  // cycles 0-7 held
  EXPECT_EQ(order, (std::vector<std::string>{"HDG ", "", "", "", "", "HDG ", "", "", "", "", "HDG ", "",
                                             "XDR ", "", ""}));
}

TEST(Slots, MoreDueThanTheSlotsIsRefused) {
  Settings s = kDefaultSettings;
  s.sentence_period_ms[compass::kHdgPeriod] = 200;  // 5 slots a second at 4800
  s.sentence_period_ms[compass::kHdtPeriod] = 200;  // 5 + THS 1 + ROT 0.5 due: one would wait and merge with its next
  EXPECT_LE(sentence_bytes_per_second(s) * 10, 4800u * 8 / 10);  // the line itself carries them
  EXPECT_EQ(validate(s), SettingsError::kSlots);
  s.sentence_period_ms[compass::kThsPeriod] = s.sentence_period_ms[compass::kRotPeriod] = 0;
  EXPECT_EQ(validate(s), SettingsError::kNone);
  Settings f = kDefaultSettings;
  f.baud = 38400;
  f.sentence_period_ms[compass::kXdrPeriod] = 20;  // 50 a second, and HDT, THS and ROT besides
  EXPECT_EQ(validate(f), SettingsError::kSlots);
  f.sentence_period_ms[compass::kHdtPeriod] = f.sentence_period_ms[compass::kThsPeriod] = f.sentence_period_ms[compass::kRotPeriod] = 0;
  EXPECT_EQ(validate(f), SettingsError::kNone);
}

}  // namespace
}  // namespace compass

namespace compass {
namespace {

TEST(Rot, IsTheRateOfTurnThroughNorthUnfooledByTheWrap) {
  Settings s = kDefaultSettings;
  s.rot_damping_ds = 1;  // 0.1 s: the wrap is the point here, not the damping
  Outputs o;
  o.configure(s, s.baud);
  AlarmSet alarms;
  ChainOutput out{};
  out.heading_valid = true;
  double worst = 0;
  for (int i = 0; i < 400; ++i) {
    // 20 deg/s at 50 Hz: 40 centidegrees a cycle, through north at i = 125.
    out.heading_cdeg = (31000 + 40 * i) % 36000;
    o.begin_cycle(out, s, Variation::Value{false, false, 0, Variation::Source::kNone});
    nmea::SentenceBuilder b;
    while (o.next(b, out, alarms, Utc{}, 20u * i, s)) {
    }
    if (i > 20) {
      ASSERT_TRUE(o.rot_valid());
      worst = std::max(worst, std::abs(o.rot_tenths_per_minute() - 12000.0));
    }
  }
  EXPECT_LE(worst, 1.0);  // 1200.0 deg/min, to a tenth
  // Turning to port the other way round north: negative.
  for (int i = 0; i < 100; ++i) {
    out.heading_cdeg = (36000 + 500 - 40 * i) % 36000;
    o.begin_cycle(out, s, Variation::Value{false, false, 0, Variation::Source::kNone});
  }
  EXPECT_NEAR(o.rot_tenths_per_minute(), -12000, 1);
}

}  // namespace
}  // namespace compass
