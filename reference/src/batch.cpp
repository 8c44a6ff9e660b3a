// Parallel evaluation of many geometries: a shared atomic index hands out work; results land
// in input order, so the output does not depend on the thread count.
#include <atomic>
#include <chrono>
#include <exception>
#include <mutex>
#include <thread>

#include "skylut/reference/reference.hpp"

namespace skylut::reference {

std::vector<SkySample> evaluate_batch(
    const ReferenceIntegrator& integrator, std::span<const Geometry> geometries, unsigned threads,
    const std::function<void(std::size_t, std::size_t)>& progress) {
  std::vector<SkySample> out(geometries.size());
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  threads = static_cast<unsigned>(std::min<std::size_t>(threads, std::max<std::size_t>(1, geometries.size())));

  std::atomic<std::size_t> next{0}, done{0};
  std::atomic<bool> failed{false};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  auto work = [&] {
    for (std::size_t i; (i = next.fetch_add(1)) < geometries.size();) {
      try {
        out[i] = integrator.evaluate(geometries[i]);
      } catch (...) {
        std::lock_guard lock(failure_mutex);
        if (!failure) failure = std::current_exception();
        failed = true;
        next = geometries.size();  // stop handing out work
      }
      ++done;
    }
  };
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < threads; ++t) pool.emplace_back(work);
  if (progress) {
    // The calling thread reports progress and works between reports.
    std::thread last(work);
    auto last_report = std::chrono::steady_clock::now();
    while (done.load() < geometries.size() && !failed.load()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      const auto now = std::chrono::steady_clock::now();
      if (now - last_report >= std::chrono::milliseconds(500)) {
        progress(std::min(done.load(), geometries.size()), geometries.size());
        last_report = now;
      }
    }
    last.join();
  } else {
    work();
  }
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
  return out;
}

}  // namespace skylut::reference
