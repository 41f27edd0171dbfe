// libFuzzer target: the heading chain, sea compensation included, on any
// settings the firmware can hold and any samples a board can give. The
// settings come from the input one field at a time, and a field that
// validate() refuses is put back (the firmware never holds one: commands
// and the EEPROM load both validate). Then every cycle's inputs are free:
// any sensor words, pot readings, bearings, speeds, gaps and outages.
// Nothing may trap (UBSan and ASan watch every product, shift and index),
// and a valid heading must lie on the card.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "compass/heading_chain.h"
#include "compass/settings.h"

namespace {

struct Reader {
  const uint8_t* p;
  const uint8_t* end;
  uint16_t u16() {
    if (end - p < 2) {
      p = end;
      return 0;
    }
    uint16_t v;
    std::memcpy(&v, p, 2);
    p += 2;
    return v;
  }
  uint8_t u8() { return p < end ? *p++ : 0; }
  bool more(ptrdiff_t n) const { return end - p >= n; }
};

// Sets one field from the input, and keeps it only if the settings stay
// valid.
template <typename T>
void try_field(compass::Settings& s, T& field, T value) {
  const T before = field;
  field = value;
  if (compass::validate(s) != compass::SettingsError::kNone) field = before;
}

compass::Settings settings_from(Reader& in) {
  compass::Settings s = compass::kDefaultSettings;
  const uint8_t mode = in.u8() % 3;
  try_field(s, s.mode, static_cast<compass::HeadingMode>(mode));
  try_field(s, s.dip_cdeg, static_cast<int16_t>(in.u16()));
  for (int16_t& a : s.arm_dm) try_field(s, a, static_cast<int16_t>(static_cast<int16_t>(in.u16()) % 1001));
  try_field(s, s.pend_fn_chz, static_cast<uint16_t>(in.u16() % 600));
  try_field(s, s.pend_zeta_pct, static_cast<uint16_t>(in.u16() % 250));
  try_field(s, s.align_tenths, static_cast<int16_t>(static_cast<int16_t>(in.u16()) % 1801));
  try_field(s, s.vector_heading_shift, static_cast<uint8_t>(in.u8() % 8));
  try_field(s, s.vector_pot_filter_shift, static_cast<uint8_t>(in.u8() % 8));
  try_field(s, s.pitch.level_counts, static_cast<uint16_t>(in.u16() % 1024));
  try_field(s, s.roll.level_counts, static_cast<uint16_t>(in.u16() % 1024));
  try_field(s, s.pitch.gain_counts_per_deg_x10, static_cast<int16_t>(static_cast<int16_t>(in.u16()) % 2001));
  try_field(s, s.roll.gain_counts_per_deg_x10, static_cast<int16_t>(static_cast<int16_t>(in.u16()) % 2001));
  if (in.u8() & 1u) {
    compass::SensorCalibration c = s.sensor;
    c.offset1 = static_cast<int16_t>(in.u16());
    c.offset2 = static_cast<int16_t>(in.u16());
    c.g11_q16 = static_cast<int32_t>(in.u16()) << 4;
    c.g21_q16 = static_cast<int16_t>(in.u16()) * 4;
    c.g22_q16 = static_cast<int32_t>(in.u16()) << 4;
    c.field = static_cast<uint16_t>(compass::kCalibratedField);
    try_field(s, s.sensor, c);
  }
  return s;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  Reader in{data, data + size};
  static compass::Settings settings;  // outlives the chain, as in the firmware
  settings = settings_from(in);
  static compass::HeadingChain chain(settings);
  chain.restart(settings);
  uint32_t t = 0;
  // Records of 13 bytes: flags, gap, bearing, sensor 1 and 2, pot x and y, speed.
  while (in.more(13)) {
    const uint8_t flags = in.u8();
    t += 1u + (flags & 0x80u ? in.u8() * 10u : 19u);
    compass::ChainInput c{};
    c.t_ms = t;
    c.frontend_ok = (flags & 1u) != 0;
    c.pendulum_ok = (flags & 2u) != 0;
    c.bearing_tenths = in.u16();
    c.sensor1 = static_cast<int16_t>(in.u16());
    c.sensor2 = static_cast<int16_t>(in.u16());
    c.pot_x_q4 = in.u16();
    c.pot_y_q4 = in.u16();
    c.speed_cm_s = flags & 4u ? in.u16() : 0;
    const compass::ChainOutput& out = chain.step(c);
    if (out.heading_valid && (out.heading_cdeg < 0 || out.heading_cdeg >= 36000)) std::abort();
  }
  return 0;
}
