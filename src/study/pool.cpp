// parallel_for (study/sweep.hpp) on one pool of worker threads for the whole process: workers are
// started once (grown to the largest thread count asked for) and wait on a condition variable
// between calls, so a tune generation no longer starts and joins threads twice. Work is shared by
// an atomic counter of indexes; f(i) alone decides what index i produces, so results do not
// depend on the thread count or the scheduling.
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#include "fxsmc/study/sweep.hpp"

namespace fxsmc {
namespace {

thread_local bool t_in_pool = false;  // a worker, or a caller while its job runs

class Pool {
 public:
  Pool() = default;
  Pool(const Pool&) = delete;
  Pool& operator=(const Pool&) = delete;
  Pool(Pool&&) = delete;
  Pool& operator=(Pool&&) = delete;
  ~Pool() {
    if (pid_ != getpid()) {  // a fork()ed child that exits: its parent's workers are not here
      new std::vector<std::thread>(std::move(workers_));  // NOLINT: leaked on purpose
      return;
    }
    {
      const std::lock_guard<std::mutex> lock(m_);
      quit_ = true;
    }
    work_cv_.notify_all();
    for (std::thread& t : workers_) t.join();
  }

  /// f(i) for i in [0, n) on the caller and at most threads - 1 workers. false: the pool is busy
  /// (another thread's job, or a nested call); the caller then runs the loop itself.
  bool run(long n, int threads, const std::function<void(long)>& f) {
    const std::unique_lock<std::mutex> call(call_m_, std::try_to_lock);
    if (!call.owns_lock()) return false;
    if (pid_ != getpid()) {
      // a fork()ed child has none of its parent's workers: forget them (never joined)
      new std::vector<std::thread>(std::move(workers_));  // NOLINT: leaked on purpose
      workers_.clear();
      pid_ = getpid();
    }
    const int helpers = threads - 1;
    {
      const std::lock_guard<std::mutex> lock(m_);
      while (static_cast<int>(workers_.size()) < helpers) {
        const int id = static_cast<int>(workers_.size());
        workers_.emplace_back([this, id] { work(id); });
      }
      f_ = &f;
      n_ = n;
      next_.store(0);
      err_ = nullptr;
      want_ = helpers;
      busy_ = helpers;
      ++epoch_;
    }
    work_cv_.notify_all();
    t_in_pool = true;
    drain();
    t_in_pool = false;
    std::unique_lock<std::mutex> lock(m_);
    done_cv_.wait(lock, [this] { return busy_ == 0; });
    f_ = nullptr;
    if (err_) std::rethrow_exception(err_);
    return true;
  }

 private:
  void drain() {
    for (long i = next_.fetch_add(1); i < n_; i = next_.fetch_add(1)) {
      try {
        (*f_)(i);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(err_m_);
        if (!err_) err_ = std::current_exception();
      }
    }
  }

  void work(int id) {
    t_in_pool = true;
    std::uint64_t seen = 0;
    std::unique_lock<std::mutex> lock(m_);
    for (;;) {
      work_cv_.wait(lock, [&] { return quit_ || epoch_ != seen; });
      if (quit_) return;
      seen = epoch_;
      if (id >= want_) continue;  // not asked for this job
      lock.unlock();
      drain();
      lock.lock();
      if (--busy_ == 0) done_cv_.notify_one();
    }
  }

  std::mutex call_m_;  // one job at a time
  std::mutex m_;
  std::condition_variable work_cv_, done_cv_;
  std::vector<std::thread> workers_;
  pid_t pid_{getpid()};
  bool quit_{false};
  std::uint64_t epoch_{0};
  const std::function<void(long)>* f_{nullptr};
  long n_{0};
  std::atomic<long> next_{0};
  int want_{0};
  int busy_{0};
  std::mutex err_m_;
  std::exception_ptr err_;
};

}  // namespace

void parallel_for(long n, int threads, const std::function<void(long)>& f) {
  if (n <= 0) return;
  const int t = std::max(1, std::min<int>(threads, static_cast<int>(std::min<long>(n, 1024))));
  if (t > 1 && !t_in_pool) {
    static Pool pool;
    if (pool.run(n, t, f)) return;
  }
  // one thread, a nested call or a busy pool: in this thread, exceptions as the pool's (the
  // first one is rethrown after every index ran)
  std::exception_ptr err;
  for (long i = 0; i < n; ++i) {
    try {
      f(i);
    } catch (...) {
      if (!err) err = std::current_exception();
    }
  }
  if (err) std::rethrow_exception(err);
}

}  // namespace fxsmc
