// Range checks of command-line values, worded one way in every command: the flag as typed,
// the value, the allowed interval ("--view-zenith 200: must be in [0, 180]"). Values from a
// CSV row name the file, the row and the column instead of a flag.
#pragma once

#include <cmath>
#include <string>

#include "skylut/cli/cli_commands.hpp"
#include "skylut/atmosphere/number_text.hpp"

namespace skylut::cli {

// The reference's accepted --tolerance (ReferenceOptions::tolerance, reference.hpp): checked
// here first so that every command words the error alike.
inline constexpr double kMinTolerance = 1e-12, kMaxTolerance = 0.1;

// `what` (a flag, or "FILE:ROW: column N (NAME)") with its value, rejected: "WHAT VALUE: REASON".
[[noreturn]] inline void reject_value(const std::string& what, const std::string& value, const std::string& reason) {
  throw InputError(what + " " + value + ": " + reason);
}

// lo <= value <= hi (NaN fails).
inline void require_in(const std::string& what, double value, double lo, double hi) {
  if (!(value >= lo && value <= hi))
    reject_value(what, atmosphere::number_text(value), "must be in [" + atmosphere::number_text(lo) + ", " + atmosphere::number_text(hi) + "]");
}

// lo < value < hi, or lo < value <= hi with `closed_hi`.
inline void require_in_open(const std::string& what, double value, double lo, double hi, bool closed_hi = false) {
  if (!(value > lo && (closed_hi ? value <= hi : value < hi)))
    reject_value(what, atmosphere::number_text(value),
                 "must be in (" + atmosphere::number_text(lo) + ", " + atmosphere::number_text(hi) + (closed_hi ? "]" : ")"));
}

inline void require_finite(const std::string& what, double value) {
  if (!std::isfinite(value)) reject_value(what, atmosphere::number_text(value), "must be a finite number");
}

// A geometry's angles (validate_geometry's ranges, reference.hpp) and a finite altitude,
// under the names `names` gives them: the four flags, or a CSV row's columns.
inline void require_geometry(const reference::Geometry& g, const std::string (&names)[4]) {
  require_finite(names[0], g.altitude_m);
  require_in(names[1], g.view_zenith_deg, 0.0, 180.0);
  require_in(names[2], g.sun_zenith_deg, 0.0, 180.0);
  require_in(names[3], g.azimuth_deg, -360.0, 360.0);
}

}  // namespace skylut::cli
