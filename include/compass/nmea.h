// IEC 61162-1 / NMEA 0183 sentence building into a fixed buffer.
//
// A sentence is "$" + talker (2) + formatter (3) + ",field"... + "*hh\r\n",
// at most 82 characters in all. The checksum is the XOR of every character
// between "$" and "*", written as two upper-case hex digits.
#pragma once

#include <stddef.h>
#include <stdint.h>

namespace compass {
namespace nmea {

constexpr uint8_t kMaxSentenceLength = 82;  // including CR LF

class SentenceBuilder {
 public:
  // Starts "$TTFFF". talker is 2 characters, formatter 3.
  void start(const char* talker, const char* formatter);
  // ",": a null field.
  void null_field();
  // ",<value with `decimals` digits after the point>", e.g. 2221 with 1
  // decimal writes "222.1" and -5 writes "-0.5".
  void fixed_field(int32_t value, uint8_t decimals);
  // fixed_field when the value is known, else a null field: no stale data.
  void fixed_or_null_field(bool known, int32_t value, uint8_t decimals);
  void char_field(char c);
  // ",<value with at least `digits` digits, zero padded>", e.g. "001".
  void digits_field(uint32_t value, uint8_t digits);
  // ",<value in `digits` upper-case hex digits>" (its low 4 x digits
  // bits: "0E0F" for 3599, "FFCE" for -50) when known, else a null field.
  void hex_or_null_field(bool known, uint16_t value, uint8_t digits = 4);
  // Appends `separator` and `value` zero padded to `digits`, within the
  // current field (the ".ss" of a time).
  void append_digits(char separator, uint32_t value, uint8_t digits);
  // ",<text>": printable characters only; reserved ones (IEC 61162-1:
  // $ * , ! \ ^ ~ CR LF) become spaces.
  void text_field(const char* text);
  // Appends `separator` and `text` within the current field, as text_field.
  void append_text(char separator, const char* text);
  // Appends "*hh\r\n". False if the sentence did not fit in 82 characters;
  // the buffer then holds no sentence and must not be sent.
  bool finish();

  void clear() { len_ = 0; }
  const char* data() const { return buf_; }
  uint8_t size() const { return len_; }

 private:
  void put(char c);
  void put_unsigned(uint32_t v, uint8_t min_digits);
  // `digits` upper-case hex digits of value's low 4 x digits bits.
  void put_hex(uint16_t value, uint8_t digits);

  char buf_[kMaxSentenceLength];
  uint8_t len_ = 0;
  bool overflow_ = false;
};

// XOR of the characters strictly between '$' (or '!') and '*'.
uint8_t checksum(const char* begin, const char* end);

}  // namespace nmea
}  // namespace compass
