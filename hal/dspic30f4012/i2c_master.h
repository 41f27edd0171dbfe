// The I2C master, polled, for the KMZ51 front end (DS70046, I2C section).
//
// Every bus event (start, byte, acknowledge, stop) is waited for within a
// budget, so a dead or stretched bus costs at most a few milliseconds of
// one control cycle and never hangs the loop. The CMPS03 stretches SCL
// while it works; the master's clock waits for SCL, so stretching only
// lengthens an event, and the budget allows for it.
//
// SCL held low for good (a slave stretching for ever, a short) is found
// before a transaction starts, by waiting at most kSclWaitMs for it to
// rise, and reported as a stuck bus; while it stays stuck the bus is tried
// again once every kStuckRetryMs, and every other read fails at once, so a
// stuck bus costs one wait a second, not one a control cycle.
#pragma once

#include <stdint.h>

#include "bus.h"
#include "clock_config.h"
#include "compass/port/frontend.h"
#include "compiler.h"
#include "tick.h"

namespace dspic {

template <class Bus, class Clock = Tick<Bus>>
class I2cMaster {
 public:
  // A byte is 9 bit times, 90 us at 100 kHz; the module may stretch it.
  static constexpr uint32_t kEventBudgetUs = 2000;
  static_assert(polls_for_us(kEventBudgetUs, kFcy) <= 0xFFFFu, "a wait's polls in 16 bits");
  static constexpr uint16_t kEventPolls = static_cast<uint16_t>(polls_for_us(kEventBudgetUs, kFcy));
  static constexpr uint8_t kRecoveryClocks = 9;
  static constexpr uint16_t kSclWaitMs = 2;
  static constexpr uint16_t kStuckRetryMs = 1000;

  static void init() {
    state_.recoveries = 0;
    state_.scl_stuck = false;
    Bus::write(sfr::I2CCON, 0);
    Bus::write(sfr::I2CBRG, kI2cBrg);
    // Both pins idle as inputs, with the latches low: recovery drives a pin
    // low by making it an output, and releases it by making it an input.
    set<Bus>(flag::SDA_TRIS);
    set<Bus>(flag::SCL_TRIS);
    clear<Bus>(flag::SDA_LAT);
    clear<Bus>(flag::SCL_LAT);
    Bus::write(sfr::I2CSTAT, 0);
    Bus::write(sfr::I2CCON, mask(bit::I2CEN));
  }

  // Reads `count` registers from `first`: START, address+W, register
  // pointer, repeated START, address+R, the bytes (ACK on all but the last,
  // which gets NACK), STOP. On any failure the bus is stopped or, if SDA is
  // held low, recovered.
  static compass::port::I2cError read_registers(uint8_t address7, uint8_t first,
                                      uint8_t* out, uint8_t count) {
    const uint16_t now = Clock::now_ms_low();
    if (state_.scl_stuck && static_cast<uint16_t>(now - state_.stuck_since_ms) < kStuckRetryMs) {
      return compass::port::I2cError::kBusStuck;
    }
    // SCL high, or rising within kSclWaitMs (1 to 2 ms by the tick).
    state_.scl_stuck = !wait_level_ms<Bus, Clock>(flag::SCL_PIN, true, kSclWaitMs - 1u, kEventPolls);
    if (state_.scl_stuck) {
      state_.stuck_since_ms = now;
      return compass::port::I2cError::kBusStuck;
    }
    compass::port::I2cError e = transaction(address7, first, out, count);
    if (e != compass::port::I2cError::kNone) e = clean_up(e);
    return e;
  }

  // Frees a bus whose SDA a slave holds low (it was cut off in the middle of
  // sending a 0): with the module off, clock SCL by hand until the slave
  // lets go, at most 9 times, then make a STOP. True when SDA is high after.
  static bool recover_bus() {
    clear<Bus>(flag::I2CEN);
    for (uint8_t i = 0; i < kRecoveryClocks && !sda_high(); ++i) {
      drive_low(flag::SCL_TRIS);
      half_bit();
      release(flag::SCL_TRIS);
      half_bit();
    }
    // STOP: SDA rises while SCL is high.
    drive_low(flag::SDA_TRIS);
    half_bit();
    release(flag::SCL_TRIS);
    half_bit();
    release(flag::SDA_TRIS);
    half_bit();
    const bool freed = sda_high();
    Bus::write(sfr::I2CSTAT, 0);
    set<Bus>(flag::I2CEN);
    ++state_.recoveries;
    return freed;
  }

  static uint16_t recoveries() { return state_.recoveries; }

 private:
  static compass::port::I2cError transaction(uint8_t address7, uint8_t first, uint8_t* out,
                                   uint8_t count) {
    compass::port::I2cError e = start(flag::SEN);
    if (e != compass::port::I2cError::kNone) return e;
    e = send(static_cast<uint8_t>(address7 << 1), compass::port::I2cError::kAddressNack);
    if (e != compass::port::I2cError::kNone) return e;
    e = send(first, compass::port::I2cError::kDataNack);
    if (e != compass::port::I2cError::kNone) return e;
    e = start(flag::RSEN);
    if (e != compass::port::I2cError::kNone) return e;
    e = send(static_cast<uint8_t>((address7 << 1) | 1u), compass::port::I2cError::kAddressNack);
    if (e != compass::port::I2cError::kNone) return e;
    for (uint8_t i = 0; i < count; ++i) {
      e = receive(out[i], i + 1u == count);
      if (e != compass::port::I2cError::kNone) return e;
    }
    return stop();
  }

  template <class Which>
  static compass::port::I2cError start(Which which) {
    set<Bus>(which);
    if (!wait_clear<Bus>(which, kEventPolls)) {
      return compass::port::I2cError::kTimeout;
    }
    if (is_set<Bus>(flag::BCL)) return compass::port::I2cError::kBusCollision;
    return compass::port::I2cError::kNone;
  }

  // TRSTAT rises only when the first bit starts, so it is not polled until
  // TBF, set by the write itself, has cleared after the eighth bit; then
  // TRSTAT clears with the acknowledge, and ACKSTAT is the slave's answer.
  static compass::port::I2cError send(uint8_t byte, compass::port::I2cError if_nacked) {
    Bus::write(sfr::I2CTRN, byte);
    if (is_set<Bus>(flag::IWCOL)) return compass::port::I2cError::kBusCollision;
    if (!wait_clear<Bus>(flag::TBF, kEventPolls) ||
        !wait_clear<Bus>(flag::TRSTAT, kEventPolls)) {
      return compass::port::I2cError::kTimeout;
    }
    if (is_set<Bus>(flag::BCL)) return compass::port::I2cError::kBusCollision;
    if (is_set<Bus>(flag::ACKSTAT)) return if_nacked;
    return compass::port::I2cError::kNone;
  }

  static compass::port::I2cError receive(uint8_t& byte, bool last) {
    set<Bus>(flag::RCEN);
    if (!wait_set<Bus>(flag::RBF, kEventPolls)) {
      return compass::port::I2cError::kTimeout;
    }
    byte = static_cast<uint8_t>(Bus::read(sfr::I2CRCV));  // clears RBF
    if (last) {
      set<Bus>(flag::ACKDT);  // NACK ends the read
    } else {
      clear<Bus>(flag::ACKDT);
    }
    set<Bus>(flag::ACKEN);
    if (!wait_clear<Bus>(flag::ACKEN, kEventPolls)) {
      return compass::port::I2cError::kTimeout;
    }
    return compass::port::I2cError::kNone;
  }

  static compass::port::I2cError stop() {
    set<Bus>(flag::PEN);
    if (!wait_clear<Bus>(flag::PEN, kEventPolls)) {
      return compass::port::I2cError::kTimeout;
    }
    return compass::port::I2cError::kNone;
  }

  // After a failure. A refused byte leaves a healthy bus: a STOP frees it.
  // Anything else may have left the module mid-event, so it is reset (which
  // also clears BCL and IWCOL), and a slave still holding SDA low is
  // clocked free.
  static compass::port::I2cError clean_up(compass::port::I2cError e) {
    const bool refused =
        e == compass::port::I2cError::kAddressNack || e == compass::port::I2cError::kDataNack;
    if (refused && stop() == compass::port::I2cError::kNone) return e;
    clear<Bus>(flag::I2CEN);
    Bus::write(sfr::I2CSTAT, 0);
    set<Bus>(flag::I2CEN);
    if (sda_high()) return e;
    return recover_bus() ? e : compass::port::I2cError::kBusStuck;
  }

  static bool sda_high() { return is_set<Bus>(flag::SDA_PIN); }
  template <class Pin>
  static void drive_low(Pin pin) { clear<Bus>(pin); }
  template <class Pin>
  static void release(Pin pin) { set<Bus>(pin); }
  // Out of line: recovery waits a half bit five times.
  static_assert(polls_for_us(5, kFcy) <= 0xFFFFu, "a delay's polls in 16 bits");
  DSPIC_NOINLINE static void half_bit() { delay_polls<Bus>(static_cast<uint16_t>(polls_for_us(5, kFcy))); }

  // One static (a record of the start-up's clearing, not three).
  struct State {
    uint16_t recoveries;
    uint16_t stuck_since_ms;
    bool scl_stuck;
  };
  static State state_;
};

template <class Bus, class Clock>
typename I2cMaster<Bus, Clock>::State I2cMaster<Bus, Clock>::state_;

}  // namespace dspic
