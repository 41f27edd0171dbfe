// UART1 against the modelled UART: baud, FIFO, ring buffer and receive
// errors.
#include <string>

#include "nmea_check.h"
#include "port_fixture.h"
#include "tick.h"
#include "uart1.h"

namespace {

using namespace dspic;

std::string wire() {
  std::string s;
  for (const auto& b : host::Mcu::instance().uart_wire()) s.push_back(static_cast<char>(b.value));
  return s;
}

const std::string kSentence = "$HCHDG,222.1,,,,*41\r\n";

class Uart1Test : public PortTest {};

TEST_F(Uart1Test, IsConfigured8N1OnTheAlternatePins) {
  const uint16_t mode = reg(sfr::U1MODE);
  EXPECT_TRUE(mode & mask(bit::UARTEN));
  EXPECT_TRUE(mode & mask(bit::ALTIO));  // U1ATX/U1ARX: SDA/SCL take the main pins
  EXPECT_EQ((mode >> bit::PDSEL) & 3u, 0u);  // 8 bits, no parity
  EXPECT_FALSE(mode & mask(bit::STSEL));     // one stop bit
  EXPECT_EQ(reg(sfr::U1BRG), 207);
  EXPECT_TRUE(reg(sfr::U1STA) & mask(bit::UTXEN));
}

TEST_F(Uart1Test, SendsASentenceAt4800BaudWithoutBlocking) {
  const uint64_t t0 = mcu().now();
  ASSERT_TRUE(host::target::serial_write(kSentence.data(), static_cast<uint8_t>(kSentence.size())));
  EXPECT_LT(elapsed_us(t0), 100.0);  // queued, not waited for
  run_for(us(60000));
  EXPECT_EQ(wire(), kSentence);
  const auto& w = mcu().uart_wire();
  for (size_t i = 1; i < w.size(); ++i) {
    // 10 bits at 16 MHz / (16 * 208) = 4807.7 baud: 2080 us a character,
    // back to back, within 0.2 % of 4800 baud's 2083.3 us.
    const double char_us = double(w[i].end_cycle - w[i - 1].end_cycle) * 1e6 / kFcy;
    EXPECT_DOUBLE_EQ(char_us, 2080.0);
    EXPECT_NEAR(char_us, 1e7 / 4800, 1e7 / 4800 * 0.002);
  }
  EXPECT_EQ(mcu().uart_fifo_overflows(), 0u);
  EXPECT_TRUE(reg(sfr::U1STA) & mask(bit::TRMT));
}

TEST_F(Uart1Test, AFullRingDropsWholeSentencesNeverPartOfOne) {
  int accepted = 0, refused = 0;
  for (int i = 0; i < 20; ++i) {
    if (host::target::serial_write(kSentence.data(), static_cast<uint8_t>(kSentence.size()))) {
      ++accepted;
    } else {
      ++refused;
    }
  }
  // The ring, plus the 4-deep FIFO and the shift register, holds this many
  // whole sentences.
  using Uart = dspic::Uart1<host::ModelBus, dspic::Tick<host::ModelBus>>;
  const int fits = static_cast<int>((Uart::kTxCapacity + 4 + 1) / kSentence.size());
  EXPECT_EQ(accepted, fits);
  EXPECT_EQ(refused, 20 - fits);
  EXPECT_EQ(host::target::uart_counters().tx_dropped.load(), static_cast<uint16_t>(20 - fits));
  run_for(us(1e6));
  const auto sentences = testsupport::parse_capture(wire());
  EXPECT_EQ(sentences.size(), static_cast<size_t>(fits));
  EXPECT_EQ(wire().size(), fits * kSentence.size());
  EXPECT_EQ(mcu().uart_fifo_overflows(), 0u);
}

TEST_F(Uart1Test, ReceivesCharactersIntoItsRing) {
  const std::string cmd = "$PKMZQ*00\r\n";
  for (size_t i = 0; i < cmd.size(); ++i) {
    mcu().uart_inject(mcu().now() + us(2084) * (i + 1), static_cast<uint8_t>(cmd[i]));
  }
  run_for(us(2084) * (cmd.size() + 2));
  uint8_t buf[64];
  const uint8_t n = host::target::serial_read(buf, sizeof buf);
  EXPECT_EQ(std::string(reinterpret_cast<char*>(buf), n), cmd);
}

// A line is dated by its '$' (a GNSS fix's time), kept as the low 16 bits
// of the ms clock: across the clock's 65.536 s wrap the date stays exact.
TEST_F(Uart1Test, ALineIsDatedByItsDollarAcrossTheClocksSixteenBitWrap) {
  const std::string cmd = "$PKMZQ*00\r\n";
  for (uint32_t dollar_ms : {1000u, 65530u, 131070u}) {
    while (host::target::now_ms() < dollar_ms) run_for(us(100));
    const uint32_t at = host::target::now_ms();
    for (size_t i = 0; i < cmd.size(); ++i) {
      mcu().uart_inject(mcu().now() + us(2084) * (i + 1), static_cast<uint8_t>(cmd[i]));
    }
    run_for(us(2084) * (cmd.size() + 2));
    char line[82];
    uint32_t start_ms = 0;
    const uint8_t n = host::target::serial_read_line(line, sizeof line, start_ms);
    ASSERT_EQ(n, cmd.size() - 2) << dollar_ms;
    // The '$' lands 2.08 ms after `at`: within that millisecond or the next few.
    EXPECT_GE(start_ms, at) << dollar_ms;
    EXPECT_LE(start_ms, at + 3) << dollar_ms;
    EXPECT_GT(host::target::now_ms(), start_ms + 20) << "read after the line's 11 characters";
  }
}

TEST_F(Uart1Test, FramingErrorsAreCountedAndTheirCharactersDropped) {
  mcu().uart_inject(mcu().now() + us(2084), 'A');
  mcu().uart_inject(mcu().now() + us(2 * 2084), 'B', true);
  mcu().uart_inject(mcu().now() + us(3 * 2084), 'C');
  run_for(us(4 * 2084));
  uint8_t buf[8];
  const uint8_t n = host::target::serial_read(buf, sizeof buf);
  EXPECT_EQ(std::string(reinterpret_cast<char*>(buf), n), "AC");
  EXPECT_EQ(host::target::uart_counters().framing_errors.load(), 1u);
}

TEST_F(Uart1Test, AnOverrunIsCountedClearedAndReceptionGoesOn) {
  // Hold off the RX interrupt so that the 4-deep FIFO overflows.
  host::ModelBus::clear_bits(sfr::IEC0, mask(bit::U1RXI));
  for (int i = 0; i < 6; ++i) mcu().uart_inject(mcu().now() + us(2084) * (i + 1), uint8_t('0' + i));
  run_for(us(2084) * 7);
  EXPECT_TRUE(reg(sfr::U1STA) & mask(bit::OERR));
  host::ModelBus::set_bits(sfr::IEC0, mask(bit::U1RXI));  // the pending flag vectors now
  run_for(us(10));
  EXPECT_FALSE(reg(sfr::U1STA) & mask(bit::OERR));
  EXPECT_EQ(host::target::uart_counters().overruns.load(), 1u);
  mcu().uart_inject(mcu().now() + us(2084), 'Z');
  run_for(us(2 * 2084));
  uint8_t buf[16];
  const uint8_t n = host::target::serial_read(buf, sizeof buf);
  // The four that fitted, then the receiver restarts and takes 'Z'.
  EXPECT_EQ(std::string(reinterpret_cast<char*>(buf), n), "0123Z");
}

class Uart1FastTest : public PortTest {
  uint32_t baud() const override { return kBaudIec61162_2; }
};

TEST_F(Uart1FastTest, Iec61162_2At38400Baud) {
  EXPECT_EQ(reg(sfr::U1BRG), 25);
  ASSERT_TRUE(host::target::serial_write(kSentence.data(), static_cast<uint8_t>(kSentence.size())));
  run_for(us(10000));
  EXPECT_EQ(wire(), kSentence);
  const auto& w = mcu().uart_wire();
  const double char_us = double(w[1].end_cycle - w[0].end_cycle) * 1e6 / kFcy;
  EXPECT_DOUBLE_EQ(char_us, 260.0);  // 16 MHz / (16 * 26): 38461.5 baud
  EXPECT_NEAR(char_us, 1e7 / 38400, 1e7 / 38400 * 0.002);
}

}  // namespace
