// The table files of a baked directory, written side by side: the files are independent, so
// each is split out, encoded, hashed, written and fsynced on its own thread, and one file's
// encoding overlaps another's fsync (docs/benchmarks.md "Writing the tables").
#include <exception>
#include <functional>
#include <future>
#include <map>
#include <string>
#include <vector>

#include "lut_internal.hpp"

namespace skylut::lut_formats {

std::map<std::string, WrittenFile> write_table_files(const std::filesystem::path& dir, const Table* transmittance,
                                                     const Table* scattering, const WriteOptions& options,
                                                     const std::function<void(const std::string&)>& written_one) {
  std::map<std::string, WrittenFile> written;
  // Each job: the file's name and how to get its table (the scattering parts are split on the
  // job's own thread, so that the copy is in parallel too).
  std::vector<std::pair<std::string, std::function<void(WrittenFile&)>>> jobs;
  if (transmittance)
    jobs.emplace_back(kTransmittanceFile, [&, transmittance](WrittenFile& out) {
      (void)write_table(dir / kTransmittanceFile, *transmittance, options, &out);
    });
  if (scattering)
    for (const auto c : {ScatteringComponent::rayleigh, ScatteringComponent::mie, ScatteringComponent::multiple}) {
      if (!holds(scattering->meta, c)) continue;
      const char* file = scattering_part_file(c);
      jobs.emplace_back(file, [&, scattering, c, file](WrittenFile& out) {
        const Table part = scattering_part(*scattering, c);
        (void)write_table(dir / file, part, options, &out);
      });
    }
  for (const auto& job : jobs) (void)written[job.first];  // the map is not modified by the threads
  std::vector<std::future<void>> running;
  // A plain reference to each job, not a structured binding: clang 15 cannot capture those.
  for (const auto& job : jobs)
    running.push_back(std::async(std::launch::async, [&written, &written_one, &job] {
      job.second(written.at(job.first));
      if (written_one) written_one(job.first);
    }));
  // Every job is joined before an error leaves; the first error wins.
  std::exception_ptr first;
  for (std::future<void>& job : running) {
    try {
      job.get();
    } catch (...) {
      if (!first) first = std::current_exception();
    }
  }
  if (first) std::rethrow_exception(first);
  return written;
}

}  // namespace skylut::lut_formats
