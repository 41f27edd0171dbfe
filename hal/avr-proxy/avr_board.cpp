// The ATmega328P register binding of the proxy board. avr-libc's headers
// are used here and only here.
#include "avr_board.h"

#include <avr/interrupt.h>
#include <avr/io.h>
#include <avr/pgmspace.h>

#include "stream_table.h"

namespace proxy {
namespace {

constexpr uint32_t kCpuHz = 16000000;
constexpr uint16_t kConversionCycles = kCpuHz / 3200;  // 5000
// 16 * 4800 overflows a 16-bit unsigned int: widen first.
constexpr uint16_t kUbrr4800 = static_cast<uint16_t>(kCpuHz / (uint32_t{16} * 4800u) - 1u);
static_assert(kUbrr4800 == 207, "same divider as the dsPIC's U1BRG");

// ---- Clock (Timer0 ISR)
volatile uint32_t ms_count = 0;

// ---- Pendulum (Timer1 ISR)
// Conversion times: the k-th (k from 1) at k * 312.5 us, kept as whole ms
// plus tenths of a microsecond so that no division runs in the ISR.
volatile uint32_t conversions = 0;
uint32_t conv_ms = 0;
uint16_t conv_frac = 0;  // tenths of a microsecond, < 10000
uint8_t in_block = 0;
uint8_t blocks_to_skip = 1;
uint8_t blocks_done = 0;
uint16_t acc_x = 0, acc_y = 0;
volatile uint16_t reading_x = 0, reading_y = 0;
volatile uint8_t reading_seq = 0;
uint8_t taken_seq = 0;

// ---- Serial (USART0 UDRE ISR)
// 128 bytes: the default sentence set queues at most about 115 bytes in
// one cycle (HDG, HDT, THS, ROT and an ALR), and 4800 baud drains 48 every
// 100 ms, as the dsPIC port's ring (uart1.h).
constexpr uint8_t kRingMask = 127;
volatile uint8_t tx_ring[kRingMask + 1];
volatile uint8_t tx_head = 0;  // main writes; wraps at 256, masked on use
volatile uint8_t tx_tail = 0;  // ISR writes

stream::Row row_at_ms(uint32_t ms) {
  const uint32_t index = ms / stream::kStepMs;
  return stream::row(index > 0xFFFFu ? 0xFFFFu : static_cast<uint16_t>(index));
}

}  // namespace

uint16_t Storage::cells_[Storage::kWords];

uint32_t Clock::now_ms() {
  const uint8_t sreg = SREG;
  cli();
  const uint32_t t = ms_count;
  SREG = sreg;
  return t;
}

compass::port::I2cError Frontend::read(compass::port::FrontendReading& out) {
  const stream::Row r = row_at_ms(Clock::now_ms());
  if (r.bearing_tenths == stream::kSilent) return compass::port::I2cError::kAddressNack;
  out.bearing_tenths = r.bearing_tenths;
  out.sensor1 = r.s1;
  out.sensor2 = r.s2;
  return compass::port::I2cError::kNone;
}

bool Pendulum::take(compass::port::PendulumReading& out) {
  const uint8_t sreg = SREG;
  cli();
  const uint8_t seq = reading_seq;
  out.x_sum = reading_x;
  out.y_sum = reading_y;
  SREG = sreg;
  const bool fresh = seq != taken_seq;
  taken_seq = seq;
  return fresh;
}

bool Serial::write(const char* data, uint8_t length) {
  const uint8_t head = tx_head;
  const uint8_t used = static_cast<uint8_t>(head - tx_tail);
  if (length > kRingMask - used) return false;
  for (uint8_t i = 0; i < length; ++i) {
    tx_ring[(head + i) & kRingMask] = static_cast<uint8_t>(data[i]);
  }
  tx_head = static_cast<uint8_t>(head + length);
  UCSR0B |= _BV(UDRIE0);
  return true;
}

namespace {
uint8_t next_line = 0;
uint16_t next_text = 0;  // where the next line begins in kRxText
}  // namespace

bool Serial::rx_waiting() {
  return next_line < stream::kRxLines && Clock::now_ms() >= pgm_read_dword(&stream::kRxReadyMs[next_line]);
}

uint8_t Serial::read_line(char* buffer, uint8_t capacity, uint32_t& start_ms) {
  if (next_line >= stream::kRxLines) return 0;
  const uint32_t ready = pgm_read_dword(&stream::kRxReadyMs[next_line]);
  if (Clock::now_ms() < ready) return 0;
  ++next_line;
  start_ms = ready;
  uint8_t n = 0;
  bool too_long = false;
  for (;;) {
    const char c = static_cast<char>(pgm_read_byte(&stream::kRxText[next_text++]));
    if (c == '\0') break;
    if (n < capacity) {
      buffer[n++] = c;
    } else {
      too_long = true;
    }
  }
  return too_long ? compass::port::kLineTooLong : n;
}

uint8_t Serial::tx_pending() { return static_cast<uint8_t>(tx_head - tx_tail); }

uint8_t Serial::tx_free() { return static_cast<uint8_t>(kRingMask - tx_pending()); }

bool Serial::idle() {
  return tx_pending() == 0 && (UCSR0A & _BV(UDRE0)) && (UCSR0A & _BV(TXC0));
}

uint32_t CycleCounter::now() {
  const uint8_t sreg = SREG;
  cli();
  uint32_t n = conversions;
  uint16_t t = TCNT1;
  // A compare match whose interrupt has not run yet: count its period.
  if (TIFR1 & _BV(OCF1A)) {
    t = TCNT1;
    ++n;
  }
  SREG = sreg;
  return n * kConversionCycles + t;
}

void Board::init() {
  // Timer0: CTC, /64, 250 counts: 1 kHz.
  TCCR0A = _BV(WGM01);
  TCCR0B = _BV(CS01) | _BV(CS00);
  OCR0A = 249;
  TIMSK0 = _BV(OCIE0A);
  // Timer1: CTC, /1, 5000 counts: 3200 Hz.
  TCCR1A = 0;
  TCCR1B = _BV(WGM12) | _BV(CS10);
  OCR1A = kConversionCycles - 1u;
  TIMSK1 = _BV(OCIE1A);
  // USART0: 4800 8N1, transmitter on.
  UBRR0H = static_cast<uint8_t>(kUbrr4800 >> 8);
  UBRR0L = static_cast<uint8_t>(kUbrr4800 & 0xFF);
  UCSR0C = _BV(UCSZ01) | _BV(UCSZ00);
  UCSR0B = _BV(TXEN0);
  sei();
}

void report_byte(uint8_t b) { GPIOR0 = b; }

}  // namespace proxy

ISR(TIMER0_COMPA_vect) { proxy::ms_count = proxy::ms_count + 1; }

ISR(TIMER1_COMPA_vect) {
  using namespace proxy;
  conversions = conversions + 1;
  conv_frac = static_cast<uint16_t>(conv_frac + 3125u);
  while (conv_frac >= 10000u) {
    conv_frac = static_cast<uint16_t>(conv_frac - 10000u);
    ++conv_ms;
  }
  const stream::Row r = row_at_ms(conv_ms);
  // Scan order AN0, AN1, AN0, ...: even conversions of a block are pitch.
  if ((in_block & 1u) == 0) {
    acc_x = static_cast<uint16_t>(acc_x + r.pot_x);
  } else {
    acc_y = static_cast<uint16_t>(acc_y + r.pot_y);
  }
  if (++in_block < 16) return;
  in_block = 0;
  if (blocks_to_skip != 0) {
    --blocks_to_skip;
    acc_x = acc_y = 0;
    return;
  }
  if (++blocks_done < 2) return;
  blocks_done = 0;
  reading_x = acc_x;
  reading_y = acc_y;
  reading_seq = static_cast<uint8_t>(reading_seq + 1u);
  acc_x = acc_y = 0;
}

// The ATmega328P names its one USART's vector USART_UDRE; parts with two
// call the first USART0_UDRE.
#if defined(USART0_UDRE_vect)
#define PROXY_UDRE_VECT USART0_UDRE_vect
#else
#define PROXY_UDRE_VECT USART_UDRE_vect
#endif

ISR(PROXY_UDRE_VECT) {
  using namespace proxy;
  const uint8_t tail = tx_tail;
  if (tail == tx_head) {
    UCSR0B &= static_cast<uint8_t>(~_BV(UDRIE0));
    return;
  }
  UCSR0A |= _BV(TXC0);  // clear "transmit complete" for the byte now sent
  UDR0 = tx_ring[tail & kRingMask];
  tx_tail = static_cast<uint8_t>(tail + 1u);
}
