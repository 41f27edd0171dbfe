// libFuzzer target: any samples, fixes and finish into a calibration
// session. Garbage must be refused, never trap (UBSan and ASan watch every
// product and index); an accepted calibration must pass the plausibility
// gates that the settings' validation holds it to; and the finish must end
// within its bound of steps.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "compass/calibration.h"
#include "compass/settings.h"
#include "ram_storage.h"

namespace {

using Storage = testsupport::RamStorage;

int16_t take16(const uint8_t*& p, const uint8_t* end) {
  if (end - p < 2) return 0;
  int16_t v;
  std::memcpy(&v, p, 2);
  p += 2;
  return v;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static compass::CalibrationSession session;  // as in the firmware: static, reused
  session.start();
  const uint8_t* p = data;
  const uint8_t* end = data + size;
  // Records of 7 bytes: kind, s1, s2, bearing; a fix adds vn, ve.
  while (end - p >= 7) {
    const uint8_t kind = *p++;
    const int16_t s1 = take16(p, end), s2 = take16(p, end);
    const uint16_t bearing = static_cast<uint16_t>(take16(p, end));
    if ((kind & 7u) == 0) {
      const int32_t vn = take16(p, end), ve = take16(p, end);
      session.add_fix(Storage{}, s1, s2, bearing, vn, ve);
      // As the firmware's background passes write a record between two
      // fixes; every fourth is left waiting, so that fixes meet it too.
      if (kind % 4u != 0) {
        while (session.write_back(Storage{})) {
        }
      }
    } else {
      session.add(s1, s2, static_cast<uint16_t>(bearing % 3600u));
    }
  }
  const compass::CalibrationMethod method =
      size > 0 && (data[0] & 1u) ? compass::CalibrationMethod::kPaperMinMax : compass::CalibrationMethod::kEllipseFit;
  session.begin_finish(method, static_cast<int16_t>(size % 301) - 150);
  uint16_t steps = 0;
  while (!session.step(Storage{})) {
    if (++steps > 400) std::abort();  // the finish must be bounded
    (void)session.write_back(Storage{});
  }
  const compass::CalibrationResult& r = session.result();
  if (r.verdict == compass::CalibrationVerdict::kOk && !compass::sensor_calibration_plausible(r.fitted)) {
    std::abort();
  }
  return 0;
}
