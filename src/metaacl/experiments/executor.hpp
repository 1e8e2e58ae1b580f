// Executor: runs independent jobs. LocalExecutor uses a pool of threads on this machine; a
// cluster executor can implement the same interface. The first failure stops the scheduling of
// new jobs; the jobs already running finish, then the failure is rethrown.
#pragma once

#include <atomic>
#include <cstddef>
#include <functional>

namespace metaacl {

class Executor {
 public:
  virtual ~Executor() = default;
  // Calls job(i) for i in [0, count); `stop` (may be null) is polled before each job starts.
  virtual void run(std::size_t count, const std::function<void(std::size_t)>& job,
                   const std::atomic<bool>* stop = nullptr) = 0;
};

class LocalExecutor : public Executor {
 public:
  explicit LocalExecutor(int threads);  // <= 0: all cores
  void run(std::size_t count, const std::function<void(std::size_t)>& job,
           const std::atomic<bool>* stop = nullptr) override;
  int threads() const { return threads_; }

 private:
  int threads_;
};

}  // namespace metaacl
