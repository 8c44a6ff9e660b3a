// Progress on stderr, one way for every command: on a terminal one line rewritten in place
// (carriage return), elsewhere (a log file, a pipe, a test) a line only each time the work
// passes another tenth, so a log holds at most ten progress lines per phase.
#pragma once

#include <cstddef>
#include <iosfwd>
#include <string>

namespace skylut::cli {

// Whether stderr is a terminal (isatty): the default of ProgressReporter's `terminal`.
bool stderr_is_terminal();

class ProgressReporter {
 public:
  // `prefix` starts every line ("bake: "); a disabled reporter (--quiet) prints nothing.
  ProgressReporter(std::ostream& err, std::string prefix, bool enabled, bool terminal = stderr_is_terminal());
  ~ProgressReporter();  // ends a pending terminal line
  ProgressReporter(const ProgressReporter&) = delete;
  ProgressReporter& operator=(const ProgressReporter&) = delete;

  // `fraction` of the phase done, [0, 1]; `text` what the line says ("scattering  47 %").
  void update(double fraction, const std::string& text);
  // update() for DONE of TOTAL items: "TEXT DONE/TOTAL (P %)".
  void items(std::size_t done, std::size_t total, const std::string& text);
  // A line that is always printed (a step, a result), after ending a pending progress line.
  void line(const std::string& text);
  // A new phase: its fraction starts again from 0.
  void restart();
  // Ends a pending terminal line (the next output starts on a line of its own).
  void finish();
  bool enabled() const { return enabled_; }

 private:
  std::ostream& err_;
  std::string prefix_;
  bool enabled_, terminal_;
  int tenths_ = 0;                 // the last tenth printed (not on a terminal)
  std::size_t pending_width_ = 0;  // characters of the open terminal line, 0: none
};

}  // namespace skylut::cli
