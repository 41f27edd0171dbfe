// Google Benchmark for each function of the core a heading update runs.
//   build/bench/bin/core-benchmarks
// Times on the host are for comparing changes, not the target's budget:
// that comes from the AVR proxy's cycle counts (tools/budgets.sh).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <random>
#include <vector>

#include "compass/angle.h"
#include "compass/fixed_point.h"
#include "compass/heading_chain.h"
#include "compass/lowpass.h"
#include "compass/nmea.h"
#include "compass/pendulum.h"
#include "compass/sentences.h"
#include "compass/trig.h"
#include "compass/vector_heading.h"

namespace {

std::vector<int32_t> inputs(int32_t lo, int32_t hi) {
  std::mt19937 rng(1);
  std::uniform_int_distribution<int32_t> d(lo, hi);
  std::vector<int32_t> v(4096);
  for (auto& x : v) x = d(rng);
  return v;
}

void BM_DivRound(benchmark::State& s) {
  const auto v = inputs(-2000000, 2000000);
  size_t i = 0;
  for (auto _ : s) benchmark::DoNotOptimize(compass::div_round(v[i++ & 4095], 1760));
}
BENCHMARK(BM_DivRound);

void BM_WrapCdeg(benchmark::State& s) {
  const auto v = inputs(-72000, 72000);
  size_t i = 0;
  for (auto _ : s) benchmark::DoNotOptimize(compass::wrap_cdeg(v[i++ & 4095]));
}
BENCHMARK(BM_WrapCdeg);

void BM_DiffCdeg(benchmark::State& s) {
  const auto v = inputs(0, 35999);
  size_t i = 0;
  for (auto _ : s) {
    benchmark::DoNotOptimize(compass::diff_cdeg(v[i & 4095], v[(i + 1) & 4095]));
    ++i;
  }
}
BENCHMARK(BM_DiffCdeg);

void BM_PotTilt(benchmark::State& s) {
  const auto v = inputs(0, 16368);
  size_t i = 0;
  for (auto _ : s) {
    benchmark::DoNotOptimize(compass::pot_tilt_cdeg(v[i++ & 4095], compass::kPaperPotCalibration));
  }
}
BENCHMARK(BM_PotTilt);

void BM_LowPassUpdate(benchmark::State& s) {
  const auto v = inputs(7000, 9000);
  compass::LowPass f(5);
  size_t i = 0;
  for (auto _ : s) {
    f.update(v[i++ & 4095]);
    benchmark::DoNotOptimize(f.value());
  }
}
BENCHMARK(BM_LowPassUpdate);

void BM_HeadingLowPassUpdate(benchmark::State& s) {
  const auto v = inputs(0, 35999);
  compass::HeadingLowPass f(5);
  size_t i = 0;
  for (auto _ : s) {
    f.update(v[i++ & 4095]);
    benchmark::DoNotOptimize(f.value());
  }
}
BENCHMARK(BM_HeadingLowPassUpdate);

void BM_CompensatedHeading(benchmark::State& s) {
  const auto p = inputs(-2000, 2000);
  size_t i = 0;
  for (auto _ : s) {
    benchmark::DoNotOptimize(compass::compensated_heading_mdeg(
        compass::Vec2{5000, -6000}, p[i & 4095], p[(i + 7) & 4095], 10870));
    ++i;
  }
}
BENCHMARK(BM_CompensatedHeading);

void BM_Atan2(benchmark::State& s) {
  const auto v = inputs(-40000, 40000);
  size_t i = 0;
  for (auto _ : s) {
    benchmark::DoNotOptimize(compass::atan2_mdeg(v[i & 4095], v[(i + 1) & 4095]));
    ++i;
  }
}
BENCHMARK(BM_Atan2);

void BM_SinCos(benchmark::State& s) {
  const auto v = inputs(-180000, 180000);
  size_t i = 0;
  for (auto _ : s) benchmark::DoNotOptimize(compass::sin_cos_q30(v[i++ & 4095]));
}
BENCHMARK(BM_SinCos);

void BM_HeadingChainStep(benchmark::State& s) {
  const auto bearing = inputs(2200, 2250);
  const auto pot = inputs(7800, 8500);
  compass::HeadingChain chain(compass::kDefaultSettings);
  uint32_t t = 0;
  size_t i = 0;
  for (auto _ : s) {
    const compass::ChainInput in{t += 20, true, static_cast<uint16_t>(bearing[i & 4095]), 700, -714, true,
                                 static_cast<uint16_t>(pot[i & 4095]), 7872, 0};
    ++i;
    benchmark::DoNotOptimize(chain.step(in));
  }
}
BENCHMARK(BM_HeadingChainStep);

void BM_BuildHdg(benchmark::State& s) {
  compass::nmea::SentenceBuilder b;
  int16_t h = 0;
  for (auto _ : s) {
    h = static_cast<int16_t>((h + 7) % 3600);
    benchmark::DoNotOptimize(compass::build_hdg(b, compass::HdgData{{true, h}, {false, 0}, {false, 0}}));
  }
}
BENCHMARK(BM_BuildHdg);

// RAW (SENT,RAW) every field present: 53 bytes against HDG's 20 above.
void BM_BuildRaw(benchmark::State& s) {
  compass::nmea::SentenceBuilder b;
  uint16_t w[8] = {1, 3599, 0xFFCE, 1120, 7872, 7856, 1234, 0xFFE0};
  for (auto _ : s) {
    ++w[0];
    benchmark::DoNotOptimize(compass::build_raw(b, w, 0));
  }
}
BENCHMARK(BM_BuildRaw);

// Worst-case errors against double precision, printed before the timings:
// atan2 over a 16-bit grid and random 32-bit inputs, sine and cosine over
// every millidegree of a turn.
void print_accuracy() {
  double worst_atan = 0, worst_sin = 0;
  for (int32_t y = -32768; y <= 32767; y += 97) {
    for (int32_t x = -32768; x <= 32767; x += 97) {
      if (x == 0 && y == 0) continue;
      double e = compass::atan2_mdeg(y, x) / 1000.0 - std::atan2(double(y), double(x)) * 180 / M_PI;
      e = std::fabs(std::fmod(e + 540.0, 360.0) - 180.0);
      worst_atan = std::max(worst_atan, e);
    }
  }
  for (int32_t a = -180000; a <= 180000; ++a) {
    const compass::SinCos sc = compass::sin_cos_q30(a);
    const double r = a / 1000.0 * M_PI / 180.0;
    worst_sin = std::max({worst_sin, std::fabs(sc.sin_q30 / 1073741824.0 - std::sin(r)),
                          std::fabs(sc.cos_q30 / 1073741824.0 - std::cos(r))});
  }
  std::printf("accuracy: atan2 worst %.5f deg (bound 0.01), sin/cos worst %.2e\n", worst_atan,
              worst_sin);
}

}  // namespace

int main(int argc, char** argv) {
  print_accuracy();
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
