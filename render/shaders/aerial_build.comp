// Builds the aerial-perspective volume of one frame (runtime_glsl/skylut_aerial.glsl) from the
// transmittance table: one invocation per chart node, marching its direction slice after slice
// and writing the slice's three texels (four with the tables' multiple component). The texels go
// to a storage buffer in the 3D texture's layout (slice by slice, row by row, skylut_aerial_blocks
// size_nu texels a row), which the host uploads as the sampled texture of the per-point pass; an
// engine would imageStore them.
layout(local_size_x = 8, local_size_y = 8) in;

layout(std140, binding = 0) uniform SkylutBlock { SkylutParams skylut_params; };
layout(binding = 1) uniform sampler2D transmittance_texture;
layout(binding = 2) uniform sampler3D rayleigh_texture;
layout(binding = 3) uniform sampler3D mie_texture;
layout(std140, binding = 10) uniform SkylutAerialBlock { SkylutAerialVolume skylut_aerial; };
layout(std430, binding = 6) writeonly buffer SkylutAerialTexels { vec4 texels[]; };

void main()
{
    ivec2 node = ivec2(gl_GlobalInvocationID.xy);
    int columns = int(skylut_aerial.size_nu);
    int rows = int(skylut_aerial.size_mu);
    if (node.x >= columns || node.y >= rows) return;
    int blocks = int(skylut_aerial_blocks(skylut_params));
    SkylutAerialMarch march = skylut_aerial_march_start(skylut_params, skylut_aerial, transmittance_texture, node);
    vec3 multiple_camera = blocks == 4
                               ? skylut_aerial_multiple_at_camera(skylut_params, skylut_aerial, rayleigh_texture, march)
                               : vec3(0.0);
    for (int k = 0; k < int(skylut_aerial.slices); ++k) {
        skylut_aerial_march_to_slice(skylut_params, skylut_aerial, transmittance_texture, k, march);
        vec4 rayleigh_texel;
        vec4 mie_texel;
        vec4 optical_depth_texel;
        skylut_aerial_texels(skylut_params, march, rayleigh_texel, mie_texel, optical_depth_texel);
        int row = (k * rows + node.y) * blocks * columns;
        texels[row + node.x] = rayleigh_texel;
        texels[row + columns + node.x] = mie_texel;
        texels[row + 2 * columns + node.x] = optical_depth_texel;
        if (blocks == 4)
            texels[row + 3 * columns + node.x] =
                skylut_aerial_multiple_texel(skylut_params, skylut_aerial, rayleigh_texture, march, multiple_camera);
    }
}
