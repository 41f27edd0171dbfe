// The target binding of the register abstraction: data-space addresses as
// volatile pointers. This is the only place in the port where volatile
// register access appears. The instructions C++ cannot express (CLRWDT,
// TBLRDL, TBLWTL, the timed NVM unlock and RESET) are in cpu_ops.s.
#pragma once

#include <stdint.h>

#include "compiler.h"

extern "C" {
void dspic_clrwdt(void);
uint16_t dspic_tblrdl(uint16_t page, uint16_t offset);
void dspic_tblwtl(uint16_t page, uint16_t offset, uint16_t value);
void dspic_nvm_unlock_and_write(void);
void dspic_reset(void);
// Two words in .pbss (cpu_ops.s), which the start-up code does not clear.
extern volatile uint16_t dspic_persistent[2];
}

namespace dspic {

struct TargetBus {
  static volatile uint16_t& at(uint16_t address) {
    return *reinterpret_cast<volatile uint16_t*>(static_cast<uintptr_t>(address));
  }
#if !DSPIC_COMPILER
  static uint16_t& raw(uint16_t address) {  // the host's compile check only
    return *reinterpret_cast<uint16_t*>(static_cast<uintptr_t>(address));
  }
#endif
  static uint16_t read(uint16_t address) { return at(address); }
  static void write(uint16_t address, uint16_t value) { at(address) = value; }
  // One BSET or BCLR with the file register and the bit as immediates
  // ("bset 132, #3"; %c prints a constant without punctuation), so no
  // interrupt can fall between a read and a write of the register. SFRs
  // lie in near data space, which BSET addresses directly.
  template <uint16_t Address, uint8_t Bit>
  static void set_bit() {
    static_assert(Address < 0x2000 && Bit < 16, "a near SFR and a bit of it");
#if DSPIC_COMPILER
    __asm__ volatile("bset %c0, #%c1" : : "i"(Address), "i"(Bit) : "memory");
#else
    __atomic_fetch_or(&raw(Address), static_cast<uint16_t>(1u << Bit), __ATOMIC_SEQ_CST);
#endif
  }
  template <uint16_t Address, uint8_t Bit>
  static void clear_bit() {
    static_assert(Address < 0x2000 && Bit < 16, "a near SFR and a bit of it");
#if DSPIC_COMPILER
    __asm__ volatile("bclr %c0, #%c1" : : "i"(Address), "i"(Bit) : "memory");
#else
    __atomic_fetch_and(&raw(Address), static_cast<uint16_t>(~(1u << Bit)), __ATOMIC_SEQ_CST);
#endif
  }
  static void clear_watchdog() { dspic_clrwdt(); }
  static uint16_t table_read(uint16_t page, uint16_t offset) {
    return dspic_tblrdl(page, offset);
  }
  static void table_write(uint16_t page, uint16_t offset, uint16_t value) {
    dspic_tblwtl(page, offset, value);
  }
  static void nvm_unlock_and_write() { dspic_nvm_unlock_and_write(); }
  static void software_reset() { dspic_reset(); }
  // RAM that survives a reset other than power-on (board.h's trap record).
  static uint16_t persistent(uint8_t i) { return dspic_persistent[i & 1u]; }
  static void set_persistent(uint8_t i, uint16_t value) { dspic_persistent[i & 1u] = value; }
};

}  // namespace dspic
