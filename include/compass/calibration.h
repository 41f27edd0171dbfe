// Calibration of the two sensor signals from a level 360-degree swing.
//
// The technician starts it, turns the ship (or the unit) through a full
// circle level, and finishes it. Each sample adds to running sums only, so
// the swing may be minutes long in a few hundred bytes of RAM. Finishing
// fits one of two models, a bounded step per main-loop pass so that no
// control cycle waits, and grades it; a poor swing is refused and the
// settings keep what they had.
//
// - Park & Lee section 2.4 (kPaperMinMax): zero offset from the extremes of
//   each axis, equation (2a); the sensitivity ratio, equation (3); the
//   non-orthogonality beta, equations (4a)-(4c).
// - A least-squares ellipse (kEllipseFit, conic_fit.h) through the 18
//   sector means, not two extremes, for hard iron (offset) and soft iron /
//   gain mismatch / skew (a lower triangular matrix).
// With GNSS fixes during the swing, a deviation fit follows (deviation_fit.h).
//
// Every division and product of the fits is bounded, and a result must
// pass the plausibility gates (sensor_calibration.h): a swing of garbage is
// refused with a verdict, never a trap.
#pragma once

#include <stdint.h>

#include "compass/conic_fit.h"
#include "compass/deviation_fit.h"
#include "compass/sensor_calibration.h"

namespace compass {

enum class CalibrationMethod : uint8_t { kPaperMinMax = 0, kEllipseFit = 1 };

enum class CalibrationVerdict : uint8_t {
  kOk = 0,
  kNotStarted,
  kTooFewSamples,
  kPoorCoverage,   // the swing did not cover the circle
  kNotAnEllipse,   // the samples do not lie on an ellipse round the centre
  kPoorFit,        // the model leaves too much misfit
  kImplausible,    // the fit's offsets, gains or skew are beyond a real module's
};
// The word a reply carries: OK, NOTSTARTED, FEWSAMPLES, COVERAGE,
// NOTELLIPSE, POORFIT, IMPLAUSIBLE.
const char* verdict_name(CalibrationVerdict v);

struct CalibrationQuality {
  uint16_t samples;
  uint8_t sectors_covered;     // of 18 twenty-degree sectors of the module's bearing
  bool residual_known;         // a model was fitted and measured
  uint16_t residual_permille;  // RMS radial misfit of the sector means, per mille
};

struct CalibrationResult {
  CalibrationVerdict verdict;
  bool deviation_fitted;     // GNSS fixes arrived: `deviation` holds their outcome
  CalibrationQuality quality;
  SensorCalibration fitted;  // what the fit gave, refused or not, for inspection
  DeviationResult deviation;
  // kOk: the one found; else kUncalibrated.
  SensorCalibration calibration() const {
    return verdict == CalibrationVerdict::kOk ? fitted : kUncalibrated;
  }
};

class CalibrationSession {
 public:
  static constexpr uint8_t kSectors = 18;  // 20 degrees each
  static constexpr uint16_t kMaxSamples = 2048;  // a swing's samples past this are ignored
  static constexpr uint16_t kMinSamples = 72;
  static constexpr uint8_t kMinSectors = 17;            // 340 degrees of the turn
  static constexpr uint16_t kMaxResidualPermille = 10;  // 1 % of the radius
  static constexpr uint8_t kSectorSamples = 255;        // a sector's sums hold this many

  void start();
  void abort() { state_ = State::kIdle; }
  bool active() const { return state_ == State::kCollecting; }
  bool finishing() const { return state_ == State::kFinishing; }
  uint16_t samples() const { return n_; }
  // The sectors with samples: while collecting only (a finish's deviation
  // fit takes their memory; begin_finish keeps the count in the result).
  uint8_t sectors_covered() const;
  // The same as it will be once a sample at this bearing is added (a
  // sample taken and not yet added counts).
  uint8_t sectors_covered_with(uint16_t bearing_tenths) const;

  // One level sample: the two signals and the module's own bearing, which
  // only sorts the sample into its sector. Past kMaxSamples, samples are
  // ignored, and past kSectorSamples in a sector, its. The caller chooses
  // the rate (a few per second suffice).
  void add(int16_t s1, int16_t s2, uint16_t bearing_tenths);
  // A GNSS fix during the swing (deviation_fit.h), whose sector's record
  // is in the board's `Storage` (static read(word) and write(word, value)).
  template <class Storage>
  void add_fix(Storage, int16_t s1, int16_t s2, uint16_t bearing_tenths, int32_t vn_cm_s, int32_t ve_cm_s) {
    if (state_ != State::kCollecting || n_ == 0) return;  // the samples come first
    const int8_t k = deviation_.sector_for_fix(bearing_tenths);
    if (k < 0) return;
    if (k & DeviationSwing::kLoad) deviation_.load<Storage>(static_cast<uint8_t>(k & ~DeviationSwing::kLoad));
    deviation_.add_fix(s1, s2, vn_cm_s, ve_cm_s);
  }
  // A fix's record waits to be written; one word of it written (true).
  bool write_waiting() const { return deviation_.write_waiting(); }
  template <class Storage>
  bool write_back(Storage s) {
    return deviation_.write_back(s);
  }

  // The finish in steps: begin_finish, then step() until it returns true
  // (each step bounded, a few thousand operations), then result().
  void begin_finish(CalibrationMethod method, int16_t variation_tenths);
  template <class Storage>
  bool step(Storage) {
    const int8_t k = state_ == State::kFinishing && stage_ == Stage::kDeviation ? deviation_.record_to_load() : -1;
    if (k == -2) return false;  // the record in use is not written yet
    if (k >= 0) deviation_.load<Storage>(static_cast<uint8_t>(k));
    return step();
  }
  // What the next step costs, in units of about 10 000 AVR cycles (measured
  // on the proxy, tools/bench): the firmware runs steps between two control
  // cycles while their sum fits its budget, and always at least one.
  uint8_t next_step_weight() const;
  const CalibrationResult& result() const { return result_; }
  // All steps at once, the writes between them, for tests and tools.
  template <class Storage>
  CalibrationResult finish(Storage s, CalibrationMethod method, int16_t variation_tenths = 0) {
    begin_finish(method, variation_tenths);
    for (uint16_t guard = 0; guard < 1000 && !step(s); ++guard) {
      while (write_back(s)) {
      }
    }
    return result_;
  }

 private:
  enum class State : uint8_t { kIdle, kCollecting, kFinishing };
  enum class Stage : uint8_t { kCheck, kMeans, kGram, kSolve, kConic, kResidual, kDeviation };
  bool step();  // with the record a deviation step reads loaded
  void frame(conic::Frame& f) const;
  void to_mean(uint8_t k);
  bool takes(uint16_t bearing_tenths, int16_t& turn) const;
  bool paper_conic();
  void done(CalibrationVerdict v);
  bool deviation_step(bool first);  // the deviation fit begun (first), or a step of it

  State state_ = State::kIdle;
  uint16_t n_ = 0;
  // The paper's extremes, in raw counts, and sensor 2 where sensor 1 peaks.
  struct Extremes {
    int16_t min1, max1, min2, max2;
    int32_t s2_sum_at_max1, s2_sum_at_min1;
    uint16_t ties_at_max1, ties_at_min1;
  };
  // What the swing and its fit need until the deviation fit, and what the
  // deviation fit needs after, share one memory.
  union Shared {
    struct Level {
      // Per sector, each signal's sum: 24 bits, the high 16 here and the low
      // 8 in `low` (255 samples of 16 bits fit). From the finish on, in
      // their place, the sector means in the fit's frame (conic_fit.h, Q13),
      // conic::kNoMean where a sector has none.
      int16_t high[2][kSectors];
      Extremes e;
      union {
        struct {
          uint8_t low[2][kSectors];
          uint8_t n[kSectors];
          // The module's last bearing (tenths; kNoBearing before the first)
          // and the turn from the first, held once it reaches a full turn.
          uint16_t bearing;
          int16_t turn;
        } collect;
        conic::Gram gram;  // the fit's system, once the means are taken
      } u;
    } level;
    DeviationSwing::Finish deviation;
  } shared_{};
  // The finish.
  CalibrationMethod method_ = CalibrationMethod::kPaperMinMax;
  Stage stage_ = Stage::kCheck;
  uint8_t index_ = 0;
  int16_t variation_tenths_ = 0;
  DeviationSwing deviation_;
  CalibrationResult result_{};
};

}  // namespace compass
