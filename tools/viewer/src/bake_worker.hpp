// The viewer's background baker: one thread that owns the OpenCL generator and bakes the
// latest requested atmosphere while the render loop keeps drawing the previous tables.
// Requests made while a bake runs replace each other (only the newest is baked next), so a
// dragged slider costs at most one bake after the one in flight.
#pragma once

#include <atomic>
#include <condition_variable>
#include <filesystem>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "skylut/atmosphere/atmosphere.hpp"
#include "skylut/runtime_cpp/cpu_sampler.hpp"
#include "skylut/runtime_cpp/engine_tables.hpp"
#include "skylut/generator/generator.hpp"

namespace skylut::viewer {

// The viewer's sky light on its ground: runtime_cpp's table of the ground's sky irradiance,
// interpolated by each ground point's sun cosine in the shader (sky_view.frag, whose
// ground_sky[48] holds runtime_cpp::kGroundSkySamples values).
using runtime_cpp::kGroundSkyMuLo;
using runtime_cpp::kGroundSkySamples;

struct BakeResult {
  std::uint64_t id = 0;                  // the request's id
  bool ok = false;
  std::string error;                     // when !ok
  atmosphere::Atmosphere atmosphere;                 // what was baked
  runtime_cpp::EngineTables tables;              // when ok and !to_directory
  // The sky's irradiance on the ground at kGroundSkySamples sun cosines from kGroundSkyMuLo to 1
  // (runtime_cpp::ground_sky_irradiance), with the tables.
  std::vector<atmosphere::Rgb> ground_sky;
  std::filesystem::path directory;       // when to_directory
  double wall_s = 0.0;                   // whole bake (or bake + write) call
  std::vector<std::string> warnings;
};

class BakeWorker {
 public:
  explicit BakeWorker(generator::BakeOptions options);
  ~BakeWorker();
  BakeWorker(const BakeWorker&) = delete;
  BakeWorker& operator=(const BakeWorker&) = delete;

  // Bake tables for the screen; returns the request id.
  std::uint64_t request_tables(const atmosphere::Atmosphere& atmosphere);
  // Bake and write a directory (skylut::generator::bake_to_directory: atomic files, manifest last).
  std::uint64_t request_directory(const atmosphere::Atmosphere& atmosphere, const std::filesystem::path& dir);

  // Forgets a table bake that has not started (at exit: nobody will see it); a bake in flight
  // and queued directory bakes still run.
  void drop_queued_tables();
  // A finished result, if any (each is returned once).
  std::optional<BakeResult> poll();
  // Blocks until nothing is queued or running; returns false on timeout.
  bool wait_idle(double timeout_s);

  bool busy() const;
  // Progress of the bake in flight: stage name and fraction, for the panel.
  std::string stage() const;
  double fraction() const { return fraction_.load(); }
  generator::BakeOptions options() const;
  // The options of the bakes requested from now on (a scene profile chosen in the panel).
  void set_options(generator::BakeOptions options);

 private:
  struct Request {
    std::uint64_t id = 0;
    atmosphere::Atmosphere atmosphere;
    std::optional<std::filesystem::path> directory;
  };
  void loop();
  BakeResult run(const Request& r);

  generator::BakeOptions options_;
  std::unique_ptr<generator::OpenClGenerator> generator_;  // created on the worker thread on first use
  mutable std::mutex mutex_;
  std::condition_variable wake_, idle_;
  std::optional<Request> next_tables_, next_directory_;
  std::vector<BakeResult> done_;
  bool running_ = false, stop_ = false;
  std::uint64_t last_id_ = 0;
  std::string stage_;
  std::atomic<double> fraction_{0.0};
  std::thread thread_;
};

}  // namespace skylut::viewer
