#include "compass/corrections.h"

#include "compass/angle.h"
#include "compass/fixed_point.h"

namespace compass {

int16_t deviation_tenths(const int16_t card[kDeviationPoints], int32_t sensor_cdeg) {
  // [0, 36000): in 16 bits, whose division is the part's own instruction.
  const uint16_t h = static_cast<uint16_t>(wrap_cdeg(sensor_cdeg));
  const uint8_t i = static_cast<uint8_t>(h / 1000u);  // point below, every 10 deg
  const uint8_t j = static_cast<uint8_t>(i + 1u < kDeviationPoints ? i + 1u : 0u);
  const int32_t frac = static_cast<uint16_t>(h % 1000u);  // 0..999 cdeg past point i
  const int32_t a = card[i], b = card[j];
  return static_cast<int16_t>(a + div_round((b - a) * frac, 1000));
}

}  // namespace compass
