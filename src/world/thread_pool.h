#pragma once
// The threads a stage steps its minds and bodies on: a oneTBB task arena of N threads, the
// stage's own among them (docs/ARCHITECTURE.md, "Threads"). It only runs jobs; what keeps a
// step's result the same on any number of threads is the stage's (world/step_log.h).

#include <cstddef>
#include <memory>
#include <type_traits>

namespace improv::world {

class ThreadPool {
 public:
  // `threads` threads, the calling one among them; 0 or less: as many as the machine has cores
  // (as many as this process may use).
  explicit ThreadPool(int threads);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int threads() const { return threads_; }

  // Calls job(i, thread) for every i in [0, count), each once, on the pool's threads in any
  // order, and returns when all have returned; `thread` in [0, threads()) is the thread that
  // runs it, which runs one job at a time. `job` must not throw. Allocates nothing once the
  // pool's threads have run a job of that many pieces (oneTBB recycles its tasks).
  template <typename F>
  void for_each(std::size_t count, F&& job) {
    run(count, &job, [](void* f, std::size_t i, int thread) {
      (*static_cast<std::remove_reference_t<F>*>(f))(i, thread);
    });
  }

  // The number of threads 0 means: the cores this process may use.
  static int machine_threads();

 private:
  void run(std::size_t count, void* job, void (*call)(void*, std::size_t, int));

  struct Arena;
  std::unique_ptr<Arena> arena_;
  int threads_;
};

}  // namespace improv::world
