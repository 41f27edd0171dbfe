// The KMZ51 front end as a CMPS03-compatible I2C slave: port Frontend.
//
// Register map (multi-byte values high byte first):
//   0     software revision
//   2-3   bearing, 0..3599 tenths of a degree
//   4-5   sensor 1 difference signal, int16, along the bow axis
//   6-7   sensor 2 difference signal, int16, along the starboard axis
#pragma once

#include <stdint.h>

#include "compass/port/frontend.h"
#include "compiler.h"

namespace dspic {

namespace cmps03 {
constexpr uint8_t kAddress = 0x60;  // 7-bit
constexpr uint8_t kRegRevision = 0;
constexpr uint8_t kRegBearing = 2;
constexpr uint8_t kRegSensor1 = 4;
constexpr uint8_t kRegSensor2 = 6;
constexpr uint8_t kReadLength = 6;  // registers 2..7
}  // namespace cmps03

template <class I2c>
struct Cmps03 {
  // Registers 2..7 in one transaction: bearing, sensor 1, sensor 2. Out of
  // line, so that the transaction's frame is not under the control cycle's
  // deepest path (the chain's), into which its one caller would fold it.
  DSPIC_NOINLINE static compass::port::I2cError read(compass::port::FrontendReading& out) {
    uint8_t b[cmps03::kReadLength];
    const compass::port::I2cError e =
        I2c::read_registers(cmps03::kAddress, cmps03::kRegBearing, b, cmps03::kReadLength);
    if (e != compass::port::I2cError::kNone) return e;
    out.bearing_tenths = word(b[0], b[1]);
    out.sensor1 = static_cast<int16_t>(word(b[2], b[3]));
    out.sensor2 = static_cast<int16_t>(word(b[4], b[5]));
    return compass::port::I2cError::kNone;
  }

 private:
  static uint16_t word(uint8_t high, uint8_t low) {
    return static_cast<uint16_t>((static_cast<uint16_t>(high) << 8) | low);
  }
};

}  // namespace dspic
