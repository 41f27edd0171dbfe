// The paper's experiments replayed through the firmware's main loop: the
// bytes on the simulated UART are parsed independently and held against
// what Park & Lee report.
//
// PaperRegression: the streams (tools/streams/make_paper_streams.py) are
// generated from the paper's own law, 1.1 counts per 0.1 deg and 0.9 deg of
// bearing per degree of pitch at 222.1 deg, so paper mode meets them by
// construction. They are regression tests of equation (5c) and of the
// firmware around it, not evidence that the method works on a ship.
// PaperOnShipMotion is that evidence, on the rigid-body generator.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "compass/heading_chain.h"
#include "nmea_check.h"
#include "replay.h"
#include "stream.h"

namespace {

using host::ReplayResult;
using host::StreamRow;

std::vector<StreamRow> load(const char* name) {
  return host::load_stream(std::string(COMPASS_TEST_DATA_DIR) + "/" + name);
}

// got - want folded into [-180, 180), snapped to the 0.01 deg grid so that
// bounds on sentences with 0.1 deg resolution are not decided by binary
// fractions.
double angle_error(double got, double want) {
  const double d = std::fmod(got - want + 540.0, 360.0) - 180.0;
  return std::round(d * 100.0) / 100.0;
}

struct Heading {
  uint32_t t_ms;
  std::optional<double> deg;  // nullopt: null field
  double true_pitch;
};

// The HDG sentences on the wire, each paired with the time it was built and
// the tilt in force then (from the trace, one row per HDG built).
std::vector<Heading> headings(const ReplayResult& r) {
  // Every sentence on the wire is checked; the HDGs are paired with the trace.
  std::vector<testsupport::Sentence> sentences;
  for (const auto& s : testsupport::parse_capture(r.uart)) {
    if (s.address == "HCHDG") sentences.push_back(s);
  }
  EXPECT_EQ(r.sentences_dropped, 0u);
  EXPECT_EQ(sentences.size(), r.trace.size());
  EXPECT_EQ(r.watchdog_timeouts, 0u);
  EXPECT_EQ(r.uart_fifo_overflows, 0u);
  EXPECT_EQ(r.i2c_protocol_violations, 0u);
  std::vector<Heading> out;
  for (size_t i = 0; i < std::min(sentences.size(), r.trace.size()); ++i) {
    EXPECT_EQ(sentences[i].address, "HCHDG");
    EXPECT_EQ(sentences[i].fields.size(), 5u);
    out.push_back(Heading{r.trace[i].t_ms, testsupport::number(sentences[i], 0),
                          r.trace[i].truth.true_pitch.value_or(0.0)});
    EXPECT_EQ(out.back().deg.has_value(), r.trace[i].valid);
    if (out.back().deg) {
      EXPECT_DOUBLE_EQ(*out.back().deg, r.trace[i].heading_deg);
    }
  }
  return out;
}

// The ADC completes its first reading 15 ms after power-up (adc_sampler.h),
// so the sentence of the very first cycle has no tilt to correct with.
constexpr uint32_t kFirstPendulumReadingMs = 15;

TEST(PaperRegression, TheFirstSentenceBeforeAnyPendulumReadingIsNull) {
  const auto rows = load("paper_fig6_tilt_0_3.csv");
  const auto hs = headings(host::replay(rows, compass::kPaperSettings));
  ASSERT_FALSE(hs.empty());
  EXPECT_LT(hs.front().t_ms, kFirstPendulumReadingMs);
  EXPECT_FALSE(hs.front().deg.has_value());
}

TEST(PaperRegression, Fig6TiltsUpToThreeDegreesStayWithin0p3OfLevel) {
  const auto rows = load("paper_fig6_tilt_0_3.csv");
  const auto hs = headings(host::replay(rows, compass::kPaperSettings));
  ASSERT_GT(hs.size(), 300u);
  double worst = 0;
  for (const auto& h : hs) {
    if (h.t_ms < kFirstPendulumReadingMs) continue;
    ASSERT_TRUE(h.deg.has_value()) << h.t_ms;
    worst = std::max(worst, std::abs(angle_error(*h.deg, 222.1)));
  }
  EXPECT_LE(worst, 0.3);
  std::printf("Fig. 6 stream, paper mode: worst |error| %.2f deg over %zu sentences\n",
              worst, hs.size());
}

TEST(PaperRegression, SentencesGoOutAtTenHertz) {
  const auto rows = load("paper_fig6_tilt_0_3.csv");
  const auto r = host::replay(rows, compass::kPaperSettings);
  ASSERT_GT(r.trace.size(), 2u);
  for (size_t i = 1; i < r.trace.size(); ++i) {
    EXPECT_EQ(r.trace[i].t_ms - r.trace[i - 1].t_ms, 100u);
  }
}

TEST(PaperRegression, RawModeShowsTheUncorrectedNineTenthsPerDegree) {
  const auto rows = load("paper_fig6_tilt_0_3.csv");
  compass::Settings s = compass::kPaperSettings;
  s.mode = compass::HeadingMode::kRaw;
  const auto hs = headings(host::replay(rows, s));
  // Held at 3 deg (t 16.5-21.5 s), after the filter settles.
  double sum = 0;
  int n = 0;
  for (const auto& h : hs) {
    if (h.t_ms >= 18000 && h.t_ms < 21500) {
      sum += angle_error(*h.deg, 222.1);
      ++n;
    }
  }
  ASSERT_GT(n, 20);
  EXPECT_NEAR(sum / n, 2.7, 0.1);
}

TEST(PaperRegression, Fig10FiveDegreesStaysWithin0p6AndLeavesTheTenthPerDegree) {
  const auto rows = load("paper_fig10_tilt_0_5.csv");
  const auto hs = headings(host::replay(rows, compass::kPaperSettings));
  double worst = 0;
  double held_sum = 0;
  int held_n = 0;
  for (const auto& h : hs) {
    if (h.t_ms < kFirstPendulumReadingMs) continue;
    ASSERT_TRUE(h.deg.has_value()) << h.t_ms;
    const double e = angle_error(*h.deg, 222.1);
    worst = std::max(worst, std::abs(e));
    if (h.t_ms >= 8000 && h.t_ms < 17000) {
      held_sum += e;
      ++held_n;
    }
  }
  EXPECT_LE(worst, 0.6);
  // Residual 0.1 deg per degree: 0.9 deg/deg sensed less 1 deg/deg removed.
  ASSERT_GT(held_n, 50);
  EXPECT_NEAR(held_sum / held_n, -0.5, 0.05);
}

TEST(PaperRegression, HeadingDitheringAcrossNorthStaysAtNorth) {
  const auto rows = load("north_dither.csv");
  // The stream really does dither across north.
  int below = 0, above = 0;
  for (const auto& r : rows) (*r.bearing_tenths > 1800 ? above : below)++;
  ASSERT_GT(above, 100);
  ASSERT_GT(below, 100);
  for (auto mode : {compass::HeadingMode::kPaper, compass::HeadingMode::kRaw}) {
    compass::Settings s = compass::kPaperSettings;
    s.mode = mode;
    for (const auto& h : headings(host::replay(rows, s))) {
      if (mode == compass::HeadingMode::kPaper && h.t_ms < kFirstPendulumReadingMs) continue;
      ASSERT_TRUE(h.deg.has_value()) << h.t_ms;
      EXPECT_LE(std::abs(angle_error(*h.deg, 0.0)), 0.2) << *h.deg << " at " << h.t_ms;
    }
  }
}

TEST(PaperRegression, NoStaleHeadingIsSentDuringAnI2cOutage) {
  const auto rows = load("i2c_outage.csv");
  const auto r = host::replay(rows, compass::kPaperSettings);
  int nulls = 0;
  for (const auto& h : headings(r)) {
    const auto& row = rows[host::row_at(rows, h.t_ms, 0)];
    if (h.t_ms < kFirstPendulumReadingMs) continue;
    if (!row.frontend_answers()) {
      EXPECT_FALSE(h.deg.has_value()) << "stale heading at " << h.t_ms;
      ++nulls;
    } else {
      ASSERT_TRUE(h.deg.has_value()) << h.t_ms;
      // 2 deg of tilt leaves the paper's 0.1 deg/deg residual: 221.9.
      EXPECT_LE(std::abs(angle_error(*h.deg, 221.9)), 0.3) << h.t_ms;
    }
  }
  EXPECT_EQ(nulls, 30);  // 3 s of outage at 10 Hz
  EXPECT_EQ(r.frontend_errors, 150u);  // 3 s of 50 Hz cycles
  EXPECT_EQ(r.watchdog_timeouts, 0u);
  EXPECT_EQ(r.i2c_protocol_violations, 0u);
}

// Peak-to-peak of a series, on the 0.001 grid (readings are 0.1 deg or
// 1/16 count, so this only removes binary-fraction noise).
double spread(const std::vector<double>& v) {
  const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
  return std::round((*hi - *lo) * 1000.0) / 1000.0;
}

TEST(PaperFilters, CutPotNoiseAndHeadingJitterAsTheFiguresShow) {
  // Run the chain at its 50 Hz cycle on each 5 s hold of the Fig. 6 stream,
  // skipping the first 1.5 s after the ramp while the filters settle.
  const auto rows = load("paper_fig6_tilt_0_3.csv");
  compass::HeadingChain chain(compass::kPaperSettings);
  for (int step = 0; step < 7; ++step) {
    const uint32_t hold_start = step * 5500;
    std::vector<double> pot_in, pot_out, hdg_in, hdg_out;
    for (uint32_t t = 0; t <= rows.back().t_ms; t += 20) {
      const auto& row = rows[host::row_at(rows, t, 0)];
      const auto& o = chain.step(compass::ChainInput{
          t, true, *row.bearing_tenths, row.s1, row.s2, true, static_cast<uint16_t>(row.pot_x * 16),
          static_cast<uint16_t>(row.pot_y * 16), 0});
      if (t >= hold_start + 1500 && t < hold_start + 5000) {
        pot_in.push_back(row.pot_x);
        pot_out.push_back(o.pot_x_q4 / 16.0);
        hdg_in.push_back(*row.bearing_tenths / 10.0);
        hdg_out.push_back(o.heading_cdeg / 100.0 + o.pitch_cdeg / 100.0);
      }
    }
    // Fig. 9: the pot's noise is 5-9 counts and the filter leaves 0-2.
    EXPECT_GE(spread(pot_in), 5) << step;
    EXPECT_LE(spread(pot_in), 9) << step;
    EXPECT_LE(spread(pot_out), 2.0) << step;
    // Fig. 8: about 0.5 deg of bearing jitter comes down to 0.1 deg.
    EXPECT_GE(spread(hdg_in), 0.4) << step;
    EXPECT_LE(spread(hdg_out), 0.1) << step;
    std::printf("hold %d: pot p-p %.3f -> %.3f counts, bearing p-p %.2f -> %.3f deg\n",
                step, spread(pot_in), spread(pot_out), spread(hdg_in), spread(hdg_out));
  }
}

// Paper mode on the rigid-body generator (tools/streams/scenarios/
// paper_headings.json): a level module pitched 5 deg at four headings.
// Subtracting the pitch removes the module's tilt error where it has the
// paper's sign, and doubles it where the frame gives it the opposite sign.
TEST(PaperOnShipMotion, RemovesThePitchWhereTheSignsAgreeAndDoublesItWhereNot) {
  const auto rows = load("paper_headings.csv");
  compass::Settings raw = compass::kPaperSettings;
  raw.mode = compass::HeadingMode::kRaw;
  const ReplayResult r_raw = host::replay(rows, raw), r_paper = host::replay(rows, compass::kPaperSettings);
  // The mean error over the last 2 s of each 5 s hold, per mode.
  auto hold_means = [](const ReplayResult& r) {
    std::vector<double> sum(8, 0.0), n(8, 0.0);
    for (const auto& t : r.trace) {
      if (!t.valid || t.t_ms % 5000 < 3000) continue;
      const size_t k = t.t_ms / 5000;
      if (k >= 8) continue;
      sum[k] += angle_error(t.heading_deg, *t.truth.true_heading);
      n[k] += 1;
    }
    for (size_t k = 0; k < 8; ++k) sum[k] /= n[k];
    return sum;
  };
  const std::vector<double> e_raw = hold_means(r_raw), e_paper = hold_means(r_paper);
  int removed = 0, doubled = 0;
  for (size_t k = 1; k < 8; k += 2) {  // the pitched holds
    const double tilt_raw = e_raw[k] - e_raw[k - 1], tilt_paper = e_paper[k] - e_paper[k - 1];
    std::printf("heading %5.1f, pitch 5: raw module %+.2f deg, paper mode %+.2f deg\n", 42.1 + 90.0 * (k / 2),
                tilt_raw, tilt_paper);
    if (tilt_raw > 3.5 && std::abs(tilt_paper) < 0.3 * tilt_raw) ++removed;
    if (tilt_raw < -3.5 && tilt_paper < 1.7 * tilt_raw) ++doubled;
  }
  EXPECT_EQ(removed, 2);  // 42.1 and 132.1 deg
  EXPECT_EQ(doubled, 2);  // 222.1 and 312.1 deg: this frame's sign is opposite the paper's there
}

}  // namespace
