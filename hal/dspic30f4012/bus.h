// The register abstraction. Drivers are templates over a Bus, a static
// class that the platform binds:
//
//   static uint16_t read(uint16_t address);
//   static void write(uint16_t address, uint16_t value);
//   template <uint16_t Address, uint8_t Bit> static void set_bit();    // BSET
//   template <uint16_t Address, uint8_t Bit> static void clear_bit();  // BCLR
//   static void clear_watchdog();                             // CLRWDT
//   static uint16_t table_read(uint16_t page, uint16_t offset);   // TBLRDL
//   static void table_write(uint16_t page, uint16_t offset, uint16_t value);  // TBLWTL
//   static void nvm_unlock_and_write();  // NVMKEY 0x55, 0xAA, then WR = 1
//   static void software_reset();        // RESET
//
// target_bus.h binds it to the part's data space through volatile pointers;
// the host binds it to register-level peripheral models. The driver source
// is the same on both.
//
// Every single-bit change goes through set_bit/clear_bit with the register
// and bit as constants, which the target binds to one BSET or BCLR: a
// flag an ISR or a peripheral raises between a read and a write of IFS0 or
// IEC0 can then not be lost. Drivers name bits as typed flags (sfr.h):
// set<Bus>(flag::T1IE).
#pragma once

#include <stdint.h>

#include "compiler.h"
#include "sfr.h"

namespace dspic {

// What one iteration of a polling loop costs on the target: a register
// read, a test, a branch and a counter decrement, about 8 instruction
// cycles. Wait budgets are sized with it, and the host model charges it
// for each register access, so a budget means the same time on both.
constexpr uint16_t kPollCycles = 8;

// Polls that make up `us` microseconds of waiting. wait_level_ms and
// delay_polls count them in 16 bits (inline, a 32-bit count is a longer
// loop at each use): each such count is asserted to fit where it is made.
constexpr uint32_t polls_for_us(uint32_t us, uint32_t fcy) {
  return (fcy / 1000000u * us + kPollCycles - 1u) / kPollCycles;
}

template <class Bus, uint16_t A, uint8_t B>
inline void set(Flag<A, B>) {
  Bus::template set_bit<A, B>();
}
template <class Bus, uint16_t A, uint8_t B>
inline void clear(Flag<A, B>) {
  Bus::template clear_bit<A, B>();
}
template <class Bus, uint16_t A, uint8_t B>
inline bool is_set(Flag<A, B>) {
  return (Bus::read(A) & Flag<A, B>::bits) != 0;
}
// Polls a register until (its value & bits) != 0 is `level`, at most
// `polls` times: true once it is. Out of line, one loop for every wait of
// the I2C master's transaction (a read a poll, as is_set reads).
template <class Bus>
DSPIC_NOINLINE bool wait_bits(uint16_t address, uint16_t bits, bool level, uint32_t polls) {
  for (uint32_t i = 0; i < polls; ++i) {
    if (((Bus::read(address) & bits) != 0) == level) return true;
  }
  return false;
}
template <class Bus, uint16_t A, uint8_t B>
inline bool wait_clear(Flag<A, B>, uint32_t polls) {
  return wait_bits<Bus>(A, Flag<A, B>::bits, false, polls);
}
template <class Bus, uint16_t A, uint8_t B>
inline bool wait_set(Flag<A, B>, uint32_t polls) {
  return wait_bits<Bus>(A, Flag<A, B>::bits, true, polls);
}
// Waits until `flag` reads `level`, timed by Clock's 1 ms tick rather than
// by the loop's speed: false once more than `over_ms` whole ticks have
// passed since the wait began (over_ms to over_ms + 1 ms). `poll_cap`
// ends it should the tick have stopped.
template <class Bus, class Clock, uint16_t A, uint8_t B>
inline bool wait_level_ms(Flag<A, B>, bool level, uint16_t over_ms, uint16_t poll_cap) {
  const uint16_t start = Clock::now_ms_low();
  for (uint16_t i = 0; i < poll_cap; ++i) {
    if (is_set<Bus>(Flag<A, B>{}) == level) return true;
    if (static_cast<uint16_t>(Clock::now_ms_low() - start) > over_ms) break;
  }
  return false;
}

// Replaces a field of `width` bits at `position`.
template <class Bus>
inline void write_field(uint16_t address, uint8_t position, uint8_t width,
                        uint16_t value) {
  const uint16_t m = static_cast<uint16_t>(((1u << width) - 1u) << position);
  const uint16_t old = Bus::read(address);
  Bus::write(address, static_cast<uint16_t>((old & ~m) | ((value << position) & m)));
}

// A busy delay made of register reads, so that the host model sees time
// pass as the target would.
template <class Bus>
inline void delay_polls(uint16_t polls) {
  for (uint16_t i = 0; i < polls; ++i) (void)Bus::read(sfr::PORTF);
}

}  // namespace dspic
