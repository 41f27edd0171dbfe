// The data EEPROM as an array, for tests and host tools that run the core
// without a board: the `Storage` a calibration session keeps its sector
// records in (swing_sector.h). It counts its writes and can refuse them.
#pragma once

#include <stdint.h>

#include <algorithm>

namespace testsupport {

struct RamStorage {
  static constexpr uint16_t kWords = 512;
  static inline uint16_t cells[kWords];
  static inline uint32_t writes = 0;
  static inline bool refuse_writes = false;

  static void erase() {
    std::fill(cells, cells + kWords, uint16_t{0xFFFF});
    writes = 0;
    refuse_writes = false;
  }
  static uint16_t read(uint16_t i) { return i < kWords ? cells[i] : uint16_t{0xFFFF}; }
  static bool write(uint16_t i, uint16_t v) {
    if (refuse_writes || i >= kWords) return false;
    cells[i] = v;
    ++writes;
    return true;
  }
};

}  // namespace testsupport
