// The serial interface through the port: commands typed into UART1's
// receive line are answered on its transmit line, a save survives a power
// cycle, and a flood of input does not starve the heading output.
#include <cstdio>
#include <string>

#include "nmea_check.h"
#include <algorithm>

#include "compass/persistence.h"
#include "port_fixture.h"

namespace {

std::string with_checksum(const std::string& body) {
  return testsupport::with_checksum(body) + "\r\n";
}

class SerialInterfaceTest : public PortTest {
 protected:
  // Types a line at 4800 baud (one character per 2.08 ms), after any line
  // still arriving.
  void type(const std::string& line) {
    uint64_t t = std::max(mcu().now(), line_free_);
    for (char c : line) mcu().uart_inject(t += us(2084), static_cast<uint8_t>(c));
    line_free_ = t;
  }
  uint64_t line_free_ = 0;
  // Runs the main loop for `ms` milliseconds of simulated time.
  void run_loop(double ms) {
    const uint64_t end = mcu().now() + us(ms * 1000);
    while (mcu().now() < end) {
      host::target::loop_once();
      run_for(us(250));
    }
  }
  std::vector<testsupport::Sentence> sentences(const char* address) {
    std::string w;
    for (const auto& b : mcu().uart_wire()) w.push_back(static_cast<char>(b.value));
    w.erase(w.rfind("\r\n") + 2);  // the sentence still on the wire is not whole yet
    std::vector<testsupport::Sentence> out;
    for (const auto& s : testsupport::parse_capture(w)) {
      if (s.address == address) out.push_back(s);
    }
    return out;
  }
};

TEST_F(SerialInterfaceTest, ACommandIsAnsweredAndTakesEffect) {
  type(with_checksum("PKMZC,UNLOCK"));
  type(with_checksum("PKMZC,SET,DIP,60.0"));
  run_loop(1000);
  const auto replies = sentences("PKMZR");
  ASSERT_EQ(replies.size(), 2u);
  EXPECT_EQ(replies[0].fields, (std::vector<std::string>{"OK", "UNLOCK"}));
  EXPECT_EQ(replies[1].fields, (std::vector<std::string>{"OK", "DIP"}));
  EXPECT_EQ(host::target::settings().dip_cdeg, 6000);
}

TEST_F(SerialInterfaceTest, ASavedSettingSurvivesAPowerCycle) {
  type(with_checksum("PKMZC,UNLOCK"));
  type(with_checksum("PKMZC,SET,DIP,61.5"));
  run_loop(1000);
  type(with_checksum("PKMZC,SAVE"));
  run_loop(3000);  // a word per pass between cycles
  const auto replies = sentences("PKMZR");
  ASSERT_EQ(replies.size(), 3u);
  EXPECT_EQ(replies[2].fields, (std::vector<std::string>{"OK", "SAVE"}));
  mcu().power_on(false);
  host::target::start(compass::kDefaultSettings, 4800);
  EXPECT_EQ(host::target::settings().dip_cdeg, compass::kDefaultDipCdeg);
  ASSERT_TRUE(host::target::boot());
  EXPECT_EQ(host::target::settings().dip_cdeg, 6150);
}

// A save's words between two cycles are a fixed count, so that it ends at
// the same cycle however long the part's cycles take. The host's model
// runs a cycle in no time; here each pass that ran one is charged 0, the
// Free image's 3.4 ms or PRO's slowest 5.5 ms (the instruction model's
// figures, docs/dspic_model.md). The expectation, from the layout alone:
// the copy's words, three a cycle, so the last of them ceil(words / 3) - 1
// cycles after the first, and the first in the cycle after the line.
TEST_F(SerialInterfaceTest, ASaveEndsAtTheSameCycleHoweverLongTheCyclesTake) {
  const uint32_t words = compass::kSlotWords;
  ASSERT_EQ(words, 80u);  // 76 bytes of settings and four words: the same on the part (settings.h)
  std::vector<uint16_t> first_cycle, last_cycle;
  for (const double cost_ms : {0.0, 3.4, 5.5}) {
    SetUp();
    line_free_ = 0;
    type(with_checksum("PKMZC,UNLOCK"));
    run_loop(500);
    type(with_checksum("PKMZC,SAVE"));
    const uint32_t ops_before = mcu().eeprom_operations();
    uint16_t read_cycle = 0, first = 0, last = 0;
    bool read = false;
    uint32_t ops = ops_before, most_in_interval = 0, in_interval = 0;
    const uint64_t end = mcu().now() + us(2e6);
    while (mcu().now() < end) {
      const uint16_t cycles = host::target::counters().cycles;
      const bool line_in = mcu().now() > line_free_;
      host::target::loop_once();
      if (host::target::counters().cycles != cycles) {
        in_interval = 0;
        run_for(us(cost_ms * 1000));
      } else if (line_in && !read) {
        read = true;  // the first background pass after the line's last character reads it
        read_cycle = cycles;
      }
      run_for(us(50));
      const uint32_t now_ops = mcu().eeprom_operations();
      if (now_ops != ops) {
        if (ops == ops_before) first = host::target::counters().cycles;
        last = host::target::counters().cycles;
        in_interval += now_ops - ops;
        most_in_interval = std::max(most_in_interval, in_interval);
        ops = now_ops;
      }
    }
    const auto replies = sentences("PKMZR");
    ASSERT_EQ(replies.size(), 2u) << "cost " << cost_ms;
    EXPECT_EQ(replies[1].fields, (std::vector<std::string>{"OK", "SAVE"}));
    EXPECT_EQ(ops - ops_before, 2u * words) << "an erase and a write a word";
    EXPECT_EQ(most_in_interval, 6u) << "three words between two cycles";
    EXPECT_EQ(first, static_cast<uint16_t>(read_cycle + 1u)) << "the first word in the cycle after the line";
    EXPECT_EQ(last - first, (words + 2u) / 3u - 1u);
    std::printf("cycle cost %.1f ms: SAVE read in cycle %u, words in cycles %u..%u\n", cost_ms, read_cycle, first, last);
    first_cycle.push_back(first);
    last_cycle.push_back(last);
  }
  EXPECT_EQ(first_cycle[0], first_cycle[1]);
  EXPECT_EQ(first_cycle[0], first_cycle[2]);
  EXPECT_EQ(last_cycle[0], last_cycle[1]);
  EXPECT_EQ(last_cycle[0], last_cycle[2]);
}

// REBOOT: its answer, then nothing until the reset, which comes on a slot
// of the control cycle's grid 300 ms of slots later, with the line idle,
// at the same slot whatever the cycles cost.
TEST_F(SerialInterfaceTest, ARebootResetsOnASlotOnceItsAnswerHasGone) {
  std::vector<uint32_t> slots;
  for (const double cost_ms : {0.0, 3.4}) {
    SetUp();
    line_free_ = 0;
    type(with_checksum("PKMZC,UNLOCK"));
    run_loop(500);
    type(with_checksum("PKMZC,REBOOT"));
    const uint64_t end = mcu().now() + us(2e6);
    while (mcu().now() < end && !mcu().reset_requested()) {
      const uint16_t cycles = host::target::counters().cycles;
      host::target::loop_once();
      if (mcu().reset_requested()) break;
      if (host::target::counters().cycles != cycles) run_for(us(cost_ms * 1000));
      run_for(us(50));
    }
    ASSERT_TRUE(mcu().reset_requested()) << "cost " << cost_ms;
    const uint32_t slot = host::target::next_cycle_ms();
    EXPECT_EQ(host::target::now_ms(), slot) << "the reset on its slot";
    EXPECT_EQ(slot % host::target::settings().control_period_ms, 0u);
    EXPECT_TRUE(mcu().uart_idle());
    EXPECT_EQ(host::target::serial_tx_pending(), 0u);
    // The answer is the last sentence, and whole.
    std::string w;
    for (const auto& b : mcu().uart_wire()) w.push_back(static_cast<char>(b.value));
    const std::string answer = with_checksum("PKMZR,OK,REBOOT");
    const size_t at = w.rfind(answer);
    ASSERT_NE(at, std::string::npos);
    EXPECT_EQ(at + answer.size(), w.size()) << "no sentence after REBOOT's answer";
    // 300 ms of slots after the slot ahead of the answer's '$'.
    const uint64_t char_cycles = 10u * 16u * (dspic::uart_brg(4800) + 1u);
    const double dollar_ms = double(mcu().uart_wire()[at].end_cycle - char_cycles) * 1000.0 / dspic::kFcy;
    EXPECT_GE(slot - dollar_ms, 280.0);
    EXPECT_LE(slot - dollar_ms, 320.0);
    std::printf("cycle cost %.1f ms: REBOOT answered at %.1f ms, reset on the slot at %u ms\n", cost_ms, dollar_ms,
                slot);
    slots.push_back(slot);
  }
  EXPECT_EQ(slots[0], slots[1]);
}

// The wait for the line is bounded: a transmitter that does not drain
// (here its baud generator slowed to 0.7 s a character once the answer is
// queued) is not waited for past twice the quiet, 600 ms.
TEST_F(SerialInterfaceTest, ARebootDoesNotWaitForeverForAStuckLine) {
  type(with_checksum("PKMZC,UNLOCK"));
  run_loop(500);
  type(with_checksum("PKMZC,REBOOT"));
  uint64_t answered = 0;
  const uint64_t end = mcu().now() + us(3e6);
  while (mcu().now() < end && !mcu().reset_requested()) {
    const uint16_t queued = host::target::counters().sentences_queued;
    const uint16_t cycles = host::target::counters().cycles;
    host::target::loop_once();
    if (mcu().reset_requested()) break;
    // A sentence queued by a pass that ran no cycle, once the line is in
    // (its CR ends it, 2 ms before the LF): REBOOT's answer.
    if (answered == 0 && host::target::counters().sentences_queued != queued &&
        host::target::counters().cycles == cycles && mcu().now() + us(5000) > line_free_) {
      answered = mcu().now();
      mcu().write(dspic::sfr::U1BRG, 0xFFFF);
    }
    run_for(us(50));
  }
  ASSERT_NE(answered, 0u);
  ASSERT_TRUE(mcu().reset_requested());
  EXPECT_FALSE(mcu().uart_idle()) << "reset with the line still busy";
  const double waited_ms = elapsed_us(answered) / 1000;
  EXPECT_GE(waited_ms, 600.0);
  EXPECT_LE(waited_ms, 640.0);
  std::printf("REBOOT with a stuck line: reset %.1f ms after its answer\n", waited_ms);
}

TEST_F(SerialInterfaceTest, AFloodOfInputDoesNotStarveTheHeading) {
  std::string junk;
  for (int i = 0; i < 900; ++i) junk += (i % 97 == 0) ? '\n' : static_cast<char>('A' + i % 26);
  type(junk);  // ~1.9 s of back-to-back characters, mostly overlong lines
  run_loop(2000);
  const auto hdg = sentences("HCHDG");
  EXPECT_GE(hdg.size(), 19u);  // 10 Hz throughout
  EXPECT_EQ(sentences("PKMZR").size(), 0u);  // none of it was ours
  EXPECT_EQ(mcu().watchdog_timeouts(), 0u);
}

}  // namespace

namespace {

// Latency: from the module's sample to the start of the HDG sentence that
// carries it, in simulated time (IEC 61162 heading transmitters: 20 ms).
TEST_F(SerialInterfaceTest, AHeadingStartsItsSentenceWithin20msOfItsSample) {
  std::vector<uint64_t> samples;  // cycle times at which the module was read
  mcu().slave.refresh = [&samples](host::Cmps03Slave& s) {
    samples.push_back(host::Mcu::instance().now());
    s.set_reading(2221, -742, 670);
  };
  mcu().analog = [](uint8_t, uint64_t) -> uint16_t { return 492; };
  run_loop(10000);
  // Each HDG's '$': its start bit begins one character time before its
  // stop bit ends.
  const auto& w = mcu().uart_wire();
  const uint64_t char_cycles = 10u * 16u * (dspic::uart_brg(4800) + 1u);
  // The j-th HDG carries the sample of cycle 5j (HDG every fifth cycle);
  // each cycle's read makes two STARTs (the pointer write, then the
  // repeated START), so cycle c's sample is samples[2c].
  double worst_ms = 0;
  int n = 0;
  for (size_t i = 0; i + 5 < w.size(); ++i) {
    if (w[i].value != '$' || w[i + 3].value != 'H' || w[i + 4].value != 'D' || w[i + 5].value != 'G') {
      continue;
    }
    const uint64_t start = w[i].end_cycle - char_cycles;
    const size_t sample = 10u * static_cast<size_t>(n);
    ASSERT_LT(sample, samples.size());
    ASSERT_LE(samples[sample], start);
    const double ms = double(start - samples[sample]) * 1000.0 / dspic::kFcy;
    if (ms > 20) std::printf("HDG %d late: %.1f ms\n", n, ms);
    worst_ms = std::max(worst_ms, ms);
    ++n;
  }
  EXPECT_GE(n, 95);
  EXPECT_LE(worst_ms, 20.0);
  std::printf("HDG latency over %d sentences: worst %.2f ms from sample to first bit\n", n, worst_ms);
}

}  // namespace
