// The live console's run mode: every transition the commands make, and those they may not.
#include "app/console_mode.h"

#include <gtest/gtest.h>

namespace mbl::app {
namespace {

TEST(ConsoleMode, DrivingModesSwitch) {
  ModeMachine m;
  EXPECT_EQ(m.Mode(), RunMode::kLive);
  EXPECT_TRUE(m.Executes());
  m.SetPaused(true);
  EXPECT_EQ(m.Mode(), RunMode::kPaused);
  EXPECT_FALSE(m.Executes());
  EXPECT_TRUE(m.Ticks());
  EXPECT_NO_THROW(m.CheckStep());
  m.SetManual(true);  // from paused straight to manual
  EXPECT_TRUE(m.Manual());
  EXPECT_FALSE(m.Paused());
  EXPECT_THROW(m.CheckStep(), std::invalid_argument);
  m.SetPaused(false);  // not paused: nothing changes
  EXPECT_TRUE(m.Manual());
  m.SetManual(false);
  EXPECT_EQ(m.Mode(), RunMode::kLive);
}

TEST(ConsoleMode, FreezingKeepsHowTheRobotIsDriven) {
  ModeMachine m;
  m.SetManual(true);
  m.SetFrozen(true);
  EXPECT_FALSE(m.Ticks());
  EXPECT_TRUE(m.Frozen());
  EXPECT_TRUE(m.Manual());
  m.SetManual(false);  // changed while frozen: takes effect after
  EXPECT_TRUE(m.Frozen());
  m.SetPaused(true);
  EXPECT_THROW(m.CheckStep(), std::invalid_argument);  // frozen
  m.SetFrozen(false);
  EXPECT_EQ(m.Mode(), RunMode::kPaused);
  m.Reset();  // a reset while frozen stays frozen; otherwise as driven
  EXPECT_EQ(m.Mode(), RunMode::kPaused);
}

TEST(ConsoleMode, AFinishedRunTicksNoMoreUntilReset) {
  ModeMachine m;
  m.SetPaused(true);
  m.Finish();
  EXPECT_FALSE(m.Ticks());
  EXPECT_THROW(m.SetFrozen(true), std::invalid_argument);
  EXPECT_THROW(m.CheckStep(), std::invalid_argument);
  m.SetPaused(false);  // how it will be driven after the reset
  EXPECT_TRUE(m.Finished());
  m.Reset();
  EXPECT_EQ(m.Mode(), RunMode::kLive);
  EXPECT_TRUE(m.Ticks());
}

}  // namespace
}  // namespace mbl::app
