// SKYLUT_FAULT_INJECT (bake_target.hpp): a crash or a full disk at a chosen step of a bake's
// write phase, so tests reach every step without timing a kill.
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <stdexcept>
#include <string>
#include <system_error>

#include "bake_target.hpp"

namespace skylut::generator::detail {
namespace {

struct Fault {
  enum class Kind { none, abort, enospc } kind = Kind::none;
  long step = 0;  // 1-based call of fault_point that faults
};

Fault parse_fault() {
  const char* text = std::getenv("SKYLUT_FAULT_INJECT");
  if (!text || !*text) return {};
  const std::string s = text;
  const auto colon = s.find(':');
  const std::string kind = s.substr(0, colon);
  Fault f;
  if (kind == "write") f.kind = Fault::Kind::abort;
  else if (kind == "enospc") f.kind = Fault::Kind::enospc;
  char* end = nullptr;
  const std::string number = colon == std::string::npos ? "" : s.substr(colon + 1);
  f.step = std::strtol(number.c_str(), &end, 10);
  if (f.kind == Fault::Kind::none || number.empty() || *end != '\0' || f.step < 1)
    throw std::invalid_argument("SKYLUT_FAULT_INJECT = '" + s + "'; expected write:N or enospc:N with N >= 1");
  return f;
}

}  // namespace

void fault_point(const char* step) {
  static const Fault fault = parse_fault();
  static std::mutex mutex;
  static long calls = 0;
  if (fault.kind == Fault::Kind::none) return;
  const std::lock_guard<std::mutex> lock(mutex);
  if (++calls != fault.step) return;
  std::fprintf(stderr, "skylut: SKYLUT_FAULT_INJECT: fault at write step %ld (%s)\n", calls, step);
  if (fault.kind == Fault::Kind::abort) std::abort();
  throw std::system_error(ENOSPC, std::generic_category(), std::string("injected at ") + step);
}

}  // namespace skylut::generator::detail
