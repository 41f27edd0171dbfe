// The other talkers' sentences the compass reads: RMC (variation, UTC,
// course and speed over ground), VTG (course and speed over ground), VHW
// (speed through water), ACK (an alarm acknowledged) and ACN (a BAM alert
// command). Only valid data
// is taken: an RMC with status V or mode N, E or S is refused, as is a VTG
// with mode N, E or S.
#pragma once

#include <stdint.h>

#include "compass/nmea_fields.h"
#include "compass/ship_inputs.h"

namespace compass {

// A valid ACN addressed to the unit (docs/alerts.md §3): one of its
// alerts, every alert (identifier 0), or one of its range (mnemonic KMZ)
// that it does not have, which is refused with ARC.
enum : uint8_t { kAcnEveryAlert = 0xFE, kAcnNotOurs = 0xFF };
struct AlertCommand {
  int32_t identifier;  // as received, for ARC
  int32_t instance;    // 0: null
  uint8_t target;      // the Alarm's index, kAcnEveryAlert or kAcnNotOurs
};

struct ShipSentenceResult {
  bool fix;             // an RMC or VTG gave course and speed: `gnss`
  char alert_command;   // an ACN's command (A, Q, O, S): `alert`; 0: none
  union {               // one sentence gives one or the other: no bytes more on the command path's stack
    GnssFix gnss;
    AlertCommand alert;
  };
  uint16_t acknowledged;  // ACK's alarm number, 0: none
};

// `at_ms` is when the sentence's '$' arrived. What it gave goes into `r`
// (cleared first): a result returned would be a second copy on the stack
// of the firmware's deepest path.
void read_ship_sentence(const nmea::Sentence& s, uint32_t at_ms, Variation& variation, ShipSpeed& speed, Utc& utc,
                        ShipSentenceResult& r);

}  // namespace compass
