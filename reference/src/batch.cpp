// Parallel evaluation of many geometries: a shared atomic index hands out work; results land
// in input order, so the output does not depend on the thread count.
#include <atomic>
#include <chrono>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <string>
#include <system_error>
#include <thread>

#include "skylut/reference/reference.hpp"

namespace skylut::reference {

unsigned max_batch_threads() { return 4 * std::max(1u, std::thread::hardware_concurrency()); }

std::vector<SkySample> evaluate_batch(
    const ReferenceIntegrator& integrator, std::span<const Geometry> geometries, unsigned threads,
    const std::function<void(std::size_t, std::size_t)>& progress) {
  if (threads > max_batch_threads())
    throw std::invalid_argument("threads = " + std::to_string(threads) + " is out of range; allowed: 0 (all " +
                                "cores) to " + std::to_string(max_batch_threads()) +
                                " (4 x the hardware's threads)");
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
  pool.reserve(threads);  // emplace_back then only throws for the thread itself
  // std::thread's constructor throws std::system_error when the system refuses a thread; a
  // joinable std::thread destroyed by that unwinding would call std::terminate, so stop the
  // work, join what started and report it.
  auto start = [&](unsigned index) {
    try {
      pool.emplace_back(work);
    } catch (const std::system_error& e) {
      next = geometries.size();
      for (auto& t : pool) t.join();
      throw std::runtime_error("could not start reference thread " + std::to_string(index + 1) + " of " +
                               std::to_string(threads) + " (" + e.what() + "); ask for fewer threads");
    }
  };
  for (unsigned t = 1; t < threads; ++t) start(t - 1);
  if (progress) {
    // The calling thread reports progress and works between reports.
    start(threads - 1);
    std::thread last = std::move(pool.back());
    pool.pop_back();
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
