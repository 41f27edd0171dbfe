// The dsPIC port instantiated on the register model (target_instance.cpp,
// compiled with the firmware's flags), seen from host code: start the
// board, run main-loop passes, and read what the firmware did.
#pragma once

#include <stdint.h>

#include "compass/firmware.h"
#include "compass/port/board.h"
#include "compass/settings.h"
#include "compass/port/frontend.h"
#include "uart1.h"

namespace host {
namespace target {

// Power-on: Board::init (every driver's init, ISRs attached) and a fresh
// Firmware with these settings. Returns the reset cause init read from RCON.
compass::port::ResetCause start(const compass::Settings& settings, uint32_t baud);
// One pass of the main loop: Firmware::poll, then CLRWDT.
void loop_once();

const compass::ChainOutput& output();
const compass::FirmwareCounters& counters();
uint32_t now_ms();  // the firmware's own clock (Timer1)
uint32_t last_cycle_ms();
uint32_t next_cycle_ms();
uint8_t serial_tx_pending();
const dspic::UartCounters& uart_counters();
uint16_t i2c_recoveries();

// The part's own start-up, Board::start as main.cpp calls it (init, boot
// with the reset's cause, the saved line speed): at power-up from the
// model's EEPROM, and after the model's software reset (the host calls
// Mcu::software_reset_now when Mcu::reset_requested).
compass::port::ResetCause restart_after_reset();
// A trap handler's record (Board::record_trap, as vectors.cpp calls it
// before halting for the watchdog).
void record_trap(compass::port::ResetCause kind);

// Calibration through the firmware (Firmware::start_calibration ...).
void start_calibration();
bool calibrating();
// Asks for a finish, which then runs a step per main-loop pass.
void request_finish(compass::CalibrationMethod method);
bool finish_pending();
const compass::CalibrationResult& calibration_result();
compass::CalibrationResult finish_calibration(compass::CalibrationMethod method);
const compass::Settings& settings();
const compass::Outputs& outputs();

// Persistence through the port's EEPROM driver (compass/persistence.h).
// save_settings runs a whole save, a word a step; false when the part
// failed or lost power. load_settings: the newest valid copy.
bool save_settings(const compass::Settings& s);
bool load_settings(compass::Settings& out);
bool boot();  // Firmware::boot: settings from storage, or the defaults
bool alarm_active(compass::Alarm a);

// The drivers, one call each, for driver tests.
compass::port::I2cError frontend_read(compass::port::FrontendReading& out);
compass::port::I2cError i2c_read(uint8_t address7, uint8_t first, uint8_t* out, uint8_t count);
bool pendulum_take(compass::port::PendulumReading& out);
bool serial_write(const char* data, uint8_t length);
uint8_t serial_read(uint8_t* buffer, uint8_t capacity);
// A whole received line (Uart1::read_line), and when its '$' arrived.
uint8_t serial_read_line(char* buffer, uint8_t capacity, uint32_t& start_ms);
void serial_rx_isr();
uint16_t eeprom_read(uint16_t word);
bool eeprom_write(uint16_t word, uint16_t value);

}  // namespace target
}  // namespace host
