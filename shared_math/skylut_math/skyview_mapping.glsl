// Sky-view texture mapping (runtime_glsl/skylut_skyview.glsl, docs/glsl_api.md "Sky-view
// texture"): the direction chart of a camera's view rays. The view axis is the scattering
// table's own (skylut_view_x at the ray's entry altitude), the azimuth axis the table's
// view-sun axis x_nu in the camera's frame, so the texture's nodes can coincide with the
// table's. Lengths in metres. Part of skylut_math.glsl: include that file, not this one.

// Zenith cosine at the camera of the ray that enters the top sphere with zenith cosine mu_e
// there, for a camera above the top (altitude > thickness): r sin(theta) is constant along a
// straight line (the impact parameter), so sin(theta_c) = (R + H) / (R + h) sin(theta_e), and
// the ray descends (mu_c <= 0). A camera inside the atmosphere has mu_c = mu_e. Entry cosines
// above 0 (which no ray from outside has) are taken as 0, the ray grazing the top.
SKYLUT_FN skylut_real skylut_camera_mu_from_entry_mu(skylut_real bottom_radius_m, skylut_real thickness_m,
                                                     skylut_real altitude_m, skylut_real entry_mu)
{
    if (altitude_m <= thickness_m) return entry_mu;
    skylut_real m = min(entry_mu, SKYLUT_R(0.0));
    skylut_real k = (bottom_radius_m + thickness_m) / (bottom_radius_m + altitude_m);
    return -sqrt(max(SKYLUT_R(1.0) - k * k * (SKYLUT_R(1.0) - m * m), SKYLUT_R(0.0)));
}

// Unit coordinate of node i on an axis of n nodes that span [0, 1] (node 0 at 0, node n - 1 at
// 1): i / (n - 1); 0 on an axis of one node.
SKYLUT_FN skylut_real skylut_node_unit(skylut_real i, skylut_real n)
{
    return n > SKYLUT_R(1.0) ? i / (n - SKYLUT_R(1.0)) : SKYLUT_R(0.0);
}
