#include "compass/ship_sentences.h"

#include "compass/corrections.h"

namespace compass {
namespace {

using nmea::Field;
using nmea::parse_fixed;

bool formatter(const Field& address, const char* f) {
  return address.n == 5 && address.p[2] == f[0] && address.p[3] == f[1] && address.p[4] == f[2];
}

// FAA mode (NMEA 2.3 on): N not valid, E estimated, S simulator.
bool mode_refused(const Field& mode) { return mode.is("N") || mode.is("E") || mode.is("S"); }

// hhmmss[.ss] to centiseconds of the day.
bool parse_utc(const Field& f, uint32_t& cs) {
  if (f.n < 6) return false;
  for (uint8_t i = 0; i < 6; ++i) {
    if (f.p[i] < '0' || f.p[i] > '9') return false;
  }
  const uint32_t hh = uint32_t(f.p[0] - '0') * 10u + uint32_t(f.p[1] - '0');
  const uint32_t mm = uint32_t(f.p[2] - '0') * 10u + uint32_t(f.p[3] - '0');
  const Field sec{f.p + 4, static_cast<uint8_t>(f.n - 4)};
  int32_t ss_x100 = 0;
  if (hh > 23 || mm > 59 || !parse_fixed(sec, 2, ss_x100, true) || ss_x100 < 0 || ss_x100 >= 6100) {
    return false;
  }
  cs = (hh * 3600u + mm * 60u) * 100u + static_cast<uint32_t>(ss_x100);
  return true;
}

// Course (degrees true) and speed (knots) over ground, as a fix.
bool parse_ground(const Field& course, const Field& knots, uint32_t at_ms, GnssFix& fix) {
  int32_t cog_x100 = 0, kn_x100 = 0;
  if (!parse_fixed(course, 2, cog_x100, true) || !parse_fixed(knots, 2, kn_x100, true)) return false;
  if (cog_x100 < 0 || cog_x100 > 36000 || kn_x100 < 0 || kn_x100 > 6000) return false;
  fix = GnssFix{at_ms, cog_x100 == 36000 ? 0 : cog_x100, ShipSpeed::knots_x100_to_cm_s(kn_x100)};
  return true;
}

}  // namespace

ShipSentenceResult read_ship_sentence(const nmea::Sentence& s, uint32_t at_ms, Variation& variation,
                                      ShipSpeed& speed, Utc& utc) {
  ShipSentenceResult r{};
  const uint8_t n = s.count;
  if (n == 0) return r;
  const Field address = s.field(0);
  if (formatter(address, "RMC")) {
    // 1 UTC, 2 status, 3-6 position, 7 speed kn, 8 course true, 9 date,
    // 10 variation, 11 E/W, 12 mode (2.3), 13 navigational status (4.10).
    if (n < 12 || !s.field(2).is("A") || (n > 12 && mode_refused(s.field(12)))) return r;
    uint32_t cs = 0;
    if (parse_utc(s.field(1), cs)) utc.set(cs, at_ms);
    int32_t var = 0;
    if (!s.field(10).empty() && parse_fixed(s.field(10), 1, var, true) && var >= 0 &&
        var <= kMaxVariationTenths && (s.field(11).is("E") || s.field(11).is("W"))) {
      variation.from_rmc(static_cast<int16_t>(s.field(11).is("W") ? -var : var), at_ms);
    }
    if (parse_ground(s.field(8), s.field(7), at_ms, r.gnss)) {
      r.fix = true;
      speed.over_ground(r.gnss.speed_cm_s, at_ms, ShipSpeed::Source::kRmc);
    }
  } else if (formatter(address, "VTG")) {
    // 1 course true, 2 T, 3 course magnetic, 4 M, 5 speed kn, 6 N, 7 km/h, 8 K, 9 mode.
    if (n < 9 || (n > 9 && mode_refused(s.field(9)))) return r;
    if (parse_ground(s.field(1), s.field(5), at_ms, r.gnss)) {
      r.fix = true;
      speed.over_ground(r.gnss.speed_cm_s, at_ms, ShipSpeed::Source::kVtg);
    }
  } else if (formatter(address, "VHW")) {
    // 1 heading true, 2 T, 3 heading magnetic, 4 M, 5 speed through water kn, 6 N, 7 km/h, 8 K.
    int32_t kn_x100 = 0;
    if (n >= 7 && parse_fixed(s.field(5), 2, kn_x100, true) && kn_x100 >= 0 && kn_x100 <= 6000) {
      speed.through_water(ShipSpeed::knots_x100_to_cm_s(kn_x100), at_ms);
    }
  } else if (formatter(address, "ACK")) {
    int32_t id = 0;
    if (n >= 2 && parse_fixed(s.field(1), 0, id) && id > 0 && id < 1000) {
      r.acknowledged = static_cast<uint16_t>(id);
    }
  }
  return r;
}

}  // namespace compass
