// The viewer's sky-view build pass (follows skylut_glsl330.glsl in the program; docs/viewer.md):
// one fragment per texel of the frame's sky-view texture (runtime_glsl/skylut_skyview.glsl),
// drawn into it through a framebuffer before the sky pass samples it.
layout(std140) uniform SkylutBlock { SkylutParams skylut_params; };
uniform sampler2D transmittance_texture;
uniform sampler3D rayleigh_texture;
uniform sampler3D mie_texture;
uniform SkylutSkyView skyview;

out vec4 texel;

void main()
{
    texel = skylut_skyview_texel(skylut_params, skyview, transmittance_texture, rayleigh_texture, mie_texture,
                                 ivec2(gl_FragCoord.xy));
}
