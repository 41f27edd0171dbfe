// The 10-bit ADC in scan mode, converting on Timer3's period: each
// conversion takes the next channel of ADCSSL (or CH0SA), writes the next
// ADCBUFn, and after SMPI + 1 of them raises ADIF.
#pragma once

#include <cstdint>
#include <functional>

#include "interrupts.h"
#include "registers.h"
#include "scheduler.h"

namespace host {

class Adc : public Peripheral {
 public:
  Adc(RegisterFile& regs, Scheduler& clock, InterruptController& irq);
  void reset();
  std::function<uint16_t(uint8_t channel, uint64_t cycle)> analog;  // 0..1023
  // False: Timer3's trigger starts no conversion then (a recording's
  // missing reading); the block in progress waits, whole, for the next.
  std::function<bool(uint64_t cycle)> converts;
  void convert();  // one conversion, if the ADC is on and Timer3-triggered

  uint16_t peek(uint16_t address) const override { return regs_.at(address); }
  void write(uint16_t address, uint16_t value) override;

 private:
  RegisterFile& regs_;
  Scheduler& clock_;
  InterruptController& irq_;
  uint8_t index_ = 0;
  uint8_t scan_pos_ = 0;
};

}  // namespace host
