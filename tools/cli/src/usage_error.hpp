// A command line CLI11 rejected, told as a person needs it: the word as typed, the closest
// valid one, where --help is; exit code 2 (kExitInvalidInput) for every usage error. Also the
// checks every option value passes before CLI11 converts it.
#pragma once

#include <cstdint>
#include <iosfwd>

#include <CLI/CLI.hpp>

namespace skylut::cli {

// Prints the message for `error` (thrown by app.parse(argc, argv)) on `err`, returns the exit
// code: CLI11's for --help and --version (0, their text on stdout), 2 for a usage error.
int report_parse_error(const CLI::App& app, const CLI::ParseError& error, int argc, const char* const* argv,
                       std::ostream& out, std::ostream& err);

// Adds to every option of `app` and its subcommands that takes a value (not the flags) a check
// run before CLI11 converts it: an empty value ("") is refused, and an integer option takes
// decimal digits only. CLI11 converts integers with strtoll(..., 0), which reads "0x10" as 16
// and "010" as 8, and an unsigned option wraps "-1" to 2^64 - 1; a float is converted with
// strtold, which reads hexadecimal "0x10" as 16. Call it after every option is added; checks
// added before it (whole_number_in) run first.
void add_value_checks(CLI::App& app);

// A check for an integer option: decimal digits whose value lies in [lo, hi]; the message
// names the range ("-1 is outside [1, 10000000]").
CLI::Validator whole_number_in(std::int64_t lo, std::int64_t hi);

}  // namespace skylut::cli
