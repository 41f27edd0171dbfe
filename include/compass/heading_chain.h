// The per-cycle signal chain of Park & Lee: filter the module's bearing and
// the pendulum, convert the pot to tilt, correct the bearing for tilt.
// Pure computation on samples; the firmware loop feeds it from the HAL.
#pragma once

#include <stdint.h>

#include "compass/heading_tracker.h"
#include "compass/lowpass.h"
#include "compass/sea_compensation.h"
#include "compass/settings.h"

namespace compass {

struct ChainInput {
  uint32_t t_ms;
  bool frontend_ok;         // the I2C read of the module succeeded
  uint16_t bearing_tenths;  // module bearing, 0..3599
  int16_t sensor1;          // raw difference signals, bow and starboard
  int16_t sensor2;
  bool pendulum_ok;         // a fresh oversampled pot reading is at hand
  uint16_t pot_x_q4;        // pitch pot, sixteenths of a count
  uint16_t pot_y_q4;        // roll pot, sixteenths of a count
  uint16_t speed_cm_s;      // through the water, for a turn's acceleration; 0: not known
};

// The three validity flags together, after the words: no padding between.
struct ChainOutput {
  int32_t heading_cdeg;  // [0, 36000) when valid
  int32_t pitch_cdeg;  // bow up positive; vector mode: compensated (sea_compensation.h)
  int32_t roll_cdeg;   // starboard down positive
  int32_t pot_x_q4;    // filtered readings, for the trace and calibration
  int32_t pot_y_q4;
  int32_t unfiltered_cdeg;  // vector mode: the compensated heading before tracking
  int32_t field_permille;   // vector mode, calibrated: horizontal field / calibrated, x1000
  int32_t rate_scaled;      // vector mode, rate_valid: the tracker's rate of turn in 2^-12 cdeg a cycle (heading_tracker.h)
  bool heading_valid;
  bool tilt_valid;
  bool rate_valid;
  // Vector mode: the accuracy estimate's figure, tenths of a degree, 0 while
  // there is none, kept between its seconds (docs/accuracy.md): in the
  // byte the flags' padding left.
  uint8_t accuracy_tenths;
};

class HeadingChain {
 public:
  // A gap longer than this between good samples means the filter's memory
  // describes a ship that may since have turned: start it afresh.
  static constexpr uint32_t kReseedAfterMs = 200;

  // The chain reads the settings through a pointer, so it keeps no copy
  // of them (RAM is 2 KB): `settings` must outlive the chain, or be
  // replaced by another configure(). A chain built without settings is
  // not started (all zero, as the firmware's state is): configure() first.
  constexpr HeadingChain() = default;
  explicit HeadingChain(const Settings& settings) { configure(settings); }

  void configure(const Settings& settings);
  // As a new chain on these settings, in place (no second chain on the stack).
  void restart(const Settings& settings);
  const ChainOutput& step(const ChainInput& in);
  const ChainOutput& output() const { return out_; }
  // The heading tracker's rate of turn, 2^-12 centidegrees a cycle (0
  // outside vector mode).
  int32_t turn_rate_scaled() const { return tracker_.seeded() ? tracker_.rate_scaled() : 0; }
  // The accuracy estimate (sea_compensation.h), vector mode only: its
  // caution; and its second's figure, when due, from the speed in use
  // (cm/s, 0: none) and the last heading, out of the control cycle.
  bool accuracy_caution() const { return sea_.accuracy_caution(); }
  bool accuracy_due() const { return sea_.accuracy_due(); }
  COMPASS_NOINLINE void accuracy_second(uint16_t speed_cm_s);

 private:
  void step_vector(const ChainInput& in, bool have_bearing);
  // The compensated heading; step_vector then runs the accuracy estimate
  // beside it, not beneath its frame. Out of line: see aligned_field.
  COMPASS_NOINLINE void step_compensated(const ChainInput& in, bool have_bearing);
  COMPASS_NOINLINE static int32_t speed_q24(uint16_t speed_cm_s);
  COMPASS_NOINLINE bool tilt_in_range() const;  // out of line: inline twice, 20 words more
  // The calibrated field turned by ALIGN, into the caller's; the heading
  // from the compensated field and tilt. Out of line: see step_vector.
  COMPASS_NOINLINE void aligned_field(const ChainInput& in, Vec2& out) const;
  COMPASS_NOINLINE void heading_from(const sea::SeaCompensation::Output& sea);

  const Settings* settings_ = nullptr;
  int32_t vertical_field_ = 0;  // Z = H tan(dip), for the calibrated H
  int32_t align_cos_q30_ = 0, align_sin_q30_ = 0;  // ALIGN as a rotation (configure)
  HeadingTracker tracker_;
  sea::SeaCompensation sea_;
  HeadingLowPass bearing_filter_;
  LowPass pot_x_filter_;
  LowPass pot_y_filter_;
  uint32_t last_frontend_ms_ = 0;
  uint32_t last_pendulum_ms_ = 0;
  ChainOutput out_{};
};

// Park & Lee equation (5c): Degree = Deg - d_X, wrapped onto the card.
int32_t paper_corrected_cdeg(int32_t bearing_cdeg, int32_t pitch_cdeg);

}  // namespace compass
