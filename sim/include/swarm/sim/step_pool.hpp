#pragma once
// A fixed set of threads that run one function per engine step: run(fn, ctx) calls fn(ctx, t)
// for t = 0 .. size() - 1, t = 0 on the calling thread, and returns when all have returned.
// Workers sleep on an atomic generation counter between steps (futex wait/notify), so a step
// costs one wake-up per worker and allocates nothing.

#include <atomic>
#include <cstdint>
#include <thread>
#include <vector>

namespace swarm::sim {

class StepPool {
  public:
    using Task = void (*)(void* ctx, int thread);

    /// threads >= 1 in all (threads - 1 workers are started).
    explicit StepPool(int threads);
    ~StepPool();
    StepPool(const StepPool&) = delete;
    StepPool& operator=(const StepPool&) = delete;

    [[nodiscard]] int size() const noexcept { return static_cast<int>(workers_.size()) + 1; }

    /// Runs task(ctx, t) on every thread t and waits for all of them. Not reentrant.
    void run(Task task, void* ctx) noexcept;

  private:
    void worker(int index) noexcept;

    std::vector<std::thread> workers_;
    std::atomic<std::uint64_t> generation_{0};
    std::atomic<int> pending_{0};
    std::atomic<bool> stop_{false};
    Task task_ = nullptr;
    void* ctx_ = nullptr;
};

}  // namespace swarm::sim
