// A command line CLI11 rejected, told as a person needs it: the word as typed, the closest
// valid one, where --help is; exit code 2 (kExitInvalidInput) for every usage error.
#pragma once

#include <iosfwd>

#include <CLI/CLI.hpp>

namespace skylut::cli {

// Prints the message for `error` (thrown by app.parse(argc, argv)) on `err`, returns the exit
// code: CLI11's for --help and --version (0, their text on stdout), 2 for a usage error.
int report_parse_error(const CLI::App& app, const CLI::ParseError& error, int argc, const char* const* argv,
                       std::ostream& out, std::ostream& err);

}  // namespace skylut::cli
