// The host binding of the dsPIC register abstraction (hal/dspic30f4012/
// bus.h): every access goes to the register-level peripheral models of
// mcu_model.h. Declarations only, so that the port's drivers compile
// against it under the firmware's own flags (C++14, freestanding).
#pragma once

#include <stdint.h>

namespace host {

struct ModelBus {
  static uint16_t read(uint16_t address);
  static void write(uint16_t address, uint16_t value);
  // BSET/BCLR: one access, which the model carries out as one.
  template <uint16_t Address, uint8_t Bit>
  static void set_bit() { set_bits(Address, static_cast<uint16_t>(1u << Bit)); }
  template <uint16_t Address, uint8_t Bit>
  static void clear_bit() { clear_bits(Address, static_cast<uint16_t>(1u << Bit)); }
  static void set_bits(uint16_t address, uint16_t mask);
  static void clear_bits(uint16_t address, uint16_t mask);
  static void clear_watchdog();
  static uint16_t table_read(uint16_t page, uint16_t offset);
  static void table_write(uint16_t page, uint16_t offset, uint16_t value);
  static void nvm_unlock_and_write();
  static void software_reset();
  static uint16_t persistent(uint8_t i);
  static void set_persistent(uint8_t i, uint16_t value);
};

// The model calls `handler` when IFS0 and IEC0 both have bit `source` set,
// as the part vectors to an ISR.
using IsrHandler = void (*)();
void model_attach_isr(uint8_t source, IsrHandler handler);

}  // namespace host
