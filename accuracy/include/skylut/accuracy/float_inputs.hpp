// The inputs a float32 sampler receives (docs/accuracy.md "Float32 transmittance at grazing
// rays"): `skylut accuracy` and `skylut bench` evaluate the reference there for the float32
// contract, beside the end-to-end figure.
#pragma once

#include <vector>

#include "skylut/reference/reference.hpp"

namespace skylut::accuracy {

// Each geometry with its altitude and view cosine rounded to float as a sampler takes them (the
// CPU sampler's arguments, render::SkyQuery's fields), the view angle recovered from the float
// cosine in double (~1e-16 rad off); sun and azimuth as they were. In the order of `set`.
std::vector<reference::Geometry> float_input_geometries(const std::vector<reference::Geometry>& set);

}  // namespace skylut::accuracy
