#include "compass/pendulum.h"

#include "compass/fixed_point.h"

namespace compass {

int32_t pot_tilt_cdeg(int32_t reading_q4, const PotAxisCalibration& cal) {
  const int32_t offset =
      reading_q4 - static_cast<int32_t>(cal.level_counts) * kPotScale;
  int32_t gain = cal.gain_counts_per_deg_x10;
  if (gain == 0) return 0;  // refused by validate(); never a division by zero
  // A negative gain turns the sign of the quotient, or as well of the
  // dividend (div_round rounds halves away from zero: symmetric), so the
  // one division stands once.
  int32_t scaled = offset * 1000;
  if (gain < 0) {
    scaled = -scaled;
    gain = -gain;
  }
  return div_round(scaled, gain * kPotScale);
}

}  // namespace compass
