#pragma once
// SharedPool: buffers handed out as shared_ptrs that come back to the pool when their last
// holder lets go, on whatever thread, so a producer reuses a few buffers while consumers (a
// recorder's queue) hold some. The hand-back goes through a mutex, so what a holder did with a
// buffer happens before its reuse (polling use_count() would not order them).
#include <cstddef>
#include <memory>
#include <mutex>
#include <vector>

namespace mbl {

template <typename T>
class SharedPool {
 public:
  /// Keeps at most `keep` free buffers; more handed back are freed.
  explicit SharedPool(size_t keep) : state_(std::make_shared<State>()) { state_->keep = keep; }

  /// A buffer: one handed back (as its last holder left it) or a new one.
  std::shared_ptr<T> Take() {
    std::unique_ptr<T> item;
    {
      std::lock_guard lock(state_->mutex);
      if (!state_->free.empty()) {
        item = std::move(state_->free.back());
        state_->free.pop_back();
      }
      if (!item) ++state_->made;
    }
    if (!item) item = std::make_unique<T>();
    // The deleter holds the pool's state: holders may outlive the pool.
    return std::shared_ptr<T>(item.release(), [state = state_](T* p) {
      std::unique_ptr<T> back(p);  // (freed after the lock, when not kept)
      std::lock_guard lock(state->mutex);
      if (state->free.size() < state->keep) state->free.push_back(std::move(back));
    });
  }

  /// Buffers made so far (a measure of how many were held at once).
  size_t Made() const {
    std::lock_guard lock(state_->mutex);
    return state_->made;
  }

 private:
  struct State {
    mutable std::mutex mutex;
    std::vector<std::unique_ptr<T>> free;
    size_t keep = 0;
    size_t made = 0;
  };
  std::shared_ptr<State> state_;
};

}  // namespace mbl
