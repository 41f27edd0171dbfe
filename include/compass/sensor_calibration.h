// The two sensor signals' calibration: c = G (raw - offset), G lower
// triangular (sensor 1 is the reference axis; sensor 2's gain and skew are
// corrected against it), in Q16. After calibration the level field's
// horizontal magnitude is kCalibratedField.
#pragma once

#include <stdint.h>

namespace compass {

struct SensorCalibration {
  int16_t offset1;
  int16_t offset2;
  int32_t g11_q16;
  int32_t g21_q16;
  int32_t g22_q16;
  uint16_t field;  // horizontal field in calibrated counts; 0: never calibrated
  // Where a host's 4-byte alignment would pad: the saved copy's layout, and
  // so a save's count of words, is the same on the part, the AVR and the host.
  uint16_t spare = 0;
};

constexpr int32_t kCalibratedField = 8192;
constexpr int32_t kGainOne = int32_t{1} << 16;
constexpr SensorCalibration make_uncalibrated() { return SensorCalibration{0, 0, kGainOne, 0, kGainOne, 0}; }
// Defined once (calibration.cpp), so that flash holds one copy, not one a file.
extern const SensorCalibration kUncalibrated;

// Plausibility gates, after ArduPilot's CompassCalibrator: what a real
// KMZ51 module on a ship can give. The module's signals span +/-2^15, so
// an offset beyond half of that leaves too little of the range for the
// field; a gain of 1/4 maps a 32768-count radius to the calibrated 8192,
// a gain of 128 a 64-count one; the axes' gains within a factor of 4 of
// each other (soft iron and gain mismatch), and a skew term under half the
// gain (about 26 deg of non-orthogonality). Within these bounds every
// product of apply_calibration and the compensation fits its integer.
constexpr int32_t kMaxOffset = 16384;
constexpr int32_t kMinGainQ16 = kGainOne / 4;
constexpr int32_t kMaxGainQ16 = kGainOne * 128;

constexpr int32_t abs32(int32_t v) { return v < 0 ? -v : v; }

// True for the uncalibrated identity and for a calibration the gates pass.
constexpr bool sensor_calibration_plausible(const SensorCalibration& c) {
  if (c.field == 0) {
    return c.offset1 == 0 && c.offset2 == 0 && c.g11_q16 == kGainOne && c.g21_q16 == 0 && c.g22_q16 == kGainOne;
  }
  // By the smaller and the larger gain: both within range and within 4x
  // of each other, the skew term under half of either (compared without
  // its magnitude, which INT32_MIN has not). lo >= kMinGainQ16 > 0 is
  // tested first, so hi >= lo > 0 there and the shifts are the divisions.
  const int32_t lo = c.g11_q16 < c.g22_q16 ? c.g11_q16 : c.g22_q16;
  const int32_t hi = c.g11_q16 < c.g22_q16 ? c.g22_q16 : c.g11_q16;
  return c.field == kCalibratedField && abs32(c.offset1) <= kMaxOffset && abs32(c.offset2) <= kMaxOffset &&
         lo >= kMinGainQ16 && hi <= kMaxGainQ16 && (hi >> 2) <= lo && c.g21_q16 <= (lo >> 1) && c.g21_q16 >= -(lo >> 1);
}

struct Vec2 {
  int32_t x;
  int32_t y;
};

// Calibrated counts. For a plausible calibration |raw - offset| < 2^16 and
// G < 2^23, so each product stays under 2^39.
Vec2 apply_calibration(const SensorCalibration& cal, int16_t s1, int16_t s2);
// The same for the mean of n > 0 raw signals given as their sums (|sum| <
// 2^23): the mean rounded to a count, then calibrated.
Vec2 apply_calibration_to_mean(const SensorCalibration& cal, int32_t sum1, int32_t sum2, int32_t n);

}  // namespace compass
