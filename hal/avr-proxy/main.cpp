// The AVR proxy's firmware: the same compass::Firmware loop as the dsPIC
// image, on the proxy board, playing the stream in flash once. It then
// reports its measured budgets on the report channel and stops the CPU
// (sleep with interrupts off), which ends the simavr run.
#include <avr/io.h>
#include <avr/pgmspace.h>

#include "avr_board.h"
#include "compass/firmware.h"
#include "compass/settings.h"
#include "stream_table.h"

extern "C" {
// Linker symbols of the avr-libc memory layout.
extern uint8_t __data_start;
extern uint8_t __data_end;
extern uint8_t __bss_start;
extern uint8_t __bss_end;
extern uint8_t __heap_start;
}

#ifndef PROXY_CALIBRATES
#define PROXY_CALIBRATES 0  // set per image by cmake/avr_proxy_firmware.cmake
#endif

namespace {

constexpr uint8_t kPaint = 0xC5;

compass::Settings proxy_settings() {
  compass::Settings s = compass::kDefaultSettings;
  s.mode = static_cast<compass::HeadingMode>(proxy::stream::kMode);
  if (proxy::stream::kDipGiven) s.dip_cdeg = proxy::stream::kDipCdeg;
  if (proxy::stream::kSensorCalGiven) {
    const int32_t* c = proxy::stream::kSensorCal;
    s.sensor = compass::SensorCalibration{static_cast<int16_t>(c[0]), static_cast<int16_t>(c[1]),
                                          c[2], c[3], c[4],
                                          static_cast<uint16_t>(compass::kCalibratedField)};
  }
  return s;
}

compass::Firmware<proxy::Board> firmware;

// Out of line, so that the settings built for the restart leave the stack
// with it: in main's frame they would lie under every cycle's (and be
// counted in the stack's high-water mark).
COMPASS_NOINLINE void start_firmware() { firmware.restart(proxy_settings()); }

// Fill the RAM between the end of .bss and the stack pointer with a
// pattern; what is still the pattern at the end was never touched.
void paint_stack() {
  uint8_t* p = &__heap_start;
  uint8_t* const top = reinterpret_cast<uint8_t*>(SP) - 8;
  while (p < top) *p++ = kPaint;
}

uint16_t stack_high_water() {
  const uint8_t* p = &__heap_start;
  const uint8_t* const end = reinterpret_cast<const uint8_t*>(RAMEND);
  while (p <= end && *p == kPaint) ++p;
  return static_cast<uint16_t>(RAMEND + 1u - reinterpret_cast<uintptr_t>(p));
}

// Keys live in flash (PSTR): the AVR would otherwise copy every string
// literal into RAM, and the report's keys are the proxy's, not the
// firmware's, so they must not count against the RAM budget.
void report(const char* key_in_flash, uint32_t value) {
  for (const char* k = key_in_flash; pgm_read_byte(k) != 0; ++k) {
    proxy::report_byte(pgm_read_byte(k));
  }
  proxy::report_byte('=');
  char digits[10];
  uint8_t n = 0;
  do {
    digits[n++] = static_cast<char>('0' + value % 10u);
    value /= 10u;
  } while (value != 0);
  while (n > 0) proxy::report_byte(static_cast<uint8_t>(digits[--n]));
  proxy::report_byte('\n');
}

uint16_t distance(const uint8_t& from, const uint8_t& to) {
  return static_cast<uint16_t>(reinterpret_cast<uintptr_t>(&to) -
                               reinterpret_cast<uintptr_t>(&from));
}

// What the run measured, reported at its end.
struct RunStats {
  uint32_t worst, total, updates, elapsed;
  uint32_t calibration_cycles, calibration_step_worst, calibration_steps;
  uint32_t background_worst;  // the longest pass that ran no cycle and no step of a finish
  uint8_t calibration_verdict;
  compass::SensorCalibration fitted;
};
RunStats stats{};

COMPASS_NOINLINE void run_stream() {
  bool calibrating = PROXY_CALIBRATES && proxy::stream::kCalibrateFirstMs > 0;
  if (calibrating) firmware.start_calibration();
  stats.calibration_verdict = 0xFF;
  stats.fitted = compass::kUncalibrated;
  const uint32_t start = proxy::CycleCounter::now();
  // Every cycle due before the stream's last row runs, and no other: the
  // rule compass-replay follows too.
  bool finishing = false;
  while (firmware.next_cycle_ms() < proxy::stream::kSpanMs) {
    const uint32_t cycles_before = firmware.counters().cycles;
    const bool stepped_before = firmware.finish_stepped();
    const uint32_t t0 = proxy::CycleCounter::now();
    firmware.poll();
    const uint32_t dt = proxy::CycleCounter::now() - t0;
    if (firmware.counters().cycles != cycles_before) {
      ++stats.updates;
      stats.total += dt;
      if (dt > stats.worst) stats.worst = dt;
    } else if (!stepped_before && firmware.finish_stepped()) {  // a pass that ran a step of the finish
      ++stats.calibration_steps;
      stats.calibration_cycles += dt;
      if (dt > stats.calibration_step_worst) stats.calibration_step_worst = dt;
    } else if (dt > stats.background_worst) {  // a received line answered, say
      stats.background_worst = dt;
    }
    // As compass-replay does: ask for the finish after the first cycle at
    // or past the swing's end; its steps then run between cycles.
    if (PROXY_CALIBRATES && calibrating &&
        firmware.last_cycle_ms() >= proxy::stream::kCalibrateFirstMs) {
      calibrating = false;
      finishing = true;
      firmware.request_finish(proxy::stream::kCalibrationFit ? compass::CalibrationMethod::kEllipseFit
                                                             : compass::CalibrationMethod::kPaperMinMax);
    }
    if (finishing && !firmware.finish_pending() && stats.calibration_verdict == 0xFF) {
      stats.calibration_verdict = static_cast<uint8_t>(firmware.calibration_result().verdict);
      stats.fitted = firmware.calibration_result().fitted;
    }
  }
  stats.elapsed = proxy::CycleCounter::now() - start;
  const uint32_t drain_until = proxy::Clock::now_ms() + 5000u;
  while (!proxy::Serial::idle() && proxy::Clock::now_ms() < drain_until) {
  }
}

COMPASS_NOINLINE void report_stats() {
  report(PSTR("updates"), stats.updates);
  report(PSTR("update_cycles_worst"), stats.worst);
  report(PSTR("update_cycles_mean"), stats.updates ? stats.total / stats.updates : 0);
  report(PSTR("update_cycles_total"), stats.total);
  report(PSTR("calibration_finish_cycles"), stats.calibration_cycles);
  report(PSTR("calibration_step_worst_cycles"), stats.calibration_step_worst);
  report(PSTR("calibration_steps"), stats.calibration_steps);
  report(PSTR("calibration_verdict"), stats.calibration_verdict);
  report(PSTR("background_pass_worst_cycles"), stats.background_worst);
  // Signed values are reported offset by 2^31 (the report prints unsigned).
  const compass::SensorCalibration& f = stats.fitted;
  report(PSTR("fitted_offset1_plus_2e31"), static_cast<uint32_t>(int32_t{f.offset1}) + 0x80000000u);
  report(PSTR("fitted_offset2_plus_2e31"), static_cast<uint32_t>(int32_t{f.offset2}) + 0x80000000u);
  report(PSTR("fitted_g11_plus_2e31"), static_cast<uint32_t>(f.g11_q16) + 0x80000000u);
  report(PSTR("fitted_g21_plus_2e31"), static_cast<uint32_t>(f.g21_q16) + 0x80000000u);
  report(PSTR("fitted_g22_plus_2e31"), static_cast<uint32_t>(f.g22_q16) + 0x80000000u);
  report(PSTR("elapsed_cycles"), stats.elapsed);
  report(PSTR("data_bytes"), distance(__data_start, __data_end));
  report(PSTR("bss_bytes"), distance(__bss_start, __bss_end));
  report(PSTR("stack_bytes"), stack_high_water());
  report(PSTR("sentences_queued"), firmware.counters().sentences_queued);
  report(PSTR("sentences_dropped"), firmware.counters().sentences_dropped);
  report(PSTR("uart_drained"), proxy::Serial::idle() ? 1u : 0u);
}

}  // namespace

int main() {
  paint_stack();
  // Before the board starts its clock: the host's model starts the
  // firmware in no time, and so must the proxy, or its cycles slip.
  start_firmware();
  proxy::Board::init();
  run_stream();
  report_stats();
  proxy::report_byte(0x04);  // the end of the run: avr_run.cpp stops here
  __asm__ volatile("cli");
  SMCR = _BV(SE);
  __asm__ volatile("sleep");
  for (;;) {
  }
}
