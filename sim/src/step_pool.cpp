#include "swarm/sim/step_pool.hpp"

namespace swarm::sim {

StepPool::StepPool(int threads) {
    for (int t = 1; t < threads; ++t) workers_.emplace_back([this, t] { worker(t); });
}

StepPool::~StepPool() {
    stop_.store(true);
    generation_.fetch_add(1);
    generation_.notify_all();
    for (auto& w : workers_) w.join();
}

void StepPool::run(Task task, void* ctx) noexcept {
    if (workers_.empty()) {
        task(ctx, 0);
        return;
    }
    task_ = task;
    ctx_ = ctx;
    pending_.store(static_cast<int>(workers_.size()));
    generation_.fetch_add(1);  // publishes task_ and ctx_ (sequentially consistent)
    generation_.notify_all();
    task(ctx, 0);
    for (int left = pending_.load(); left != 0; left = pending_.load()) pending_.wait(left);
}

void StepPool::worker(int index) noexcept {
    std::uint64_t seen = 0;
    for (;;) {
        generation_.wait(seen);
        seen = generation_.load();
        if (stop_.load()) return;
        task_(ctx_, index);
        if (pending_.fetch_sub(1) == 1) pending_.notify_one();
    }
}

}  // namespace swarm::sim
