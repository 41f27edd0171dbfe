// dsPIC30F4012 special function registers that the port touches: addresses
// in data space and bit positions. From the DS70135 SFR tables (dsPIC30F4011/
// 4012 data sheet) and the DS70046 family reference manual sections for each
// peripheral. Nothing here is accessed directly: drivers go through a Bus
// (bus.h), and tests hold this map against a second transcription.
#pragma once

#include <stdint.h>

namespace dspic {
namespace sfr {

// ---- Interrupt controller (DS70135 table "Interrupt controller register map")
constexpr uint16_t INTCON1 = 0x0080;
constexpr uint16_t INTCON2 = 0x0082;
constexpr uint16_t IFS0 = 0x0084;
constexpr uint16_t IEC0 = 0x008C;
constexpr uint16_t IPC0 = 0x0094;
constexpr uint16_t IPC1 = 0x0096;
constexpr uint16_t IPC2 = 0x0098;
constexpr uint16_t IPC3 = 0x009A;

// ---- Timers 1-3
constexpr uint16_t TMR1 = 0x0100;
constexpr uint16_t PR1 = 0x0102;
constexpr uint16_t T1CON = 0x0104;
constexpr uint16_t TMR2 = 0x0106;
constexpr uint16_t TMR3HLD = 0x0108;
constexpr uint16_t TMR3 = 0x010A;
constexpr uint16_t PR2 = 0x010C;
constexpr uint16_t PR3 = 0x010E;
constexpr uint16_t T2CON = 0x0110;
constexpr uint16_t T3CON = 0x0112;

// ---- I2C (the part has one module; its registers carry no number)
constexpr uint16_t I2CRCV = 0x0200;
constexpr uint16_t I2CTRN = 0x0202;
constexpr uint16_t I2CBRG = 0x0204;
constexpr uint16_t I2CCON = 0x0206;
constexpr uint16_t I2CSTAT = 0x0208;
constexpr uint16_t I2CADD = 0x020A;

// ---- UART1
constexpr uint16_t U1MODE = 0x020C;
constexpr uint16_t U1STA = 0x020E;
constexpr uint16_t U1TXREG = 0x0210;
constexpr uint16_t U1RXREG = 0x0212;
constexpr uint16_t U1BRG = 0x0214;

// ---- 10-bit ADC: sixteen result buffers, then the control registers
constexpr uint16_t ADCBUF0 = 0x0280;  // ADCBUFn = ADCBUF0 + 2n, n = 0..15
constexpr uint16_t ADCON1 = 0x02A0;
constexpr uint16_t ADCON2 = 0x02A2;
constexpr uint16_t ADCON3 = 0x02A4;
constexpr uint16_t ADCHS = 0x02A6;
constexpr uint16_t ADPCFG = 0x02A8;
constexpr uint16_t ADCSSL = 0x02AA;

// ---- Ports used here
constexpr uint16_t TRISB = 0x02C6;
constexpr uint16_t PORTB = 0x02C8;
constexpr uint16_t LATB = 0x02CA;
constexpr uint16_t TRISC = 0x02CC;
constexpr uint16_t PORTC = 0x02CE;
constexpr uint16_t LATC = 0x02D0;
constexpr uint16_t TRISF = 0x02DE;
constexpr uint16_t PORTF = 0x02E0;
constexpr uint16_t LATF = 0x02E2;

// ---- System
constexpr uint16_t RCON = 0x0740;
constexpr uint16_t OSCCON = 0x0742;
constexpr uint16_t NVMCON = 0x0760;
constexpr uint16_t NVMADR = 0x0762;
constexpr uint16_t NVMADRU = 0x0764;
constexpr uint16_t NVMKEY = 0x0766;

constexpr uint16_t adcbuf(uint8_t n) { return static_cast<uint16_t>(ADCBUF0 + 2u * n); }

}  // namespace sfr

// Bit positions. A field is (position, width); single bits have width 1.
namespace bit {

// IFS0 / IEC0: one flag and one enable per source, same positions.
constexpr uint8_t T1I = 3;
constexpr uint8_t T3I = 7;
constexpr uint8_t U1RXI = 9;
constexpr uint8_t U1TXI = 10;
constexpr uint8_t ADI = 11;
constexpr uint8_t NVMI = 12;
constexpr uint8_t MI2CI = 14;

// Priority fields (3 bits each).
constexpr uint8_t IPC0_T1IP = 12;
constexpr uint8_t IPC1_T3IP = 12;
constexpr uint8_t IPC2_U1RXIP = 4;
constexpr uint8_t IPC2_U1TXIP = 8;
constexpr uint8_t IPC2_ADIP = 12;
constexpr uint8_t IPC3_NVMIP = 0;
constexpr uint8_t IPC3_MI2CIP = 8;

// TxCON
constexpr uint8_t TON = 15;
constexpr uint8_t TCKPS = 4;  // 2 bits: 1, 8, 64, 256
constexpr uint8_t TCS = 1;

// I2CCON
constexpr uint8_t I2CEN = 15;
constexpr uint8_t SCLREL = 12;
constexpr uint8_t DISSLW = 9;
constexpr uint8_t ACKDT = 5;
constexpr uint8_t ACKEN = 4;
constexpr uint8_t RCEN = 3;
constexpr uint8_t PEN = 2;
constexpr uint8_t RSEN = 1;
constexpr uint8_t SEN = 0;

// I2CSTAT
constexpr uint8_t ACKSTAT = 15;
constexpr uint8_t TRSTAT = 14;
constexpr uint8_t BCL = 10;
constexpr uint8_t IWCOL = 7;
constexpr uint8_t I2COV = 6;
constexpr uint8_t P = 4;
constexpr uint8_t S = 3;
constexpr uint8_t RBF = 1;
constexpr uint8_t TBF = 0;

// U1MODE
constexpr uint8_t UARTEN = 15;
constexpr uint8_t ALTIO = 10;
constexpr uint8_t PDSEL = 1;  // 2 bits: 00 = 8 bits, no parity
constexpr uint8_t STSEL = 0;

// U1STA
constexpr uint8_t UTXISEL = 15;
constexpr uint8_t UTXEN = 10;
constexpr uint8_t UTXBF = 9;
constexpr uint8_t TRMT = 8;
constexpr uint8_t URXISEL = 6;  // 2 bits
constexpr uint8_t PERR = 3;
constexpr uint8_t FERR = 2;
constexpr uint8_t OERR = 1;
constexpr uint8_t URXDA = 0;

// ADCON1
constexpr uint8_t ADON = 15;
constexpr uint8_t FORM = 8;  // 2 bits: 00 = unsigned integer
constexpr uint8_t SSRC = 5;  // 3 bits: 010 = Timer3 compare starts conversion
constexpr uint8_t ASAM = 2;
constexpr uint8_t SAMP = 1;
constexpr uint8_t DONE = 0;

// ADCON2
constexpr uint8_t VCFG = 13;  // 3 bits: 000 = AVDD / AVSS
constexpr uint8_t CSCNA = 10;
constexpr uint8_t SMPI = 2;  // 4 bits: interrupt after SMPI + 1 conversions
constexpr uint8_t BUFM = 1;

// ADCON3
constexpr uint8_t SAMC = 8;  // 5 bits
constexpr uint8_t ADRC = 7;
constexpr uint8_t ADCS = 0;  // 6 bits

// NVMCON
constexpr uint8_t WR = 15;
constexpr uint8_t WREN = 14;
constexpr uint8_t WRERR = 13;

// INTCON1: interrupt nesting disable (the trap flags below it are not used)
constexpr uint8_t NSTDIS = 15;

// RCON: reset causes
constexpr uint8_t TRAPR = 15;
constexpr uint8_t IOPUWR = 14;
constexpr uint8_t EXTR = 7;
constexpr uint8_t SWR = 6;
constexpr uint8_t WDTO = 4;
constexpr uint8_t BOR = 1;
constexpr uint8_t POR = 0;

// Port bits
constexpr uint8_t RF2_SDA = 2;
constexpr uint8_t RF3_SCL = 3;
constexpr uint8_t RC13_U1ATX = 13;
constexpr uint8_t RC14_U1ARX = 14;
constexpr uint8_t RB0_AN0 = 0;
constexpr uint8_t RB1_AN1 = 1;

}  // namespace bit

constexpr uint16_t mask(uint8_t position) { return static_cast<uint16_t>(1u << position); }
constexpr uint16_t field(uint16_t value, uint8_t position) {
  return static_cast<uint16_t>(value << position);
}

// A single bit of one register, as a type: the register travels with the
// bit, so a bit of one register cannot be set in another, and the binding
// gets both as compile-time constants for BSET/BCLR (bus.h).
template <uint16_t Address, uint8_t Bit>
struct Flag {
  static constexpr uint16_t address = Address;
  static constexpr uint8_t position = Bit;
  static constexpr uint16_t bits = static_cast<uint16_t>(1u << Bit);
};

namespace flag {
// Interrupt flags and enables, which the ISRs share with the main loop.
constexpr Flag<sfr::IFS0, bit::T1I> T1IF{};
constexpr Flag<sfr::IEC0, bit::T1I> T1IE{};
constexpr Flag<sfr::IFS0, bit::U1RXI> U1RXIF{};
constexpr Flag<sfr::IEC0, bit::U1RXI> U1RXIE{};
constexpr Flag<sfr::IFS0, bit::U1TXI> U1TXIF{};
constexpr Flag<sfr::IEC0, bit::U1TXI> U1TXIE{};
constexpr Flag<sfr::IFS0, bit::ADI> ADIF{};
constexpr Flag<sfr::IEC0, bit::ADI> ADIE{};
// I2C control and status.
constexpr Flag<sfr::I2CCON, bit::I2CEN> I2CEN{};
constexpr Flag<sfr::I2CCON, bit::ACKDT> ACKDT{};
constexpr Flag<sfr::I2CCON, bit::ACKEN> ACKEN{};
constexpr Flag<sfr::I2CCON, bit::RCEN> RCEN{};
constexpr Flag<sfr::I2CCON, bit::PEN> PEN{};
constexpr Flag<sfr::I2CCON, bit::RSEN> RSEN{};
constexpr Flag<sfr::I2CCON, bit::SEN> SEN{};
constexpr Flag<sfr::I2CSTAT, bit::ACKSTAT> ACKSTAT{};
constexpr Flag<sfr::I2CSTAT, bit::TRSTAT> TRSTAT{};
constexpr Flag<sfr::I2CSTAT, bit::BCL> BCL{};
constexpr Flag<sfr::I2CSTAT, bit::IWCOL> IWCOL{};
constexpr Flag<sfr::I2CSTAT, bit::RBF> RBF{};
constexpr Flag<sfr::I2CSTAT, bit::TBF> TBF{};
// The I2C pins driven by hand for bus recovery.
constexpr Flag<sfr::TRISF, bit::RF2_SDA> SDA_TRIS{};
constexpr Flag<sfr::TRISF, bit::RF3_SCL> SCL_TRIS{};
constexpr Flag<sfr::LATF, bit::RF2_SDA> SDA_LAT{};
constexpr Flag<sfr::LATF, bit::RF3_SCL> SCL_LAT{};
constexpr Flag<sfr::PORTF, bit::RF2_SDA> SDA_PIN{};
constexpr Flag<sfr::PORTF, bit::RF3_SCL> SCL_PIN{};
// UART1 status.
constexpr Flag<sfr::U1STA, bit::UTXBF> UTXBF{};
constexpr Flag<sfr::U1STA, bit::TRMT> TRMT{};
constexpr Flag<sfr::U1STA, bit::OERR> OERR{};
// ADC and NVM.
constexpr Flag<sfr::ADCON1, bit::ADON> ADON{};
constexpr Flag<sfr::NVMCON, bit::WR> WR{};
constexpr Flag<sfr::NVMCON, bit::WREN> WREN{};
constexpr Flag<sfr::NVMCON, bit::WRERR> WRERR{};
// Interrupts one at a time.
constexpr Flag<sfr::INTCON1, bit::NSTDIS> NSTDIS{};
}  // namespace flag

// NVMCON operations for the data EEPROM (DS70046 section "Data EEPROM").
constexpr uint16_t kNvmEraseWord = 0x4044;  // WREN | erase one word
constexpr uint16_t kNvmWriteWord = 0x4004;  // WREN | write one word
constexpr uint16_t kNvmKey1 = 0x55;
constexpr uint16_t kNvmKey2 = 0xAA;
// Data EEPROM: 1 KB at program address 0x7FFC00..0x7FFFFF.
constexpr uint16_t kEepromPage = 0x007F;     // TBLPAG / NVMADRU
constexpr uint16_t kEepromOffset = 0xFC00;  // first word
constexpr uint16_t kEepromWords = 512;

}  // namespace dspic
