// Port: what the firmware loop needs from a board. A board is a struct of
// static classes, one per peripheral, passed to compass::Firmware as a
// template parameter:
//
//   struct Board {
//     using Clock = ...;     // port/clock.h
//     using Frontend = ...;  // port/frontend.h
//     using Pendulum = ...;  // port/pendulum.h
//     using Serial = ...;    // port/serial.h
//     using Storage = ...;   // below
//     static void reset();   // a software reset; need not return
//   };
//
// Storage is the data EEPROM in 16-bit words:
//   static constexpr uint16_t kWords;
//   static uint16_t read(uint16_t word_index);
//   static bool write(uint16_t word_index, uint16_t value);
// where write erases and programs one word within a bounded time and
// returns false when the part did not finish in it.
//
// Static classes cost no RAM for pointers or vtables and let the compiler
// inline each driver into the loop. check_board<Board>() turns a missing or
// wrongly typed member into a compile error that names it.
#pragma once

#include <stdint.h>

#include "compass/port/clock.h"
#include "compass/port/detect.h"
#include "compass/port/frontend.h"
#include "compass/port/pendulum.h"
#include "compass/port/serial.h"

namespace compass {
namespace port {

// Why the part last reset, as the board reads it (dsPIC: RCON and a
// trap's record; board.h says which wins when several are flagged).
enum class ResetCause : uint8_t {
  kPowerOn = 0,
  kBrownOut,
  kIllegalOpcode,  // or an uninitialised W register used as a pointer
  kSoftware,
  kMclr,
  // Those announced in a TXT at start-up, last: the watchdog's; a trap
  // whose handler named it before the watchdog reset the part, and kTrap
  // for any other (a trap conflict).
  kWatchdog,
  kTrap,
  kTrapOscillator,
  kTrapAddress,
  kTrapStack,
  kTrapMath,
};
constexpr bool is_trap(ResetCause c) { return c >= ResetCause::kTrap; }
constexpr bool announced(ResetCause c) { return c >= ResetCause::kWatchdog; }

namespace detect {
using detect::declval;
COMPASS_DETECT(ClockNow, T::now_ms(), uint32_t);
COMPASS_DETECT(FrontendRead, T::read(declval<FrontendReading&>()), I2cError);
COMPASS_DETECT(PendulumTake, T::take(declval<PendulumReading&>()), bool);
COMPASS_DETECT(SerialWrite, T::write(declval<const char*>(), declval<uint8_t>()), bool);
COMPASS_DETECT(SerialReadLine,
               T::read_line(declval<char*>(), declval<uint8_t>(), declval<uint32_t&>()), uint8_t);
COMPASS_DETECT(SerialIdle, T::idle(), bool);
COMPASS_DETECT(SerialTxFree, T::tx_free(), uint8_t);
COMPASS_DETECT(SerialRxWaiting, T::rx_waiting(), bool);
COMPASS_DETECT(StorageWords, T::kWords, const uint16_t);
COMPASS_DETECT(StorageRead, T::read(declval<uint16_t>()), uint16_t);
COMPASS_DETECT(StorageWrite, T::write(declval<uint16_t>(), declval<uint16_t>()), bool);
COMPASS_DETECT(BoardReset, T::reset(), void);
}  // namespace detect

template <class Board>
constexpr bool check_board() {
  using namespace detect;
  static_assert(ClockNow<typename Board::Clock>::value,
                "Board::Clock must provide static uint32_t now_ms()");
  static_assert(FrontendRead<typename Board::Frontend>::value,
                "Board::Frontend must provide static I2cError read(FrontendReading&)");
  static_assert(PendulumTake<typename Board::Pendulum>::value,
                "Board::Pendulum must provide static bool take(PendulumReading&)");
  static_assert(SerialWrite<typename Board::Serial>::value,
                "Board::Serial must provide static bool write(const char*, uint8_t)");
  static_assert(SerialReadLine<typename Board::Serial>::value,
                "Board::Serial must provide static uint8_t read_line(char*, uint8_t, uint32_t&)");
  static_assert(SerialIdle<typename Board::Serial>::value,
                "Board::Serial must provide static bool idle()");
  static_assert(SerialTxFree<typename Board::Serial>::value,
                "Board::Serial must provide static uint8_t tx_free()");
  static_assert(SerialRxWaiting<typename Board::Serial>::value,
                "Board::Serial must provide static bool rx_waiting()");
  static_assert(StorageWords<typename Board::Storage>::value,
                "Board::Storage must provide static constexpr uint16_t kWords");
  static_assert(StorageRead<typename Board::Storage>::value,
                "Board::Storage must provide static uint16_t read(uint16_t)");
  static_assert(StorageWrite<typename Board::Storage>::value,
                "Board::Storage must provide static bool write(uint16_t, uint16_t)");
  static_assert(BoardReset<Board>::value, "Board must provide static void reset()");
  return true;
}

}  // namespace port
}  // namespace compass
