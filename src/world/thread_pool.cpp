#include "world/thread_pool.h"

#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/global_control.h>
#include <oneapi/tbb/info.h>
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/partitioner.h>
#include <oneapi/tbb/task_arena.h>

#include <optional>

namespace improv::world {

struct ThreadPool::Arena {
  // More threads than cores were asked for: oneTBB's pool of workers, one fewer than the cores
  // by default, may grow to them while this lives (else the arena would get no more than the
  // cores, with a warning).
  std::optional<tbb::global_control> limit;
  tbb::task_arena arena;
  explicit Arena(int threads) : arena(threads) {
    if (threads > tbb::info::default_concurrency()) {
      limit.emplace(tbb::global_control::max_allowed_parallelism,
                    static_cast<std::size_t>(threads));
    }
    arena.initialize();
  }
};

int ThreadPool::machine_threads() { return tbb::info::default_concurrency(); }

ThreadPool::ThreadPool(int threads) : threads_(threads > 0 ? threads : machine_threads()) {
  arena_ = std::make_unique<Arena>(threads_);
}

ThreadPool::~ThreadPool() = default;

void ThreadPool::run(std::size_t count, void* job, void (*call)(void*, std::size_t, int)) {
  arena_->arena.execute([&] {
    // One task a piece: the stage cuts a phase into a few pieces a thread, of even work.
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, count, 1),
        [&](const tbb::blocked_range<std::size_t>& range) {
          const int thread = tbb::this_task_arena::current_thread_index();
          for (std::size_t i = range.begin(); i != range.end(); ++i) call(job, i, thread);
        },
        tbb::simple_partitioner());
  });
}

}  // namespace improv::world
