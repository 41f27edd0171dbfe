#include "i2c.h"

#include "clock_config.h"
#include "sfr_names.h"

namespace host {

namespace {
constexpr uint64_t kNever = Scheduler::kNever;
}  // namespace

I2cMaster::I2cMaster(RegisterFile& regs, Scheduler& clock, InterruptController& irq,
                     Cmps03Slave& slave)
    : regs_(regs), clock_(clock), irq_(irq), slave_(slave) {
  for (uint16_t a : {sfr::I2CRCV, sfr::I2CTRN, sfr::I2CCON, sfr::I2CSTAT, sfr::TRISF, sfr::PORTF,
                     sfr::LATF}) {
    regs_.claim(a, this);
  }
  clock_.on(Scheduler::kI2c, [this] { complete(); });
  clock_.on(Scheduler::kI2cStart, [this] { transmit_step(); });
}

void I2cMaster::reset() {
  op_ = Op::kNone;
  tx_phase_ = 0;
  violations_ = 0;
  scl_held_by_slave_ = false;
}

uint64_t I2cMaster::bit_cycles() const {
  // DS70046: I2CBRG = Fcy/Fscl - Fcy/1111111 - 1, so one SCL period is
  // I2CBRG + 1 + Fcy/1111111 cycles.
  return uint64_t{regs_.at(sfr::I2CBRG)} + 1u + dspic::kFcy / 1111111u;
}

bool I2cMaster::busy() const {
  return op_ != Op::kNone || has(regs_.at(sfr::I2CSTAT), bit::TRSTAT) ||
         has(regs_.at(sfr::I2CSTAT), bit::TBF);
}

bool I2cMaster::sda_level() const {
  const bool master_low = !has(regs_.at(sfr::I2CCON), bit::I2CEN) &&
                          !has(regs_.at(sfr::TRISF), bit::RF2_SDA) &&
                          !has(regs_.at(sfr::LATF), bit::RF2_SDA);
  return !master_low && !slave_.holds_sda();
}

bool I2cMaster::scl_level() const {
  const bool master_low = !has(regs_.at(sfr::I2CCON), bit::I2CEN) &&
                          !has(regs_.at(sfr::TRISF), bit::RF3_SCL) &&
                          !has(regs_.at(sfr::LATF), bit::RF3_SCL);
  const bool slave_low = slave_.stretch_forever && scl_held_by_slave_;
  return !master_low && !slave_low;
}

uint16_t I2cMaster::peek(uint16_t address) const {
  if (address == sfr::PORTF) {
    uint16_t v = static_cast<uint16_t>(regs_.at(sfr::LATF) &
                                       ~(mask(bit::RF2_SDA) | mask(bit::RF3_SCL)));
    if (sda_level()) v |= mask(bit::RF2_SDA);
    if (scl_level()) v |= mask(bit::RF3_SCL);
    return v;
  }
  return regs_.at(address);
}

uint16_t I2cMaster::read(uint16_t address) {
  const uint16_t v = peek(address);
  if (address == sfr::I2CRCV) {
    regs_.at(sfr::I2CSTAT) = static_cast<uint16_t>(regs_.at(sfr::I2CSTAT) & ~mask(bit::RBF));
  }
  return v;
}

void I2cMaster::write(uint16_t address, uint16_t value) {
  const uint16_t old = regs_.at(address);
  switch (address) {
    case sfr::I2CCON:
      regs_.at(address) = value;
      control_written(old, value);
      return;
    case sfr::I2CSTAT: {
      // Only the error flags are writable (to clear them).
      const uint16_t writable = mask(bit::BCL) | mask(bit::IWCOL) | mask(bit::I2COV);
      regs_.at(address) = static_cast<uint16_t>((old & ~writable) | (value & writable));
      return;
    }
    case sfr::I2CTRN:
      transmit(static_cast<uint8_t>(value));
      return;
    case sfr::I2CRCV:
      return;  // read-only
    case sfr::TRISF:
    case sfr::LATF: {
      const uint16_t old_tris = regs_.at(sfr::TRISF), old_lat = regs_.at(sfr::LATF);
      regs_.at(address) = value;
      pins_written(old_tris, old_lat);
      return;
    }
    case sfr::PORTF: {
      const uint16_t old_lat = regs_.at(sfr::LATF);
      regs_.at(sfr::LATF) = value;  // writing PORT writes the latch
      pins_written(regs_.at(sfr::TRISF), old_lat);
      return;
    }
    default:
      regs_.at(address) = value;
  }
}

void I2cMaster::begin(Op op, uint64_t duration) {
  op_ = op;
  if (duration == kNever) {
    clock_.cancel(Scheduler::kI2c);
  } else {
    clock_.at(Scheduler::kI2c, clock_.now + duration);
  }
}

void I2cMaster::control_written(uint16_t old_value, uint16_t value) {
  if (!has(value, bit::I2CEN)) {
    if (has(old_value, bit::I2CEN)) {  // the module resets when disabled
      regs_.at(sfr::I2CSTAT) = 0;
      regs_.at(sfr::I2CCON) = static_cast<uint16_t>(value & ~0x1Fu);
      op_ = Op::kNone;
      tx_phase_ = 0;
      clock_.cancel(Scheduler::kI2c);
      clock_.cancel(Scheduler::kI2cStart);
    }
    return;
  }
  const uint16_t events = static_cast<uint16_t>(value & ~old_value & 0x1Fu);
  if (events == 0) return;
  const bool one_event = (events & (events - 1u)) == 0;
  if (!one_event || busy()) {
    // The FRM: the lower five bits cannot be set while an event is under
    // way; the write is ignored. A correct driver never does this.
    ++violations_;
    regs_.at(sfr::I2CCON) = static_cast<uint16_t>(regs_.at(sfr::I2CCON) & ~events);
    return;
  }
  const uint64_t bit_t = bit_cycles();
  const uint64_t byte_stretch = slave_.stretch_forever ? kNever : slave_.stretch_cycles;
  if (events & (mask(bit::SEN) | mask(bit::RSEN))) {
    if (!sda_level() || !scl_level()) {  // the bus is not free: collision
      regs_.at(sfr::I2CSTAT) |= mask(bit::BCL);
      regs_.at(sfr::I2CCON) = static_cast<uint16_t>(regs_.at(sfr::I2CCON) & ~events);
      irq_.raise(bit::MI2CI);
      return;
    }
    begin(has(events, bit::SEN) ? Op::kStart : Op::kRestart, bit_t);
  } else if (has(events, bit::PEN)) {
    begin(Op::kStop, bit_t);
  } else if (has(events, bit::RCEN)) {
    begin(Op::kReceive, byte_stretch == kNever ? kNever : 8 * bit_t + byte_stretch);
  } else if (has(events, bit::ACKEN)) {
    begin(Op::kAck, bit_t);
  }
}

void I2cMaster::transmit(uint8_t byte) {
  uint16_t& stat = regs_.at(sfr::I2CSTAT);
  if (!has(regs_.at(sfr::I2CCON), bit::I2CEN) || busy()) {
    stat |= mask(bit::IWCOL);  // the write is lost
    return;
  }
  regs_.at(sfr::I2CTRN) = byte;
  tx_byte_ = byte;
  stat |= mask(bit::TBF);
  op_ = Op::kTransmit;
  tx_phase_ = 0;
  clock_.at(Scheduler::kI2cStart, clock_.now + bit_cycles() / 2);
}

void I2cMaster::transmit_step() {
  uint16_t& stat = regs_.at(sfr::I2CSTAT);
  if (tx_phase_ == 0) {  // the first bit starts
    stat |= mask(bit::TRSTAT);
    tx_phase_ = 1;
    if (slave_.stretch_forever) {
      scl_held_by_slave_ = true;  // the bits never get clocked out
      return;
    }
    clock_.at(Scheduler::kI2cStart, clock_.now + 8 * bit_cycles());
    return;
  }
  stat = static_cast<uint16_t>(stat & ~mask(bit::TBF));  // eight bits sent
  clock_.at(Scheduler::kI2c, clock_.now + bit_cycles() + slave_.stretch_cycles);
}

void I2cMaster::complete() {
  uint16_t& con = regs_.at(sfr::I2CCON);
  uint16_t& stat = regs_.at(sfr::I2CSTAT);
  const Op op = op_;
  op_ = Op::kNone;
  switch (op) {
    case Op::kStart:
    case Op::kRestart:
      stat = static_cast<uint16_t>((stat | mask(bit::S)) & ~mask(bit::P));
      con = static_cast<uint16_t>(con & ~(mask(bit::SEN) | mask(bit::RSEN)));
      slave_.start();
      break;
    case Op::kStop:
      stat = static_cast<uint16_t>((stat | mask(bit::P)) & ~mask(bit::S));
      con = static_cast<uint16_t>(con & ~mask(bit::PEN));
      slave_.stop();
      break;
    case Op::kReceive: {
      const uint8_t b = slave_.read_byte();
      if (has(stat, bit::RBF)) {
        stat |= mask(bit::I2COV);  // the old byte was never read: this one is lost
      } else {
        regs_.at(sfr::I2CRCV) = b;
        stat |= mask(bit::RBF);
      }
      con = static_cast<uint16_t>(con & ~mask(bit::RCEN));
      break;
    }
    case Op::kAck:
      slave_.master_ack(!has(con, bit::ACKDT));
      con = static_cast<uint16_t>(con & ~mask(bit::ACKEN));
      break;
    case Op::kTransmit: {
      const bool ack = slave_.write_byte(tx_byte_);
      stat = static_cast<uint16_t>(stat & ~(mask(bit::TBF) | mask(bit::TRSTAT) | mask(bit::ACKSTAT)));
      if (!ack) stat |= mask(bit::ACKSTAT);
      tx_phase_ = 0;
      break;
    }
    case Op::kNone:
      return;
  }
  irq_.raise(bit::MI2CI);
}

void I2cMaster::pins_written(uint16_t old_tris, uint16_t old_lat) {
  // SCL driven by hand (bus recovery): each rising edge clocks the slave.
  const uint16_t tris = regs_.at(sfr::TRISF), lat = regs_.at(sfr::LATF);
  auto scl_low = [this](uint16_t t, uint16_t l) {
    return !has(regs_.at(sfr::I2CCON), bit::I2CEN) && !has(t, bit::RF3_SCL) &&
           !has(l, bit::RF3_SCL);
  };
  if (scl_low(old_tris, old_lat) && !scl_low(tris, lat)) slave_.scl_pulse();
}

}  // namespace host
