// The command interface: every command answered, bad input changing nothing.
#include "compass/commands.h"
#include "compass/alarms.h"
#include "compass/persistence.h"
#include "compass/version.h"

#include <gtest/gtest.h>

#include "settings_equal.h"

#include <cstdio>
#include <cstring>
#include <string>

#include "nmea_check.h"

namespace compass {
namespace {

using testsupport::with_checksum;

struct Outcome {
  CommandAction action;
  std::string reply;
};

// A line handled with the protection window open, as after UNLOCK.
// line_baud: the line as it is open; 0 for the settings' own BAUD.
Outcome run(const std::string& line, Settings& s, Variation& v, uint32_t now = 0, uint32_t line_baud = 0) {
  nmea::SentenceBuilder r;
  ShipSpeed speed;
  Utc utc;
  Protection protection;
  protection.unlock(now);
  CommandContext c{s, v, speed, utc, protection, false, port::ResetCause::kPowerOn, 0, now, now,
                   static_cast<uint16_t>(line_baud != 0 ? line_baud : s.baud), {}};
  const CommandAction a = handle_line(line.data(), static_cast<uint8_t>(line.size()), c, r);
  return Outcome{a, std::string(r.data(), r.size())};
}

std::vector<std::string> fields(const std::string& reply) {
  const auto s = testsupport::parse_capture(reply);
  EXPECT_EQ(s.size(), 1u) << reply;
  if (s.empty()) return {};
  EXPECT_EQ(s.front().address, "PKMZR");
  return s.front().fields;
}

bool same(const Settings& a, const Settings& b) { return testsupport::same_settings(a, b); }

using Fields = std::vector<std::string>;

TEST(Commands, SetAndGetEverySetting) {
  Settings s = kDefaultSettings;
  Variation v;
  struct Case { std::string set, get; Fields answer; };
  const Case cases[] = {
      {"PKMZC,SET,MODE,PAPER", "PKMZC,GET,MODE", {"MODE", "PAPER"}},
      {"PKMZC,SET,POTREF,X,500", "PKMZC,GET,POTREF,X", {"POTREF", "X", "500"}},
      {"PKMZC,SET,POTGAIN,Y,120", "PKMZC,GET,POTGAIN,Y", {"POTGAIN", "Y", "120"}},
      {"PKMZC,SET,FILTER,HDG,4", "PKMZC,GET,FILTER,HDG", {"FILTER", "HDG", "4"}},
      {"PKMZC,SET,DIP,60.5", "PKMZC,GET,DIP", {"DIP", "60.50"}},
      {"PKMZC,SET,DEV,9,-2.5", "PKMZC,GET,DEV,9", {"DEV", "9", "-2.5"}},
      // GET,VAR answers the variation in use and where it comes from.
      {"PKMZC,SET,VAR,-7.3", "PKMZC,GET,VAR", {"VAR", "-7.3", "HAND"}},
      {"PKMZC,SET,RMCLAPSE,120", "PKMZC,GET,RMCLAPSE", {"RMCLAPSE", "120"}},
      // 38400 first: at 4800 ROT at 1 Hz would not fit beside the rest.
      {"PKMZC,SET,BAUD,38400", "PKMZC,GET,BAUD", {"BAUD", "38400"}},
      {"PKMZC,SET,SENT,ROT,1000", "PKMZC,GET,SENT,ROT", {"SENT", "ROT", "1000"}},
  };
  for (const Case& c : cases) {
    const Outcome set = run(with_checksum(c.set), s, v);
    EXPECT_EQ(set.action, CommandAction::kSettingsChanged);
    EXPECT_EQ(fields(set.reply)[0], "OK") << c.set << ": " << set.reply;
    EXPECT_EQ(fields(run(with_checksum(c.get), s, v).reply), c.answer) << c.get;
  }
  EXPECT_EQ(s.mode, HeadingMode::kPaper);
  EXPECT_EQ(s.pitch.level_counts, 500);
  EXPECT_EQ(s.roll.gain_counts_per_deg_x10, 120);
  EXPECT_EQ(s.dip_cdeg, 6050);
  EXPECT_EQ(s.deviation_tenths[9], -25);
  EXPECT_TRUE(s.manual_variation_set);
  EXPECT_EQ(s.manual_variation_tenths, -73);
  EXPECT_EQ(s.baud, 38400u);
  EXPECT_EQ(validate(s), SettingsError::kNone);
}

TEST(Commands, BadInputIsRefusedAndChangesNothing) {
  const Settings before = kDefaultSettings;
  struct Case { std::string line; Fields error; };
  const Case cases[] = {
      {"$PKMZC,SET,DIP,60*00", {"ERR", "CHECKSUM", "MISMATCH"}},
      {"$PKMZC,SET,DIP,60", {"ERR", "CHECKSUM", "MISSING"}},
      // A checksum is there, but the line goes on after it, or it is not two hex digits.
      {"$PKMZC,GET,DIP*44 junk", {"ERR", "CHECKSUM", "MALFORMED"}},
      {"$PKMZC,GET,DIP*4", {"ERR", "CHECKSUM", "MALFORMED"}},
      {"$PKMZC,GET,DIP*4G", {"ERR", "CHECKSUM", "MALFORMED"}},
      {with_checksum("PKMZC,FROB"), {"ERR", "COMMAND", "UNKNOWN"}},
      {with_checksum("PKMZC"), {"ERR", "COMMAND", "MISSING"}},
      {with_checksum("PKMZC,SET,DIP"), {"ERR", "VALUE", "MISSING"}},
      {with_checksum("PKMZC,SET,DIP,"), {"ERR", "VALUE", "EMPTY"}},
      {with_checksum("PKMZC,SET"), {"ERR", "NAME", "MISSING"}},
      {with_checksum("PKMZC,SET,DIP,95"), {"ERR", "DIP", "RANGE"}},
      {with_checksum("PKMZC,SET,DIP,abc"), {"ERR", "VALUE", "RANGE"}},
      {with_checksum("PKMZC,SET,ARM,X,12.05"), {"ERR", "VALUE", "RANGE"}},  // finer than 0.1 m: no parse
      {with_checksum("PKMZC,SET,DEV,36,1.0"), {"ERR", "INDEX", "UNKNOWN"}},
      {with_checksum("PKMZC,SET,DEV,3,46.0"), {"ERR", "DEV", "RANGE"}},
      {with_checksum("PKMZC,SET,POTREF,Z,10"), {"ERR", "AXIS", "UNKNOWN"}},
      {with_checksum("PKMZC,SET,MODE,SIDEWAYS"), {"ERR", "MODE", "RANGE"}},
      {with_checksum("PKMZC,SET,SENT,HDM,100"), {"ERR", "SENT", "BANDWIDTH"}},
      {with_checksum("PKMZC,SET,SENT,HDM,110"), {"ERR", "SENT", "RANGE"}},
      // HDG is the heading itself: it cannot be turned off, and its refusal
      // names its field like every other's.
      {with_checksum("PKMZC,SET,SENT,HDG,0"), {"ERR", "SENT", "RANGE"}},
      {with_checksum("PKMZC,SET,SENT,HDG,110"), {"ERR", "SENT", "RANGE"}},
      {with_checksum("PKMZC,SET,BAUD,9600"), {"ERR", "BAUD", "RANGE"}},
      {with_checksum("PKMZC,SET,WHAT,1"), {"ERR", "NAME", "UNKNOWN"}},
      {with_checksum("PKMZC,CAL,SIDEWAYS"), {"ERR", "CAL", "UNKNOWN"}},
      // NAME is checked before FIELDS: too many fields after a known name.
      {with_checksum("PKMZC,SET,DIP,A,B,C,D,E,F,G,H,I,J,K,L"), {"ERR", "FIELDS", "TOOMANY"}},
  };
  for (const Case& c : cases) {
    Settings s = before;
    Variation v;
    const Outcome r = run(c.line, s, v);
    EXPECT_EQ(fields(r.reply), c.error) << c.line << " -> " << r.reply;
    EXPECT_TRUE(same(s, before)) << c.line;
    EXPECT_EQ(r.action, CommandAction::kNone);
  }
}

// A sentence due more often than its slots come is refused by its reason,
// and changes nothing: at 4800 baud one slot follows each HDG.
TEST(Commands, MoreSentencesThanSlotsAreRefusedAsSlots) {
  Settings s = kDefaultSettings;
  Variation v;
  EXPECT_EQ(fields(run(with_checksum("PKMZC,SET,SENT,HDG,200"), s, v).reply), (Fields{"OK", "SENT"}));
  const Settings before = s;
  EXPECT_EQ(fields(run(with_checksum("PKMZC,SET,SENT,HDT,200"), s, v).reply), (Fields{"ERR", "SENT", "SLOTS"}));
  EXPECT_TRUE(same(s, before));
}

// CALDATA is written into the settings as it is parsed, and SET puts the
// bytes back when it is refused: a value that fails after others were
// written leaves nothing of them.
TEST(Commands, ARefusedCalibrationLeavesTheOldOneWhole) {
  Settings s = kDefaultSettings;
  Variation v;
  ASSERT_EQ(fields(run(with_checksum("PKMZC,SET,CALDATA,120,-80,65536,0,59578"), s, v).reply),
            (Fields{"OK", "CALDATA"}));
  const Settings before = s;
  const struct {
    const char* line;
    Fields error;
  } cases[] = {
      {"PKMZC,SET,CALDATA,7,8,65536,0,x", {"ERR", "VALUE", "RANGE"}},          // the last does not parse
      {"PKMZC,SET,CALDATA,40000,8,65536,0,65536", {"ERR", "CALDATA", "IMPLAUSIBLE"}},  // past 16 bits
      {"PKMZC,SET,CALDATA,7,8,0,0,0", {"ERR", "CALDATA", "IMPLAUSIBLE"}},       // no gain: the gates
  };
  for (const auto& c : cases) {
    EXPECT_EQ(fields(run(with_checksum(c.line), s, v).reply), c.error) << c.line;
    EXPECT_TRUE(same(s, before)) << c.line;
    EXPECT_EQ(s.sensor.offset1, 120) << c.line;
    EXPECT_EQ(s.sensor.g22_q16, 59578) << c.line;
  }
}

// BAUD applies at the next start: until then the line runs at the old
// speed, and a sentence set must fit it as well as the new one.
TEST(Commands, ASentenceSetMustFitTheLineAsItIsOpenAndAfterTheNextStart) {
  Settings s = kDefaultSettings;
  Variation v;
  EXPECT_EQ(fields(run(with_checksum("PKMZC,SET,BAUD,38400"), s, v, 0, 4800).reply), (Fields{"OK", "BAUD"}));
  for (const char* off : {"PKMZC,SET,SENT,HDT,0", "PKMZC,SET,SENT,THS,0", "PKMZC,SET,SENT,ROT,0"}) {
    EXPECT_EQ(fields(run(with_checksum(off), s, v, 0, 4800).reply), (Fields{"OK", "SENT"})) << off;
  }
  const Settings before = s;
  // XDR every cycle: more bytes than a 4800 line carries (384 a second).
  EXPECT_EQ(fields(run(with_checksum("PKMZC,SET,SENT,XDR,20"), s, v, 0, 4800).reply),
            (Fields{"ERR", "SENT", "BANDWIDTH"}));
  EXPECT_TRUE(same(s, before));
  // HDG at 5 Hz with HDT, and THS besides: the bytes fit 4800, but its
  // slots (one after each HDG, 5 a second) do not; 38400's (every cycle) do.
  EXPECT_EQ(fields(run(with_checksum("PKMZC,SET,SENT,HDG,200"), s, v, 0, 4800).reply), (Fields{"OK", "SENT"}));
  EXPECT_EQ(fields(run(with_checksum("PKMZC,SET,SENT,HDT,200"), s, v, 0, 4800).reply), (Fields{"OK", "SENT"}));
  const Settings five_due = s;
  EXPECT_EQ(fields(run(with_checksum("PKMZC,SET,SENT,THS,1000"), s, v, 0, 4800).reply),
            (Fields{"ERR", "SENT", "SLOTS"}));
  EXPECT_TRUE(same(s, five_due));
  // Once the line is open at 38400 (the next start), it is taken.
  EXPECT_EQ(fields(run(with_checksum("PKMZC,SET,SENT,THS,1000"), s, v, 0, 38400).reply), (Fields{"OK", "SENT"}));
  EXPECT_EQ(s.sentence_period_ms[compass::kThsPeriod], 1000);
}

TEST(Commands, OthersTrafficIsIgnoredSilently) {
  Settings s = kDefaultSettings;
  Variation v;
  for (const std::string& line : {std::string("$GPGGA,1,2*00"), with_checksum("GPGSV,1,1"),
                                 std::string("garbage"), std::string("")}) {
    const Outcome r = run(line, s, v);
    EXPECT_EQ(r.reply, "") << line;
  }
  EXPECT_TRUE(same(s, kDefaultSettings));
}

TEST(Commands, ActionsAreReturnedForTheFirmware) {
  Settings s = kDefaultSettings;
  Variation v;
  EXPECT_EQ(run(with_checksum("PKMZC,SAVE"), s, v).action, CommandAction::kSave);
  EXPECT_EQ(run(with_checksum("PKMZC,DEFAULTS"), s, v).action, CommandAction::kDefaults);
  EXPECT_EQ(run(with_checksum("PKMZC,CAL,START"), s, v).action, CommandAction::kCalibrationStart);
  EXPECT_EQ(run(with_checksum("PKMZC,CAL,FINISH"), s, v).action, CommandAction::kCalibrationFinishFit);
  EXPECT_EQ(run(with_checksum("PKMZC,CAL,FINISH,PAPER"), s, v).action,
            CommandAction::kCalibrationFinishPaper);
  EXPECT_EQ(run(with_checksum("PKMZC,CAL,ABORT"), s, v).action, CommandAction::kCalibrationAbort);
}

TEST(Commands, RmcGivesTheVariation) {
  Settings s = kDefaultSettings;
  Variation v;
  // A valid fix, variation 7.1 W.
  run(with_checksum("GPRMC,123519,A,4807.038,N,01131.000,E,022.4,084.4,230394,007.1,W,A"), s, v, 1000);
  auto x = v.at(1500, 600000, false, 0);
  ASSERT_TRUE(x.valid);
  EXPECT_TRUE(x.from_rmc);
  EXPECT_EQ(x.tenths, -71);
  // No fix (V): ignored.
  Variation w;
  run(with_checksum("GNRMC,123519,V,,,,,,,230394,003.1,E,N"), s, w, 1000);
  EXPECT_FALSE(w.at(1500, 600000, false, 0).valid);
}

// The reply to one command on a unit with these settings and variation.
std::string reply_on(const std::string& body, Settings& s, Variation& v) { return run(with_checksum(body), s, v).reply; }

// The reply to one command on a unit at its defaults, locked, that reset
// for `cause` and has the alarms `active_alarms` up.
std::string reply_on_a_unit(const std::string& body, port::ResetCause cause, uint8_t active_alarms = 0) {
  Settings s = kDefaultSettings;
  Variation v;
  ShipSpeed speed;
  Utc utc;
  Protection protection;
  CommandContext c{s, v, speed, utc, protection, false, cause, active_alarms, 0, 0, static_cast<uint16_t>(s.baud), {}};
  nmea::SentenceBuilder r;
  const std::string line = with_checksum(body);
  handle_line(line.data(), static_cast<uint8_t>(line.size()), c, r);
  return std::string(r.data(), r.size());
}

// GET,RESET in the layout README gives: the cause's word, and for a trap
// TRAP and its kind as a field of its own.
TEST(Commands, GetResetNamesEachCauseAndATrapsKind) {
  const struct {
    port::ResetCause cause;
    Fields answer;
  } cases[] = {{port::ResetCause::kPowerOn, {"RESET", "POR"}},
               {port::ResetCause::kBrownOut, {"RESET", "BOR"}},
               {port::ResetCause::kWatchdog, {"RESET", "WDT"}},
               {port::ResetCause::kIllegalOpcode, {"RESET", "IOPUW"}},
               {port::ResetCause::kSoftware, {"RESET", "SWR"}},
               {port::ResetCause::kMclr, {"RESET", "MCLR"}},
               {port::ResetCause::kTrap, {"RESET", "TRAP", "OTHER"}},
               {port::ResetCause::kTrapOscillator, {"RESET", "TRAP", "OSC"}},
               {port::ResetCause::kTrapAddress, {"RESET", "TRAP", "ADDRESS"}},
               {port::ResetCause::kTrapStack, {"RESET", "TRAP", "STACK"}},
               {port::ResetCause::kTrapMath, {"RESET", "TRAP", "MATH"}}};
  for (const auto& k : cases) EXPECT_EQ(fields(reply_on_a_unit("PKMZC,GET,RESET", k.cause)), k.answer);
}

// GET,VERSION: the firmware's version and the layout its EEPROM copies
// carry (the layout word's low byte, persistence.h); read-only.
TEST(Commands, GetVersionAnswersTheFirmwareAndTheLayout) {
  Settings s = kDefaultSettings;
  Variation v;
  EXPECT_EQ(fields(run(with_checksum("PKMZC,GET,VERSION"), s, v).reply),
            (Fields{"VERSION", kFirmwareVersion, std::to_string(kLayoutWord & 0xFFu)}));
  EXPECT_EQ(fields(run(with_checksum("PKMZC,SET,VERSION,1"), s, v).reply), (Fields{"ERR", "VERSION", "READONLY"}));
}

// GET,ALARMS: the active alarms' numbers in order (001 SENSOR LOST .. 004
// NOT CALIBRATED), or NONE.
TEST(Commands, GetAlarmsListsTheActiveOnesOrNone) {
  const struct {
    uint8_t active;
    Fields answer;
  } cases[] = {{0, {"ALARMS", "NONE"}},
               {1u << uint8_t(Alarm::kCalibration), {"ALARMS", "004"}},
               {(1u << uint8_t(Alarm::kFrontEndLost)) | (1u << uint8_t(Alarm::kCalibration)), {"ALARMS", "001", "004"}},
               {0x0F, {"ALARMS", "001", "002", "003", "004"}}};
  for (const auto& k : cases) {
    EXPECT_EQ(fields(reply_on_a_unit("PKMZC,GET,ALARMS", port::ResetCause::kPowerOn, k.active)), k.answer);
  }
}

// GET,ALL's lines against each setting's own GET (the same unit): one for
// every saved setting and selector, the 36 deviation points included, in
// the table's order; VAR as stored, not in use; nothing read-only or
// runtime; then OK,ALL.
TEST(Commands, GetAllIsEachSavedSettingsOwnGetThenOk) {
  Settings s = kDefaultSettings;
  s.deviation_tenths[9] = -25;
  s.manual_variation_set = true;
  s.manual_variation_tenths = -30;
  Variation v;
  v.from_rmc(75, 0);  // in use: RMC's 7.5 E, which GET,VAR tells and GET,ALL does not
  ShipSpeed speed;
  Utc utc;
  Protection protection;
  CommandContext c{s, v, speed, utc, protection, false, port::ResetCause::kPowerOn, 0, 0, 0, static_cast<uint16_t>(s.baud), {}};
  EXPECT_EQ(run(with_checksum("PKMZC,GET,ALL"), s, v).action, CommandAction::kGetAll);
  EXPECT_EQ(fields(run(with_checksum("PKMZC,GET,ALL,X"), s, v).reply), (Fields{"ERR", "FIELDS", "TOOMANY"}));
  std::vector<Fields> lines;
  for (uint8_t k = 0;; ++k) {
    nmea::SentenceBuilder r;
    const bool more = all_reply(r, k, c);
    lines.push_back(fields(std::string(r.data(), r.size())));
    if (!more) break;
    ASSERT_LT(k, 200);
  }
  ASSERT_EQ(lines.back(), (Fields{"OK", "ALL"}));
  lines.pop_back();
  // MODE, POTREF x2, POTGAIN x2, FILTER x4, DIP, DEV x36, ALIGN, VAR,
  // RMCLAPSE, SENT x7, BAUD, ARM x3, PEND x2, SPEEDLAPSE, ROTDAMP, CALDATA,
  // ALERTS, HBT.
  EXPECT_EQ(lines.size(), 67u);
  int dev = 0;
  for (const Fields& line : lines) {
    ASSERT_FALSE(line.empty());
    for (const char* skipped : {"SPEED", "CAL", "RESET", "VERSION", "ALARMS"}) {
      EXPECT_NE(line[0], skipped);
    }
    if (line[0] == "DEV") {
      EXPECT_EQ(line[1], std::to_string(dev++));
    }
    if (line[0] == "VAR") {
      EXPECT_EQ(line, (Fields{"VAR", "-3.0", "HAND"}));
      continue;
    }
    std::string get = "PKMZC,GET," + line[0];
    const bool selected = line[0] == "POTREF" || line[0] == "POTGAIN" || line[0] == "FILTER" || line[0] == "DEV" ||
                          line[0] == "SENT" || line[0] == "ARM" || line[0] == "PEND";
    if (selected) get += "," + line[1];
    EXPECT_EQ(fields(reply_on(get, s, v)), line) << get;
  }
  EXPECT_EQ(dev, 36);
  EXPECT_EQ(fields(reply_on("PKMZC,GET,VAR", s, v)), (Fields{"VAR", "7.5", "RMC"}));
}

}  // namespace
}  // namespace compass
