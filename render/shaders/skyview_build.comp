// Builds the sky-view texture of one frame (runtime_glsl/skylut_skyview.glsl) from the baked
// tables: one invocation per node, each writing its Rayleigh, Mie and (with the table's multiple
// component) multiple texel. The texels go to a storage buffer in the texture's layout (row by
// row, skylut_skyview_blocks size_nu texels a row), which the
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
    vec4 multiple_texel;
    skylut_skyview_node(skylut_params, skylut_skyview, transmittance_texture, rayleigh_texture, mie_texture,
                        node, rayleigh_texel, mie_texel, multiple_texel);
    int blocks = int(skylut_skyview_blocks(skylut_params));
    int row = node.y * blocks * columns;
    texels[row + node.x] = rayleigh_texel;
    texels[row + columns + node.x] = mie_texel;
    if (blocks == 3) texels[row + 2 * columns + node.x] = multiple_texel;
}
