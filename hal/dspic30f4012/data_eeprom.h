// The 1 KB data EEPROM: 512 words at program address 0x7FFC00. hal Storage.
//
// A word is erased, then written (DS70046, data EEPROM): load NVMADRU:
// NVMADR, set NVMCON to the operation, unlock and start with the NVMKEY
// sequence, and wait for WR to clear. The part takes about 2 ms per
// operation (DS70135: TDEW); each wait is bounded by the tick at 4 ms (4 to
// 5 ms: the tick counts whole milliseconds), whatever the loop's speed, so
// a save costs the main loop at most 10 ms per word and never hangs it. A
// poll count far beyond that stands behind it should the tick stop (the
// watchdog then restarts the part: board.h).
#pragma once

#include <stdint.h>

#include "bus.h"
#include "clock_config.h"
#include "compiler.h"
#include "tick.h"

namespace dspic {

template <class Bus, class Clock = Tick<Bus>>
class DataEeprom {
 public:
  static constexpr uint16_t kWords = kEepromWords;
  static constexpr uint32_t kOperationBudgetMs = 4;
  // The backstop: eight times the budget at the nominal poll's speed.
  static_assert(8u * polls_for_us(1000u * kOperationBudgetMs, kFcy) <= 0xFFFFu, "a wait's polls in 16 bits");
  static constexpr uint16_t kOperationPollCap = static_cast<uint16_t>(8u * polls_for_us(1000u * kOperationBudgetMs, kFcy));

  // Out of line: the settings' store reads at eight places.
  DSPIC_NOINLINE static uint16_t read(uint16_t word_index) {
    return Bus::table_read(kEepromPage, offset(word_index));
  }

  // Erases and writes one word, then reads it back. False when the index
  // is out of range, an operation did not finish in its budget, the part
  // flagged WRERR, or the word did not read back.
  static bool write(uint16_t word_index, uint16_t value) {
    if (word_index >= kWords) return false;
    if (!operate(word_index, kNvmEraseWord)) return false;
    Bus::table_write(kEepromPage, offset(word_index), value);
    if (!operate(word_index, kNvmWriteWord)) return false;
    return read(word_index) == value;
  }

 private:
  static uint16_t offset(uint16_t word_index) {
    return static_cast<uint16_t>(kEepromOffset + 2u * word_index);
  }

  static bool operate(uint16_t word_index, uint16_t nvmcon) {
    Bus::write(sfr::NVMADRU, kEepromPage);
    Bus::write(sfr::NVMADR, offset(word_index));
    Bus::write(sfr::NVMCON, nvmcon);
    Bus::nvm_unlock_and_write();
    const bool done = wait_level_ms<Bus, Clock>(flag::WR, false, kOperationBudgetMs, kOperationPollCap);
    const bool error = is_set<Bus>(flag::WRERR);
    clear<Bus>(flag::WREN);
    return done && !error;
  }
};

}  // namespace dspic
