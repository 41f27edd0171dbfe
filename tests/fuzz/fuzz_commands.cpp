// libFuzzer target: any bytes as received lines into the command handler,
// the protection open and shut by the input itself. The settings must stay
// valid whatever arrives, and a reply, when there is one, must be a
// well-framed sentence of at most 82 characters.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "compass/commands.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  compass::Settings s = compass::kDefaultSettings;
  compass::Variation variation;
  compass::ShipSpeed speed;
  compass::Utc utc;
  compass::Protection protection;
  size_t start = 0;
  for (size_t i = 0; i <= size; ++i) {
    if (i == size || data[i] == '\n' || data[i] == '\r') {
      const size_t n = i - start;
      if (n > 0 && n <= 82) {
        const uint32_t now = static_cast<uint32_t>(i) * 100u;
        compass::CommandContext c{s,     variation, speed, utc, protection, (i & 64u) != 0,
                                  compass::port::ResetCause::kPowerOn, static_cast<uint8_t>(i & 15u), now, now,
                                  static_cast<uint16_t>(s.baud), compass::ShipSentenceResult{}};
        compass::nmea::SentenceBuilder reply;
        compass::handle_line(reinterpret_cast<const char*>(data + start), static_cast<uint8_t>(n), c, reply);
        if (compass::validate(s) != compass::SettingsError::kNone) std::abort();
        if (reply.size() != 0 && (reply.size() > 82 || reply.data()[0] != '$' ||
                                  std::memcmp(reply.data() + reply.size() - 2, "\r\n", 2) != 0)) {
          std::abort();
        }
      }
      start = i + 1;
    }
  }
  return 0;
}
