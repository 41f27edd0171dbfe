// Settings that survive power loss: two copies in the data EEPROM.
//
// A copy is: a layout word (magic and an explicit layout version), a
// fingerprint of the layout (every field's offset and size), a sequence
// number, the settings' bytes, and a CRC-16 over all of them. A copy of
// another layout, even one that only reorders fields of the same size, is
// not loaded: the defaults stand, with the calibration alarm. A save writes
// the copy the unit is not running on (SaveProgress::keep), the CRC last,
// one word per step: a power cut at any word leaves the other copy
// untouched and the one being written without a valid CRC, so power-up
// finds either the old settings or the new, never a mix.
// Storage is the board's (compass/port/board.h): read(word), write(word, value).
#pragma once

#include <stddef.h>
#include <stdint.h>

#include "compass/deviation_fit.h"
#include "compass/object_words.h"
#include "compass/settings.h"

namespace compass {

uint16_t crc16_ccitt(uint16_t crc, uint16_t word);

// Bump when a field's meaning or unit changes without its layout changing.
constexpr uint16_t kSettingsLayoutVersion = 4;
constexpr uint16_t kLayoutWord = static_cast<uint16_t>(0xC500u | kSettingsLayoutVersion);

// A sentence's period's offset: the same numbers as when each was a field
// of its own, so that the fingerprint and the saved copies stand.
constexpr uint16_t period_offset(uint8_t kind) {
  return static_cast<uint16_t>(offsetof(Settings, sentence_period_ms) + kind * sizeof(uint16_t));
}

// Every field's offset and size, in order: the fingerprint covers them.
constexpr uint16_t kLayoutList[] = {
    sizeof(Settings),
    offsetof(Settings, sensor), sizeof(SensorCalibration),
    offsetof(Settings, align_tenths), offsetof(Settings, deviation_tenths),
    offsetof(Settings, pitch), offsetof(Settings, roll), sizeof(PotAxisCalibration),
    offsetof(Settings, dip_cdeg), offsetof(Settings, arm_dm), offsetof(Settings, pend_fn_chz),
    offsetof(Settings, pend_zeta_pct), offsetof(Settings, baud), offsetof(Settings, mode),
    offsetof(Settings, pot_filter_shift), offsetof(Settings, heading_filter_shift),
    offsetof(Settings, vector_pot_filter_shift), offsetof(Settings, vector_heading_shift),
    offsetof(Settings, control_period_ms), period_offset(kHdgPeriod),
    period_offset(kHdmPeriod), period_offset(kHdtPeriod),
    period_offset(kThsPeriod), period_offset(kRotPeriod),
    period_offset(kXdrPeriod), period_offset(kRawPeriod), offsetof(Settings, rot_damping_ds),
    offsetof(Settings, manual_variation_set), offsetof(Settings, manual_variation_tenths),
    offsetof(Settings, rmc_lapse_s), offsetof(Settings, speed_lapse_s), offsetof(Settings, hbt_s),
    offsetof(Settings, alerts)};

constexpr uint16_t layout_fingerprint() {
  uint16_t h = 0x1D0F;
  for (uint16_t v : kLayoutList) h = static_cast<uint16_t>(h * 31u + v + 1u);
  return h;
}
constexpr uint16_t kLayoutFingerprint = layout_fingerprint();

constexpr uint16_t kSettingsWords = static_cast<uint16_t>((sizeof(Settings) + 1u) / 2u);
constexpr uint16_t kHeaderWords = 3u;  // layout, fingerprint, sequence
constexpr uint16_t kSlotWords = kSettingsWords + kHeaderWords + 1u;  // ..., CRC
constexpr uint16_t kSlotBase[2] = {0, 256};  // two halves of the 512 words
static_assert(kSlotWords <= 256, "a copy fits half the EEPROM");
// A calibration swing's fix records sit between the first copy and the
// second (deviation_fit.h).
static_assert(kFixRecordBase >= kSlotBase[0] + kSlotWords && kFixRecordBase + kFixRecordsWords <= kSlotBase[1],
              "the swing's records clear both copies");

// The settings as words, little-endian bytes, the last byte padded with 0
// (object_words.h).
inline uint16_t settings_word(const Settings& s, uint16_t i) { return object_word(&s, sizeof s, i); }
inline void set_settings_word(Settings& s, uint16_t i, uint16_t w) { set_object_word(&s, sizeof s, i, w); }

// A save under way: which copy, how far, and the CRC so far. Zero: none.
struct SaveProgress {
  const Settings* source = nullptr;
  uint16_t sequence = 0;
  uint16_t next = 0;
  uint16_t crc = 0;
  uint8_t slot = 0;
  // The copy the running settings were loaded from or last saved to, plus
  // one (0: none known). A save never overwrites it, even when it is the
  // older: its newer neighbour may be whole but refused by validate(), and
  // a save cut short over the only good copy would leave none.
  uint8_t keep = 0;
  bool failed = false;
  bool busy() const { return source != nullptr; }
};

template <class Storage>
struct SettingsStore {
  // The newest copy that is whole (its CRC) and valid (validate()) into
  // `out`: the older one when the newest is whole but refused, say by a
  // later firmware's stricter range. False when neither is both. `keep`
  // gets the copy taken, for SaveProgress::keep.
  static bool load(Settings& out, uint8_t& keep) {
    uint16_t seq[2] = {0, 0};
    const bool whole[2] = {valid(0, seq[0]), valid(1, seq[1])};
    // Newer by sequence, across its wrap.
    const uint8_t newest = whole[0] && whole[1] ? (static_cast<int16_t>(seq[1] - seq[0]) > 0 ? 1 : 0)
                                                : (whole[0] ? 0 : 1);
    for (uint8_t k = 0; k < 2; ++k) {
      const uint8_t slot = static_cast<uint8_t>(newest ^ k);
      if (!whole[slot]) continue;
      const uint16_t base = kSlotBase[slot];
      for (uint16_t i = 0; i < kSettingsWords; ++i) {
        set_settings_word(out, i, Storage::read(static_cast<uint16_t>(base + kHeaderWords + i)));
      }
      if (validate(out) == SettingsError::kNone) {
        keep = static_cast<uint8_t>(slot + 1u);
        return true;
      }
    }
    return false;
  }

  // Starts a save of `s` (which must not change until it finishes) over the
  // copy p.keep does not name, else over the older or broken one.
  static void begin(SaveProgress& p, const Settings& s) {
    // valid() leaves a broken copy's sequence 0.
    uint16_t seq0 = 0, seq1 = 0;
    const bool v0 = valid(0, seq0), v1 = valid(1, seq1);
    // The first copy is the newer valid one: valid, and the second broken
    // or not newer (by sequence, across its wrap).
    const bool first_newer = v0 && (!v1 || static_cast<int16_t>(seq0 - seq1) >= 0);
    p.slot = p.keep != 0 ? static_cast<uint8_t>(2u - p.keep) : (first_newer ? 1 : 0);
    p.sequence = static_cast<uint16_t>((first_newer ? seq0 : seq1) + 1u);
    p.source = &s;
    p.next = 0;
    p.crc = 0xFFFF;
    p.failed = false;
  }

  // Writes the next word. True when the save has ended (see p.failed).
  static bool step(SaveProgress& p) {
    if (p.source == nullptr) return true;
    const uint16_t n = p.next;
    const uint16_t word = n == 0   ? kLayoutWord
                          : n == 1 ? kLayoutFingerprint
                          : n == 2 ? p.sequence
                          : n < kSlotWords - 1u ? settings_word(*p.source, static_cast<uint16_t>(n - kHeaderWords))
                                                : p.crc;
    if (n < kSlotWords - 1u) p.crc = crc16_ccitt(p.crc, word);
    if (!Storage::write(static_cast<uint16_t>(kSlotBase[p.slot] + n), word)) {
      p.failed = true;
      p.source = nullptr;
      return true;
    }
    if (++p.next == kSlotWords) {
      p.source = nullptr;
      p.keep = static_cast<uint8_t>(p.slot + 1u);  // the new copy is now the one to keep
    }
    return p.source == nullptr;
  }

 private:
  static bool valid(uint8_t slot, uint16_t& sequence) {
    const uint16_t base = kSlotBase[slot];
    if (Storage::read(base) != kLayoutWord) return false;
    if (Storage::read(static_cast<uint16_t>(base + 1u)) != kLayoutFingerprint) return false;
    uint16_t crc = 0xFFFF;
    for (uint16_t i = 0; i < kSlotWords - 1u; ++i) {
      crc = crc16_ccitt(crc, Storage::read(static_cast<uint16_t>(base + i)));
    }
    if (crc != Storage::read(static_cast<uint16_t>(base + kSlotWords - 1u))) return false;
    sequence = Storage::read(static_cast<uint16_t>(base + 2u));
    return true;
  }
};

}  // namespace compass
