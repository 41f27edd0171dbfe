// The AVR proxy board: an ATmega328P at 16 MHz under simavr standing in for
// the dsPIC30F4012, to show the portable core and the firmware loop run
// bare metal with a 16-bit int and 2 KB of RAM, built by an old GCC.
//
// Its peripherals reproduce, from a stream in flash, what the dsPIC port
// delivers on the host's register model, at the same instants:
// - Clock: Timer0, 1 ms exactly (16 MHz / 64 / 250).
// - Frontend: the stream row in force at the firmware's time.
// - Pendulum: Timer1 at 3200 Hz stands in for the dsPIC ADC trigger; each
//   interrupt is one conversion, AN0 and AN1 in turn, of the row in force
//   at that instant. 16 conversions make a block, the first block is
//   discarded, two blocks make a reading (dsPIC adc_sampler.h).
// - Serial: USART0 at 4800 baud (UBRR 207, as U1BRG), a 128-byte ring
//   drained by the UDRE interrupt; simavr's runner captures the bytes. The
//   receive side plays the stream's script of lines from flash.
#pragma once

#include <stdint.h>

#include "compass/port/board.h"

namespace proxy {

struct Clock {
  static uint32_t now_ms();
};

struct Frontend {
  static compass::port::I2cError read(compass::port::FrontendReading& out);
};

struct Pendulum {
  static bool take(compass::port::PendulumReading& out);
};

struct Serial {
  static bool write(const char* data, uint8_t length);
  static uint8_t tx_pending();
  static uint8_t tx_free();
  static bool rx_waiting();
  static bool idle();  // ring empty and the last stop bit sent
  // The lines of the stream's receive script (stream_table.h), each once
  // it is complete, as the dsPIC's ring would hand it over; dated when
  // complete (no ship sentence in a script, so no fix is dated by it).
  static uint8_t read_line(char* buffer, uint8_t capacity, uint32_t& start_ms);
};

// Cycle counting for the budgets: Timer1 runs at 5000 cycles a period.
struct CycleCounter {
  static uint32_t now();
};

// The data EEPROM in RAM: a calibration swing keeps its sector records
// there, as the part does. Nothing survives a power-up, so every power-up
// is a first one. Kept complemented, so that zeroed RAM reads erased.
struct Storage {
  static constexpr uint16_t kWords = 512;
  static uint16_t read(uint16_t i) { return i < kWords ? static_cast<uint16_t>(~cells_[i]) : 0xFFFF; }
  static bool write(uint16_t i, uint16_t v) {
    if (i >= kWords) return false;
    cells_[i] = static_cast<uint16_t>(~v);
    return true;
  }
  static uint16_t cells_[kWords];
};

struct Board {
  using Clock = proxy::Clock;
  using Storage = proxy::Storage;
  using Frontend = proxy::Frontend;
  using Pendulum = proxy::Pendulum;
  using Serial = proxy::Serial;

  static void init();
  static void reset() {}  // the proxy plays its stream once
};

// A byte on the report channel (GPIOR0), which the runner captures apart
// from the UART.
void report_byte(uint8_t b);

}  // namespace proxy
