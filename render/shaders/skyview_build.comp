// Builds the sky-view texture of one frame (runtime_glsl/skylut_skyview.glsl) from the baked
// tables: one invocation per node, each writing its Rayleigh and its Mie texel. The texels go
// to a storage buffer in the texture's layout (row by row, 2 size_nu texels a row), which the
// host uploads as the sampled texture of the per-pixel pass; an engine would imageStore them.
layout(local_size_x = 8, local_size_y = 8) in;

layout(std140, binding = 0) uniform SkylutBlock { SkylutParams skylut_params; };
layout(binding = 1) uniform sampler2D transmittance_texture;
layout(binding = 2) uniform sampler3D rayleigh_texture;
layout(binding = 3) uniform sampler3D mie_texture;
layout(std140, binding = 8) uniform SkylutSkyViewBlock { SkylutSkyView skylut_skyview; };
layout(std430, binding = 6) writeonly buffer SkylutSkyViewTexels { vec4 texels[]; };

void main()
{
    ivec2 node = ivec2(gl_GlobalInvocationID.xy);
    int columns = int(skylut_skyview.size_nu);
    if (node.x >= columns || node.y >= int(skylut_skyview.size_mu)) return;
    vec4 rayleigh_texel;
    vec4 mie_texel;
    skylut_skyview_node(skylut_params, skylut_skyview, transmittance_texture, rayleigh_texture, mie_texture,
                        node, rayleigh_texel, mie_texel);
    int row = node.y * 2 * columns;
    texels[row + node.x] = rayleigh_texel;
    texels[row + columns + node.x] = mie_texel;
}
