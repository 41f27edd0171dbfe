// The port's drivers and the firmware loop instantiated on the host's
// register model. Compiled with the firmware's flags (C++14, freestanding,
// no exceptions or RTTI), so compass-replay runs the code that is flashed
// with only the Bus swapped.
#include <new>

#include "board.h"
#include "compass/firmware.h"
#include "compass/persistence.h"
#include "model_bus.h"
#include "sfr.h"
#include "target_api.h"

namespace host {
namespace target {
namespace {

using ModelBoard = dspic::Board<ModelBus>;
compass::Firmware<ModelBoard> firmware;

void attach_handlers() {
  model_attach_isr(dspic::bit::T1I, &ModelBoard::Clock::isr);
  model_attach_isr(dspic::bit::ADI, &ModelBoard::Pendulum::isr);
  model_attach_isr(dspic::bit::U1TXI, &ModelBoard::Serial::tx_isr);
  model_attach_isr(dspic::bit::U1RXI, &ModelBoard::Serial::rx_isr);
}

}  // namespace

compass::port::ResetCause start(const compass::Settings& settings, uint32_t baud) {
  attach_handlers();
  const compass::port::ResetCause cause = ModelBoard::init(baud);
  firmware.restart(settings, cause);
  return cause;
}

// What a reset leaves of RAM once the start-up code has run: .bss cleared
// and the objects constructed again. The firmware's object is most of it;
// the drivers' own state is set again by their init(). Only the Bus's
// persistent words go through.
void clear_ram() {
  firmware.~Firmware();
  uint8_t* bytes = reinterpret_cast<uint8_t*>(&firmware);
  for (size_t i = 0; i < sizeof firmware; ++i) bytes[i] = 0;
  new (&firmware) compass::Firmware<ModelBoard>();
}

compass::port::ResetCause restart_after_reset() {
  // main.cpp's start-up itself (Board::start), on the model.
  clear_ram();
  attach_handlers();
  return ModelBoard::start(firmware);
}

void record_trap(compass::port::ResetCause kind) { ModelBoard::record_trap(kind); }


void loop_once() { ModelBoard::loop_once(firmware); }

const compass::ChainOutput& output() { return firmware.output(); }
const compass::FirmwareCounters& counters() { return firmware.counters(); }
uint32_t now_ms() { return ModelBoard::Clock::now_ms(); }
uint32_t last_cycle_ms() { return firmware.last_cycle_ms(); }
uint32_t next_cycle_ms() { return firmware.next_cycle_ms(); }
uint8_t serial_tx_pending() { return ModelBoard::Serial::tx_pending(); }
const dspic::UartCounters& uart_counters() { return ModelBoard::Serial::counters(); }
uint16_t i2c_recoveries() { return ModelBoard::I2c::recoveries(); }

void start_calibration() { firmware.start_calibration(); }
bool calibrating() { return firmware.calibrating(); }
void request_finish(compass::CalibrationMethod method) { firmware.request_finish(method); }
bool finish_pending() { return firmware.finish_pending(); }
const compass::CalibrationResult& calibration_result() { return firmware.calibration_result(); }
compass::CalibrationResult finish_calibration(compass::CalibrationMethod method) {
  return firmware.finish_calibration(method);
}
const compass::Settings& settings() { return firmware.settings(); }
const compass::Outputs& outputs() { return firmware.outputs(); }

bool save_settings(const compass::Settings& s) {
  compass::SaveProgress save;
  compass::SettingsStore<ModelBoard::Storage>::begin(save, s);
  while (!compass::SettingsStore<ModelBoard::Storage>::step(save)) {
  }
  return !save.failed;
}
bool load_settings(compass::Settings& out) {
  uint8_t keep = 0;
  return compass::SettingsStore<ModelBoard::Storage>::load(out, keep);
}
bool boot() { return firmware.boot(); }
bool alarm_active(compass::Alarm a) { return firmware.alarms().active(a); }

compass::port::I2cError frontend_read(compass::port::FrontendReading& out) {
  return ModelBoard::Frontend::read(out);
}
compass::port::I2cError i2c_read(uint8_t address7, uint8_t first, uint8_t* out, uint8_t count) {
  return ModelBoard::I2c::read_registers(address7, first, out, count);
}
bool pendulum_take(compass::port::PendulumReading& out) { return ModelBoard::Pendulum::take(out); }
bool serial_write(const char* data, uint8_t length) {
  return ModelBoard::Serial::write(data, length);
}
uint8_t serial_read(uint8_t* buffer, uint8_t capacity) {
  return ModelBoard::Serial::read(buffer, capacity);
}
uint8_t serial_read_line(char* buffer, uint8_t capacity, uint32_t& start_ms) {
  return ModelBoard::Serial::read_line(buffer, capacity, start_ms);
}
void serial_rx_isr() { ModelBoard::Serial::rx_isr(); }
uint16_t eeprom_read(uint16_t word) { return ModelBoard::Storage::read(word); }
bool eeprom_write(uint16_t word, uint16_t value) {
  return ModelBoard::Storage::write(word, value);
}

}  // namespace target
}  // namespace host
