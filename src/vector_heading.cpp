#include "compass/vector_heading.h"

#include "compass/fixed_point.h"
#include "compass/trig.h"

namespace compass {
namespace {

constexpr uint8_t kQ = 30;

int32_t mul_q30(int32_t a, int32_t b_q30) { return mul_shift<kQ>(a, b_q30); }

}  // namespace

int32_t vertical_field(int32_t horizontal_field, int32_t dip_cdeg) {
  const SinCos d = sin_cos_q30(dip_cdeg * 10);
  return mul_div(horizontal_field, d.sin_q30, d.cos_q30);  // cos(dip) > 0: |dip| <= 80 deg
}

int32_t field_magnitude(int32_t x, int32_t y) {
  return static_cast<int32_t>(isqrt64(static_cast<uint64_t>(mul_wide(x, x) + mul_wide(y, y))));
}

int32_t compensated_heading_mdeg(const Vec2& b, int32_t pitch_cdeg, int32_t roll_cdeg,
                                 int32_t vertical, int32_t* horizontal) {
  const SinCos th = sin_cos_q30(pitch_cdeg * 10);
  const SinCos ph = sin_cos_q30(roll_cdeg * 10);
  // bz from the known vertical component (header), in counts. The field is
  // under 2^24 counts for any calibration the gates pass, its vertical part
  // under 2^27, and the tilt within 45 deg (the chain's range) keeps the
  // denominator above 2^29: bz, xh and yh are under 2^28. Products of two
  // Q30 factors are reduced to Q30 before a count meets them.
  const int64_t numerator_q30 = mul_wide(vertical, int32_t{1} << kQ) + mul_wide(b.x, th.sin_q30) -
                                mul_wide(b.y, mul_q30(ph.sin_q30, th.cos_q30));
  const int32_t bz = static_cast<int32_t>(div_round64(numerator_q30, mul_q30(th.cos_q30, ph.cos_q30)));
  // Back to the level frame.
  const int32_t xh = mul_q30(b.x, th.cos_q30) + mul_q30(b.y, mul_q30(th.sin_q30, ph.sin_q30)) +
                     mul_q30(bz, mul_q30(th.sin_q30, ph.cos_q30));
  const int32_t yh = mul_q30(b.y, ph.cos_q30) - mul_q30(bz, ph.sin_q30);
  if (horizontal != nullptr) {
    *horizontal = field_magnitude(xh, yh);
  }
  int32_t psi = atan2_mdeg(-yh, xh);
  if (psi < 0) psi += kMdegPerTurn;
  return psi;
}

}  // namespace compass
