// BAM (issue 35 §2, docs/alerts.md): each sentence field by field against
// the layout docs/alerts.md §1 gives (hand-written expectations, not the
// project's formatter), and the alert state machine against §3's table,
// cell by cell.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "compass/alarms.h"
#include "compass/nmea.h"
#include "compass/sentences.h"
#include "compass/settings.h"

namespace compass {
namespace {

// The sentence's fields after its address, its checksum checked by a XOR
// written here, and its length with CR LF (at most 82, §1).
std::vector<std::string> fields_of(const nmea::SentenceBuilder& b, const char* address) {
  const std::string line(b.data(), b.size());
  EXPECT_LE(line.size(), 82u) << line;
  EXPECT_EQ(line.substr(line.size() - 2), "\r\n") << line;
  const size_t star = line.find('*');
  EXPECT_NE(star, std::string::npos) << line;
  unsigned x = 0;
  for (size_t i = 1; i < star; ++i) x ^= static_cast<unsigned char>(line[i]);
  char hex[3];
  std::snprintf(hex, sizeof hex, "%02X", x);
  EXPECT_EQ(line.substr(star + 1, 2), hex) << line;
  std::vector<std::string> f;
  std::string body = line.substr(1, star - 1);
  size_t at = 0;
  for (;;) {
    const size_t comma = body.find(',', at);
    f.push_back(body.substr(at, comma == std::string::npos ? std::string::npos : comma - at));
    if (comma == std::string::npos) break;
    at = comma + 1;
  }
  EXPECT_EQ(f[0], address) << line;
  f.erase(f.begin());
  return f;
}

// An alarm set whose alarm `a` changed `changes` times (the first raises
// it), each change announced with BAM: its revision is `changes`.
AlarmSet changed(Alarm a, int changes) {
  AlarmSet s;
  uint32_t t = 0;
  for (int k = 0; k < changes; ++k) {
    t += 2000;
    s.set(a, k % 2 == 0, t);
    s.announced(a, t, true);
  }
  return s;
}

TEST(BamSentences, AlfFieldByField) {
  nmea::SentenceBuilder b;
  // 001 SENSOR LOST, a warning, active-unacknowledged, its first ALF, at 12:34:56.78.
  const uint32_t cs = ((12u * 60u + 34u) * 60u + 56u) * 100u + 78u;
  AlarmSet w = changed(Alarm::kFrontEndLost, 1);
  ASSERT_TRUE(build_alf(b, w, Alarm::kFrontEndLost, true, cs));
  const std::vector<std::string> f = fields_of(b, "HCALF");
  const std::vector<std::string> want = {"1",   "1",     "0", "123456.78", "B", "W", "V",
                                         "KMZ", "10001", "1", "1",         "0", "SENSOR LOST"};
  EXPECT_EQ(f, want);  // 13 fields: total, number, message id, time, category, priority, state,
                       // mnemonic, identifier, instance, revision, escalation, title
  // The next message's identifier; UTC not known: the time null; a
  // caution's state A; a two-digit revision.
  AlarmSet c = changed(Alarm::kAccuracy, 41);
  ASSERT_TRUE(build_alf(b, c, Alarm::kAccuracy, false, 0));
  ASSERT_TRUE(build_alf(b, c, Alarm::kAccuracy, false, 0));
  const std::vector<std::string> g = fields_of(b, "HCALF");
  EXPECT_EQ(g, (std::vector<std::string>{"1", "1", "1", "", "B", "C", "A", "KMZ", "10005", "1", "41", "0",
                                          "HDG ACCURACY"}));
}

TEST(BamSentences, AlfLongestIsTheBudgetsFigure) {
  // §5: the longest the unit sends, 004 NOT CALIBRATED at 23:59:59.99,
  // message 9, revision 99 (a warning's W and escalation digit are as long
  // as a caution's C and 0).
  nmea::SentenceBuilder b;
  AlarmSet s = changed(Alarm::kCalibration, 99);
  for (int k = 0; k < 9; ++k) s.next_alf_sequence();
  ASSERT_TRUE(build_alf(b, s, Alarm::kCalibration, true, 8639999u));
  EXPECT_EQ(b.size(), kMaxAlfLength);
  const std::string line(b.data(), b.size());
  EXPECT_EQ(line.substr(0, line.find('*')), "$HCALF,1,1,9,235959.99,B,C,A,KMZ,10004,1,99,0,NOT CALIBRATED");
}

TEST(BamSentences, AlcFieldByField) {
  nmea::SentenceBuilder b;
  const uint8_t revisions[kAlarmCount] = {7, 1, 99, 12, 3};
  // No alert: `$HCALC,01,01,nn,0`.
  ASSERT_TRUE(build_alc(b, 1, 1, 5, 0, revisions));
  EXPECT_EQ(fields_of(b, "HCALC"), (std::vector<std::string>{"01", "01", "05", "0"}));
  // 001 and 004: two entries of four fields each.
  ASSERT_TRUE(build_alc(b, 1, 1, 42, 0b01001, revisions));
  EXPECT_EQ(fields_of(b, "HCALC"), (std::vector<std::string>{"01", "01", "42", "2", "KMZ", "10001", "1", "7", "KMZ",
                                                              "10004", "1", "12"}));
  // Five: four in the first sentence (82 characters with two-digit
  // revisions), the fifth in the second, the same message identifier.
  const uint8_t wide[kAlarmCount] = {10, 11, 12, 13, 14};
  ASSERT_TRUE(build_alc(b, 2, 1, 99, 0b01111, wide));
  EXPECT_EQ(b.size(), 82u);
  EXPECT_EQ(fields_of(b, "HCALC"),
            (std::vector<std::string>{"02", "01", "99", "4", "KMZ", "10001", "1", "10", "KMZ", "10002", "1", "11",
                                      "KMZ", "10003", "1", "12", "KMZ", "10004", "1", "13"}));
  const uint8_t first = b.size();
  ASSERT_TRUE(build_alc(b, 2, 2, 99, 0b10000, wide));
  EXPECT_EQ(fields_of(b, "HCALC"), (std::vector<std::string>{"02", "02", "99", "1", "KMZ", "10005", "1", "14"}));
  EXPECT_EQ(first + b.size(), kMaxAlcLength);
}

TEST(BamSentences, ArcAndHbtFieldByField) {
  nmea::SentenceBuilder b;
  ASSERT_TRUE(build_arc(b, 10009, 1, 'A'));
  EXPECT_EQ(fields_of(b, "HCARC"), (std::vector<std::string>{"", "KMZ", "10009", "1", "A"}));
  ASSERT_TRUE(build_arc(b, 10001, 0, 'S'));  // the ACN's instance was null
  EXPECT_EQ(fields_of(b, "HCARC"), (std::vector<std::string>{"", "KMZ", "10001", "", "S"}));
  ASSERT_TRUE(build_hbt(b, 60, true, 0));
  EXPECT_EQ(fields_of(b, "HCHBT"), (std::vector<std::string>{"60", "A", "0"}));
  ASSERT_TRUE(build_hbt(b, 255, false, 9));
  EXPECT_EQ(fields_of(b, "HCHBT"), (std::vector<std::string>{"255", "V", "9"}));
  EXPECT_EQ(b.size(), kMaxHbtLength);
}

// ---- The state machine (§3)

constexpr Alarm kWarning = Alarm::kFrontEndLost;
constexpr Alarm kCaution = Alarm::kCalibration;

// An alarm set with `a` brought to `state` (V S A O U N) through the
// commands and conditions §3 names, each change announced.
struct Machine {
  AlarmSet set;
  uint32_t t = 100000;
  void announce() {
    Alarm which;
    while (set.due(t, which, true)) set.announced(which, t, true);
  }
  void condition(Alarm a, bool on) {
    t += 2000;
    set.set(a, on, t);
    announce();
  }
  bool command(Alarm a, char c) {
    t += 2000;
    const bool ok = set.command(a, c, t);
    announce();
    return ok;
  }
  void bring(Alarm a, char state) {
    if (state == 'N') return;
    condition(a, true);
    const bool caution = static_cast<uint8_t>(a) >= kWarningCount;  // active is its A
    if (!caution && (state == 'S' || state == 'A' || state == 'O')) {
      ASSERT_TRUE(command(a, state));
    }
    if (state == 'U') condition(a, false);
    ASSERT_EQ(set.state(a), state);
  }
};

TEST(BamStateMachine, EveryCellOfTheCommandTable) {
  // §3: the state each command leads to, '-' for ARC (refused), 'Q' for the ALF again, unchanged.
  struct Row {
    char command;
    const char* warning;  // from V, S, A, O, U
    char caution_active;
    char normal;
  };
  const Row table[] = {{'A', "AA-AN", '-', '-'}, {'S', "S----", '-', '-'}, {'O', "OOO--", '-', '-'},
                       {'Q', "QQQQQ", 'Q', '-'}};
  const char* states = "VSAOU";
  for (const Row& row : table) {
    for (int k = 0; k < 5; ++k) {
      Machine m;
      m.bring(kWarning, states[k]);
      const uint8_t revision = m.set.revision(kWarning);
      const bool ok = m.command(kWarning, row.command);
      const char want = row.warning[k];
      SCOPED_TRACE(std::string("warning ") + states[k] + " ACN " + row.command);
      EXPECT_EQ(ok, want != '-');
      EXPECT_EQ(m.set.state(kWarning), want == '-' || want == 'Q' ? states[k] : want);
      // A change takes the next revision; a refusal or a repeat keeps it.
      EXPECT_EQ(m.set.revision(kWarning), want == '-' || want == 'Q' ? revision : revision + 1);
    }
    Machine c;
    c.bring(kCaution, 'A');
    EXPECT_EQ(c.command(kCaution, row.command), row.caution_active != '-') << "caution ACN " << row.command;
    EXPECT_EQ(c.set.state(kCaution), 'A');
    Machine n;
    EXPECT_EQ(n.command(kWarning, row.command), false);
    EXPECT_EQ(n.command(kCaution, row.command), false);
  }
}

TEST(BamStateMachine, ConditionsAndTheWarningsRepetition) {
  Machine m;
  // Raised: V, revision 1, escalation 0; cleared unacknowledged: U; back: V.
  m.condition(kWarning, true);
  EXPECT_EQ(m.set.state(kWarning), 'V');
  EXPECT_EQ(m.set.revision(kWarning), 1);
  EXPECT_EQ(m.set.escalation(kWarning), 0);
  // Silenced, then left 60 s after its last ALF: repeated as V, escalation 1.
  ASSERT_TRUE(m.command(kWarning, 'S'));
  const uint32_t silenced_at = m.t;
  for (uint32_t t = m.t; t < silenced_at + 59980; t += 20) {
    m.t = t;
    m.set.set(kWarning, true, t);
    m.announce();
  }
  EXPECT_EQ(m.set.state(kWarning), 'S');
  m.t = silenced_at + 60000;
  m.set.set(kWarning, true, m.t);
  m.announce();
  EXPECT_EQ(m.set.state(kWarning), 'V');
  EXPECT_EQ(m.set.escalation(kWarning), 1);
  EXPECT_EQ(m.set.revision(kWarning), 3);
  // Held at 9.
  for (int k = 0; k < 12; ++k) {
    m.t += 60000;
    m.set.set(kWarning, true, m.t);
    m.announce();
  }
  EXPECT_EQ(m.set.escalation(kWarning), 9);
  m.condition(kWarning, false);
  EXPECT_EQ(m.set.state(kWarning), 'U');
  EXPECT_EQ(m.set.listed_mask() & 1u, 1u);  // ALC still lists it
  m.condition(kWarning, true);
  EXPECT_EQ(m.set.state(kWarning), 'V');
  EXPECT_EQ(m.set.escalation(kWarning), 9);  // the same alert, active again
  ASSERT_TRUE(m.command(kWarning, 'A'));
  m.condition(kWarning, false);
  EXPECT_EQ(m.set.state(kWarning), 'N');  // acknowledged, then rectified: normal
  EXPECT_EQ(m.set.listed_mask() & 1u, 0u);
  m.condition(kWarning, true);
  EXPECT_EQ(m.set.escalation(kWarning), 0);  // a fresh alert
  // A caution: A, or N; never repeated.
  m.condition(kCaution, true);
  EXPECT_EQ(m.set.state(kCaution), 'A');
  const uint8_t r = m.set.revision(kCaution);
  m.t += 300000;
  m.set.set(kCaution, true, m.t);
  m.announce();
  EXPECT_EQ(m.set.revision(kCaution), r);
  m.condition(kCaution, false);
  EXPECT_EQ(m.set.state(kCaution), 'N');
}

TEST(BamStateMachine, RevisionCounterWrapsFrom99To1) {
  Machine m;
  for (int k = 0; k < 100; ++k) m.condition(kCaution, k % 2 == 0);
  EXPECT_EQ(m.set.revision(kCaution), 1);  // the 100th change
}

TEST(BamStateMachine, AlrIsUnchangedByIt) {
  // With ALR an active alarm is repeated every 30 s and no revision is counted.
  AlarmSet s;
  s.set(kWarning, true, 0);
  Alarm a;
  ASSERT_TRUE(s.due(0, a));
  s.announced(a, 0);
  EXPECT_FALSE(s.due(29980, a));
  EXPECT_TRUE(s.due(30000, a));
  EXPECT_EQ(s.revision(kWarning), 0);
}

TEST(BamSettings, AlertsAndHbtRangesAndTheLine) {
  Settings s = kDefaultSettings;
  EXPECT_EQ(s.alerts, AlertLanguage::kAlr);
  EXPECT_EQ(s.hbt_s, 60);
  s.alerts = static_cast<AlertLanguage>(2);
  EXPECT_EQ(validate(s), SettingsError::kAlerts);
  s = kDefaultSettings;
  s.hbt_s = 0;
  EXPECT_EQ(validate(s), SettingsError::kHbt);
  // The default set with BAM: ALC 119 B / 30 s, HBT 19 B / 60 s and the two
  // warnings' 65 B / 60 s replace ALR's five 44 B / 30 s (docs/alerts.md §5).
  s = kDefaultSettings;
  const uint32_t alr = sentence_bytes_per_second(s);
  s.alerts = AlertLanguage::kBam;
  const uint32_t bam = sentence_bytes_per_second(s);
  // x1000: 5*44000/30 = 7333 against 119000/30 + 19000/60 + 2*65000/60 = 3966 + 317 + 2166.
  EXPECT_EQ(alr - bam, 1u);
  EXPECT_EQ(validate(s), SettingsError::kNone);
  // HBT every second adds 19 B/s: over the 384 B/s that 80 % of 4800 baud
  // allows beside the default set, as is every 2 s (385 B/s); every 3 s fits.
  s.hbt_s = 1;
  EXPECT_EQ(sentence_bytes_per_second(s), bam + 19u);
  EXPECT_EQ(validate(s), SettingsError::kBandwidth);
  s.hbt_s = 2;
  EXPECT_EQ(validate(s), SettingsError::kBandwidth);
  s.hbt_s = 3;
  EXPECT_EQ(validate(s), SettingsError::kNone);
}

}  // namespace
}  // namespace compass
