#!/usr/bin/env bash
# The shared math must stay valid GLSL: compile it with glslangValidator, after the GLSL
# prelude, as GLSL 330 core, GLSL ES 3.00 and Vulkan GLSL 450, failing on any diagnostic.
# Exit 77 (CTest SKIP_RETURN_CODE) where glslangValidator is missing.
set -euo pipefail
root="$1"
command -v glslangValidator >/dev/null || { echo "glslangValidator not found: GLSL not checked"; exit 77; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# Every file that skylut_math.glsl includes, inlined by the build's own flattener.
python3 "$root/runtime_glsl/flatten_glsl.py" --entry "$root/shared_math/skylut_math/skylut_math.glsl" \
  --include-dir "$root/shared_math" --dialect 330 --version check --out "$tmp/skylut_math.glsl"
body() {
  cat "$root/runtime_glsl/skylut_prelude.glsl"
  cat "$tmp/skylut_math.glsl"
  cat <<'GLSL'
// Uses every shared function so none is compiled away unchecked.
void main() {
    float R = 6360000.0, H = 100000.0, h = 1000.0, mu = 0.3;
    float v = skylut_distance_to_top(R, H, h, mu) + skylut_altitude_along_ray(R, h, mu, 1000.0)
            + skylut_horizon_mu(R, h) + skylut_rayleigh_phase(mu)
            + skylut_cornette_shanks_phase(0.8, mu) + skylut_henyey_greenstein_phase(0.8, mu)
            + skylut_density(1.0 / 8000.0, h) + skylut_x_r(R, H, h)
            + skylut_altitude_from_x_r(R, H, 0.5) + skylut_x_mu_sky(R, H, h, mu)
            + skylut_mu_sky_from_x(R, H, h, 0.5) + skylut_mu_ground_from_x(R, h, 0.5)
            + skylut_v_mu(0.5, 128.0, true) + skylut_x_mu_s(R, H, h, mu)
            + skylut_mu_s_from_x(R, H, h, 0.5)
            + skylut_mu_s_min(R, H) + skylut_clamp_nu(0.2, mu, 0.5)
            + skylut_nu_from_x(mu, 0.5, 0.25) + skylut_x_nu(mu, 0.5, 0.2) + skylut_unit_from_tc(0.5, 8.0)
            + skylut_zenith_cosine_along_ray(R + h, mu, 0.5, 10.0, R + h)
            + skylut_ground_discriminant(R, h, -mu)
            + skylut_distance_to_top_from_outside(R, H, 2.0 * H, -0.9)
            + skylut_shadow_bound(R, h, mu, -0.1, 0.2, false)
            + skylut_shadow_bound(R, h, mu, -0.1, 0.2, true)
            + skylut_scattering_start(R, h, mu, -0.1, 0.2, 1.0e5)
            + skylut_distance_to_end(R, H, h, mu, false) + skylut_perigee_distance(R + h, -mu)
            + skylut_zenith_cosine_at_distance(R, h, mu, 0.5, 0.2, 10.0)
            + skylut_entry_distance(R, H, 2.0 * H, -0.9) + skylut_entry_altitude(H, 2.0 * H)
            + skylut_entry_mu(R, 2.0 * H, -0.9, 1.0e4) + skylut_entry_mu_s(R, 2.0 * H, -0.9, 0.5, 0.2, 1.0e4)
            + skylut_texel_position(0.3, 8.0) + skylut_texel_index(0.3, 8.0) + skylut_texel_fraction(0.3, 8.0)
            + skylut_cubic_weight(1.5, 0) + skylut_cubic_weight(1.5, 3) + skylut_stencil_start(5.5, 0.0, 16.0)
            + skylut_stencil_position(0.5, 16.0, 16.0) + skylut_nu_slice(0.4, 8.0) + skylut_nu_fraction(0.4, 8.0)
            + skylut_scattering_u(2.0, 0.3, 8.0, 16.0) + skylut_decode_scattering(-3.0)
            + skylut_ray_length_over_thickness(R, H, h, mu, false)
            + skylut_tone_curve(0.5) + skylut_srgb_encode(0.2) + skylut_turbo_red(0.3)
            + skylut_turbo_green(0.3) + skylut_turbo_blue(0.3);
    if (skylut_ray_hits_ground(R, h, -mu)) v += skylut_distance_to_ground(R, h, -mu) + skylut_x_mu_ground(R, h, -mu);
    skylut_out = vec4(v);
}
GLSL
}
{ echo "#version 330 core"; echo "out vec4 skylut_out;"; body; } > "$tmp/s330.frag"
{ echo "#version 300 es"; echo "precision highp float;"; echo "out vec4 skylut_out;"; body; } > "$tmp/s300es.frag"
{ echo "#version 450"; echo "layout(location = 0) out vec4 skylut_out;"; body; } > "$tmp/s450.frag"
status=0
for f in s330 s300es; do
  out=$(glslangValidator "$tmp/$f.frag" 2>&1) || { echo "$out"; status=1; }
  if echo "$out" | grep -qiE "warning|error"; then echo "$f: $out"; status=1; else echo "$f: ok"; fi
done
out=$(glslangValidator -V -o "$tmp/s450.spv" "$tmp/s450.frag" 2>&1) || { echo "$out"; status=1; }
if echo "$out" | grep -qiE "warning|error"; then echo "s450: $out"; status=1; else echo "s450 (SPIR-V): ok"; fi
exit $status
