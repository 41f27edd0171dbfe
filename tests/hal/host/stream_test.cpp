#include "stream.h"

#include "replay.h"

#include <gtest/gtest.h>

#include <sstream>

namespace host {
namespace {

std::vector<StreamRow> parse(const std::string& text) {
  std::istringstream in(text);
  return parse_stream(in, "s.csv");
}

std::string error_of(const std::string& text) {
  try {
    parse(text);
  } catch (const StreamError& e) {
    return e.what();
  }
  return "no error";
}

const char kHeader[] = "t_ms,cmps_bearing,cmps_s1,cmps_s2,pot_x,pot_y\n";

TEST(Stream, ReadsColumnsInAnyOrderAndIgnoresExtras) {
  const auto rows = parse(
      "pot_y,extra,cmps_s2,t_ms,cmps_bearing,pot_x,cmps_s1,true_pitch\n"
      "490,zz,-5,0,2221,500,7,1.5\r\n"
      "491,,6,10,3599,0,-7,\n");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].t_ms, 0u);
  EXPECT_EQ(*rows[0].bearing_tenths, 2221);
  EXPECT_EQ(rows[0].s1, 7);
  EXPECT_EQ(rows[0].s2, -5);
  EXPECT_EQ(rows[0].pot_x, 500);
  EXPECT_EQ(rows[0].pot_y, 490);
  EXPECT_DOUBLE_EQ(*rows[0].true_pitch, 1.5);
  EXPECT_FALSE(rows[1].true_pitch.has_value());
  EXPECT_FALSE(rows[0].true_heading.has_value());
}

TEST(Stream, AnEmptyModuleCellIsAFailedRead) {
  const auto rows = parse(std::string(kHeader) + "0,,,,492,492\n10,2221,1,2,492,492\n");
  EXPECT_FALSE(rows[0].frontend_answers());
  EXPECT_TRUE(rows[1].frontend_answers());
}

TEST(Stream, ErrorsNameFileLineAndColumn) {
  EXPECT_EQ(error_of(std::string(kHeader) + "0,2221,1,2,49x,492\n"),
            "s.csv:2:5: column pot_x: '49x' is not an integer in 0..1023");
  EXPECT_EQ(error_of(std::string(kHeader) + "0,2221,1,2,1024,492\n"),
            "s.csv:2:5: column pot_x: '1024' is not an integer in 0..1023");
  EXPECT_EQ(error_of(std::string(kHeader) + "0,3600,1,2,1,492\n"),
            "s.csv:2:2: column cmps_bearing: '3600' is not an integer in 0..3599");
  EXPECT_EQ(error_of(std::string(kHeader) + "10,1,1,2,1,492\n\n5,1,1,2,1,492\n"),
            "s.csv:4:1: column t_ms: time 5 does not come after the previous row's 10");
  EXPECT_EQ(error_of("t_ms,cmps_bearing,cmps_s1,cmps_s2,pot_x\n0,1,1,1,1\n"),
            "s.csv:1:1: missing required column pot_y");
  EXPECT_EQ(error_of(std::string(kHeader) + "0,1,1,2,1\n"),
            "s.csv:2:6: row has 5 cells, header has 6");
  EXPECT_EQ(error_of(std::string(kHeader) + "0,1,1,2,,492\n"),
            "s.csv:2:5: column pot_x: '' is not an integer in 0..1023");
  EXPECT_EQ(error_of(std::string("t_ms,cmps_bearing,cmps_s1,cmps_s2,pot_x,pot_y,true_roll\n") +
                     "0,1,1,2,3,492,abc\n"),
            "s.csv:2:7: column true_roll: 'abc' is not a number");
  EXPECT_EQ(error_of(kHeader), "s.csv:1:1: stream has no rows");
  EXPECT_EQ(error_of(""), "s.csv:0:1: no header line");
}

TEST(Stream, RowAtFindsTheRowInForce) {
  const auto rows = parse(std::string(kHeader) + "0,1,1,1,1,1\n10,2,1,1,1,1\n30,3,1,1,1,1\n");
  EXPECT_EQ(row_at(rows, 0, 0), 0u);
  EXPECT_EQ(row_at(rows, 9, 0), 0u);
  EXPECT_EQ(row_at(rows, 10, 0), 1u);
  EXPECT_EQ(row_at(rows, 29, 1), 1u);
  EXPECT_EQ(row_at(rows, 1000, 1), 2u);
  EXPECT_EQ(row_at(rows, 5, 2), 0u);  // a stale hint is not trusted
}

TEST(Stream, AByteOrderMarkBeforeTheHeaderIsSkipped) {
  // As a spreadsheet program saves "CSV UTF-8".
  const auto rows = parse(std::string("\xEF\xBB\xBF") + kHeader + "0,100,1,2,3,4\n");
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(*rows[0].bearing_tenths, 100);
}

TEST(Stream, TheReaderGivesRowsOneAtATime) {
  std::istringstream in(std::string(kHeader) + "0,1,0,0,0,0\n\n10,2,0,0,0,0\n5,3,0,0,0,0\n");
  StreamReader reader(in, "s.csv");
  StreamRow r;
  ASSERT_TRUE(reader.next(r));
  EXPECT_EQ(r.t_ms, 0u);
  ASSERT_TRUE(reader.next(r));  // the blank line skipped
  EXPECT_EQ(r.t_ms, 10u);
  EXPECT_EQ(reader.rows_read(), 2u);
  try {  // a time going back is found when its row is read
    reader.next(r);
    FAIL() << "no error";
  } catch (const StreamError& e) {
    EXPECT_EQ(std::string(e.what()).substr(0, 9), "s.csv:5:1");
  }
}

// Rows every 10 ms, counting how many were asked for.
class CountingRows : public RowSource {
 public:
  explicit CountingRows(uint32_t n) : n_(n) {}
  bool next(StreamRow& row) override {
    if (given_ == n_) return false;
    row = StreamRow{};
    row.t_ms = 10 * given_++;
    row.bearing_tenths = static_cast<uint16_t>(given_ % 3600);
    return true;
  }
  uint32_t given_ = 0;

 private:
  uint32_t n_;
};

TEST(StreamPlayer, ReadsAsTimeComesAndKeepsOnlyASecond) {
  CountingRows source(100000);  // 1000 s
  StreamPlayer player(source);
  for (uint32_t t = 0; t < 999000; t += 7) {
    const StreamRow& r = player.at_ms(t);
    ASSERT_EQ(r.t_ms, t / 10 * 10);  // the row in force
    ASSERT_LE(source.given_, t / 10 + 2);  // one row read ahead, no more
    ASSERT_LE(player.rows_kept(), StreamPlayer::kKeepMs / 10 + 3);
  }
  const StreamRow& earlier = player.at_ms(999000 - 900);  // within the second kept
  EXPECT_EQ(earlier.t_ms, 999000u - 900u);
  EXPECT_THROW(player.at_ms(10000), std::logic_error);  // long forgotten: an error, never a wrong row
  EXPECT_TRUE(player.has_row_after(999980));
  EXPECT_FALSE(player.has_row_after(999990));
  EXPECT_EQ(player.at_ms(2000000).t_ms, 999990u);  // held at the last row
}

TEST(StreamPlayer, ATimePastTheLastRowNearTheClocksEndDoesNotWrap) {
  std::vector<StreamRow> rows(2);
  rows[0].t_ms = 0xFFFFFF00u;
  rows[1].t_ms = 0xFFFFFFF0u;
  VectorRows source(rows);
  StreamPlayer player(source);
  EXPECT_TRUE(player.has_row_after(0xFFFFFF00u));
  EXPECT_FALSE(player.has_row_after(uint64_t{0xFFFFFFF0u} + 20u));  // 2^32 + 4: past the end, not 4
}

}  // namespace
}  // namespace host
