// The error of one value against the reference and of one geometry over its channels: the
// definitions behind every accuracy figure (docs/accuracy.md, docs/cli.md `skylut accuracy`).
#pragma once

namespace skylut::accuracy {

// |got - want| / max(|want|, floor), dimensionless (got, want and floor in one unit).
// A zero scale (want = 0 with no floor) counts 0 when got is 0 too, else 1. A NaN or Inf in
// got, want or floor gives +inf: a non-finite value is the worst error there is, never one
// that a comparison (std::max) silently drops.
double relative_error(double got, double want, double floor);

// True when x is neither NaN nor +-Inf.
bool is_finite(double x);

// One geometry's error: the maximum of relative_error over the channels added, and whether
// any value (got, want or floor) was NaN or Inf.
struct GeometryError {
  double error = 0.0;       // dimensionless; +inf when non_finite
  bool non_finite = false;  // some channel held a NaN or Inf
  void add_channel(double got, double want, double floor);
};

}  // namespace skylut::accuracy
