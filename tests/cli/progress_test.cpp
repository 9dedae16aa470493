// SPDX-License-Identifier: GPL-2.0-or-later
#include "sift/io/progress.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <thread>
#include <vector>

namespace {

using testing::HasSubstr;

TEST(Progress, DisabledDrawsNothing) {
  testing::internal::CaptureStderr();
  {
    sift::io::Progress p("quiet", 10, false);
    for (int i = 0; i < 10; ++i) p.advance();
    p.finish();
  }
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
}

TEST(Progress, EnabledDrawsABarEndingAtHundredPercentFromManyThreads) {
  testing::internal::CaptureStderr();
  {
    sift::io::Progress p("ensemble", 400, true);
    std::vector<std::thread> workers;
    for (int t = 0; t < 4; ++t) {
      workers.emplace_back([&p] {
        for (int i = 0; i < 100; ++i) p.advance();
      });
    }
    for (auto& w : workers) w.join();
    p.finish();
  }
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_THAT(err, HasSubstr("ensemble ["));
  // The final frame is drawn once, complete, and ends the line.
  EXPECT_THAT(err, HasSubstr("[##############################] 100%"));
  EXPECT_EQ(err.back(), '\n');
}

TEST(Progress, NotWantedWhenQuiet) { EXPECT_FALSE(sift::io::Progress::wanted(true)); }

}  // namespace
