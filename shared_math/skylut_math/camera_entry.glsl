// A camera anywhere, moved into the tables' domain (docs/lut_format.md "Cameras outside the
// table's domain"): below the ground it is put on the ground; above the top (altitude >
// thickness) it is moved along its view ray to where the ray enters the top sphere, and its
// view and sun zenith cosines become those at that point. The distance moved is computed once
// (skylut_entry_distance) and passed to the others; inside the atmosphere (distance 0) they
// return the camera's own values exactly.
// Lengths in metres. Part of skylut_math.glsl: include that file, not this one.

// Distance moved along the view ray: 0 inside the atmosphere; from above the top, the near
// root of the top sphere (skylut_distance_to_top_from_outside), or -1 if the ray misses it.
SKYLUT_FN skylut_real skylut_entry_distance(skylut_real bottom_radius_m, skylut_real thickness_m,
                                            skylut_real altitude_m, skylut_real mu)
{
    return altitude_m <= thickness_m
               ? SKYLUT_R(0.0)
               : skylut_distance_to_top_from_outside(bottom_radius_m, thickness_m, altitude_m, mu);
}

// Altitude of the entry point: clamp(h, 0, H) (the ground below it, the top above it).
SKYLUT_FN skylut_real skylut_entry_altitude(skylut_real thickness_m, skylut_real altitude_m)
{
    return clamp(altitude_m, SKYLUT_R(0.0), thickness_m);
}

// The view ray's zenith cosine at the entry point, entry_m = skylut_entry_distance(...) along the
// ray (skylut_zenith_cosine_at_distance, nu = 1). Meaningless where entry_m is -1 (a miss).
SKYLUT_FN skylut_real skylut_entry_mu(skylut_real bottom_radius_m, skylut_real altitude_m, skylut_real mu,
                                      skylut_real entry_m)
{
    return entry_m > SKYLUT_R(0.0)
               ? skylut_zenith_cosine_at_distance(bottom_radius_m, altitude_m, mu, mu, SKYLUT_R(1.0), entry_m)
               : mu;
}

// The sun's zenith cosine at the entry point (the sun's cosine with the view ray is nu).
SKYLUT_FN skylut_real skylut_entry_mu_s(skylut_real bottom_radius_m, skylut_real altitude_m, skylut_real mu,
                                        skylut_real mu_s, skylut_real nu, skylut_real entry_m)
{
    return entry_m > SKYLUT_R(0.0)
               ? skylut_zenith_cosine_at_distance(bottom_radius_m, altitude_m, mu, mu_s, nu, entry_m)
               : mu_s;
}
