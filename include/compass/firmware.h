// The firmware's main loop, written once against the ports the core owns
// (compass/port/board.h) and instantiated per board. poll() never blocks:
// it runs a control cycle when one is due, and otherwise one bounded piece
// of background work, and returns, so the caller can service the watchdog.
#pragma once

#include <stdint.h>

#include "compass/alarms.h"
#include "compass/angle.h"
#include "compass/calibration.h"
#include "compass/clear_state.h"
#include "compass/commands.h"
#include "compass/heading_chain.h"
#include "compass/nmea.h"
#include "compass/outputs.h"
#include "compass/persistence.h"
#include "compass/port/board.h"
#include "compass/protection.h"
#include "compass/sentences.h"
#include "compass/setting_table.h"
#include "compass/settings.h"
#include "compass/ship_inputs.h"
#include "compass/trig.h"
#include "compass/words.h"

namespace compass {

// Diagnostics in 16 bits (RAM is 2 KB): the two tallies wrap, the two
// fault counts stop at 65535.
struct FirmwareCounters {
  uint16_t cycles;             // mod 65536
  uint16_t frontend_errors;
  uint16_t sentences_queued;   // mod 65536
  uint16_t sentences_dropped;  // the UART queue had no room for all of one
};

// Every state the firmware keeps besides its settings. Each member's
// power-up state is all bytes zero (the default member initializers say so,
// and configure() supplies what depends on the settings), so that the
// firmware object needs no constructor at start-up (it lies in .bss) and a
// restart clears the whole of it at once instead of member by member.
// Hot scalars first: on the dsPIC a field within the first 512 bytes of
// the object is one instruction away (tests/core/firmware_state_test.cpp
// holds the zero invariant).
struct FirmwareState {
  enum class PendingFinish : uint8_t { kNone, kRunning };
  // Every 5 s of a swing: the sectors covered, the module's turn rate over
  // the last 5 s, and what the technician should change.
  struct Progress {
    bool seeded = false;
    uint8_t cycles = 0;
    uint16_t bearing_tenths = 0;  // the module's, when the window began
    uint16_t tilt_max_cdeg = 0;   // the largest |pitch| or |roll| in it
  };

  uint32_t next_cycle_ms_ = 0;
  uint32_t last_cycle_ms_ = 0;
  // The board opens the line at the settings' BAUD at a start (restart);
  // a SET,BAUD waits for the next.
  uint16_t line_baud_ = 0;  // 4800 or 38400 (validate)
  uint16_t raw_countdown_ = 0;  // cycles to the next $PKMZD (SENT,RAW)
  FirmwareCounters counters_{};
  port::FrontendReading last_front_{};
  Progress progress_{};
  port::I2cError last_error_ = port::I2cError::kNone;
  port::ResetCause reset_cause_ = port::ResetCause::kPowerOn;
  PendingFinish pending_finish_ = PendingFinish::kNone;
  uint8_t cycles_to_calibration_sample_ = 0;
  // A swing's level sample is last_front_, taken in the cycle and added
  // to the fit's sums in the next background pass (the sums' 64-bit work
  // stays out of the cycle's time), or before a cycle's reading replaces it.
  bool sample_due_ = false;
  bool finish_stepped_ = false;  // a finish step ran since the last cycle
  bool settings_defaulted_ = false;
  bool reply_waiting_ = false;  // a received line waits for the transmitter's room
  uint8_t reply_wait_cycles_ = 0;  // ... for this many cycles
  bool reboot_pending_ = false;
  uint8_t reboot_slots_ = 0;  // REBOOT's: the slots passed since its answer
  uint8_t save_words_left_ = 0;  // a save's words still allowed before the next cycle
  bool announce_reset_ = false;
  bool started_ = false;
  // GET,ALL's next line (commands.h all_reply) plus one; 0, none: zero,
  // so that the object stays in .bss, with no initial image in flash.
  uint8_t all_next_ = 0;
  Protection protection_;
  Variation variation_;
  ShipSpeed speed_;
  Utc utc_;
  AlarmSet alarms_;
  AlarmMonitor monitor_;
  SaveProgress store_;
  Outputs outputs_;
  HeadingChain chain_;
  CalibrationSession calibration_;
};

// The settings, apart: a restart keeps them while it clears the state.
struct FirmwareSettings {
  Settings settings_{};
};

template <class Board>
class Firmware : private FirmwareSettings, private FirmwareState {
  static_assert(port::check_board<Board>(), "the board provides every port");
  using Storage = typename Board::Storage;
  using Store = SettingsStore<Storage>;

 public:
  // Zero: a firmware that has not started. boot() or restart() starts it.
  constexpr Firmware() = default;
  Firmware(const Firmware&) = delete;
  Firmware& operator=(const Firmware&) = delete;

  // Power-up state with these settings: RAM as a reset leaves it.
  void restart(const Settings& settings, port::ResetCause cause = port::ResetCause::kPowerOn) {
    if (&settings != &settings_) settings_ = settings;
    clear_state(static_cast<FirmwareState&>(*this));
    line_baud_ = static_cast<uint16_t>(settings_.baud);
    reset_cause_ = cause;
    announce_reset_ = port::announced(cause);
    reconfigure();
  }

  void poll() {
    uint32_t now = Board::Clock::now_ms();
    if (!started_) {
      // The schedule on the clock's grid, whatever the start-up took (on
      // the part several ms): the pendulum's readings, which start with
      // the clock, then stay 5 ms from the cycles (adc_sampler.h). The
      // first cycle is dated by its slot, not by the start-up's length
      // (on the part 3 to 5 ms: an alarm it raises was dated by it). Its
      // slot is due, and the next is ahead of it: no stall.
      started_ = true;
      now -= now % settings_.control_period_ms;
      next_cycle_ms_ = now;
    }
    if (!port::time_reached(now, next_cycle_ms_)) {
      background(now);
      return;
    }
    // REBOOT resets on a slot of the grid, kRebootQuietMs of slots after its
    // answer, the line idle: at the same instant of the world however long
    // the part's cycles take. (Were it when the line fell idle, 3 ms later
    // on the part than in the host's model, whose instructions take no
    // time, the clock's new grid would follow, and every pendulum sum.)
    // A line still busy twice as long is not waited for.
    if (reboot_pending_ && reboot_due()) {
      Board::reset();
      return;
    }
    next_cycle_ms_ += settings_.control_period_ms;
    // After a stall longer than a period, resume the schedule from now
    // rather than running the missed cycles back to back.
    if (port::time_reached(now, next_cycle_ms_)) next_cycle_ms_ = now + settings_.control_period_ms;
    run_cycle(now);
  }

  const ChainOutput& output() const { return chain_.output(); }
  const Outputs& outputs() const { return outputs_; }
  const AlarmSet& alarms() const { return alarms_; }
  const Settings& settings() const { return settings_; }
  port::ResetCause reset_cause() const { return reset_cause_; }

  // Power-up: the newest valid settings from storage. When neither copy is
  // valid the defaults stay, and the calibration alarm says so.
  bool boot(port::ResetCause cause = port::ResetCause::kPowerOn) {
    // Straight into the settings (no second copy on the stack): a load that
    // fails may leave them half written, and the defaults replace them.
    uint8_t keep = 0;
    const bool ok = Store::load(settings_, keep);
    if (!ok) settings_ = kDefaultSettings;
    restart(settings_, cause);
    store_.keep = keep;  // after the restart, which clears the state
    settings_defaulted_ = !ok;
    return ok;
  }
  bool settings_defaulted() const { return settings_defaulted_; }
  bool saving() const { return store_.busy(); }

  // Calibration (calibration.h): start a level swing; finish it, a step per
  // pass (finish_calibration runs every step at once, for tools), and on
  // success take the new sensor calibration into the settings.
  static constexpr uint8_t kCalibrationEvery = 10;
  void start_calibration() {
    sample_due_ = false;
    calibration_.start();
    cycles_to_calibration_sample_ = 0;
    progress_ = Progress{};
  }
  void abort_calibration() {
    sample_due_ = false;
    calibration_.abort();
  }
  bool calibrating() const { return calibration_.active() || calibration_.finishing(); }
  void request_finish(CalibrationMethod method) {
    if (!calibration_.active()) return;
    if (sample_due_) take_sample();  // the swing's last sample belongs to it
    calibration_.begin_finish(method, variation_in_use(last_cycle_ms_));
    pending_finish_ = PendingFinish::kRunning;
  }
  bool finish_pending() const { return pending_finish_ != PendingFinish::kNone; }
  // A finish step ran since the last cycle: a pass that sets it ran one
  // (the budgets time those passes).
  bool finish_stepped() const { return finish_stepped_; }
  const CalibrationResult& calibration_result() const { return calibration_.result(); }
  CalibrationResult finish_calibration(CalibrationMethod method) {
    request_finish(method);
    while (pending_finish_ != PendingFinish::kNone) {
      finish_step();
      while (calibration_.write_back(Storage{})) {
      }
    }
    return calibration_.result();
  }

  // When the latest cycle ran, by the board's clock: the time its samples
  // were taken and its sentence built.
  uint32_t last_cycle_ms() const { return last_cycle_ms_; }
  // When the next cycle is due (0 before the first poll).
  uint32_t next_cycle_ms() const { return next_cycle_ms_; }
  const FirmwareCounters& counters() const { return counters_; }
  const port::I2cError& last_frontend_error() const { return last_error_; }

 private:
  // 0 when none is valid (Variation::at gives 0 tenths then).
  int16_t variation_in_use(uint32_t now) const { return variation_.in_use(now, settings_).tenths; }

  // A control cycle: the readings and the chain, then the sentences, each
  // in a frame of its own so that the chain's deep stack and the sentence
  // builder are never on the stack together.
  void run_cycle(uint32_t now) {
    ++counters_.cycles;
    save_words_left_ = kSaveWordsPerInterval;
    finish_stepped_ = false;
    last_cycle_ms_ = now;
    const ChainOutput& out = sense_and_compute(now);
    emit(out, now);
  }

  COMPASS_NOINLINE const ChainOutput& sense_and_compute(uint32_t now) {
    port::FrontendReading front{};
    last_error_ = Board::Frontend::read(front);
    if (last_error_ != port::I2cError::kNone && counters_.frontend_errors != 0xFFFF) ++counters_.frontend_errors;
    port::PendulumReading pend{};
    const bool pend_fresh = Board::Pendulum::take(pend);
    // A pot at its rail gives no tilt: the cycle has no pendulum reading.
    const bool pend_ok = pend_fresh && !AlarmMonitor::at_rail(pend.x_sum, pend.y_sum);

    const bool front_ok = last_error_ == port::I2cError::kNone;
    if (front_ok) {
      if (sample_due_) take_sample();  // no background pass came between: none is lost
      last_front_ = front;
    }
    // A speed not valid is 0 cm/s (ShipSpeed::at): the chain's "not known".
    const ShipSpeed::Value speed = speed_.in_use(now, settings_);
    const ChainInput in{now,           front_ok,      front.bearing_tenths, front.sensor1,
                        front.sensor2, pend_ok,       pend.x_sum,           pend.y_sum,
                        speed.cm_s};
    raw_cycle(in, pend_fresh, speed.valid);
    // A calibration swing takes a level sample every kCalibrationEvery
    // cycles (5 Hz at 50 Hz), and keeps the protection window open.
    if (calibration_.active() || calibration_.finishing()) protection_.restart(now);
    if (calibration_.active()) {
      if (front_ok && ++cycles_to_calibration_sample_ >= kCalibrationEvery) {
        cycles_to_calibration_sample_ = 0;
        sample_due_ = true;
      }
      if (front_ok && !progress_.seeded) {
        progress_.seeded = true;
        progress_.bearing_tenths = front.bearing_tenths;
      }
    }
    const ChainOutput& out = chain_.step(in);
    if (calibration_.active() && out.tilt_valid) {
      const int32_t p = out.pitch_cdeg < 0 ? -out.pitch_cdeg : out.pitch_cdeg;
      const int32_t r = out.roll_cdeg < 0 ? -out.roll_cdeg : out.roll_cdeg;
      const int32_t t = p > r ? p : r;
      // Capped first, then kept if larger: the same maximum, compared in 16 bits.
      const uint16_t capped = static_cast<uint16_t>(t > 0xFFFF ? 0xFFFF : t);
      if (capped > progress_.tilt_max_cdeg) progress_.tilt_max_cdeg = capped;
    }
    monitor_.update(alarms_, settings_, front_ok, pend_fresh, pend.x_sum, pend.y_sum, out, now,
                    settings_defaulted_, chain_.accuracy_caution());
    return out;
  }

  // RAW, when due: what this cycle consumes, before it is consumed (a
  // recording's replay gives the chain the same). A change of its period
  // takes effect within the old one.
  // The speed in use is in.speed_cm_s (0 when none is).
  COMPASS_NOINLINE void raw_cycle(const ChainInput& in, bool pend_fresh, bool speed_valid) {
    if (settings_.sentence_period_ms[kRawPeriod] == 0 || raw_countdown_-- != 0) return;
    raw_countdown_ = static_cast<uint16_t>(settings_.sentence_period_ms[kRawPeriod] / settings_.control_period_ms - 1u);
    const Variation::Value v = variation_.in_use(in.t_ms, settings_);
    const uint16_t words[8] = {counters_.cycles, in.bearing_tenths, static_cast<uint16_t>(in.sensor1),
                               static_cast<uint16_t>(in.sensor2), in.pot_x_q4, in.pot_y_q4,
                               ShipSpeed::cm_s_to_knots_x100(in.speed_cm_s), static_cast<uint16_t>(v.tenths)};
    nmea::SentenceBuilder b;
    // Each input's flag where it is present (a bool is 0 or 1), then the
    // complement: the flags of those missing.
    const uint8_t present =
        static_cast<uint8_t>(in.frontend_ok * kRawNoFrontend | pend_fresh * kRawNoPendulum | speed_valid * kRawNoSpeed |
                             v.valid * kRawNoVariation);
    constexpr uint8_t kAll = kRawNoFrontend | kRawNoPendulum | kRawNoSpeed | kRawNoVariation;
    build_raw(b, words, static_cast<uint8_t>(present ^ kAll));
    queue(b);
  }

  COMPASS_NOINLINE void emit(const ChainOutput& out, uint32_t now) {
    // The sentences go out in the cycle that computed them: no added latency.
    outputs_.begin_cycle(out, settings_, variation_.in_use(now, settings_));
    // A line kept waiting kHoldAfterCycles for the transmitter's room: the
    // cycles carry HDG alone until it is read (background).
    if (!reply_waiting_) {
      reply_wait_cycles_ = 0;
    } else if (reply_wait_cycles_ != 0xFF) {
      ++reply_wait_cycles_;
    }
    if (reply_wait_cycles_ > kHoldAfterCycles) outputs_.hold_slot();
    // Quiet until REBOOT's reset (poll): the line drains, and no sentence is
    // cut by it. The cycles still run, and feed the watchdog.
    if (reboot_pending_) return;
    // The builder lives on the stack, only while the cycle runs.
    nmea::SentenceBuilder builder;
    if (announce_reset_) {
      announce_reset_ = false;
      announce_reset(builder);
    }
    if (calibration_.active() && ++progress_.cycles >= kProgressEveryCycles) report_progress(builder);
    while (outputs_.next(builder, out, alarms_, utc_, now, settings_)) queue(builder);
  }

  // Between control cycles, one bounded piece of work: a swing's sample, a step of a
  // calibration finish (at most one between two cycles, so the finish ends
  // at the same cycle on every part, however fast), a word of a save, a
  // software reset once the line is quiet, or a received line. Each in its
  // own frame, so that no step's stack carries another's.
  void background(uint32_t now) {
    reply_waiting_ = false;  // each pass finds it anew: a finish or a save is not the transmitter
    if (sample_due_) {
      take_sample();
    } else if (pending_finish_ != PendingFinish::kNone) {
      if (!finish_stepped_) {
        finish_stepped_ = true;
        finish_step();
      } else {
        swing_write_step();  // after the step: the finish keeps the cycles' pace
      }
    } else if (store_.busy()) {
      // Lines wait in the receive ring until the save ends.
      if (save_words_left_ != 0) {
        --save_words_left_;
        save_step();
      }
    } else if (calibration_.write_waiting()) {
      swing_write_step();
    } else if (chain_.accuracy_due()) {
      accuracy_step(now);
    } else if (reboot_pending_) {
      // Lines wait: the reset comes on its slot (poll).
    } else if (Board::Serial::tx_free() >= kReplyRoom) {
      // A line is read only when its longest reply will fit: it waits in
      // the receive ring rather than lose its answer. What it asks for is
      // done once its line and reply are off the stack.
      const CommandAction a = input_line(now);
      if (a != CommandAction::kNone) act(a);
    } else {
      // No room for a reply. Once a line has waited kHoldAfterCycles, the
      // cycles carry HDG alone, which validate holds under 80 % of the
      // line, so the ring drains by at least a fifth of the line's rate:
      // the line is read 82 B at that rate later (0.9 s more at 4800 baud,
      // 0.11 s at 38400).
      reply_waiting_ = Board::Serial::rx_waiting();
    }
  }

  // The chain and the sentences' schedule from the settings, as they now are.
  COMPASS_NOINLINE void reconfigure() {
    chain_.configure(settings_);
    outputs_.configure(settings_, line_baud_);
  }

  // Out of line: poll's frame is on the deepest path (background's), this not.
  COMPASS_NOINLINE bool reboot_due() {
    const uint16_t waited_ms = static_cast<uint16_t>(reboot_slots_++ * settings_.control_period_ms);
    return waited_ms >= kRebootQuietMs && (Board::Serial::idle() || waited_ms >= 2u * kRebootQuietMs);
  }

  // A word of a swing's fix record to the EEPROM (deviation_fit.h).
  COMPASS_NOINLINE void swing_write_step() { (void)calibration_.write_back(Storage{}); }

  COMPASS_NOINLINE void take_sample() {
    sample_due_ = false;
    calibration_.add(last_front_.sensor1, last_front_.sensor2, last_front_.bearing_tenths);
  }

  static constexpr uint16_t kProgressEveryCycles = 250;  // 5 s at 20 ms
  // A save's words (an erase and a write, 2 ms each, DS70135's TDEW) between
  // two cycles: a fixed count, so that a save ends at the same cycle on
  // every part, however fast. Three and the slowest cycle (PRO's 5.5 ms
  // while calibrating, the instruction model) leave the interval 2.5 ms.
  static constexpr uint8_t kSaveWordsPerInterval = 3;
  // REBOOT's answer and what is queued before it drain first: the 128-byte
  // transmit ring takes 267 ms at 4800 baud.
  static constexpr uint16_t kRebootQuietMs = 300;
  static_assert(2u * kRebootQuietMs / kMinControlPeriodMs < 0xFF, "REBOOT's slots in a byte");
  // A second at 50 Hz: a line that waits no longer than the usual
  // burst leaves the sentences' timing alone.
  static constexpr uint8_t kHoldAfterCycles = 50;
  void report_progress(nmea::SentenceBuilder& b) {
    const int32_t turned = diff_cdeg(int32_t{last_front_.bearing_tenths} * 10, int32_t{progress_.bearing_tenths} * 10);
    const int32_t rate_tenths = div_round(turned, 50);  // cdeg in 5 s to tenths of a deg/s
    const int32_t speed = rate_tenths < 0 ? -rate_tenths : rate_tenths;
    const char* hint = speed > 100 ? word::kTooFast
                                   : (speed < 10 ? word::kTooSlow : (progress_.tilt_max_cdeg > 500 ? word::kTilted : word::kOk));
    const uint8_t sectors = sample_due_ ? calibration_.sectors_covered_with(last_front_.bearing_tenths)
                                        : calibration_.sectors_covered();
    calibration_progress_reply(b, sectors, rate_tenths, hint);
    queue(b);
    progress_ = Progress{true, 0, last_front_.bearing_tenths, 0};
  }

  void announce_reset(nmea::SentenceBuilder& b) {
    // RESET WDT, or RESET TRAP and the trap's kind.
    const port::ResetCause c = reset_cause_;
    const bool trap = port::is_trap(c);
    build_txt(b, trap ? word::kResetTrap : word::kReset, trap ? trap_name(c) : reset_name(c));
    queue(b);
  }

  // Steps of the finish while their weight fits the budget (always one):
  // about 100 000 AVR cycles between two cycles, so that a finish takes half
  // a second, not two, and still leaves the next cycle its time.
  static constexpr uint8_t kFinishBudget = 10;
  COMPASS_NOINLINE void finish_step() {
    uint8_t budget = kFinishBudget;
    for (;;) {
      const uint8_t w = calibration_.next_step_weight();
      if (w > budget && budget != kFinishBudget) return;
      budget = static_cast<uint8_t>(w > budget ? 0 : budget - w);
      if (calibration_.step(Storage{})) break;
    }
    pending_finish_ = PendingFinish::kNone;
    finished(calibration_.result());
  }

  // Out of line, so that its reply is not on the stack under the finish's
  // steps (the firmware's deepest paths).
  COMPASS_NOINLINE void finished(const CalibrationResult& r) {
    if (r.verdict == CalibrationVerdict::kOk) {
      settings_.sensor = r.calibration();
      if (r.deviation_fitted && r.deviation.status == DeviationStatus::kOk) apply_deviation(r.deviation);
      chain_.configure(settings_);
    }
    nmea::SentenceBuilder reply;
    calibration_reply(reply, r.verdict, r.quality.sectors_covered, r.quality.residual_known,
                      r.quality.residual_permille);
    queue(reply);
    if (r.deviation_fitted) {
      deviation_reply(reply, r.deviation);
      queue(reply);
    }
  }

  // acc += c s. Out of line: the sum stays in memory, not in registers
  // spilled around each call.
  COMPASS_NOINLINE static void add_product(int64_t& acc, int32_t c, int32_t s) { acc += mul_wide(c, s); }

  // A, the constant, becomes the alignment; B..E the card, evaluated every
  // 10 deg of the aligned heading.
  void apply_deviation(const DeviationResult& d) {
    settings_.align_tenths = static_cast<int16_t>(
        clamp32(div_round(d.fit_cdeg[0], 10), -kMaxAlignTenths, kMaxAlignTenths));
    for (uint8_t i = 0; i < kDeviationPoints; ++i) {
      // B sin h + C cos h + D sin 2h + E cos 2h, in that order. Each angle's
      // sine and cosine once: 72 CORDICs, not 144, so that the finish's
      // last pass (this and the fit's step) ends before the next cycle on
      // the part (410,711 cycles, 25.7 ms, before: the cycle after it ran
      // 9.4 ms late). Four coefficients of at most 9000 cdeg: the sum is
      // under 2^46.
      int64_t cdeg = 0;
      const int16_t* c = &d.fit_cdeg[1];
      for (int32_t angle = int32_t{i} * 10000; c != &d.fit_cdeg[5]; angle += angle, c += 2) {
        const SinCos h = sin_cos_q30(angle);
        add_product(cdeg, c[0], h.sin_q30);
        add_product(cdeg, c[1], h.cos_q30);
      }
      settings_.deviation_tenths[i] = static_cast<int16_t>(clamp32(
          quotient(static_cast<int32_t>(round_shift64(cdeg, 30)), 10), -kMaxDeviationTenths, kMaxDeviationTenths));
    }
  }

  void deviation_reply(nmea::SentenceBuilder& r, const DeviationResult& d) {
    r.start(word::kPkmzr, word::kPkmzr + 2);
    r.text_field(word::kDev);
    r.text_field(deviation_status_name(d.status));
    for (const int16_t v : d.fit_cdeg) r.fixed_or_null_field(d.status == DeviationStatus::kOk, v, 2);
    r.finish();
  }

  // The accuracy estimate's second (heading_chain.h): after the finish's
  // and the save's steps, so that it takes no pass from them.
  COMPASS_NOINLINE void accuracy_step(uint32_t now) {
    const ShipSpeed::Value v = speed_.in_use(now, settings_);
    chain_.accuracy_second(v.cm_s);  // 0 when none is valid (ShipSpeed::at)
  }

  void save_step() {
    if (!Store::step(store_)) return;
    if (!store_.failed) settings_defaulted_ = false;
    answer(word::kSave, store_.failed ? word::kStorage : nullptr);
  }

  // Reads and answers a line; what it asks for beyond that is returned, for
  // act(), except another talker's data, which is taken here.
  COMPASS_NOINLINE CommandAction input_line(uint32_t now) {
    char line[nmea::kMaxSentenceLength];
    nmea::SentenceBuilder reply;
    CommandContext context{settings_, variation_, speed_, utc_,       protection_,
                           calibrating(), reset_cause_, alarms_.active_mask(), now, now, line_baud_,
                           ShipSentenceResult{}, chain_.output().accuracy_tenths};
    // 82 characters with CR LF: 80 before them.
    const uint8_t n = Board::Serial::read_line(line, sizeof line - 2u, context.line_start_ms);
    if (n == 0) {
      // GET,ALL's lines, one a pass as the transmitter has room, in the
      // passes no received line takes: the receive ring never fills
      // behind them (an RMC a second), and a command is answered among them.
      if (all_next_ != 0) {
        const bool more = all_reply(reply, static_cast<uint8_t>(all_next_ - 1u), context);
        all_next_ = more ? static_cast<uint8_t>(all_next_ + 1u) : 0;
        queue(reply);
      }
      return CommandAction::kNone;
    }
    if (n == port::kLineTooLong) {
      answer(word::kLine, word::kTooLong);
      return CommandAction::kNone;
    }
    const CommandAction a = handle_line(line, n, context, reply);
    if (reply.size() != 0) queue(reply);
    if (a != CommandAction::kShipSentence) return a;
    ship_input(context.ship, now, reply);
    return CommandAction::kNone;
  }

  // An ACN (BAM) is taken as docs/alerts.md §3's table allows it; a
  // refusal is answered with ARC at once, as a command's reply (the
  // transmitter had room for one when the line was read), in `reply`,
  // input_line's, empty after another talker's sentence. Identifier 0 acts
  // on every alert that allows the command, and refuses none.
  // What another talker's sentence gave: a fix, or the alerts' commands of
  // the language in force (ACK with ALR, ACN with BAM). Out of line:
  // input_line's frame is the deepest path's first.
  COMPASS_NOINLINE void ship_input(const ShipSentenceResult& r, uint32_t now, nmea::SentenceBuilder& reply) {
    if (r.fix) take_fix(r.gnss, now);
    const bool bam = settings_.alerts == AlertLanguage::kBam;
    if (!bam) {
      if (r.acknowledged != 0) alarms_.acknowledge(r.acknowledged);
      return;
    }
    const AlertCommand& c = r.alert;
    if (r.alert_command == 0) return;
    const uint8_t target = c.target;
    bool refused = target == kAcnNotOurs;
    for (uint8_t i = 0; i < kAlarmCount; ++i) {
      const bool named = target == i;
      if ((named || target == kAcnEveryAlert) && !alarms_.command(static_cast<Alarm>(i), r.alert_command, now) && named) {
        refused = true;
      }
    }
    if (!refused) return;
    build_arc(reply, c.identifier, c.instance, r.alert_command);
    queue(reply);
  }

  COMPASS_NOINLINE void act(CommandAction a) {
    switch (a) {
      case CommandAction::kSettingsChanged:
        reconfigure();
        break;
      case CommandAction::kSave:
        Store::begin(store_, settings_);
        save_words_left_ = 0;  // from the next cycle: every interval whole
        break;
      case CommandAction::kDefaults:
      case CommandAction::kDefaultsAll:
        if (a == CommandAction::kDefaults) {
          restore_processing_defaults(settings_);
        } else {
          settings_ = kDefaultSettings;
        }
        reconfigure();
        answer(word::kDefaults);
        break;
      case CommandAction::kCalibrationStart:
        start_calibration();
        answer(word::kCal);
        break;
      case CommandAction::kCalibrationAbort:
        abort_calibration();
        answer(word::kCal);
        break;
      case CommandAction::kCalibrationFinishFit:
      case CommandAction::kCalibrationFinishPaper:
        if (!calibration_.active()) {
          answer(word::kCal, word::kNotStarted);
        } else {
          request_finish(a == CommandAction::kCalibrationFinishFit ? CalibrationMethod::kEllipseFit
                                                                   : CalibrationMethod::kPaperMinMax);
        }
        break;
      case CommandAction::kGetAll:
        all_next_ = 1;
        break;
      case CommandAction::kReboot:
        answer(word::kReboot);
        reboot_pending_ = true;  // reboot_slots_ is 0: one REBOOT a start is acted on
        break;
      default:
        break;
    }
  }

  // A GNSS fix for a running swing: its ground velocity, brought from its
  // '$' to now by the turn since (at 4 deg/s the rest of an RMC takes
  // 0.6 deg), against the module's latest signals.
  COMPASS_NOINLINE void take_fix(const GnssFix& fix, uint32_t now) {
    if (!calibration_.active() || last_error_ != port::I2cError::kNone) return;
    // The tracker's rate is 2^-12 cdeg a cycle; the age in ms.
    // The product's quotient truncated towards zero, as C++ divides.
    const int64_t turned = mul_wide(chain_.turn_rate_scaled(), static_cast<int32_t>(now - fix.at_ms));
    const int64_t per_cycle_magnitude = div_floor64(turned < 0 ? -turned : turned, settings_.control_period_ms);
    const int64_t per_cycle = turned < 0 ? -per_cycle_magnitude : per_cycle_magnitude;
    const int64_t turned_cdeg = round_shift64(per_cycle, 12);
    const SinCos c = sin_cos_q30(wrap_cdeg(fix.course_cdeg + static_cast<int32_t>(turned_cdeg)) * 10);
    const int32_t vn = mul_shift<30>(fix.speed_cm_s, c.cos_q30);
    const int32_t ve = mul_shift<30>(fix.speed_cm_s, c.sin_q30);
    calibration_.add_fix(Storage{}, last_front_.sensor1, last_front_.sensor2, last_front_.bearing_tenths, vn, ve);
  }

  // $PKMZR,OK,<what>, or $PKMZR,ERR,<what>,<reason>, sent.
  COMPASS_NOINLINE void answer(const char* what, const char* reason = nullptr) {
    nmea::SentenceBuilder reply;
    if (reason == nullptr) {
      ok_reply(reply, what);
    } else {
      error_reply(reply, what, reason);
    }
    queue(reply);
  }

  static constexpr uint8_t kReplyRoom = nmea::kMaxSentenceLength;
  // Out of line: a dozen places queue a sentence.
  COMPASS_NOINLINE void queue(const nmea::SentenceBuilder& b) {
    if (Board::Serial::write(b.data(), b.size())) {
      ++counters_.sentences_queued;
    } else {
      if (counters_.sentences_dropped != 0xFFFF) ++counters_.sentences_dropped;
    }
  }

};

}  // namespace compass
