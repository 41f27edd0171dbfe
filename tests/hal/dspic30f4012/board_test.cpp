// Start-up, the tick, interrupt priorities and the watchdog.
#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "board.h"
#include "nmea_check.h"
#include "port_fixture.h"

namespace {

using namespace dspic;

class BoardTest : public PortTest {};

TEST_F(BoardTest, InitReportsTheResetCauseAndClearsIt) {
  EXPECT_EQ(cause_at_start_, compass::port::ResetCause::kPowerOn);  // RCON held POR and BOR
  EXPECT_EQ(reg(sfr::RCON), 0);
}

TEST_F(BoardTest, InterruptPrioritiesPutTheTickFirstAndHandlersDoNotNest) {
  EXPECT_TRUE(reg(sfr::INTCON1) & mask(bit::NSTDIS));
  EXPECT_EQ((reg(sfr::IPC0) >> bit::IPC0_T1IP) & 7u, 6u);
  EXPECT_EQ((reg(sfr::IPC2) >> bit::IPC2_U1TXIP) & 7u, 5u);
  EXPECT_EQ((reg(sfr::IPC2) >> bit::IPC2_U1RXIP) & 7u, 5u);
  EXPECT_EQ((reg(sfr::IPC2) >> bit::IPC2_ADIP) & 7u, 4u);
  EXPECT_TRUE(reg(sfr::IEC0) & mask(bit::T1I));
  EXPECT_TRUE(reg(sfr::IEC0) & mask(bit::ADI));
  EXPECT_TRUE(reg(sfr::IEC0) & mask(bit::U1RXI));
}

TEST_F(BoardTest, TheTickCountsMillisecondsAcrossTheSixteenBitCarry) {
  EXPECT_EQ(reg(sfr::PR1), kPr1);
  run_for(kFcy);  // 1 s
  EXPECT_EQ(host::target::now_ms(), 1000u);
  run_for(uint64_t{kFcy} * 69);  // past 65 536 ms: the high half carries
  EXPECT_EQ(host::target::now_ms(), 70000u);
}

TEST_F(BoardTest, OnlyTheMainLoopServicesTheWatchdog) {
  for (int i = 0; i < 4000; ++i) {  // 1 s of main loop at 250 us a pass
    host::target::loop_once();
    run_for(us(250));
  }
  EXPECT_EQ(mcu().watchdog_timeouts(), 0u);
  // Once a control cycle (about 50 in the second), not once a pass (4000).
  EXPECT_GE(mcu().watchdog_clears(), 50u);
  EXPECT_LE(mcu().watchdog_clears(), host::target::counters().cycles);
  run_for(us(600000));  // the loop stops: interrupts alone do not feed it
  EXPECT_EQ(mcu().watchdog_timeouts(), 1u);
}

// The loop spins on, but Timer1's interrupt is off: the clock stands, no
// cycle runs, and the watchdog is no longer fed. Before, every pass fed it.
TEST_F(BoardTest, AStoppedTickStopsTheCyclesAndTheWatchdogResetsThePart) {
  for (int i = 0; i < 2000; ++i) {  // 0.5 s
    host::target::loop_once();
    run_for(us(250));
  }
  ASSERT_EQ(mcu().watchdog_timeouts(), 0u);
  mcu().write(sfr::IEC0, static_cast<uint16_t>(mcu().peek(sfr::IEC0) & ~mask(bit::T1I)));
  const uint64_t stopped = mcu().now();
  uint64_t timed_out = 0;
  for (int i = 0; i < 4000 && timed_out == 0; ++i) {  // up to 1 s more
    host::target::loop_once();
    run_for(us(250));
    if (mcu().watchdog_timeouts() != 0) timed_out = mcu().now();
  }
  ASSERT_NE(timed_out, 0u) << "the watchdog was fed while no cycle ran";
  EXPECT_LE(double(timed_out - stopped) * 1e6 / kFcy, 512e3 + 20e3 + 250);  // its period after the last cycle
  // The part restarts with RCON's WDTO (the model counts the timeout; the
  // reset is the start-up's): GET,RESET then answers WDT.
  mcu().software_reset_now();
  mcu().write(sfr::RCON, mask(bit::WDTO));
  host::target::restart_after_reset();
  std::string line = testsupport::with_checksum("PKMZC,GET,RESET") + "\r\n";
  uint64_t t = mcu().now();
  for (char c : line) mcu().uart_inject(t += us(2084), static_cast<uint8_t>(c));
  for (int i = 0; i < 4000; ++i) {
    host::target::loop_once();
    run_for(us(250));
  }
  std::string wire;
  for (const auto& b : mcu().uart_wire()) wire.push_back(static_cast<char>(b.value));
  EXPECT_NE(wire.find("$PKMZR,RESET,WDT*"), std::string::npos);
  EXPECT_NE(wire.find("$HCTXT,01,01,01,RESET WDT*"), std::string::npos);
}

// After a watchdog or trap reset: RESET <cause> in one TXT at start-up,
// and GET,RESET names it; after any other, no TXT.
std::string wire_text() {
  std::string out;
  for (const auto& b : host::Mcu::instance().uart_wire()) out.push_back(static_cast<char>(b.value));
  return out;
}

std::string start_after(uint16_t rcon_bits) {
  host::Mcu& m = host::Mcu::instance();
  m.power_on(true);
  m.slave.set_reading(2221, -742, 670);
  host::target::start(compass::kDefaultSettings, kBaudIec61162_1);
  m.software_reset_now();
  m.write(sfr::RCON, rcon_bits);  // as the part leaves it after that reset
  host::target::restart_after_reset();
  for (int i = 0; i < 2000; ++i) {  // 0.5 s of main loop
    host::target::loop_once();
    m.advance_to(m.now() + kFcy / 4000);
  }
  return wire_text();
}

TEST_F(BoardTest, AWatchdogOrTrapResetIsAnnouncedOnceInATxt) {
  const std::string wdt = start_after(mask(bit::WDTO));
  const std::string trap = start_after(mask(bit::TRAPR));
  const std::string mclr = start_after(mask(bit::EXTR));
  const std::string txt_wdt = "$HCTXT,01,01,01,RESET WDT*";
  const std::string txt_trap = "$HCTXT,01,01,01,RESET TRAP OTHER*";  // a conflict: no handler named it
  ASSERT_NE(wdt.find(txt_wdt), std::string::npos) << wdt.substr(0, 200);
  EXPECT_EQ(wdt.find(txt_wdt, wdt.find(txt_wdt) + 1), std::string::npos);  // once
  EXPECT_NE(trap.find(txt_trap), std::string::npos);
  EXPECT_EQ(mclr.find("$HCTXT"), std::string::npos);
}

// A trap's handler records its kind (Board::record_trap, the one act of
// vectors.cpp's handlers before they halt); the watchdog's reset follows,
// and the start-up names the trap. The model's reset clears the firmware's
// RAM (target_instance.cpp), so only the persistent words carry it.
std::string after_trap(compass::port::ResetCause kind, bool power_cycle = false) {
  host::Mcu& m = host::Mcu::instance();
  m.power_on(true);
  m.slave.set_reading(2221, -742, 670);
  host::target::start(compass::kDefaultSettings, kBaudIec61162_1);
  for (int i = 0; i < 400; ++i) {  // 0.1 s of running before the trap
    host::target::loop_once();
    m.advance_to(m.now() + kFcy / 4000);
  }
  host::target::record_trap(kind);
  if (power_cycle) {
    m.power_on(false);  // the record is still in RAM: POR outranks it
  } else {
    m.watchdog_reset_now();
  }
  host::target::restart_after_reset();
  const std::string line = testsupport::with_checksum("PKMZC,GET,RESET") + "\r\n";
  uint64_t t = m.now();
  for (char c : line) m.uart_inject(t += kFcy / 4800, static_cast<uint8_t>(c));
  for (int i = 0; i < 2000; ++i) {  // 0.5 s
    host::target::loop_once();
    m.advance_to(m.now() + kFcy / 4000);
  }
  return wire_text();
}

TEST_F(BoardTest, ATrapIsNamedAfterTheWatchdogsReset) {
  using compass::port::ResetCause;
  const struct {
    ResetCause kind;
    const char* name;
  } kTraps[] = {{ResetCause::kTrapOscillator, "OSC"},
                {ResetCause::kTrapAddress, "ADDRESS"},
                {ResetCause::kTrapStack, "STACK"},
                {ResetCause::kTrapMath, "MATH"},
                {ResetCause::kTrap, "OTHER"}};  // _DefaultInterrupt
  for (const auto& trap : kTraps) {
    const std::string wire = after_trap(trap.kind);
    const std::string reply = std::string("$PKMZR,RESET,TRAP,") + trap.name + "*";
    const std::string txt = std::string("$HCTXT,01,01,01,RESET TRAP ") + trap.name + "*";
    EXPECT_NE(wire.find(reply), std::string::npos) << trap.name << ": " << wire.substr(0, 300);
    EXPECT_NE(wire.find(txt), std::string::npos) << trap.name;
    EXPECT_EQ(wire.find(txt, wire.find(txt) + 1), std::string::npos) << trap.name;  // once
  }
}

TEST_F(BoardTest, ATrapRecordIsSpentByTheStartUpAndOutrankedByAPowerOn) {
  using compass::port::ResetCause;
  // Power lost after the record (RAM may keep any pattern): a power-on.
  const std::string power = after_trap(ResetCause::kTrapMath, true);
  EXPECT_NE(power.find("$PKMZR,RESET,POR*"), std::string::npos) << power.substr(0, 300);
  EXPECT_EQ(power.find("$HCTXT"), std::string::npos);
  // A trap's reset, then a plain watchdog reset: the second is WDT.
  (void)after_trap(ResetCause::kTrapAddress);
  host::Mcu& m = host::Mcu::instance();
  m.watchdog_reset_now();
  EXPECT_EQ(host::target::restart_after_reset(), ResetCause::kWatchdog);
}

TEST(ResetCause, ARecordIsTakenOnlyWithItsMagicAndComplement) {
  using compass::port::ResetCause;
  const uint16_t word = kTrapMagic | uint16_t(ResetCause::kTrapStack);
  EXPECT_EQ(recorded_trap(word, uint16_t(~word)), ResetCause::kTrapStack);
  EXPECT_EQ(recorded_trap(word, word), ResetCause::kWatchdog);  // spent
  EXPECT_EQ(recorded_trap(word ^ 0x0100u, uint16_t(~(word ^ 0x0100u))), ResetCause::kWatchdog);  // magic
  const uint16_t not_trap = kTrapMagic | uint16_t(ResetCause::kSoftware);
  EXPECT_EQ(recorded_trap(not_trap, uint16_t(~not_trap)), ResetCause::kWatchdog);
  const uint16_t past = kTrapMagic | uint16_t(uint8_t(ResetCause::kTrapMath) + 1u);
  EXPECT_EQ(recorded_trap(past, uint16_t(~past)), ResetCause::kWatchdog);
  // WDTO with a record is the trap; TRAPR without one is kTrap; POR wins.
  EXPECT_EQ(reset_cause(mask(bit::WDTO), ResetCause::kTrapMath), ResetCause::kTrapMath);
  EXPECT_EQ(reset_cause(mask(bit::WDTO)), ResetCause::kWatchdog);
  EXPECT_EQ(reset_cause(mask(bit::TRAPR)), ResetCause::kTrap);
  EXPECT_EQ(reset_cause(mask(bit::TRAPR), ResetCause::kTrapAddress), ResetCause::kTrapAddress);
  EXPECT_EQ(reset_cause(mask(bit::POR) | mask(bit::WDTO), ResetCause::kTrapMath), ResetCause::kPowerOn);
}

// GET,ALL through the part's loop on the model, a DIP asked right behind
// it and an RMC every 0.5 s meanwhile: every line in order, then OK,ALL;
// DIP answered among them; every RMC read (its variation in use after);
// how long from the command's last byte to OK,ALL's; no watchdog timeout.
struct AllAnswer {
  std::vector<std::string> replies;
  double seconds = 0;
  uint32_t watchdog_timeouts = 0;
};

AllAnswer get_all_at(uint32_t baud) {
  host::Mcu& m = host::Mcu::instance();
  m.power_on(true);
  m.slave.set_reading(2221, -742, 670);
  compass::Settings settings = compass::kDefaultSettings;
  settings.baud = baud;
  host::target::start(settings, baud);
  const uint64_t bit = kFcy / baud;
  uint64_t t = m.now() + kFcy / 2;
  for (const char* body : {"PKMZC,GET,ALL", "PKMZC,GET,DIP"}) {
    for (char c : testsupport::with_checksum(body) + "\r\n") m.uart_inject(t += 10 * bit, static_cast<uint8_t>(c));
  }
  const uint64_t asked = t - 16 * 10 * bit;  // GET,ALL's LF: the DIP line is 16 characters
  // RMCs, each its own second's variation, 0.5 s apart for 6 s: the last
  // (12.0 W) is in use after, if none was lost to a full receive ring.
  uint64_t at = t;
  for (int k = 0; k < 12; ++k) {
    const std::string rmc = testsupport::with_checksum("GPRMC,120000.00,A,5418.0000,N,01009.0000,E,0.0,0.0,141226," +
                                                       std::to_string(k + 1) + ".0,W,A,V");
    at += kFcy / 2;
    uint64_t c_at = at;
    for (char c : rmc + "\r\n") m.uart_inject(c_at += 10 * bit, static_cast<uint8_t>(c));
  }
  at += kFcy / 2;
  for (char c : testsupport::with_checksum("PKMZC,GET,VAR") + "\r\n") {
    m.uart_inject(at += 10 * bit, static_cast<uint8_t>(c));
  }
  for (int i = 0; i < 4000 * 8; ++i) {  // 8 s of main loop
    host::target::loop_once();
    m.advance_to(m.now() + kFcy / 4000);
  }
  AllAnswer a;
  a.watchdog_timeouts = m.watchdog_timeouts();
  std::string line;
  for (const auto& b : m.uart_wire()) {
    line.push_back(static_cast<char>(b.value));
    if (b.value != '\n') continue;
    if (line.rfind("$PKMZR,", 0) == 0) {
      a.replies.push_back(line.substr(0, line.find('*')));
      if (a.replies.back() == "$PKMZR,OK,ALL") a.seconds = double(b.end_cycle - asked) / kFcy;
    }
    line.clear();
  }
  return a;
}

TEST_F(BoardTest, GetAllAnswersEveryLineThenTheNextCommandAtEitherSpeed) {
  for (uint32_t baud : {dspic::kBaudIec61162_1, 38400u}) {
    const AllAnswer a = get_all_at(baud);
    // The last answer is GET,VAR's; DIP's is among GET,ALL's.
    ASSERT_FALSE(a.replies.empty());
    std::vector<std::string> all(a.replies.begin(), a.replies.end() - 1);
    const auto dip = std::find(all.begin(), all.end(), "$PKMZR,DIP,53.00");
    ASSERT_NE(dip, all.end()) << baud;
    all.erase(dip);
    ASSERT_EQ(all.size(), 68u) << baud << ": " << ::testing::PrintToString(a.replies);  // 67 settings and OK,ALL
    EXPECT_EQ(all.front(), "$PKMZR,MODE,VECTOR");
    EXPECT_EQ(all[47], "$PKMZR,VAR,,NONE");  // as stored, whatever RMC says
    EXPECT_EQ(all.back(), "$PKMZR,OK,ALL");
    EXPECT_EQ(a.replies.back(), "$PKMZR,VAR,-12.0,RMC") << baud;  // the twelfth RMC: none lost
    EXPECT_EQ(a.watchdog_timeouts, 0u);
    // Bounded: the lines share the line with the periodic sentences.
    std::printf("GET,ALL at %u baud: %.2f s\n", baud, a.seconds);
    EXPECT_LT(a.seconds, baud == 38400u ? 1.0 : 6.0) << baud;
  }
}

// SCL held low for good mid-run: the cycles go on at their rate, HDG goes
// null and the sensor alarm rises; released, the heading returns within
// the stuck bus's once-a-second retry.
TEST_F(BoardTest, AStuckClockLineNullsTheHeadingAndItReturnsWhenReleased) {
  const auto run_s = [](double seconds) {
    for (int i = 0; i < int(seconds * 4000); ++i) {
      host::target::loop_once();
      run_for(us(250));
    }
  };
  mcu().analog = [](uint8_t, uint64_t) -> uint16_t { return 492; };  // the pendulum level
  run_s(2.0);
  ASSERT_NE(wire_text().find("$HCHDG,2"), std::string::npos) << "no heading before the fault";
  const size_t stuck_at = wire_text().size();
  const uint32_t cycles_before = host::target::counters().cycles;
  mcu().slave.stretch_forever = true;
  run_s(3.0);
  const std::string stuck = wire_text().substr(stuck_at);
  EXPECT_GE(host::target::counters().cycles - cycles_before, 148u);  // 50 a second, none lost
  EXPECT_EQ(mcu().watchdog_timeouts(), 0u);
  const std::string last_second = stuck.substr(stuck.size() * 2 / 3);
  EXPECT_NE(last_second.find("$HCHDG,,"), std::string::npos) << last_second.substr(0, 300);
  EXPECT_EQ(last_second.find("$HCHDG,2"), std::string::npos) << "a heading while the bus was stuck";
  EXPECT_NE(stuck.find(",001,A,"), std::string::npos) << stuck.substr(0, 600);
  const size_t released_at = wire_text().size();
  mcu().slave.stretch_forever = false;
  run_s(1.5);
  EXPECT_NE(wire_text().substr(released_at).find("$HCHDG,2"), std::string::npos);
}

// A received line waits while the transmitter has no room for its reply,
// and once it has waited a second the cycles carry HDG alone until it is
// read (README, Commands). That holds however long the wait: here the line
// is held from leaving the part for 5 to 11 s (a count of the wait's cycles
// that wrapped at 256, 5.12 s, would let the other sentences back in for a
// second in every 5.12). After the line moves again, the bytes the queue
// and the UART held when it stopped go first; beyond them, nothing but HDG
// comes before the reply.
TEST_F(BoardTest, ALineThatWaitsLongerThanFiveSecondsStillHoldsTheOtherSentences) {
  host::Mcu& m = mcu();
  for (double held_s = 5.0; held_s < 11.0; held_s += 0.37) {
    m.power_on(true);
    m.slave.set_reading(2221, -742, 670);
    host::target::start(compass::kDefaultSettings, kBaudIec61162_1);
    const auto run_s = [&](double seconds) {
      const uint64_t until = m.now() + static_cast<uint64_t>(seconds * kFcy);
      while (m.now() < until) {
        host::target::loop_once();
        run_for(us(250));
      }
    };
    run_s(2.0);
    const uint64_t release = m.now() + static_cast<uint64_t>(held_s * kFcy);
    m.uart_tx_held_until = release;
    uint64_t t = m.now() + us(300000);
    for (char c : testsupport::with_checksum("PKMZC,GET,ALIGN") + "\r\n") m.uart_inject(t += kFcy / 480, static_cast<uint8_t>(c));
    run_s(held_s + 3.0);
    std::string after;  // what left the part after it moved again
    for (const auto& b : m.uart_wire()) {
      if (b.end_cycle > release) after.push_back(static_cast<char>(b.value));
    }
    const size_t reply = after.find("$PKMZR,ALIGN,");
    ASSERT_NE(reply, std::string::npos) << "held " << held_s << " s";
    // The queue's 128 bytes, the UART's FIFO of 4 and its shift register.
    constexpr size_t kHeldBytes = 128 + 4 + 1;
    for (size_t at = after.find('$', kHeldBytes); at < reply; at = after.find('$', at + 1)) {
      EXPECT_EQ(after.compare(at, 6, "$HCHDG"), 0)
          << "held " << held_s << " s: " << after.substr(at, 6) << " before the reply";
    }
  }
}

}  // namespace
