#include "compass/outputs.h"

#include "compass/angle.h"
#include "compass/fixed_point.h"
#include "compass/words.h"

namespace compass {
namespace {

static_assert(word::offset(word::Id::kHdm) == word::offset(word::Id::kHdg) + 4u * 1 &&
                  word::offset(word::Id::kHdt) == word::offset(word::Id::kHdg) + 4u * 2 &&
                  word::offset(word::Id::kThs) == word::offset(word::Id::kHdg) + 4u * 3 &&
                  word::offset(word::Id::kRot) == word::offset(word::Id::kHdg) + 4u * 4,
              "HDG, HDM, HDT, THS, ROT: three letters each, in Kind's order");

uint16_t period_of(const Settings& s, uint8_t kind) {
  return s.sentence_period_ms[kind < kSlotKinds ? kind : kSlotKinds - 1u];
}

bool card_is_set(const int16_t card[kDeviationPoints]) {
  for (uint8_t i = 0; i < kDeviationPoints; ++i) {
    if (card[i] != 0) return true;
  }
  return false;
}

COMPASS_NOINLINE int16_t wrapped_tenths(int32_t tenths) {
  return static_cast<int16_t>(static_cast<uint32_t>(wrap_cdeg(tenths * 10)) / 10u);
}

// XDR's tilt: cdeg to tenths, held to +/-limit.
COMPASS_NOINLINE int16_t tenths_within(int32_t cdeg, int16_t limit) {
  return static_cast<int16_t>(clamp32(div_round(cdeg, 10), -limit, limit));
}

}  // namespace

void Outputs::configure(const Settings& s, uint32_t line_baud) {
  every_cycle_slot_ = slots_every_cycle(line_baud);
  for (uint8_t k = 0; k < kKinds; ++k) countdown_[k] = 0;
  pending_ = 0;
  cycles_since_hdg_ = 0;
  valid_run_ = 0;
  rot_seeded_ = false;
  // a = T / (tau + T): tau in tenths of a second (validate: 1..600), T the
  // control period in ms.
  const int32_t t = s.control_period_ms, tau_ms = int32_t{s.rot_damping_ds} * 100;
  rot_alpha_q16_ = div_round(t * 65536, tau_ms + t);
}

void Outputs::update_rot(const ChainOutput& out, const Settings& s) {
  // The change since the last cycle, the short way round north, damped.
  // Valid once 8 cycles in a row had a heading.
  if (out.heading_valid && valid_run_ > 0) {
    // Vector mode: the heading tracker's own rate, which its beta already
    // smooths; else the change since the last cycle.
    const int32_t x = out.rate_valid ? clamp32(out.rate_scaled, -(int32_t{1} << 27), int32_t{1} << 27)
                                     : diff_cdeg(out.heading_cdeg, previous_cdeg_) * 4096;  // |x| < 2^27
    if (!rot_seeded_) {
      rot_state_ = x;
      rot_seeded_ = true;
    } else {
      rot_state_ += mul_shift<16>(x - rot_state_, rot_alpha_q16_);
    }
  } else {
    rot_seeded_ = false;
  }
  valid_run_ = out.heading_valid ? static_cast<uint8_t>(valid_run_ < 255 ? valid_run_ + 1 : 255) : 0;
  previous_cdeg_ = static_cast<uint16_t>(out.heading_cdeg);
  rot_valid_ = valid_run_ >= 8 && rot_seeded_;
  // 2^-12 cdeg per cycle to tenths of a degree per minute:
  // x 60000 / period / 10 / 4096.
  const int32_t rot = mul_div(rot_state_, 6000, int32_t{4096} * s.control_period_ms);
  rot_tenths_ = rot_valid_ ? static_cast<int16_t>(clamp32(rot, -32767, 32767)) : int16_t{0};
}

void Outputs::begin_cycle(const ChainOutput& out, const Settings& s, const Variation::Value& variation) {
  update_rot(out, s);
  const int16_t sensor = static_cast<int16_t>(cdeg_to_tenths(out.heading_cdeg));
  hdg_.heading = Tenths{out.heading_valid, sensor};
  // Without a card the deviation is not known: null, and magnetic = sensor.
  const bool card = card_is_set(s.deviation_tenths);
  hdg_.deviation = Tenths{out.heading_valid && card,
                          card ? deviation_tenths(s.deviation_tenths, out.heading_cdeg) : int16_t{0}};
  magnetic_ = Tenths{out.heading_valid, wrapped_tenths(int32_t{sensor} + hdg_.deviation.value)};
  hdg_.variation = Tenths{variation.valid, variation.tenths};
  true_ = Tenths{out.heading_valid && variation.valid,
                 wrapped_tenths(int32_t{magnetic_.value} + variation.tenths)};
  hdg_due_ = period_of(s, kHdg) != 0 && countdown_[kHdg] == 0;
  for (uint8_t k = 0; k < kKinds; ++k) {
    const uint16_t period = period_of(s, k);
    const uint8_t bit = static_cast<uint8_t>(1u << k);
    if (period == 0) {
      pending_ = static_cast<uint8_t>(pending_ & ~bit);
      continue;
    }
    if (countdown_[k] == 0) {
      pending_ = static_cast<uint8_t>(pending_ | bit);  // HDG's bit 0 is never read: HDG goes by hdg_due_
      countdown_[k] = static_cast<uint16_t>(period / s.control_period_ms);
    }
    --countdown_[k];
  }
  // Slots (settings.h), an alarm first. Where not every cycle is one, HDG
  // goes out in its cycle alone and the slot is the second cycle after it,
  // 40 ms on, while the next HDG is still 60 ms away.
  slot_open_ = every_cycle_slot_ || cycles_since_hdg_ == 1;  // HDG is never off (validate)
  cycles_since_hdg_ = hdg_due_ ? 0 : static_cast<uint16_t>(cycles_since_hdg_ < 0xFFFF ? cycles_since_hdg_ + 1 : 0xFFFF);
  cursor_ = 0;
  hdg_sent_ = false;
}

bool Outputs::next(nmea::SentenceBuilder& b, const ChainOutput& out, AlarmSet& alarms, const Utc& utc,
                   uint32_t now_ms, const Settings& s) {
  const bool bam = s.alerts == AlertLanguage::kBam;
  if (cursor_ == kHdg) {
    ++cursor_;
    if (bam) {
      // A period begins when its number's parity changes: ALC's 30 s (bit
      // 0), HBT's interval (bit 1); each then waits in pending_ (bits 6, 7).
      const uint8_t phase = static_cast<uint8_t>(((now_ms / kAlcPeriodMs) & 1u) |
                                                 (((now_ms / (uint32_t{s.hbt_s} * 1000u)) & 1u) << 1));
      const uint8_t begun = static_cast<uint8_t>((phase ^ bam_bits_) & (kAlcPhase | kHbtPhase));
      bam_bits_ = static_cast<uint8_t>(bam_bits_ ^ begun);
      pending_ = static_cast<uint8_t>(pending_ | begun << 6);
    }
    if (hdg_due_) {
      hdg_sent_ = true;
      return build_hdg(b, hdg_);
    }
  }
  if (!slot_open_) return false;
  slot_open_ = false;  // one sentence in the slot
  Alarm a;
  if (alarms.due(now_ms, a, bam)) {
    const bool utc_known = utc.known();
    const uint32_t utc_cs = utc_known ? utc.at(alarms.changed_ms(a)) : 0;
    alarms.announced(a, now_ms, bam);  // neither its condition nor its acknowledgement changes
    return build_alert(b, alarms, a, bam, utc_known, utc_cs);
  }
  // Of those waiting, the one due again soonest (earliest deadline first:
  // with no more due than slots come, none is still waiting when due
  // again, which would merge it with its next); a tie in the kinds' order.
  uint8_t k = kKinds;
  for (uint8_t j = kHdm; j < kKinds; ++j) {
    if ((pending_ & (1u << j)) != 0 && (k == kKinds || countdown_[j] < countdown_[k])) k = j;
  }
  if (k != kKinds) {
    pending_ = static_cast<uint8_t>(pending_ & ~(1u << k));
    if (k == kXdr) {
      return build_xdr(b, out.tilt_valid, tenths_within(out.pitch_cdeg, 1800), tenths_within(out.roll_cdeg, 1800));
    }
    // HDM, HDT, THS, ROT: build_hdm, build_hdt, build_ths (mode A) and
    // build_rot as sentences.cpp has them, their formatters a run from HDG.
    const bool rot = k == kRot;
    const Tenths& t = k == kHdm ? magnetic_ : true_;
    const bool valid = rot ? rot_valid_ : t.valid;
    return build_value_letter(b, word::kHdg + 4u * k, valid, rot ? int32_t{rot_tenths_} : int32_t{t.value},
                              k == kHdm ? 'M' : (k == kHdt ? 'T' : (valid ? 'A' : 'V')));
  }
  return bam && next_bam(b, alarms, s);
}

// ALC, then HBT, when due and nothing else waits. ALC waits while an ALF
// does, so that it lists what the ALFs last said; five alerts take two
// sentences, in two slots.
COMPASS_NOINLINE bool Outputs::next_bam(nmea::SentenceBuilder& b, AlarmSet& alarms, const Settings& s) {
  if ((pending_ & kAlcPending) != 0 && !alarms.announcing()) {
    // Four entries a sentence: all five listed take two, 001-004 then 005.
    const uint8_t listed = alarms.listed_mask();
    const bool two = listed == (1u << kAlarmCount) - 1u;
    const bool second = (bam_bits_ & kAlcSecondPart) != 0;
    if (second || !two) pending_ = static_cast<uint8_t>(pending_ & ~kAlcPending);
    bam_bits_ = static_cast<uint8_t>(second ? bam_bits_ & ~kAlcSecondPart : bam_bits_ | (two ? kAlcSecondPart : 0));
    return build_alc(b, two ? 2 : 1, second ? 2 : 1, alarms.alc_sequence(!second),
                     second ? 0x10u : (two ? 0x0Fu : listed), alarms.revisions());
  }
  if ((pending_ & kHbtPending) != 0) {
    pending_ = static_cast<uint8_t>(pending_ & ~kHbtPending);
    return build_hbt(b, s.hbt_s, hdg_.heading.valid, alarms.next_hbt_sequence());
  }
  return false;
}

}  // namespace compass
