// The viewer's sky (follows skylut_glsl330.glsl in the program; docs/viewer.md). Per pixel:
// the view ray from the camera frame, the sky by table sampling or by the runtime's ray-march,
// a lit ground where the ray hits it, the sun disc, the PNG tone curve of `skylut render`
// (1 - exp(-x), then sRGB). Mode 2 draws the tables' relative difference to the ray-march in
// false colour (Turbo, log scale 1e-4 .. 1e-1, as `skylut render --compare`). Mode 3 samples the
// frame's sky-view texture (built just before by skyview_build.frag) instead of the tables.

// The tables' parameters (the atmosphere they were baked with) and the current atmosphere's
// (the ray-march): they differ while a re-bake is in flight.
layout(std140) uniform SkylutBlock { SkylutParams skylut_params; };
layout(std140) uniform SkylutMarchBlock { SkylutParams skylut_march_params; };
uniform sampler2D transmittance_texture;
uniform sampler3D rayleigh_texture;
uniform sampler3D mie_texture;
uniform sampler2D skyview_texture;  // mode 3: the frame's sky-view texture
uniform SkylutSkyView skyview;      // its size, the camera altitude and the sun of this frame

uniform vec3 camera_forward;
uniform vec3 camera_right;
uniform vec3 camera_up;
uniform vec2 tan_half_fov;       // x, y
uniform float camera_altitude_m;
uniform vec3 local_up;           // zenith at the camera (world frame)
uniform vec3 sun_dir;
uniform int mode;                // 0 tables, 1 ray-march, 2 error view, 3 sky-view
uniform int have_tables;         // 0 until the first bake arrives: ray-march instead
uniform int view_steps;
uniform int light_steps;
uniform float exposure_scale;    // kExposureScale * 2^EV / mean(E)
uniform vec3 ground_albedo;
// The sky's irradiance on the ground at ground_sky_count sun cosines evenly from
// ground_sky_mu_lo to 1 (the tables' sky irradiance facing up, computed with each bake on the
// CPU); count 0: none.
uniform vec3 ground_sky[48];
uniform int ground_sky_count;
uniform float ground_sky_mu_lo;

in vec2 ndc;
out vec4 colour;

// Lambertian ground lit by the sun and the sky (ground_sky, interpolated by the point's sun
// cosine) seen through the view ray's transmittance; 0 if the ray misses the ground. The
// intersection is in float around the planet's centre: only the ground normal comes from it,
// good to ~1e-6 rad.
vec3 viewer_ground(SkylutParams p, vec3 v, vec3 view_transmittance, bool use_tables)
{
    float R = p.bottom_radius_m;
    float h = max(camera_altitude_m, 0.0);
    vec3 c = local_up * (R + h);
    float b = dot(c, v);
    float disc = b * b - h * (2.0 * R + h);  // |c|^2 - R^2 without cancellation
    if (disc < 0.0 || b > 0.0) return vec3(0.0);
    float t = h * (2.0 * R + h) / (-b + sqrt(disc));  // the near root, stable form
    vec3 n = normalize(c + t * v);
    float mu_s = dot(n, sun_dir);
    vec3 light = vec3(0.0);
    float x = skylut_ground_sky_position(mu_s, ground_sky_mu_lo, float(ground_sky_count));
    if (ground_sky_count > 1 && x >= 0.0) {
        int i = min(int(x), ground_sky_count - 2);
        light = mix(ground_sky[i], ground_sky[i + 1], x - float(i));
    }
    if (mu_s > 0.0) {
        vec3 sun = use_tables ? skylut_sun_irradiance(p, transmittance_texture, 0.0, mu_s)
                              : p.solar_irradiance * exp(-skylut_raymarch_optical_depth(p, 0.0, mu_s, light_steps));
        light += sun * mu_s;
    }
    return view_transmittance * ground_albedo / 3.14159265 * light;
}

void main()
{
    vec3 v = normalize(camera_forward + ndc.x * tan_half_fov.x * camera_right + ndc.y * tan_half_fov.y * camera_up);
    int m = have_tables == 0 ? 1 : mode;
    vec3 transmittance;
    vec3 radiance;
    if (m == 2) {
        vec3 t2;
        vec3 lut = skylut_sky_radiance(skylut_params, transmittance_texture, rayleigh_texture, mie_texture,
                                       camera_altitude_m, local_up, v, sun_dir, transmittance);
        vec3 ref = skylut_raymarch_radiance(skylut_march_params, camera_altitude_m, local_up, v, sun_dir, 1e30,
                                            view_steps, light_steps, t2);
        float peak = max(ref.r, max(ref.g, ref.b));
        vec3 d = abs(lut - ref);
        float e = peak > 0.0 ? max(d.r, max(d.g, d.b)) / peak : (max(lut.r, max(lut.g, lut.b)) > 0.0 ? 1.0 : 0.0);
        float lo = -4.0;
        float hi = -1.0;
        float t = e > 0.0 ? (log(e) / log(10.0) - lo) / (hi - lo) : 0.0;
        colour = vec4(skylut_turbo_red(t), skylut_turbo_green(t), skylut_turbo_blue(t), 1.0);
        return;
    }
    if (m == 0) {
        radiance = skylut_sky_radiance(skylut_params, transmittance_texture, rayleigh_texture, mie_texture,
                                       camera_altitude_m, local_up, v, sun_dir, transmittance);
        radiance += skylut_sun_disc_radiance(skylut_params, transmittance_texture, camera_altitude_m, local_up, v, sun_dir);
        radiance += viewer_ground(skylut_params, v, transmittance, true);
    } else if (m == 3) {
        // Sky and sun disc from the sky-view texture; the ground still needs the view ray's
        // transmittance, from the transmittance table.
        radiance = skylut_skyview_radiance_with_sun(skylut_params, skyview, skyview_texture, transmittance_texture,
                                                    local_up, v, sun_dir);
        transmittance = skylut_transmittance(skylut_params, transmittance_texture, camera_altitude_m, dot(v, local_up));
        radiance += viewer_ground(skylut_params, v, transmittance, true);
    } else {
        radiance = skylut_raymarch_radiance(skylut_march_params, camera_altitude_m, local_up, v, sun_dir, 1e30,
                                            view_steps, light_steps, transmittance);
        if (!skylut_view_hits_ground(skylut_march_params, camera_altitude_m, dot(v, local_up)))
            radiance += skylut_sun_disc_radiance_through(skylut_march_params, dot(v, sun_dir), transmittance);
        radiance += viewer_ground(skylut_march_params, v, transmittance, false);
    }
    vec3 x = max(radiance * exposure_scale, vec3(0.0));
    colour = vec4(skylut_srgb_encode(skylut_tone_curve(x.r)), skylut_srgb_encode(skylut_tone_curve(x.g)),
                  skylut_srgb_encode(skylut_tone_curve(x.b)), 1.0);
}
