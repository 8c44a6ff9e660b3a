// OpenCL C prelude for the shared math (shared_math/skylut_math/*.glsl): float32 everywhere,
// OpenCL C 1.2, no fast-math (the program is built with -cl-std=CL1.2 and nothing else).
#define skylut_real float
#define SKYLUT_R(x) x##f
#define SKYLUT_PI M_PI_F
#define SKYLUT_PRECISE
// Veltkamp splitter 2^12 + 1 for float32 (ray_sphere.glsl).
#define SKYLUT_SPLITTER 4097.0f
// Distances to the ground from the compensated discriminant (ray_sphere.glsl).
#define SKYLUT_COMPENSATED_GROUND
#define SKYLUT_FN
