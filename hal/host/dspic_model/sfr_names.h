// The names every peripheral model uses for the part's registers and bits
// (the port's own sfr.h), and a bit test on a register value.
#pragma once

#include <cstdint>

#include "sfr.h"

namespace host {

namespace sfr = dspic::sfr;
namespace bit = dspic::bit;
using dspic::mask;

inline bool has(uint16_t v, uint8_t position) { return (v & mask(position)) != 0; }

}  // namespace host
