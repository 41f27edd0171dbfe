// UART1 on its alternate pins U1ATX/U1ARX (RC13/RC14): on the 28-pin part
// the main U1TX/U1RX pins are SCL/SDA. hal Serial.
//
// Transmit: sentences go into a 128-byte ring; the TX interrupt, raised as
// each character moves into the shift register, refills the part's 4-deep
// FIFO. write() never waits and takes a sentence whole or not at all.
// Receive: the RX interrupt moves characters into a ring for the command
// parser and notes when each '$' or '!' arrived (a GNSS fix is dated by
// it); characters with framing or parity errors are counted and dropped,
// and an overrun is counted and cleared. read_line frames lines from '$'
// or '!' to CR/LF: bytes before a '$' are noise, and a '$' inside a line
// starts a new one, so a command after line noise is still read.
#pragma once

#include <stdint.h>

#include "bus.h"
#include "clock_config.h"
#include "compass/port/serial.h"
#include "compiler.h"
#include "isr_shared.h"

namespace dspic {

// Each counter is written by one side only: framing, parity, overruns and
// rx_ring_full by the RX interrupt, the others by the main loop. Each is
// an IsrCell, a volatile 16-bit word that is read and written whole, so
// the other side never sees one half-updated.
struct UartCounters {
  IsrCell<uint16_t> framing_errors;
  IsrCell<uint16_t> parity_errors;
  IsrCell<uint16_t> overruns;
  IsrCell<uint16_t> rx_ring_full;     // characters lost because the parser lagged
  IsrCell<uint16_t> tx_dropped;       // sentences refused: the ring had no room
  IsrCell<uint16_t> rx_overlong;      // received lines dropped for their length
  IsrCell<uint16_t> rx_noise;         // bytes outside any line, and lines cut short by a '$'
  void clear() {
    framing_errors.store(0);
    parity_errors.store(0);
    overruns.store(0);
    rx_ring_full.store(0);
    tx_dropped.store(0);
    rx_overlong.store(0);
    rx_noise.store(0);
  }
};

template <class Bus, class Clock>
class Uart1 {
 public:
  static constexpr uint8_t kPriority = 5;
  // 128-byte rings: a received line is at most 82 bytes, and the default
  // sentence set queues at most about 115 bytes in a cycle. The indices are
  // free-running 8-bit counts (their difference is the fill, so full and
  // empty differ) and each access is masked.
  static constexpr uint16_t kRingBytes = 128;
  static constexpr uint8_t kMask = kRingBytes - 1u;
  static constexpr uint16_t kTxCapacity = kRingBytes;
  static_assert((kRingBytes & kMask) == 0 && 256 % kRingBytes == 0, "a power of two dividing 256");

  static void init(uint32_t baud) {
    baud_ = static_cast<uint16_t>(baud);
    s_.dropping = false;
    s_.stamp_in.store(0);
    s_.stamp_out = 0;
    Bus::write(sfr::U1MODE, 0);
    Bus::write(sfr::U1STA, 0);
    Bus::write(sfr::U1BRG, uart_brg(baud));
    s_.tx_head.store(0);
    s_.tx_tail.store(0);
    s_.rx_head.store(0);
    s_.rx_tail.store(0);
    s_.counters.clear();
    // Both priorities in one read-modify-write of IPC2.
    Bus::write(sfr::IPC2, static_cast<uint16_t>((Bus::read(sfr::IPC2) & ~(field(7, bit::IPC2_U1TXIP) | field(7, bit::IPC2_U1RXIP))) |
                                                field(kPriority, bit::IPC2_U1TXIP) | field(kPriority, bit::IPC2_U1RXIP)));
    // 8 data bits, no parity, 1 stop bit; alternate pins.
    Bus::write(sfr::U1MODE, static_cast<uint16_t>(mask(bit::UARTEN) | mask(bit::ALTIO)));
    // UTXISEL = 0: interrupt as each character leaves the FIFO.
    // URXISEL = 00: interrupt on each received character.
    Bus::write(sfr::U1STA, mask(bit::UTXEN));
    clear<Bus>(flag::U1TXIF);
    clear<Bus>(flag::U1RXIF);
    set<Bus>(flag::U1RXIE);
  }

  static bool write(const char* data, uint8_t length) {
    const uint8_t head = s_.tx_head.load();
    const uint8_t used = static_cast<uint8_t>(head - s_.tx_tail.load());
    if (length > kTxCapacity - used) {
      count(s_.counters.tx_dropped);
      return false;
    }
    for (uint8_t i = 0; i < length; ++i) {
      s_.tx_ring[(head + i) & kMask].store(static_cast<uint8_t>(data[i]));
    }
    s_.tx_head.store(static_cast<uint8_t>(head + length));
    kick();
    return true;
  }

  // Bytes write() would take now.
  static uint8_t tx_free() { return static_cast<uint8_t>(kTxCapacity - tx_pending()); }

  // Bytes queued and not yet in the part's FIFO.
  static uint8_t tx_pending() {
    return static_cast<uint8_t>(s_.tx_head.load() - s_.tx_tail.load());
  }

  // True when received bytes wait in the ring.
  static bool rx_waiting() { return s_.rx_head.load() != s_.rx_tail.load(); }

  // True when everything queued has left the shift register.
  static bool idle() {
    return tx_pending() == 0 && is_set<Bus>(flag::TRMT);
  }

  // One received line, from its '$' or '!' up to its CR/LF (port serial.h):
  // its length and the time its '$' arrived, 0 when none is complete, or
  // kLineTooLong once for a line longer than `capacity`, which is dropped
  // whole. Nothing is copied until the line is complete.
  static uint8_t read_line(char* buffer, uint8_t capacity, uint32_t& start_ms) {
    // One pass over what has arrived: outside a line (n == 0) each byte is
    // noise, or the rest of an overlong line (dropping), and is consumed;
    // within one, n counts it from its '$' at `tail`.
    uint8_t tail = s_.rx_tail.load();
    const uint8_t head = s_.rx_head.load();
    uint8_t n = 0;
    for (uint8_t i = tail; i != head; ++i) {
      const uint8_t c = s_.rx_ring[i & kMask].load();
      if (is_start(c)) {
        s_.rx_tail.store(i);
        if (s_.dropping) {  // an overlong line cut short by a new one: reported all the same
          s_.dropping = false;
          return kTooLong();
        }
        if (n != 0) count(s_.counters.rx_noise);  // a new line begins: what came before it is noise
        tail = i;
        n = 1;
        continue;
      }
      const bool end = c == '\r' || c == '\n';
      if (n == 0) {
        if (!s_.dropping) {
          count(s_.counters.rx_noise);
        } else if (end) {  // the overlong line's end
          s_.dropping = false;
          s_.rx_tail.store(static_cast<uint8_t>(i + 1u));
          return kTooLong();
        }
        continue;
      }
      if (end) {
        s_.rx_tail.store(static_cast<uint8_t>(i + 1u));
        start_ms = stamp_for(tail, n);
        if (n > capacity) {
          count(s_.counters.rx_overlong);
          return kTooLong();
        }
        for (uint8_t k = 0; k < n; ++k) {
          buffer[k] = static_cast<char>(s_.rx_ring[(tail + k) & kMask].load());
        }
        return n;
      }
      if (n < 0xFE) ++n;
      if (n > capacity) {  // overlong already: drop what is here, the rest as it comes
        count(s_.counters.rx_overlong);
        (void)stamp_for(tail, n);
        s_.rx_tail.store(static_cast<uint8_t>(i + 1u));
        s_.dropping = true;
        return 0;
      }
    }
    if (n == 0) s_.rx_tail.store(head);  // noise, or an overlong line's middle: consumed
    return 0;
  }

  static uint8_t read(uint8_t* buffer, uint8_t capacity) {
    uint8_t n = 0;
    uint8_t tail = s_.rx_tail.load();
    const uint8_t head = s_.rx_head.load();
    while (tail != head && n < capacity) {
      buffer[n++] = s_.rx_ring[tail & kMask].load();
      ++tail;
    }
    s_.rx_tail.store(tail);
    return n;
  }

  // _U1TXInterrupt
  DSPIC_ISR_BODY static void tx_isr() {
    clear<Bus>(flag::U1TXIF);
    fill_fifo();
    if (tx_pending() == 0) clear<Bus>(flag::U1TXIE);
  }

  // _U1RXInterrupt
  DSPIC_ISR_BODY static void rx_isr() {
    clear<Bus>(flag::U1RXIF);
    for (uint8_t i = 0; i < 8; ++i) {  // the FIFO holds 4; bounded anyway
      const uint16_t status = Bus::read(sfr::U1STA);
      if ((status & mask(bit::URXDA)) == 0) break;
      // FERR and PERR describe the character at the top of the FIFO, so
      // they are read before it.
      const uint8_t c = static_cast<uint8_t>(Bus::read(sfr::U1RXREG));
      if (status & mask(bit::FERR)) {
        count(s_.counters.framing_errors);
      } else if (status & mask(bit::PERR)) {
        count(s_.counters.parity_errors);
      } else {
        push_rx(c);
      }
    }
    if (is_set<Bus>(flag::OERR)) {
      // Clearing OERR empties the FIFO and restarts the receiver.
      count(s_.counters.overruns);
      clear<Bus>(flag::OERR);
    }
  }

  static const UartCounters& counters() { return s_.counters; }

 private:
  // Runs with the TX interrupt masked (from kick) or inside it, so the
  // two never race on s_.tx_tail.
  DSPIC_ISR_BODY static void fill_fifo() {
    uint8_t tail = s_.tx_tail.load();
    const uint8_t head = s_.tx_head.load();
    while (tail != head && !is_set<Bus>(flag::UTXBF)) {
      Bus::write(sfr::U1TXREG, s_.tx_ring[tail & kMask].load());
      ++tail;
    }
    s_.tx_tail.store(tail);
  }

  // Starts an idle transmitter: the interrupt comes only as characters
  // leave the FIFO, so the first ones are put there from here.
  static void kick() {
    clear<Bus>(flag::U1TXIE);
    fill_fifo();
    if (tx_pending() != 0) set<Bus>(flag::U1TXIE);
  }

  DSPIC_ISR_BODY static void push_rx(uint8_t c) {
    const uint8_t head = s_.rx_head.load();
    const uint8_t next = static_cast<uint8_t>(head + 1u);
    if (static_cast<uint8_t>(head - s_.rx_tail.load()) >= kRingBytes) {
      count(s_.counters.rx_ring_full);
      return;
    }
    s_.rx_ring[head & kMask].store(c);
    if (is_start(c)) {  // date the line: the newest kStamps starts are kept
      const uint8_t in = s_.stamp_in.load();
      s_.stamp_lo[in % kStamps].store(Clock::now_ms_low());  // the low half is all a stamp keeps
      s_.stamp_index[in % kStamps].store(head);
      s_.stamp_in.store(static_cast<uint8_t>(in + 1u));
    }
    s_.rx_head.store(next);
  }

  static bool is_start(uint8_t c) { return c == '$' || c == '!'; }
  static void count(IsrCell<uint16_t>& c) { c.store(static_cast<uint16_t>(c.load() + 1u)); }
  static constexpr uint8_t kTooLong() { return compass::port::kLineTooLong; }

  // When the line starting at ring index `start` began: its '$' stamp, or,
  // if that stamp was overwritten, the line's length in character times
  // before now. Stamps of earlier starts are spent. A stamp keeps the low
  // 16 bits of the ms clock: the line's age is read modulo 65.536 s, which a
  // talker's sentence (under a second on the line) never reaches. The ISR
  // may reuse a slot while it is read, so a stamp counts only if its slot
  // was not reused meanwhile (the ISR publishes s_.stamp_in last).
  static uint32_t stamp_for(uint8_t start, uint8_t length) {
    const uint32_t now = Clock::now_ms();
    for (uint8_t guard = 0; guard < 2u * kStamps; ++guard) {
      const uint8_t in = s_.stamp_in.load();
      if (static_cast<uint8_t>(in - s_.stamp_out) > kStamps) {
        s_.stamp_out = static_cast<uint8_t>(in - kStamps);  // older ones were overwritten
      }
      if (s_.stamp_out == in) break;
      const uint8_t e = s_.stamp_out;
      const uint8_t k = e % kStamps;
      const uint8_t index = s_.stamp_index[k].load();
      const uint16_t age = static_cast<uint16_t>(static_cast<uint16_t>(now) - s_.stamp_lo[k].load());
      const bool intact = static_cast<uint8_t>(s_.stamp_in.load() - e) <= kStamps;
      s_.stamp_out = static_cast<uint8_t>(e + 1u);
      if (intact && index == start) return now - age;
    }
    // 10 bits a character, rounded up.
    return now - (uint32_t{length} + 2u) * 10000u / baud_ - 1u;
  }

  static constexpr uint8_t kStamps = 4;
  // The driver's state in one static (each static is a record of the
  // start-up's clearing), the rings' indices and the framing's bytes
  // together (each a word of RAM on its own).
  struct State {
    IsrCell<uint8_t> tx_ring[kRingBytes];
    IsrCell<uint8_t> rx_ring[kRingBytes];
    UartCounters counters;
    IsrCell<uint16_t> stamp_lo[kStamps];  // '$' arrival times, ms mod 2^16: the ISR fills, the main loop spends
    IsrCell<uint8_t> stamp_index[kStamps];
    IsrCell<uint8_t> tx_head;  // main loop writes
    IsrCell<uint8_t> tx_tail;  // TX interrupt writes
    IsrCell<uint8_t> rx_head;  // RX interrupt writes
    IsrCell<uint8_t> rx_tail;  // main loop writes
    IsrCell<uint8_t> stamp_in;
    uint8_t stamp_out;
    bool dropping;  // the rest of an overlong line is being discarded
  };
  static State s_;
  static uint16_t baud_;  // 4800 or 38400 (validate); before init, 4800
};

template <class Bus, class Clock>
typename Uart1<Bus, Clock>::State Uart1<Bus, Clock>::s_;
template <class Bus, class Clock>
uint16_t Uart1<Bus, Clock>::baud_ = 4800;

}  // namespace dspic
