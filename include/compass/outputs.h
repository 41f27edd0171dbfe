// Which sentences a control cycle sends, and what they carry: HDG, HDM,
// HDT, THS, ROT and XDR at their set periods, and ALR as the alarms
// require. Invalid data goes out as null fields, never as the last good
// value.
#pragma once

#include <stdint.h>

#include "compass/alarms.h"
#include "compass/corrections.h"
#include "compass/heading_chain.h"
#include "compass/nmea.h"
#include "compass/sentences.h"
#include "compass/settings.h"
#include "compass/ship_inputs.h"

namespace compass {

class Outputs {
 public:
  // Starts every sentence's schedule afresh (each is due in the first
  // cycle) and takes ROT's damping from the settings; the slots are those
  // of the line as it is open (line_baud), which BAUD changes only at the
  // next start.
  void configure(const Settings& s, uint32_t line_baud);

  // Once per control cycle, with the chain's output and the variation now.
  void begin_cycle(const ChainOutput& out, const Settings& s, const Variation::Value& variation);
  // This cycle carries HDG alone: its slot's sentence waits for a later
  // one (a command's reply needs the transmitter's room).
  void hold_slot() { slot_open_ = false; }
  // Builds the next sentence due in this cycle, of the chain's output
  // that began it, an alarm's ALR first (dated by `utc` when it is
  // known); false when none is left.
  // With BAM (s.alerts): ALF in the alarm's place, and ALC every 30 s and
  // HBT every HBT seconds each in a slot of its own, after the others.
  bool next(nmea::SentenceBuilder& b, const ChainOutput& out, AlarmSet& alarms, const Utc& utc, uint32_t now_ms,
            const Settings& s);

  // The values of the cycle, for the trace and the tests.
  const Tenths& sensor() const { return hdg_.heading; }
  const Tenths& magnetic() const { return magnetic_; }
  const Tenths& true_heading() const { return true_; }
  bool rot_valid() const { return rot_valid_; }
  int32_t rot_tenths_per_minute() const { return rot_tenths_; }
  bool hdg_sent() const { return hdg_sent_; }

 private:
  enum Kind : uint8_t { kHdg = 0, kHdm, kHdt, kThs, kRot, kXdr, kKinds };
  // BAM's two, in pending_'s last bits; their times from the clock's
  // 30 s and HBT-second grid (bam_bits_ keeps the parity of each period).
  enum : uint8_t { kAlcPending = 1u << 6, kHbtPending = 1u << 7 };
  enum : uint8_t { kAlcPhase = 1u << 0, kHbtPhase = 1u << 1, kAlcSecondPart = 1u << 2 };
  static_assert(kKinds <= 6, "pending_ holds a bit a kind, and ALC's and HBT's");
  bool next_bam(nmea::SentenceBuilder& b, AlarmSet& alarms, const Settings& s);
  static_assert(kKinds == kSlotKinds, "a period for each kind, in its order (settings.h)");
  void update_rot(const ChainOutput& out, const Settings& s);

  uint16_t countdown_[kKinds] = {};
  uint16_t cycles_since_hdg_ = 0;
  bool hdg_due_ = false;   // HDG goes out this cycle
  uint8_t pending_ = 0;    // bit k: kind k was due and waits for its slot (HDG's, bit 0, unread)
  uint8_t cursor_ = 0;
  bool slot_open_ = false;     // this cycle may still carry one sentence besides HDG
  bool every_cycle_slot_ = false;  // slots_every_cycle(line_baud)
  bool hdg_sent_ = false;
  // ROT's flags, with the others: no padding between.
  bool rot_seeded_ = false;
  uint8_t valid_run_ = 0;
  bool rot_valid_ = false;
  uint8_t bam_bits_ = 0;
  HdgData hdg_{};  // the sensor's heading, the deviation and the variation: HDG as it goes out
  Tenths magnetic_{}, true_{};
  // ROT: the per-cycle change of the heading, damped by a first-order
  // filter of time constant ROTDAMP: y += a (x - y), a = T / (tau + T) in
  // Q16, the rate kept in 2^-12 centidegrees a cycle.
  int32_t rot_state_ = 0;
  int32_t rot_alpha_q16_ = 0;
  uint16_t previous_cdeg_ = 0;  // [0, 36000): read only after a valid cycle
  int16_t rot_tenths_ = 0;  // held within +/-3276.7 deg/min
};

}  // namespace compass
