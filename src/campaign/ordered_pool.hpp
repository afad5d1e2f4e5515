#pragma once
/// Runs independent jobs on N threads and hands their results back in index order.
///
/// Why by hand and not TBB: the campaign needs exactly one pattern, an ordered parallel map with
/// a bounded reorder window (results are written as a contiguous prefix, so a sweep's memory
/// does not grow with its size) and a stop flag polled between jobs (Ctrl-C: start nothing new).
/// That is ~80 lines on std::thread; tbb::parallel_pipeline would do it too, at the price of a
/// dependency for one loop.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

namespace ofc::campaign {

/// work(k) for k = 0 .. count - 1 on `jobs` threads (jobs >= 1); emit(k, result) on the calling
/// thread for k = 0, 1, 2, ... in order, as soon as each is ready. At most `window` results wait
/// to be emitted. When `stop` becomes true no new job starts; results already computed are still
/// emitted while they extend the contiguous prefix. Returns how many were emitted. An exception
/// from work stops the pool and is rethrown here.
template <class R>
long ordered_parallel(long count, int jobs, const std::atomic<bool>& stop, const std::function<R(long)>& work,
                      const std::function<void(long, R&)>& emit, long window = 0) {
  if (window <= 0) window = 8L * jobs + 16;
  std::mutex mutex;
  std::condition_variable ready, room;
  std::map<long, R> done;
  long next_job = 0, next_emit = 0;
  int running = 0;
  std::exception_ptr failure;
  bool abort = false;

  auto worker = [&] {
    for (;;) {
      long k;
      {
        std::unique_lock<std::mutex> lock(mutex);
        // Timed waits: `stop` is set from a signal handler, which cannot notify.
        while (!(abort || stop.load() || next_job >= count || next_job < next_emit + window))
          room.wait_for(lock, std::chrono::milliseconds(50));
        if (abort || stop.load() || next_job >= count) break;
        k = next_job++;
        ++running;
      }
      std::optional<R> r;
      try {
        r.emplace(work(k));
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!failure) failure = std::current_exception();
        abort = true;
        --running;
        ready.notify_all();
        room.notify_all();
        break;
      }
      std::lock_guard<std::mutex> lock(mutex);
      done.emplace(k, std::move(*r));
      --running;
      ready.notify_all();
    }
    std::lock_guard<std::mutex> lock(mutex);
    ready.notify_all();
  };

  std::vector<std::thread> threads;
  for (int i = 0; i < jobs; ++i) threads.emplace_back(worker);
  for (;;) {
    std::unique_lock<std::mutex> lock(mutex);
    while (!(done.count(next_emit) || abort || next_emit >= count || ((stop.load() || next_job >= count) && running == 0)))
      ready.wait_for(lock, std::chrono::milliseconds(50));
    if (abort || next_emit >= count) break;
    auto it = done.find(next_emit);
    if (it == done.end()) break;  // stopped: nothing more will arrive
    R r = std::move(it->second);
    done.erase(it);
    lock.unlock();
    emit(next_emit, r);  // on this thread, in order, without the lock
    lock.lock();
    ++next_emit;
    room.notify_all();
  }
  {
    std::lock_guard<std::mutex> lock(mutex);
    abort = abort || next_emit < count;  // release waiting workers
    room.notify_all();
  }
  for (auto& t : threads) t.join();
  if (failure) std::rethrow_exception(failure);
  return next_emit;
}

}  // namespace ofc::campaign
