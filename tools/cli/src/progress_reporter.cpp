// ProgressReporter (tools/cli/include/skylut/progress_reporter.hpp).
#include "skylut/cli/progress_reporter.hpp"

#include <algorithm>
#include <cmath>
#include <ostream>

#include <unistd.h>

namespace skylut::cli {

bool stderr_is_terminal() { return ::isatty(STDERR_FILENO) == 1; }

ProgressReporter::ProgressReporter(std::ostream& err, std::string prefix, bool enabled, bool terminal)
    : err_(err), prefix_(std::move(prefix)), enabled_(enabled), terminal_(terminal) {}

ProgressReporter::~ProgressReporter() { finish(); }

void ProgressReporter::update(double fraction, const std::string& text) {
  if (!enabled_) return;
  if (terminal_) {
    // Overwrite the previous text; spaces clear what a shorter line would leave (no escape
    // sequences: they show as garbage on a dumb terminal).
    const std::string body = prefix_ + text;
    err_ << '\r' << body;
    if (body.size() < pending_width_) err_ << std::string(pending_width_ - body.size(), ' ');
    err_ << std::flush;
    pending_width_ = std::max<std::size_t>(body.size(), 1);
    return;
  }
  const int tenths = static_cast<int>(std::floor(10.0 * std::clamp(fraction, 0.0, 1.0)));
  if (tenths <= tenths_) return;
  tenths_ = tenths;
  err_ << prefix_ << text << '\n' << std::flush;
}

void ProgressReporter::items(std::size_t done, std::size_t total, const std::string& text) {
  const double fraction = total == 0 ? 1.0 : static_cast<double>(done) / static_cast<double>(total);
  update(fraction, text + " " + std::to_string(done) + "/" + std::to_string(total) + " (" +
                       std::to_string(static_cast<int>(std::floor(100.0 * fraction))) + " %)");
}

void ProgressReporter::line(const std::string& text) {
  if (!enabled_) return;
  finish();
  err_ << prefix_ << text << '\n' << std::flush;
}

void ProgressReporter::restart() {
  finish();
  tenths_ = 0;
}

void ProgressReporter::finish() {
  if (pending_width_ == 0) return;
  err_ << '\n' << std::flush;
  pending_width_ = 0;
}

}  // namespace skylut::cli
