#include "bake_worker.hpp"

#include "skylut/runtime_cpp/cpu_sampler.hpp"

#include <chrono>

namespace skylut::viewer {

generator::BakeOptions BakeWorker::options() const {
  std::lock_guard lock(mutex_);
  return options_;
}

void BakeWorker::set_options(generator::BakeOptions options) {
  generator::validate_bake_options(options);
  std::lock_guard lock(mutex_);
  options_ = std::move(options);
}

BakeWorker::BakeWorker(generator::BakeOptions options) : options_(std::move(options)) {
  generator::validate_bake_options(options_);  // refuse bad sizes before the window opens
  thread_ = std::thread([this] { loop(); });
}

BakeWorker::~BakeWorker() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  // A bake in flight finishes first (the generator has no cancel); at most one bake's time.
  thread_.join();
}

std::uint64_t BakeWorker::request_tables(const atmosphere::Atmosphere& atmosphere) {
  std::lock_guard lock(mutex_);
  next_tables_ = Request{++last_id_, atmosphere, std::nullopt};
  wake_.notify_all();
  return last_id_;
}

std::uint64_t BakeWorker::request_directory(const atmosphere::Atmosphere& atmosphere, const std::filesystem::path& dir) {
  std::lock_guard lock(mutex_);
  next_directory_ = Request{++last_id_, atmosphere, dir};
  wake_.notify_all();
  return last_id_;
}

void BakeWorker::drop_queued_tables() {
  {
    std::lock_guard lock(mutex_);
    next_tables_.reset();
  }
  idle_.notify_all();
}

std::optional<BakeResult> BakeWorker::poll() {
  std::lock_guard lock(mutex_);
  if (done_.empty()) return std::nullopt;
  BakeResult r = std::move(done_.front());
  done_.erase(done_.begin());
  return r;
}

bool BakeWorker::wait_idle(double timeout_s) {
  std::unique_lock lock(mutex_);
  return idle_.wait_for(lock, std::chrono::duration<double>(timeout_s),
                        [this] { return !running_ && !next_tables_ && !next_directory_; });
}

bool BakeWorker::busy() const {
  std::lock_guard lock(mutex_);
  return running_ || next_tables_ || next_directory_;
}

std::string BakeWorker::stage() const {
  std::lock_guard lock(mutex_);
  return stage_;
}

void BakeWorker::loop() {
  for (;;) {
    Request r;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [this] { return stop_ || next_tables_ || next_directory_; });
      if (stop_) return;
      // The screen's tables first: they are what the user is waiting to see.
      if (next_tables_) {
        r = std::move(*next_tables_);
        next_tables_.reset();
      } else {
        r = std::move(*next_directory_);
        next_directory_.reset();
      }
      running_ = true;
      stage_ = r.directory ? "baking to " + r.directory->string() : "baking";
      fraction_ = 0.0;
    }
    BakeResult result = run(r);
    {
      std::lock_guard lock(mutex_);
      done_.push_back(std::move(result));
      running_ = false;
      stage_.clear();
    }
    idle_.notify_all();
  }
}

BakeResult BakeWorker::run(const Request& r) {
  BakeResult out;
  out.id = r.id;
  out.atmosphere = r.atmosphere;
  const auto t0 = std::chrono::steady_clock::now();
  const generator::BakeProgress progress = [this](const std::string& stage, double fraction) {
    {
      std::lock_guard lock(mutex_);
      stage_ = stage;
    }
    fraction_ = fraction;
  };
  const generator::BakeOptions opts = options();  // this bake's copy (set_options may change them)
  try {
    out.warnings = generator::quadrature_warnings(r.atmosphere, opts);
    if (r.directory) {
      generator::bake_to_directory(r.atmosphere, opts, *r.directory, progress);
      out.directory = *r.directory;
    } else {
      if (!generator_) generator_ = std::make_unique<generator::OpenClGenerator>(opts.device);
      generator::BakedTables baked = generator_->bake(r.atmosphere, opts, progress);
      out.tables = runtime_cpp::make_engine_tables(r.atmosphere, baked.transmittance, baked.scattering);
      if (baked.transmittance && baked.scattering) {
        progress("sky light", 1.0);
        const runtime_cpp::CpuSampler sampler(r.atmosphere, std::move(baked.transmittance), std::move(baked.scattering));
        out.ground_sky = runtime_cpp::ground_sky_irradiance(sampler, kGroundSkyMuLo, kGroundSkySamples);
      }
    }
    out.ok = true;
  } catch (const std::exception& e) {
    out.error = e.what();
  }
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace skylut::viewer
