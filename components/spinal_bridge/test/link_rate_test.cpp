#include <chrono>

#include <gtest/gtest.h>

#include "delta/spinal_bridge/link_report.hpp"

namespace delta::spinal_bridge {
namespace {

using namespace std::chrono_literals;

runtime::Time At(runtime::Duration d) { return runtime::Time{} + d; }

TEST(LinkRateTest, TheFirstWindowOpensAtTheFirstUpdateNotAtTheClocksZero) {
  // A steady clock reads the machine's uptime: here the bridge starts after 10^5 s.
  const runtime::Time start = At(std::chrono::duration_cast<runtime::Duration>(100000s));
  LinkRate rate;
  LinkCounters c;
  c.bytes_in = 100;  // what arrived before the first update belongs to no window
  rate.Update(start, c);
  EXPECT_EQ(rate.rx_Bps(), 0.0) << "no window has closed yet";
  c.bytes_in += 12000;
  c.bytes_out += 3000;
  rate.Update(start + std::chrono::duration_cast<runtime::Duration>(500ms), c);
  EXPECT_EQ(rate.rx_Bps(), 0.0) << "half a window";
  rate.Update(start + std::chrono::duration_cast<runtime::Duration>(1s), c);
  EXPECT_DOUBLE_EQ(rate.rx_Bps(), 12000.0);
  EXPECT_DOUBLE_EQ(rate.tx_Bps(), 3000.0);
  c.bytes_in += 4000;
  rate.Update(start + std::chrono::duration_cast<runtime::Duration>(3s), c);
  EXPECT_DOUBLE_EQ(rate.rx_Bps(), 2000.0) << "a two-second window";
  EXPECT_DOUBLE_EQ(rate.tx_Bps(), 0.0);
}

}  // namespace
}  // namespace delta::spinal_bridge
