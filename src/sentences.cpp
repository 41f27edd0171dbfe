#include "compass/sentences.h"

#include "compass/fixed_point.h"
#include "compass/settings.h"
#include "compass/words.h"

namespace compass {
namespace {

constexpr const char* kTalker = word::kHc;

// A signed angle as magnitude plus E/W, or two null fields.
void east_west_fields(nmea::SentenceBuilder& b, const Tenths& t) {
  if (!t.valid) {
    b.null_field();
    b.null_field();
    return;
  }
  const int32_t v = t.value;
  b.fixed_field(v < 0 ? -v : v, 1);
  b.char_field(v < 0 ? 'W' : 'E');
}

COMPASS_NOINLINE void heading_field(nmea::SentenceBuilder& b, const Tenths& t) { b.fixed_or_null_field(t.valid, t.value, 1); }

}  // namespace

bool build_hdg(nmea::SentenceBuilder& b, const HdgData& d) {
  b.start(kTalker, word::kHdg);
  heading_field(b, d.heading);
  east_west_fields(b, d.deviation);
  east_west_fields(b, d.variation);
  return b.finish();
}

// HDM, HDT, THS and ROT share one layout: a value (null when not valid)
// and a letter.
bool build_value_letter(nmea::SentenceBuilder& b, const char* formatter, bool valid, int32_t tenths, char letter) {
  b.start(kTalker, formatter);
  b.fixed_or_null_field(valid, tenths, 1);
  b.char_field(letter);
  return b.finish();
}

bool build_hdm(nmea::SentenceBuilder& b, const Tenths& magnetic) {
  return build_value_letter(b, word::kHdm, magnetic.valid, magnetic.value, 'M');
}

bool build_hdt(nmea::SentenceBuilder& b, const Tenths& true_heading) {
  return build_value_letter(b, word::kHdt, true_heading.valid, true_heading.value, 'T');
}

bool build_ths(nmea::SentenceBuilder& b, const Tenths& true_heading, char mode) {
  return build_value_letter(b, word::kThs, true_heading.valid, true_heading.value, true_heading.valid ? mode : 'V');
}

bool build_rot(nmea::SentenceBuilder& b, bool valid, int32_t tenths_per_minute) {
  return build_value_letter(b, word::kRot, valid, tenths_per_minute, valid ? 'A' : 'V');
}

namespace {

// hhmmss.ss, or null: ALR's and ALF's.
COMPASS_NOINLINE void utc_field(nmea::SentenceBuilder& b, bool utc_known, uint32_t utc_cs) {
  if (utc_known) {
    const uint32_t s = utc_cs / 100u;
    b.digits_field(s / 3600u * 10000u + s / 60u % 60u * 100u + s % 60u, 6);
    b.append_digits('.', utc_cs % 100u, 2);
  } else {
    b.null_field();
  }
}

// The unit's mnemonic and an identifier: ",KMZ,<identifier>".
COMPASS_NOINLINE void alert_id_fields(nmea::SentenceBuilder& b, int32_t identifier) {
  b.text_field(word::kKmz);
  b.fixed_field(identifier, 0);
}

// Alarm i's identifier, instance 1 and its revision: ALF's and each of
// ALC's entries ",KMZ,1000n,1,r".
COMPASS_NOINLINE void alert_entry_fields(nmea::SentenceBuilder& b, uint8_t i, uint8_t revision) {
  alert_id_fields(b, 10001 + int32_t{i});
  b.char_field('1');
  b.digits_field(revision, 1);
}

}  // namespace

namespace {

// ALR's alarm number, condition and acknowledgement.
inline void alr_fields(nmea::SentenceBuilder& b, uint16_t number, bool active, bool acknowledged) {
  b.digits_field(number, 3);
  b.char_field(active ? 'A' : 'V');
  b.char_field(acknowledged ? 'A' : 'V');
}

}  // namespace

bool build_alr(nmea::SentenceBuilder& b, bool utc_known, uint32_t utc_cs, uint16_t number,
               bool active, bool acknowledged, const char* text) {
  b.start(kTalker, word::kAlr);
  utc_field(b, utc_known, utc_cs);
  alr_fields(b, number, active, acknowledged);
  b.text_field(text);
  return b.finish();
}

bool build_alert(nmea::SentenceBuilder& b, AlarmSet& alarms, Alarm a, bool bam, bool utc_known, uint32_t utc_cs) {
  b.start(kTalker, bam ? word::kAlf : word::kAlr);
  if (bam) {
    b.char_field('1');
    b.char_field('1');
    b.digits_field(alarms.next_alf_sequence(), 1);
  }
  utc_field(b, utc_known, utc_cs);
  if (bam) {
    b.char_field('B');
    b.char_field(static_cast<uint8_t>(a) < kWarningCount ? 'W' : 'C');
    b.char_field(alarms.state(a));
    alert_entry_fields(b, static_cast<uint8_t>(a), alarms.revision(a));
    b.digits_field(alarms.escalation(a), 1);
  } else {
    alr_fields(b, alarm_number(a), alarms.active(a), alarms.acknowledged(a));
  }
  b.text_field(alarm_text(a));
  return b.finish();
}

bool build_alf(nmea::SentenceBuilder& b, AlarmSet& alarms, Alarm a, bool utc_known, uint32_t utc_cs) {
  return build_alert(b, alarms, a, true, utc_known, utc_cs);
}

bool build_alc(nmea::SentenceBuilder& b, uint8_t total, uint8_t number, uint8_t sequence, uint8_t entries,
               const uint8_t revisions[]) {
  b.start(kTalker, word::kAlc);
  b.digits_field(total, 2);
  b.digits_field(number, 2);
  b.digits_field(sequence, 2);
  uint8_t count = 0;
  for (uint8_t m = entries; m != 0; m = static_cast<uint8_t>(m >> 1)) count = static_cast<uint8_t>(count + (m & 1u));
  b.digits_field(count, 1);
  for (uint8_t i = 0; i < kAlarmCount; ++i) {
    if ((entries & (1u << i)) == 0) continue;
    alert_entry_fields(b, i, revisions[i]);
  }
  return b.finish();
}

bool build_arc(nmea::SentenceBuilder& b, int32_t identifier, int32_t instance, char command) {
  b.start(kTalker, word::kArc);
  b.null_field();
  alert_id_fields(b, identifier);
  b.fixed_or_null_field(instance != 0, instance, 0);
  b.char_field(command);
  return b.finish();
}

bool build_hbt(nmea::SentenceBuilder& b, uint8_t interval_s, bool normal, uint8_t sequence) {
  b.start(kTalker, word::kHbt);
  b.digits_field(interval_s, 1);
  b.char_field(normal ? 'A' : 'V');
  b.digits_field(sequence, 1);
  return b.finish();
}

bool build_xdr(nmea::SentenceBuilder& b, bool valid, int32_t pitch_tenths, int32_t roll_tenths) {
  b.start(kTalker, word::kXdr);
  b.char_field('A');
  b.fixed_or_null_field(valid, pitch_tenths, 1);
  b.char_field('D');
  b.text_field(word::kPtch);
  b.char_field('A');
  b.fixed_or_null_field(valid, roll_tenths, 1);
  b.char_field('D');
  b.text_field(word::kRoll);
  return b.finish();
}

bool build_raw(nmea::SentenceBuilder& b, const uint16_t words[8], uint8_t missing) {
  // The bit that makes each word null; flags go before the speed.
  static constexpr uint8_t kNullWhen[8] = {0, kRawNoFrontend, kRawNoFrontend, kRawNoFrontend,
                                           kRawNoPendulum, kRawNoPendulum, kRawNoSpeed, kRawNoVariation};
  b.start(word::kPkmzd, word::kPkmzd + 2);
  for (uint8_t i = 0; i < 8; ++i) {
    if (i == 6) b.hex_or_null_field(true, static_cast<uint16_t>(missing & (kRawNoFrontend | kRawNoPendulum)), 1);
    b.hex_or_null_field((missing & kNullWhen[i]) == 0, words[i]);
  }
  return b.finish();
}

bool build_txt(nmea::SentenceBuilder& b, const char* text, const char* word) {
  b.start(kTalker, word::kTxt);
  for (uint8_t i = 0; i < 3; ++i) b.digits_field(1, 2);  // sentence 1 of 1, message 1
  b.text_field(text);
  if (word != nullptr) b.append_text(' ', word);
  return b.finish();
}

}  // namespace compass
