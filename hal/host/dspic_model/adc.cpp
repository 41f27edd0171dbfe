#include "adc.h"

#include <algorithm>
#include <vector>

#include "sfr_names.h"

namespace host {

Adc::Adc(RegisterFile& regs, Scheduler& clock, InterruptController& irq)
    : regs_(regs), clock_(clock), irq_(irq) {
  for (uint8_t n = 0; n < 16; ++n) regs_.claim(sfr::adcbuf(n), this);
  regs_.claim(sfr::ADCON1, this);
}

void Adc::reset() {
  index_ = scan_pos_ = 0;
  analog = nullptr;
  converts = nullptr;
}

void Adc::write(uint16_t address, uint16_t value) {
  if (address != sfr::ADCON1) return;  // the result buffers are read-only
  const uint16_t old = regs_.at(address);
  regs_.at(address) = value;
  if (has(value, bit::ADON) != has(old, bit::ADON)) {
    index_ = 0;
    scan_pos_ = 0;
  }
}

void Adc::convert() {
  const uint16_t con1 = regs_.at(sfr::ADCON1);
  const bool timer3_triggered = ((con1 >> bit::SSRC) & 7u) == 2u;
  if (!has(con1, bit::ADON) || !timer3_triggered || !has(con1, bit::ASAM)) return;
  if (converts && !converts(clock_.now)) return;
  const uint16_t con2 = regs_.at(sfr::ADCON2);
  uint8_t channel = static_cast<uint8_t>(regs_.at(sfr::ADCHS) & 0x0Fu);
  if (has(con2, bit::CSCNA)) {
    std::vector<uint8_t> scan;
    for (uint8_t c = 0; c < 16; ++c) {
      if (regs_.at(sfr::ADCSSL) & mask(c)) scan.push_back(c);
    }
    if (scan.empty()) return;
    channel = scan[scan_pos_ % scan.size()];
    scan_pos_ = static_cast<uint8_t>((scan_pos_ + 1u) % scan.size());
  }
  const bool analog_pin = !has(regs_.at(sfr::ADPCFG), channel);
  const uint16_t value =
      analog_pin && analog ? std::min<uint16_t>(analog(channel, clock_.now), 1023) : 0;
  regs_.at(sfr::adcbuf(index_)) = value;
  regs_.at(sfr::ADCON1) |= mask(bit::DONE);
  const uint8_t per_interrupt = static_cast<uint8_t>(((con2 >> bit::SMPI) & 0x0Fu) + 1u);
  if (++index_ >= per_interrupt) {
    index_ = 0;
    irq_.raise(bit::ADI);
  }
}

}  // namespace host
