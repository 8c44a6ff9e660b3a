// libFuzzer target: the atmosphere JSON reader (docs/atmosphere_format.md). Any input must either
// be rejected with skylut::atmosphere::AtmosphereError (anything else escaping is a crash: the reader is
// documented to throw only that) or be accepted, and then the documented canonical round trip
// must hold: parse(to_json(a)) == a and to_json(parse(to_json(a))) == to_json(a) byte for byte.
// Built with -fsanitize=fuzzer,address,undefined by fuzz/CMakeLists.txt; the same function runs
// the committed corpus in every build (fuzz/replay_main.cpp, ctest `fuzz.replay_*`).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "skylut/atmosphere/atmosphere.hpp"

namespace {
[[noreturn]] void fail(const char* what, const std::string& detail) {
  std::fprintf(stderr, "fuzz_atmosphere_json: %s\n%s\n", what, detail.c_str());
  std::abort();
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  skylut::atmosphere::Atmosphere a;
  try {
    a = skylut::atmosphere::parse_atmosphere_json(text, "fuzz-input");
  } catch (const skylut::atmosphere::AtmosphereError& e) {
    // Rejected. Every message names its source first (docs/atmosphere_format.md "Validation").
    if (std::string_view(e.what()).substr(0, 10) != "fuzz-input") fail("message without its source", e.what());
    return 0;
  }
  std::string json;
  try {
    json = skylut::atmosphere::atmosphere_to_json(a);
  } catch (const skylut::atmosphere::AtmosphereError& e) {
    fail("an accepted atmosphere does not serialise", e.what());
  }
  skylut::atmosphere::Atmosphere b;
  try {
    b = skylut::atmosphere::parse_atmosphere_json(json, "canonical");
  } catch (const skylut::atmosphere::AtmosphereError& e) {
    fail("the canonical form of an accepted atmosphere is rejected", std::string(e.what()) + "\n" + json);
  }
  if (!(b == a)) fail("parse(to_json(a)) != a", json);
  if (skylut::atmosphere::atmosphere_to_json(b) != json) fail("to_json is not a fixed point", json);
  return 0;
}
