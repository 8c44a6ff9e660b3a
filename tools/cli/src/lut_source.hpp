// The tables of `--lut DIR` for the commands that compare them with the reference (eval,
// irradiance): loaded with the CPU sampler and checked to hold the atmosphere evaluated.
#pragma once

#include <filesystem>
#include <optional>

#include "skylut/atmosphere/atmosphere.hpp"
#include "skylut/runtime_cpp/cpu_sampler.hpp"

namespace skylut::cli {

// Empty when `dir` is empty; InputError when the tables were baked for another atmosphere.
std::optional<runtime_cpp::CpuSampler> load_lut_for(const std::filesystem::path& dir,
                                                    const atmosphere::Atmosphere& atmosphere);

}  // namespace skylut::cli
