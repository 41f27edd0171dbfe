// The dsPIC30F4012 board for the firmware loop (compass/port/board.h), over
// a Bus. With TargetBus it is the flashed board; with the host's register
// model it is the board compass-replay and the driver tests run.
#pragma once

#include <stdint.h>

#include "adc_sampler.h"
#include "bus.h"
#include "clock_config.h"
#include "cmps03.h"
#include "compass/port/board.h"
#include "data_eeprom.h"
#include "i2c_master.h"
#include "tick.h"
#include "uart1.h"

namespace dspic {

// RCON's reset flags as the port's cause. Where several are set the first
// of POR, BOR, WDT, TRAP, IOPUW, SWR, MCLR is reported: a power-on sets
// both POR and BOR, and MCLR is pulled low during every power-up.
constexpr compass::port::ResetCause reset_cause(uint16_t rcon) {
  using compass::port::ResetCause;
  return (rcon & mask(bit::POR))      ? ResetCause::kPowerOn
         : (rcon & mask(bit::BOR))    ? ResetCause::kBrownOut
         : (rcon & mask(bit::WDTO))   ? ResetCause::kWatchdog
         : (rcon & mask(bit::TRAPR))  ? ResetCause::kTrap
         : (rcon & mask(bit::IOPUWR)) ? ResetCause::kIllegalOpcode
         : (rcon & mask(bit::SWR))    ? ResetCause::kSoftware
                                      : ResetCause::kMclr;
}

template <class Bus>
struct Board {
  using Clock = Tick<Bus>;
  using I2c = I2cMaster<Bus, Clock>;
  using Frontend = Cmps03<I2c>;
  using Pendulum = AdcSampler<Bus>;
  using Serial = Uart1<Bus, Clock>;
  using Storage = DataEeprom<Bus>;

  // Power-up: read and clear why the part reset, then bring up each
  // peripheral. Interrupt priorities: tick 6, UART 5, ADC 4; I2C and NVM
  // are polled. The part nests interrupts by priority unless told not to
  // (INTCON1.NSTDIS): the handlers are a few microseconds long, so one at a
  // time loses no tick or character (the priorities still order those
  // pending together), and the stack then holds the main loop's deepest
  // path and one handler, not three nested (tools/bench/dspic_stack_estimate.py).
  static compass::port::ResetCause init(uint32_t baud) {
    const uint16_t rcon = Bus::read(sfr::RCON);
    Bus::write(sfr::RCON, 0);  // so the next reset's cause is its own
    Bus::write(sfr::IEC0, 0);
    Bus::write(sfr::IFS0, 0);
    set<Bus>(flag::NSTDIS);
    Clock::init();
    I2c::init();
    Pendulum::init();
    Serial::init(baud);
    return reset_cause(rcon);
  }

  // The RESET instruction: RCON.SWR then says why.
  static void reset() { Bus::software_reset(); }

  // The part's one start-up, which main.cpp and the host's model both run:
  // the board at IEC 61162-1's speed, the saved settings (or the defaults,
  // with the calibration alarm) booted with the reset's cause, then the
  // line reopened at the speed they ask for.
  template <class Firmware>
  static compass::port::ResetCause start(Firmware& firmware) {
    const compass::port::ResetCause cause = init(kBaudIec61162_1);
    firmware.boot(cause);
    if (firmware.settings().baud != kBaudIec61162_1) Serial::init(firmware.settings().baud);
    return cause;
  }

  // One pass of the main loop; only here is the watchdog serviced, and only
  // in a pass that ran a control cycle. So a loop that stops passing resets
  // the part, and so does one that spins without cycles: a stopped tick
  // (Timer1's interrupt off, its flag stuck) freezes the clock, and 512 ms
  // after the last cycle (FWDT) the part restarts, reporting WDT.
  template <class Firmware>
  static void loop_once(Firmware& firmware) {
    const uint16_t cycles = firmware.counters().cycles;
    firmware.poll();
    if (firmware.counters().cycles != cycles) Bus::clear_watchdog();
  }
};

}  // namespace dspic
