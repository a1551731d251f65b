#include "core/shared_pool.h"

#include <gtest/gtest.h>

#include <thread>
#include <vector>

namespace mbl {
namespace {

// A buffer comes back when its last holder lets go, as that holder left it; the pool keeps at
// most its bound; holders may outlive the pool.
TEST(SharedPool, ABufferComesBackWhenItsLastHolderLetsGo) {
  std::shared_ptr<std::vector<int>> outliving;
  {
    SharedPool<std::vector<int>> pool(1);
    auto a = pool.Take();
    a->assign(3, 7);
    const int* storage = a->data();
    auto copy = a;
    a.reset();
    auto b = pool.Take();  // `copy` still holds the first
    EXPECT_NE(b.get(), copy.get());
    EXPECT_EQ(pool.Made(), 2u);
    copy.reset();
    auto c = pool.Take();  // the first, as it was left
    EXPECT_EQ(c->data(), storage);
    EXPECT_EQ(*c, std::vector<int>(3, 7));
    EXPECT_EQ(pool.Made(), 2u);
    b.reset();
    c.reset();  // the pool keeps one of the two
    auto d = pool.Take(), e = pool.Take();
    EXPECT_EQ(pool.Made(), 3u);
    outliving = std::move(d);
  }
  outliving->push_back(1);  // the pool is gone; its buffer is still good
  outliving.reset();
}

// Handed back on another thread, what that thread wrote is seen by the next taker (under TSan).
TEST(SharedPool, WhatAHolderWroteHappensBeforeTheBufferIsTakenAgain) {
  SharedPool<std::vector<int>> pool(4);
  for (int round = 0; round < 200; ++round) {
    auto item = pool.Take();
    item->assign(16, round);
    std::thread holder([held = std::move(item), round]() mutable {
      for (int& v : *held) v = v + round;  // a holder writing, then letting go
      held.reset();
    });
    auto next = pool.Take();
    next->assign(16, -1);
    holder.join();
  }
  EXPECT_LE(pool.Made(), 3u);
}

}  // namespace
}  // namespace mbl
