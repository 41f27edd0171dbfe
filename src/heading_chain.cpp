#include "compass/heading_chain.h"

#include "compass/angle.h"
#include "compass/trig.h"
#include "compass/vector_heading.h"

namespace compass {
namespace {

// True when the last good sample is too old for the filters' memory to be
// kept; records now as the time of the newest good sample.
bool gap_too_long(uint32_t& last_ms, uint32_t now_ms) {
  const bool gap = now_ms - last_ms > HeadingChain::kReseedAfterMs;
  last_ms = now_ms;
  return gap;
}

}  // namespace

// The speed in m/s Q24: floor(cm 2^24 / 100) = 167772 cm + floor(16 cm /
// 100), 2^24 being 167772 x 100 + 16: in 32 bits for the 40.01 m/s past
// which the compensation holds the speed anyway.
int32_t HeadingChain::speed_q24(uint16_t speed_cm_s) {
  const uint16_t cm = speed_cm_s < 4001 ? speed_cm_s : uint16_t{4001};
  return int32_t{167772} * cm + static_cast<uint16_t>(cm * 16u) / 100u;
}

int32_t paper_corrected_cdeg(int32_t bearing_cdeg, int32_t pitch_cdeg) {
  return wrap_cdeg(bearing_cdeg - pitch_cdeg);
}

void HeadingChain::configure(const Settings& settings) {
  settings_ = &settings;
  const bool vector = settings.mode == HeadingMode::kVector;
  const uint8_t pot_shift = vector ? settings.vector_pot_filter_shift : settings.pot_filter_shift;
  bearing_filter_.set_shift(settings.heading_filter_shift);
  tracker_.set_shift(settings.vector_heading_shift);
  pot_x_filter_.set_shift(pot_shift);
  pot_y_filter_.set_shift(pot_shift);
  vertical_field_ = vertical_field(settings.sensor.field, settings.dip_cdeg);
  const SinCos a = sin_cos_q30(int32_t{settings.align_tenths} * 100);
  align_cos_q30_ = a.cos_q30;
  align_sin_q30_ = a.sin_q30;
  sea_.configure(settings);
}

void HeadingChain::restart(const Settings& settings) {
  tracker_.clear();
  bearing_filter_.clear();
  pot_x_filter_.clear();
  pot_y_filter_.clear();
  last_frontend_ms_ = last_pendulum_ms_ = 0;
  out_ = ChainOutput{};
  configure(settings);
  sea_.reset();
}

void HeadingChain::step_vector(const ChainInput& in, bool have_bearing) {
  step_compensated(in, have_bearing);
  // The estimate of the heading's dynamic error: its second counted here,
  // its figure in a background pass (accuracy_second; docs/accuracy.md).
  sea_.accuracy_cycle(out_.heading_valid, out_.accuracy_tenths);
}

void HeadingChain::step_compensated(const ChainInput& in, bool have_bearing) {
  out_.heading_valid = have_bearing && out_.tilt_valid && tilt_in_range();
  if (!out_.heading_valid) return;
  // At sea: the field and the tilt in the pendulum's matched frame, the
  // accelerations' tilt removed (sea_compensation.h). The steps before and
  // after are out of line, so that their frames are not on the stack under
  // the compensation's (the firmware's deepest path).
  sea::SeaCompensation::Output sea;
  aligned_field(in, sea.field);
  sea.tilt.axis[sea::kPitch] = sea::rad_from_cdeg(out_.pitch_cdeg);
  sea.tilt.axis[sea::kRoll] = sea::rad_from_cdeg(out_.roll_cdeg);
  sea_.step(speed_q24(in.speed_cm_s), sea);
  out_.pitch_cdeg = sea::cdeg_from_rad(sea.tilt.axis[sea::kPitch]);
  out_.roll_cdeg = sea::cdeg_from_rad(sea.tilt.axis[sea::kRoll]);
  // The compensation can carry a reading near the limit past it: the same
  // limit holds for the tilt the heading is computed with.
  out_.heading_valid = tilt_in_range();
  if (!out_.heading_valid) return;
  heading_from(sea);
}

bool HeadingChain::tilt_in_range() const {
  return out_.pitch_cdeg <= kMaxTiltCdeg && out_.pitch_cdeg >= -kMaxTiltCdeg && out_.roll_cdeg <= kMaxTiltCdeg &&
         out_.roll_cdeg >= -kMaxTiltCdeg;
}

void HeadingChain::aligned_field(const ChainInput& in, Vec2& out) const {
  // ALIGN turns the calibrated sensor vector, before the tilt is applied:
  // the rotation a level swing leaves (soft iron, skew, mounting) lies
  // between the sensor's axes and the ship's, in which the pendulum reads.
  // psi = atan2(-y, x), so psi + A is (x cos A + y sin A, y cos A - x sin A).
  const Vec2 c = apply_calibration(settings_->sensor, in.sensor1, in.sensor2);
  out.x = static_cast<int32_t>(round_shift64(mul_wide(c.x, align_cos_q30_) + mul_wide(c.y, align_sin_q30_), 30));
  out.y = static_cast<int32_t>(round_shift64(mul_wide(c.y, align_cos_q30_) - mul_wide(c.x, align_sin_q30_), 30));
}

void HeadingChain::heading_from(const sea::SeaCompensation::Output& sea) {
  int32_t vertical = vertical_field_;
  if (settings_->sensor.field == 0) {
    // Never calibrated: take the measured magnitude as the horizontal
    // field, which is right only when level. The calibration alarm says so.
    vertical = vertical_field(field_magnitude(sea.field.x, sea.field.y), settings_->dip_cdeg);
  }
  int32_t horizontal;  // written by the heading
  const int32_t mdeg =
      compensated_heading_mdeg(sea.field, out_.pitch_cdeg, out_.roll_cdeg, vertical, &horizontal);
  // In 64 bits, held to 1000 times the calibrated field: a sensor word of
  // garbage can give a field far past 2^31 / 1000.
  if (settings_->sensor.field == 0) {
    out_.field_permille = 1000;
  } else {
    out_.field_permille = clamp32(mul_div(horizontal, 1000, settings_->sensor.field), 0, 1000000);
  }
  out_.unfiltered_cdeg = wrap_cdeg(div_round(mdeg, 10));
  sea_.update_turn(out_.unfiltered_cdeg, sea);
  tracker_.update(out_.unfiltered_cdeg);
  out_.rate_valid = tracker_.seeded();
  out_.rate_scaled = tracker_.rate_scaled();
  // The matched frame is late by the pendulum's delay: predict the heading
  // forward by it (the tracker's rate, 2^-12 cdeg a cycle, times 2^-8 cycles).
  out_.heading_cdeg = wrap_cdeg(tracker_.heading_cdeg() +
                                mul_shift<20>(tracker_.rate_scaled(), sea_.delay_cycles_q8()));
}

void HeadingChain::accuracy_second(uint16_t speed_cm_s) {
  sea_.accuracy_second(speed_q24(speed_cm_s), out_.heading_cdeg, out_.accuracy_tenths);
}

const ChainOutput& HeadingChain::step(const ChainInput& in) {
  const bool bearing_in_range = in.bearing_tenths < kTenthsPerTurn;
  const bool have_bearing = in.frontend_ok && bearing_in_range;
  if (have_bearing) {
    if (gap_too_long(last_frontend_ms_, in.t_ms)) {
      bearing_filter_.clear();
      tracker_.clear();
      sea_.reset();
    }
    bearing_filter_.update(static_cast<int32_t>(in.bearing_tenths) * 10);
  }
  if (in.pendulum_ok) {
    if (gap_too_long(last_pendulum_ms_, in.t_ms)) {
      pot_x_filter_.clear();
      pot_y_filter_.clear();
    }
    pot_x_filter_.update(in.pot_x_q4);
    pot_y_filter_.update(in.pot_y_q4);
  }

  // Only this cycle's samples make an output valid: a failed read gives a
  // null field, never the last good value.
  out_.tilt_valid = in.pendulum_ok;
  out_.pot_x_q4 = pot_x_filter_.value();
  out_.pot_y_q4 = pot_y_filter_.value();
  out_.pitch_cdeg = pot_tilt_cdeg(out_.pot_x_q4, settings_->pitch);
  out_.roll_cdeg = pot_tilt_cdeg(out_.pot_y_q4, settings_->roll);

  out_.rate_valid = false;
  if (settings_->mode == HeadingMode::kVector) {
    step_vector(in, have_bearing);
    return out_;
  }
  // Paper and raw: the bearing, corrected for pitch in paper mode, turned by ALIGN.
  out_.accuracy_tenths = 0;  // vector mode's only
  int32_t heading = bearing_filter_.value();
  out_.heading_valid = have_bearing;
  if (settings_->mode == HeadingMode::kPaper) {
    out_.heading_valid = have_bearing && out_.tilt_valid;
    heading = paper_corrected_cdeg(heading, out_.pitch_cdeg);
  }
  out_.heading_cdeg = wrap_cdeg(heading + int32_t{settings_->align_tenths} * 10);
  return out_;
}

}  // namespace compass
