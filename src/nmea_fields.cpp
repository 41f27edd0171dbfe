#include "compass/nmea_fields.h"

#include "compass/fixed_point.h"
#include "compass/nmea.h"
#include "compass/words.h"

namespace compass {
namespace nmea {
namespace {

int hex_value(char c) {
  return c >= '0' && c <= '9' ? c - '0' : (c >= 'A' && c <= 'F' ? c - 'A' + 10 : -1);
}

}  // namespace

COMPASS_NOINLINE bool Field::is(const char* s) const {
  uint8_t i = 0;
  for (; s[i] != '\0'; ++i) {
    if (i >= n || p[i] != s[i]) return false;
  }
  return i == n;
}

uint8_t Field::among(const char* first, uint8_t count) const {
  const char* w = first;
  uint8_t i = 0;
  for (; i < count && !is(w); ++i) w = word::word_after(w, 1);
  return i;
}

// k within the arrays by a mask (kMaxFields is a power of two): every
// caller asks a field below kMaxFields, which split() keeps.
static_assert((kMaxFields & (kMaxFields - 1u)) == 0, "a mask bounds k");
Field Sentence::masked(uint8_t k) const { return Field{line + at[k & (kMaxFields - 1u)], length[k & (kMaxFields - 1u)]}; }

bool Sentence::is(uint8_t k, const char* word) const { return masked(k).is(word); }

uint8_t Sentence::among(uint8_t k, const char* first, uint8_t choices) const { return masked(k).among(first, choices); }

Framing split(const char* line, uint8_t length, Sentence& out) {
  out.line = line;
  out.count = 0;
  out.too_many = false;
  for (uint8_t k = 0; k < kMaxFields; ++k) out.at[k] = out.length[k] = 0;
  if (length < 6 || (line[0] != '$' && line[0] != '!')) return Framing::kNotASentence;
  // Checksum: the XOR between $ and *, as two hex digits; required.
  uint8_t star = 0;
  while (star < length && line[star] != '*') ++star;
  if (star == length) return Framing::kChecksumMissing;
  if (star + 3 != length) return Framing::kChecksumMalformed;
  // Its two digits in one loop: hex_value's body once.
  int sent = 0;
  for (uint8_t k = 1; k <= 2; ++k) {
    const int h = hex_value(line[star + k]);
    if (h < 0) return Framing::kChecksumMalformed;
    sent = sent * 16 + h;
  }
  if (checksum(line + 1, line + star) != sent) return Framing::kChecksumMismatch;
  uint8_t start = 1;
  for (uint8_t i = 1; i <= star; ++i) {
    if (i == star || line[i] == ',') {
      if (out.count < kMaxFields) {
        out.at[out.count] = start;
        out.length[out.count++] = static_cast<uint8_t>(i - start);
      } else {
        out.too_many = true;
      }
      start = static_cast<uint8_t>(i + 1);
    }
  }
  return Framing::kOk;
}

bool parse_fixed(const char* p, uint8_t n, uint8_t decimals, int32_t& out, bool round_extra) {
  if (n == 0) return false;
  uint8_t i = 0;
  bool negative = false;
  if (p[0] == '-' || p[0] == '+') {
    negative = p[0] == '-';
    i = 1;
  }
  int32_t v = 0;
  uint8_t digits = 0, after = 0;
  bool point = false, round_up = false, extra = false;
  for (; i < n; ++i) {
    const char c = p[i];
    if (c == '.' && !point) {
      point = true;
      continue;
    }
    if (c < '0' || c > '9') return false;
    if (point && after >= decimals) {
      if (!round_extra) return false;
      if (!extra) round_up = c >= '5';  // the first digit dropped decides
      extra = true;
      continue;
    }
    if (digits >= 7) return false;
    if (point) ++after;
    v = v * 10 + (c - '0');
    ++digits;
  }
  if (digits == 0) return false;
  for (; after < decimals; ++after) v *= 10;
  if (round_up) ++v;
  out = negative ? -v : v;
  return true;
}

}  // namespace nmea
}  // namespace compass
