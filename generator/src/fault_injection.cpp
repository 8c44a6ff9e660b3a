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
  bool no_exchange = false;
};

Fault parse_fault() {
  const char* text = std::getenv("SKYLUT_FAULT_INJECT");
  if (!text || !*text) return {};
  std::string s = text;
  bool no_exchange = false;
  if (s.rfind("no-exchange", 0) == 0) {  // "no-exchange" or "no-exchange,write:N"
    no_exchange = true;
    s = s.size() > 11 && s[11] == ',' ? s.substr(12) : s.substr(11);
    if (s.empty()) return {Fault::Kind::none, 0, true};
  }
  const auto colon = s.find(':');
  const std::string kind = s.substr(0, colon);
  Fault f;
  if (kind == "write") f.kind = Fault::Kind::abort;
  else if (kind == "enospc") f.kind = Fault::Kind::enospc;
  char* end = nullptr;
  const std::string number = colon == std::string::npos ? "" : s.substr(colon + 1);
  f.step = std::strtol(number.c_str(), &end, 10);
  if (f.kind == Fault::Kind::none || number.empty() || *end != '\0' || f.step < 1)
    throw std::invalid_argument("SKYLUT_FAULT_INJECT = '" + s + "'; expected [no-exchange,]write:N or enospc:N with N >= 1");
  f.no_exchange = no_exchange;
  return f;
}

const Fault& fault() {
  static const Fault f = parse_fault();
  return f;
}

}  // namespace

bool exchange_disabled() { return fault().no_exchange; }

void fault_point(const char* step) {
  static std::mutex mutex;
  static long calls = 0;
  const Fault& f = fault();
  if (f.kind == Fault::Kind::none) return;
  const std::lock_guard<std::mutex> lock(mutex);
  if (++calls != f.step) return;
  std::fprintf(stderr, "skylut: SKYLUT_FAULT_INJECT: fault at write step %ld (%s)\n", calls, step);
  if (f.kind == Fault::Kind::abort) std::abort();
  throw std::system_error(ENOSPC, std::generic_category(), std::string("injected at ") + step);
}

}  // namespace skylut::generator::detail
