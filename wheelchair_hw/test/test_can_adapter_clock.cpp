#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>

#include "wheelchair_hw/adapter_clock.h"

using namespace wheelchair_hw;

namespace {

// The adapter's Z1 count for a time in seconds.
uint32_t countAt(double adapter_s) { return static_cast<uint32_t>(std::llround(adapter_s * 1000.0)) % 60000u; }

}  // namespace

TEST(AdapterClock, TheFirstStampIsItsReadTime) {
  AdapterClock c;
  EXPECT_DOUBLE_EQ(c.toHost(1234, 500.0), 500.0);
}

TEST(AdapterClock, ABurstReadAtOnceKeepsItsSpacing) {
  AdapterClock c;
  c.toHost(countAt(10.0), 100.0);  // the first frame came at once
  // Ten frames sent 20 ms apart, all read 0.3 s after the last of them.
  for (int i = 1; i <= 10; ++i) {
    const double host = c.toHost(countAt(10.0 + 0.02 * i), 100.0 + 0.2 + 0.3);
    // Off by no more than the drift the offset may take over the 0.5 s gap.
    EXPECT_NEAR(host, 100.0 + 0.02 * i, 2e-4 * 0.5 + 1e-9) << i;
  }
}

TEST(AdapterClock, TheOffsetIsTheLeastDelaySeen) {
  AdapterClock c;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> delay(0.002, 0.030);
  const double host_minus_adapter = 1000.0 - 3.0;
  double worst = 0.0;
  for (int i = 0; i < 2000; ++i) {
    const double sent = 3.0 + 0.01 * i;  // adapter time
    const double d = i == 5 ? 0.002 : delay(rng);
    const double host = c.toHost(countAt(sent), sent + host_minus_adapter + d);
    if (i > 5) worst = std::max(worst, std::abs(host - (sent + host_minus_adapter + 0.002)));
  }
  // After the quickest reading only drift (2e-4 s/s over 20 s) and the 1 ms tick remain.
  EXPECT_LT(worst, 0.006);
}

TEST(AdapterClock, CountsWrapAtSixtySecondsEvenAcrossLongSilences) {
  AdapterClock c;
  double last = c.toHost(countAt(59.99), 0.0);
  const double steps[] = {0.02, 0.02, 1.0, 150.0, 0.01, 59.5, 0.5};
  double t = 59.99;
  for (double s : steps) {
    t += s;
    const double host = c.toHost(countAt(t), t - 59.99 + 0.001);
    EXPECT_NEAR(host - last, s, 0.0015) << "after a step of " << s << " s";
    last = host;
  }
}

TEST(AdapterClock, FollowsASlowAdapterCrystal) {
  AdapterClock c;
  double worst = 0.0;
  for (int i = 0; i < 60000; ++i) {  // ten minutes at 10 ms
    const double host = 0.01 * i;
    const double adapter = host * (1.0 - 1e-4);  // 100 ppm slow
    const double mapped = c.toHost(countAt(adapter), host + 0.001);
    worst = std::max(worst, std::abs(mapped - host));
  }
  EXPECT_LT(worst, 0.003);
}
