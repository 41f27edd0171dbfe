// Heading from the two raw sensor signals, calibrated and compensated for
// tilt (issue: "heading from the raw sensor vector").
//
// Frames: body x bow, y starboard, z down; pitch theta bow up positive, roll
// phi starboard down positive. The level frame is the body frame turned
// back through roll, then pitch:
//   h = Ry(theta) Rx(phi) b
//   X_h =  cos(theta) bx + sin(theta) sin(phi) by + sin(theta) cos(phi) bz
//   Y_h =                cos(phi) by             - sin(phi) bz
//   Z_h = -sin(theta) bx + cos(theta) sin(phi) by + cos(theta) cos(phi) bz
// and in the level frame the field is (H cos psi, -H sin psi, Z), so
//   psi = atan2(-Y_h, X_h), clockwise from magnetic north.
// A 2-axis compass does not measure bz. As Cho and Park (Electronics
// Letters 39(22), 2003) do, take the level-frame vertical component as known,
// Z = H tan(dip), and solve the third line for bz:
//   bz = (Z + sin(theta) bx - cos(theta) sin(phi) by) / (cos(theta) cos(phi)).
#pragma once

#include <stdint.h>

#include "compass/fixed_point.h"
#include "compass/sensor_calibration.h"

namespace compass {

// The dip the compensation assumes, and its valid range: beyond 80 deg the
// horizontal field is under a sixth of the total and tan(dip) amplifies
// every tilt error more than sixfold.
constexpr int16_t kDefaultDipCdeg = 5300;
constexpr int16_t kMaxDipCdeg = 8000;
// Tilts the compensation accepts; the pendulum's mechanical range.
constexpr int32_t kMaxTiltCdeg = 4500;

// Z = H tan(dip), in calibrated counts, for a horizontal field H.
int32_t vertical_field(int32_t horizontal_field, int32_t dip_cdeg);

// |(x, y)| rounded down: the root of x^2 + y^2 in 64 bits. Out of line:
// the chain and the heading each take one.
COMPASS_NOINLINE int32_t field_magnitude(int32_t x, int32_t y);

// The tilt-compensated heading, in millidegrees [0, 360000). When
// `horizontal` is given, it receives the level-frame horizontal field's
// strength, for the magnetic disturbance alarm.
int32_t compensated_heading_mdeg(const Vec2& b, int32_t pitch_cdeg, int32_t roll_cdeg,
                                 int32_t vertical, int32_t* horizontal = nullptr);

}  // namespace compass
