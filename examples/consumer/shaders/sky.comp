// The consumer's sky pass: one invocation per pixel, the sky radiance of its view ray plus the
// sun disc, from the installed GLSL runtime. The declarations below are the ones
// docs/glsl_api.md gives an engine (block and samplers); the bindings are this example's.
#version 450
#extension GL_GOOGLE_include_directive : require
#include "skylut.glsl"

layout(local_size_x = 8, local_size_y = 8) in;

layout(std140, set = 0, binding = 0) uniform SkylutBlock { SkylutParams skylut_params; };
layout(set = 0, binding = 1) uniform sampler2D transmittance_texture;
layout(set = 0, binding = 2) uniform sampler3D rayleigh_texture;
layout(set = 0, binding = 3) uniform sampler3D mie_texture;

// x, y: image size in pixels; camera.x: the camera altitude above the ground in metres (the
// engine keeps it in double and rounds once: a planet-centred float position would resolve
// altitude to 0.5 m only).
layout(std140, set = 0, binding = 4) uniform ConsumerView { ivec4 image_size; vec4 camera; };
// Per pixel, row 0 at the top: (mu, mu_s, nu, 1 if the pixel has a view ray), the cosines of
// the view zenith, sun zenith and view-sun angles, computed by the camera in double.
layout(std430, set = 0, binding = 5) readonly buffer ConsumerRays { vec4 rays[]; };
// Per pixel: (radiance in E/sr, alpha).
layout(std430, set = 0, binding = 6) writeonly buffer ConsumerImage { vec4 pixels[]; };

void main()
{
    uvec2 px = gl_GlobalInvocationID.xy;
    if (px.x >= uint(image_size.x) || px.y >= uint(image_size.y)) return;
    uint i = px.y * uint(image_size.x) + px.x;
    vec4 ray = rays[i];
    if (ray.w < 0.5) {
        pixels[i] = vec4(0.0);
        return;
    }
    float altitude_m = camera.x;
    vec3 transmittance;
    vec3 radiance = skylut_sky_radiance(skylut_params, transmittance_texture, rayleigh_texture,
                                        mie_texture, altitude_m, ray.x, ray.y, ray.z, transmittance);
    // The sun disc through the view ray's own transmittance (no second table lookup); the
    // ground hides it.
    if (!skylut_view_hits_ground(skylut_params, altitude_m, ray.x))
        radiance += skylut_sun_disc_radiance_through(skylut_params, ray.z, transmittance);
    pixels[i] = vec4(radiance, 1.0);
}
