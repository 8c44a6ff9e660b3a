#!/usr/bin/env bash
# A third-party shader can use the GLSL runtime in every dialect: compile the flattened files
# (GLSL 330 core, GLSL ES 3.00, Vulkan 450) and the #include form (450 with
# GL_GOOGLE_include_directive), each with every combination of the user switches
# SKYLUT_MANUAL_FILTERING and SKYLUT_BILINEAR_TRANSMITTANCE (and SKYLUT_COMPENSATED_GROUND on its
# own), failing on any diagnostic. Also: no #line or #include left in the flattened files, and every name the
# library declares at global scope carries the skylut prefix.
# Usage: compile_runtime.sh SOURCE_DIR GLSL_BUILD_DIR. Exit 77 (skip) without glslangValidator.
set -euo pipefail
root="$1"
flat="$2"
command -v glslangValidator >/dev/null || { echo "glslangValidator not found: GLSL not checked"; exit 77; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
status=0

# The user's code: uniforms of the engine, every public function called.
user_code() {
  local out_decl="$1" block_layout="$2" sampler_layout="$3"
  cat <<GLSL
layout(${block_layout}) uniform SkylutBlock { SkylutParams skylut_params; };
${sampler_layout/BINDING/1} uniform sampler2D transmittance_texture;
${sampler_layout/BINDING/2} uniform sampler3D rayleigh_texture;
${sampler_layout/BINDING/3} uniform sampler3D mie_texture;
${out_decl}
void main() {
    vec3 up = vec3(0.0, 0.0, 1.0);
    vec3 view = normalize(vec3(0.3, 0.1, 0.2));
    vec3 sun = normalize(vec3(-0.2, 0.4, 0.5));
    vec3 t1;
    vec3 t2;
    vec3 t3;
    vec3 t4;
    vec3 c = skylut_sky_radiance(skylut_params, transmittance_texture, rayleigh_texture, mie_texture,
                                 1000.0, up, view, sun, t1);
    c += skylut_sky_radiance(skylut_params, transmittance_texture, rayleigh_texture, mie_texture,
                             1000.0, 0.2, 0.3, 0.4, t1);
    c += skylut_radiance_to_point(skylut_params, transmittance_texture, rayleigh_texture, mie_texture,
                                  1000.0, up, view, sun, 5000.0, t2);
    c += skylut_sun_disc_radiance(skylut_params, transmittance_texture, 1000.0, up, view, sun);
    if (!skylut_view_hits_ground(skylut_params, 1000.0, view.z)) c += skylut_sun_disc_radiance_through(skylut_params, 0.9, t1);
    c += skylut_sun_irradiance(skylut_params, transmittance_texture, 1000.0, sun.z);
    c += skylut_transmittance(skylut_params, transmittance_texture, 1000.0, view.z);
    c += skylut_transmittance_to_point(skylut_params, transmittance_texture, 1000.0, view.z, 500.0);
    c += skylut_raymarch_radiance(skylut_params, 1000.0, up, view, sun, 1e30, 16, 8, t3);
    c += skylut_raymarch_radiance(skylut_params, 1000.0, 0.2, 0.3, 0.4, 2000.0, 4, 2, t4);
    c += vec3(skylut_rayleigh_phase(0.5) + skylut_mie_phase(skylut_params, 0.5));
    skylut_out = vec4(c * t1 * t2 * t3 * t4, 1.0);
}
GLSL
}

check() {  # name, then the glslangValidator arguments
  local name="$1"; shift
  local out
  if ! out=$(glslangValidator "$@" 2>&1); then echo "$name: FAILED"; echo "$out"; status=1; return; fi
  if echo "$out" | grep -qiE "warning|error"; then echo "$name: diagnostics"; echo "$out"; status=1; return; fi
  echo "$name: ok"
}

# The switches a user may define before the include: none, manual filtering, bilinear
# transmittance, both; the compensated ground distance.
for manual in "" "#define SKYLUT_MANUAL_FILTERING" "#define SKYLUT_BILINEAR_TRANSMITTANCE" \
              "#define SKYLUT_MANUAL_FILTERING
#define SKYLUT_BILINEAR_TRANSMITTANCE" "#define SKYLUT_COMPENSATED_GROUND"; do
  tag=$(echo "$manual" | sed -E 's/#define SKYLUT_//g; s/MANUAL_FILTERING/manual/; s/BILINEAR_TRANSMITTANCE/bilinear-T/; s/COMPENSATED_GROUND/compensated/' | tr '\n' '+')
  tag=${tag%+}
  tag=${tag:+ [$tag]}
  { echo "#version 330 core"; echo "$manual"; cat "$flat/skylut_glsl330.glsl"
    user_code "out vec4 skylut_out;" "std140" ""; } > "$tmp/u330$tag.frag"
  check "330 core$tag" "$tmp/u330$tag.frag"
  { echo "#version 300 es"; echo "$manual"; cat "$flat/skylut_glsl300es.glsl"
    user_code "out vec4 skylut_out;" "std140" ""; } > "$tmp/u300es$tag.frag"
  check "300 es$tag" "$tmp/u300es$tag.frag"
  { echo "#version 450"; echo "$manual"; cat "$flat/skylut_glsl450.glsl"
    user_code "layout(location = 0) out vec4 skylut_out;" "std140, binding = 0" "layout(binding = BINDING)"; } > "$tmp/u450$tag.frag"
  check "450 flattened$tag (SPIR-V)" -V -o "$tmp/u450$tag.spv" "$tmp/u450$tag.frag"
  { echo "#version 450"; echo "#extension GL_GOOGLE_include_directive : require"; echo "$manual"
    echo '#include "skylut.glsl"'
    user_code "layout(location = 0) out vec4 skylut_out;" "std140, binding = 0" "layout(binding = BINDING)"; } > "$tmp/i450$tag.frag"
  check "450 #include$tag (SPIR-V)" -V -I"$root/runtime_glsl" -I"$root/shared_math" -o "$tmp/i450$tag.spv" "$tmp/i450$tag.frag"
done

for f in "$flat"/skylut_glsl330.glsl "$flat"/skylut_glsl300es.glsl "$flat"/skylut_glsl450.glsl; do
  if grep -nE '^\s*#\s*(line|include)' "$f"; then echo "$f: #line/#include left"; status=1; fi
  # Global declarations: functions (a type at column 0 followed by name and '('), macros, structs.
  bad=$( { grep -oE '^(void|bool|int|float|vec[234]|ivec[234]|skylut_real|SkylutParams) +[A-Za-z_0-9]+\(' "$f" \
             | sed -E 's/^[^ ]+ +//; s/\($//' | grep -vE '^skylut_' || true
           grep -oE '^\s*#\s*define +[A-Za-z_0-9]+' "$f" | sed -E 's/.*define +//' | grep -vE '^(SKYLUT_|skylut_)' || true
           grep -oE '^struct +[A-Za-z_0-9]+' "$f" | sed -E 's/^struct +//' | grep -vE '^Skylut' || true; } )
  if [ -n "$bad" ]; then echo "$f: unprefixed global names: $bad"; status=1; fi
done
[ $status -eq 0 ] && echo "names: all prefixed; no #line/#include in the flattened files"
exit $status
