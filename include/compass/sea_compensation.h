// Heading at sea with the real pendulum (issue: MSC.116(73) 4.3.2.3).
//
// The pendulum hangs along g - a, and follows that direction through its
// own second-order response H(s) = wn^2 / (s^2 + 2 zeta wn s + wn^2). So it
// reads, besides the tilt, a turn's centripetal acceleration, the lever
// arm's w' x r + w x (w x r), and all of it late. Each cycle:
//
// 1. Matched frame. Rather than invert H (differentiating a pot quantised to
//    a count), the field is passed through the same H, so that field and
//    pendulum are equally old; and through half a sample more, for the
//    10 ms age of the oversampled pot. The heading found in this frame is
//    predicted forward by the frame's delay, 2 zeta / wn + 10 ms.
//
// 2. The tilt that the accelerations add, removed. The pendulum's reading
//    p is the direction of g - a for the attitude (theta, phi):
//       roll_f  - phi   = atan2(-a_y cos phi + a_z sin phi,
//                               g cos theta - a_y sin phi - a_z cos phi)
//       pitch_f - theta = atan2((g sin theta + a_x) cos theta - D sin theta,
//                               (g sin theta + a_x) sin theta + D cos theta)
//    with D = |(g_y - a_y, g_z - a_z)| (exact: the direction of g - a turned
//    into the frame of the attitude), and a in the body frame:
//       a = w' x r + w x (w x r) + (0, v r_turn cos phi, -v r_turn sin phi)
//    r the sensor's arm, v r_turn the turn's centripetal acceleration in the
//    level frame, and the body rates from the Euler rates:
//       p = phi' - psi' sin th            q = th' cos phi + psi' sin phi cos th
//       r = -th' sin phi + psi' cos phi cos th
//    The tilt is then the fixed point of  tilt = p - Delta(tilt). Delta
//    depends on the tilt chiefly through the arm's h phi'' = -h w0^2 phi,
//    a slope k = h w0^2 / g, so one Newton step a cycle, from the reading
//    less the last cycle's correction, solves it:
//       tilt = guess + (p - Delta(guess) - guess) / (1 + k)
//    w0 is held to |k| <= 0.7, away from the pole at k = -1 (a sensor below
//    the roll axis) and from a correction larger than the tilt.
//
// 3. The motion Delta needs, from the tilt itself. Ship roll is a lightly
//    damped resonance, so narrow-band: per axis, phi'' = -w0^2 (phi - mean),
//    with w0^2 = <phi'^2> / <(phi - mean)^2> tracked from the signal (and
//    slewed no faster than an e-fold in 20 s, so a transient cannot throw
//    it to its limit), and
//    phi' the derivative of a second-order low-pass L at wd, advanced by
//    L's phase at w0 and divided by its gain there:
//       phi'(t) = y' (1 - w0^2 / wd^2) - y 2 zd w0^2 / wd
//    (y, y' L's output and derivative; exact for a sinusoid at w0).
//
// 4. The turn rate psi', for the centripetal term, from a heading whose
//    tilt leaves out the turn's terms (so the rate does not feed back on
//    itself through them): the final heading less the linearised effect of
//    the turn's tilt, tan(dip) (cos psi dphi - sin psi dtheta), tracked by
//    an alpha-beta tracker (shift 4).
//
// What is not compensated, and why (README): heave along the vertical,
// which rescales the arm's effect by g / (g + a_heave) and which nothing
// on board measures; changes of turn rate faster than the rate tracker;
// and seas far from narrow-band, where phi'' = -w0^2 phi holds only on
// average.
//
// Units: angles in radians, rates in rad/s, accelerations in rad/s^2 and
// m/s^2, lengths in metres, all in Q24 int32 (|x| < 128), but the arm in Q22. Products are
// taken in 64 bits and shifted back.
#pragma once

#include <stdint.h>

#include "compass/heading_tracker.h"
#include "compass/sensor_calibration.h"
#include "compass/settings.h"

namespace compass {
namespace sea {

constexpr uint8_t kQ = 24;
constexpr int32_t kOne = int32_t{1} << kQ;
constexpr int32_t kG = 164528285;  // 9.80665 m/s^2 in Q24

// Q24 radians from centidegrees, and back.
int32_t rad_from_cdeg(int32_t cdeg);
int32_t cdeg_from_rad(int32_t rad);

// The body-frame acceleration of the sensor and the tilt it adds to the
// pendulum's reading, for an attitude, its Euler rates and accelerations,
// the turn's rate and speed, and the arm. Exposed for the tests, which hold
// it against the rigid-body physics of the stream generator. Arrays with
// named indices, so that the two axes are one loop and the body rates' table
// reads its operands by index.
enum MotionWord : uint8_t {
  kTheta, kPhi,        // attitude
  kDTheta, kDPhi,      // Euler rates
  kDdTheta, kDdPhi,    // Euler accelerations
  kDPsi,               // turn rate
  kSpeed,              // m/s through the water
  kMotionWords
};
struct Motion {
  int32_t w[kMotionWords];
};
enum Axis : uint8_t { kPitch, kRoll };
struct Tilt {
  int32_t axis[2];  // kPitch, kRoll
};
// The tilt the accelerations add: to pitch, to roll with the turn's
// centripetal term, and to roll without it (for the turn's rate tracker).
constexpr uint8_t kRollNoTurn = 2;
struct Correction {
  int32_t w[3];  // kPitch, kRoll, kRollNoTurn
};
struct Arm {
  int32_t xyz[3];  // body frame, Q22 metres: z down, so a height above the roll axis is negative
};
// sin and cos of theta and phi in Q24, computed once a cycle, by series
// (the tilt is under 1 rad; the CORDIC of trig.h costs the AVR ten times more).
struct SmallSinCos {
  int32_t sin, cos;
};
SmallSinCos small_sin_cos(int32_t x);
// cos of any heading (cdeg), by the series about the nearest quadrant.
int32_t heading_cos(int32_t cdeg);
enum TrigWord : uint8_t { kSt, kCt, kSp, kCp, kTrigWords };
struct Trig {
  int32_t w[kTrigWords];  // sin and cos of theta, then of phi
};
void trig_of(int32_t theta, int32_t phi, Trig& t);
Correction acceleration_tilt(const Motion& m, const Trig& t, const Arm& r);
// Its two halves: the arm's acceleration in the body frame (w' x r +
// w x (w x r)), and the tilt that an acceleration adds, each into the
// caller's struct.
struct Vec3 {
  int32_t xyz[3];
};
void arm_acceleration(const Motion& m, const Trig& t, const Arm& r, Vec3& a);
void tilt_of_acceleration(const Motion& m, const Trig& t, const Vec3& a, Correction& c);

// The second-order low-pass that is the pendulum's model, as a biquad
// (bilinear, prewarped to wn), run on the field's two components with one
// response.
class PendulumModel {
 public:
  // Q28; b1 = 2 b0 and b2 = b0 for a low-pass. b0 = 0: the identity (FN 0,
  // a tilt sensor without lag); a real low-pass has b0 > 0.
  struct Response {
    int32_t b0, a1, a2;
  };
  // Into the caller's (no copy of it); by value for the tests.
  static void design(uint16_t fn_chz, uint16_t zeta_pct, uint16_t period_ms, Response& r);
  static Response design(uint16_t fn_chz, uint16_t zeta_pct, uint16_t period_ms) {
    Response r;
    design(fn_chz, zeta_pct, period_ms, r);
    return r;
  }
  COMPASS_NOINLINE void reset(const Vec2& x);
  // x through the model, in place; by value for the tests.
  COMPASS_NOINLINE void filter(Vec2& x, const Response& r);
  Vec2 step(Vec2 x, const Response& r) {
    filter(x, r);
    return x;
  }

 private:
  struct Channel {
    int32_t x1, x2;  // the last inputs
    int32_t y1, y2;  // the last outputs, with 8 more fraction bits
  };
  COMPASS_NOINLINE static void seed(Channel& c, int32_t x);
  static int32_t step(Channel& c, int32_t x, const Response& r);

  Channel x_{}, y_{};
};

// One axis of narrow-band motion: its mean, its frequency and the low-pass
// whose derivative gives its rate.
class NarrowBand {
 public:
  static constexpr uint8_t kW0Every = 16;  // cycles between updates of w0
  // What both axes share, from the settings: w0 at most sqrt(w0_max_sq);
  // h_over_g the arm's height over g, for the Newton step's slope; L's
  // substep from the control period.
  struct Shape {
    int32_t w0_max_sq;  // Q24 (rad/s)^2
    int32_t h_over_g;   // Q24 s^2
    int32_t h;          // Q24 s
  };
  static void shape(int32_t w0_max_sq, int32_t h_over_g, uint16_t period_ms, Shape& s);
  static Shape shape(int32_t w0_max_sq, int32_t h_over_g, uint16_t period_ms) {  // for the tests
    Shape s;
    shape(w0_max_sq, h_over_g, period_ms, s);
    return s;
  }
  // phase staggers the axes' w0 updates.
  COMPASS_NOINLINE void reset(int32_t x, const Shape& shape, uint8_t phase);
  // The rate and acceleration at tilt x, from the state after the last update.
  int32_t rate() const;
  COMPASS_NOINLINE int32_t acceleration(int32_t x) const;
  void update(int32_t x, const Shape& shape);
  int32_t w0_sq() const { return w0_sq_; }
  int32_t mean() const { return mean_[1]; }
  int32_t newton_gain() const { return newton_gain_; }  // 1 / (1 + w0^2 h / g), Q24
  // The accuracy estimate's averages (docs/accuracy.md): <u^2>, u = y'' +
  // w0^2 y the narrow-band model's miss, Q28 (rad/s^2)^2, over 1024 cycles;
  // <y^2> over the first stage (the same 20 s), Q30 rad^2.
  int32_t miss_sq() const { return miss_sq_; }
  int32_t dev_sq_first() const { return dev_sq_[0]; }
  // One cycle of the tilt = p - Delta(tilt) (header) on this axis. Delta's
  // slope in the tilt is, to first order, the arm's k = h w0^2 / g (the
  // narrow-band acceleration -w0^2 (tilt - mean) at the height h), so one
  // Newton step from the guess, the reading less the last cycle's
  // correction, solves it: guess + (p - Delta(guess) - guess) / (1 + k).
  // predict: the guess, its rate and acceleration into w[kTheta],
  // w[kDTheta], w[kDdTheta] (w offset by the axis); newton: the step for a
  // Delta; finish: the step, the correction kept for the next cycle, and
  // the update with the tilt found.
  void predict(int32_t reading, int32_t* w) const;
  COMPASS_NOINLINE int32_t newton(int32_t reading, int32_t correction) const;
  int32_t finish(int32_t reading, int32_t correction, const Shape& shape);

 private:
  void set_w0_sq(int32_t w0_sq, const Shape& shape);

  int32_t w0_sq_ = 0;          // Q24 (rad/s)^2
  int32_t newton_gain_ = 0;    // Q24 (reset)
  uint8_t countdown_ = 0;
  uint8_t age_ = 0;            // the averages' shift, growing to kMeanShift after a reset
  uint16_t age_cycles_ = 0;
  int32_t mean_[2] = {};    // Q24, two stages
  int32_t dev_sq_[2] = {};  // Q30, two stages
  int32_t der_sq_[2] = {};  // Q30, two stages
  int32_t y_ = 0, v_ = 0;              // L's output (about the mean) and derivative, Q24
  int32_t miss_sq_ = 0;                // <u^2>, Q28 (accuracy estimate)
  int32_t correction_ = 0;             // the last cycle's p - tilt
};

class SeaCompensation {
 public:
  void configure(const Settings& s);
  COMPASS_NOINLINE void reset();  // out of line: the chain calls it too

  struct Output {
    Vec2 field;       // the field in the matched frame, for the compensation
    Tilt tilt;        // the tilt in the matched frame
    int32_t roll_no_turn;  // its roll, the turn's terms left out (they leave the pitch as it is)
  };
  // One cycle, in the caller's struct: io.field the calibrated field now
  // and io.tilt the pendulum's reading (Q24) in, the Output out; the speed
  // (m/s Q24, 0: none known). In place, not passed or returned by value: no
  // copies of them on the stack of the firmware's deepest path, nor the
  // code that makes them.
  void step(int32_t speed, Output& io);
  // The same from separate inputs (the tests').
  void step(Vec2 field, Tilt pendulum, int32_t speed, Output& out) {
    out.field = field;
    out.tilt = pendulum;
    step(speed, out);
  }
  // After the heading was computed: the heading without the turn's terms
  // feeds the turn's rate tracker. heading in cdeg.
  void update_turn(int32_t heading_cdeg, const Output& out);
  // Cycles to predict the matched frame's heading forward, 2^-8 cycle.
  int32_t delay_cycles_q8() const { return made_.delay_q8; }
  int32_t turn_rate() const { return turn_rate_; }  // rad/s, Q24
  bool active() const { return active_; }

  // The estimate of the heading's dynamic error (docs/accuracy.md, issue
  // 35), once a second from the averages: the fast part's figure in tenths
  // of a degree (0: no estimate, before the first second or with no
  // heading; the largest error's figure is the same, k_max = 1), and the caution's state
  // (raised after kHoldS seconds over 0.5 deg, cleared after kClearS under
  // 0.45 deg). accuracy_cycle runs each vector cycle after the heading,
  // with whether there is one: it counts the second and nulls the figure
  // without a heading. The second's figure and caution are then
  // accuracy_second's, with the speed in use (m/s Q24) and the heading
  // (cdeg), in a background pass (firmware.h), not in the control cycle:
  // its fifteen products and two roots would be the cycle's worst. The
  // figure is kept by the caller (the chain's output, in a byte its
  // padding had): `tenths` is left as it is between two seconds.
  static constexpr uint8_t kAccuracyHoldS = 5, kAccuracyClearS = 10;
  COMPASS_NOINLINE void accuracy_cycle(bool heading_valid, uint8_t& tenths);
  bool accuracy_due() const { return accuracy_.due; }
  COMPASS_NOINLINE void accuracy_second(int32_t speed, int32_t heading_cdeg, uint8_t& tenths);
  bool accuracy_caution() const { return accuracy_.raised; }

 private:
  // The square of the fast figure, 4 x (tenths of a degree)^2, from the
  // averages now, the speed (m/s Q24) and the heading (cdeg).
  int32_t accuracy_square4(int32_t speed, int32_t heading_cdeg) const;

  bool active_ = false;  // vector mode with a pendulum model or an arm
  bool seeded_ = false;
  // What the settings make of which the estimate is made: a change of it
  // starts the estimate again (configure). Words only, no padding, so that
  // it compares as words.
  struct Made {
    PendulumModel::Response model;
    NarrowBand::Shape shape;
    Arm arm;
    int32_t delay_q8;  // the matched frame's delay, 2^-8 cycle
  } made_{};
  PendulumModel model_;
  NarrowBand axis_[2];  // kPitch, kRoll
  int32_t tan_dip_ = 0;  // Q24
  uint16_t period_ms_ = 0;
  Vec2 previous_field_{};
  // The turn's rate tracker, on the heading without the turn's terms.
  HeadingTracker turn_;
  int32_t turn_rate_ = 0;  // rad/s Q24
  struct Accuracy {
    uint8_t countdown;    // cycles to the next second's figure; 0: none since the reset
    int8_t run;           // seconds running over the bound (> 0) or under the clear bound (< 0)
    bool raised : 1;
    bool due : 1;         // a second is up: accuracy_second's turn
  } accuracy_{};
};

}  // namespace sea
}  // namespace compass
