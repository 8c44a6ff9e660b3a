// Runs a fuzz target's LLVMFuzzerTestOneInput over files and directories (recursively), without
// libFuzzer: the committed corpus and the regression inputs become ordinary tests in every
// build, the sanitizer build included (ctest `fuzz.replay_*`, tests/stress/CMakeLists.txt).
// Like libFuzzer's -rss_limit_mb (.ci/fuzz.sh), an input after which the process has needed
// more than 1 GiB of memory fails the run: a reader that allocates gigabytes for a small file is
// a finding even where the allocation succeeds.
#include <sys/resource.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

int main(int argc, char** argv) {
  std::size_t count = 0;
  auto run = [&](const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    const std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::fprintf(stderr, "replay: %s (%zu bytes)\n", p.c_str(), bytes.size());
    LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
    ++count;
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    if (usage.ru_maxrss > 1024L * 1024L) {  // kilobytes
      std::fprintf(stderr, "replay: %s: peak memory %ld MiB > 1024 MiB\n", p.c_str(), usage.ru_maxrss / 1024);
      std::exit(1);
    }
  };
  for (int i = 1; i < argc; ++i) {
    const std::filesystem::path p(argv[i]);
    if (!std::filesystem::exists(p)) {
      std::fprintf(stderr, "replay: %s does not exist (no inputs there yet)\n", p.c_str());
    } else if (std::filesystem::is_directory(p)) {
      std::vector<std::filesystem::path> files;
      for (const auto& e : std::filesystem::recursive_directory_iterator(p))
        if (e.is_regular_file()) files.push_back(e.path());
      std::sort(files.begin(), files.end());
      for (const auto& f : files) run(f);
    } else {
      run(p);
    }
  }
  std::printf("replay: %zu inputs, no crash\n", count);
  return count > 0 ? 0 : 1;
}
