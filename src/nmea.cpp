#include "compass/nmea.h"

#include "compass/fixed_point.h"

namespace compass {
namespace nmea {
namespace {

char hex_digit(uint8_t nibble) {
  return static_cast<char>(nibble < 10 ? '0' + nibble : 'A' + (nibble - 10));
}

}  // namespace

uint8_t checksum(const char* begin, const char* end) {
  uint8_t sum = 0;
  for (const char* p = begin; p != end; ++p) {
    sum = static_cast<uint8_t>(sum ^ static_cast<uint8_t>(*p));
  }
  return sum;
}

COMPASS_NOINLINE void SentenceBuilder::put(char c) {
  if (len_ < kMaxSentenceLength) {
    buf_[len_++] = c;
  } else {
    overflow_ = true;
  }
}

void SentenceBuilder::put_unsigned(uint32_t v, uint8_t min_digits) {
  char digits[10];
  uint8_t n = 0;
  do {
    digits[n++] = static_cast<char>('0' + v % 10u);
    v /= 10u;
  } while (v != 0 || n < min_digits);
  while (n > 0) put(digits[--n]);
}

void SentenceBuilder::start(const char* talker, const char* formatter) {
  len_ = 0;
  overflow_ = false;
  put('$');
  for (uint8_t i = 0; i < 2; ++i) put(talker[i]);
  for (uint8_t i = 0; i < 3; ++i) put(formatter[i]);
}

void SentenceBuilder::null_field() { put(','); }

COMPASS_NOINLINE void SentenceBuilder::put_hex(uint16_t value, uint8_t digits) {
  while (digits-- != 0) put(hex_digit(static_cast<uint8_t>((value >> (4u * digits)) & 0x0Fu)));
}

void SentenceBuilder::hex_or_null_field(bool known, uint16_t value, uint8_t digits) {
  put(',');
  if (known) put_hex(value, digits);
}

void SentenceBuilder::fixed_or_null_field(bool known, int32_t value, uint8_t decimals) {
  if (known) {
    fixed_field(value, decimals);
  } else {
    null_field();
  }
}

void SentenceBuilder::char_field(char c) {
  put(',');
  put(c);
}

void SentenceBuilder::digits_field(uint32_t value, uint8_t digits) { append_digits(',', value, digits); }

COMPASS_NOINLINE void SentenceBuilder::append_digits(char separator, uint32_t value, uint8_t digits) {
  put(separator);
  put_unsigned(value, digits);
}

void SentenceBuilder::text_field(const char* text) { append_text(',', text); }

void SentenceBuilder::append_text(char separator, const char* text) {
  put(separator);
  // The reserved characters besides '~' (0x7E, with what lies above it,
  // and what lies below 0x20: out of the printable range).
  static const char kReserved[] = "$*,!\\^";
  for (const char* p = text; *p != '\0'; ++p) {
    const char c = *p;
    bool reserved = c < 0x20 || c >= 0x7E;
    for (const char* q = kReserved; !reserved && *q != '\0'; ++q) reserved = c == *q;
    put(reserved ? ' ' : c);
  }
}

void SentenceBuilder::fixed_field(int32_t value, uint8_t decimals) {
  put(',');
  // Negate in unsigned arithmetic: -INT32_MIN does not fit an int32_t.
  uint32_t magnitude = static_cast<uint32_t>(value);
  if (value < 0) {
    put('-');
    magnitude = 0u - magnitude;
  }
  uint32_t scale = 1;
  for (uint8_t i = 0; i < decimals; ++i) scale *= 10u;
  put_unsigned(magnitude / scale, 1);
  if (decimals > 0) {
    put('.');
    put_unsigned(magnitude % scale, decimals);
  }
}

bool SentenceBuilder::finish() {
  const uint8_t sum = checksum(buf_ + 1, buf_ + len_);
  put('*');
  put_hex(sum, 2);
  put('\r');
  put('\n');
  if (overflow_) len_ = 0;
  return !overflow_;
}

}  // namespace nmea
}  // namespace compass
