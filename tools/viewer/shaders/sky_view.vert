// One triangle that covers the screen; ndc goes to the fragment shader, which builds the
// pixel's view ray itself (no geometry: the sky is the whole image).
out vec2 ndc;
void main()
{
    vec2 p = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2)) * 2.0 - 1.0;
    ndc = p;
    gl_Position = vec4(p, 0.0, 1.0);
}
