// skylut's GLSL ES 3.00 runtime in plain WebGL2: loads a `skylut export --format raw` directory
// (export/skylut.json and its .bin textures) and draws the sky of a perspective camera.
// URL parameters (all optional): export=DIR (default "export"), glsl=FILE (default
// "skylut_glsl300es.glsl"), filtering=manual (NEAREST textures and the runtime's
// SKYLUT_MANUAL_FILTERING even where the hardware could filter); a fixed view for tests: width, height, altitude (m), view_zenith,
// view_azimuth, fov (horizontal, deg), sun_zenith, sun_azimuth (deg); report=URL makes the page
// POST the linear radiance (float32 RGBA, top row first) to URL/pixels and a PNG to
// URL/screenshot, as `skylut render --out FILE.exr` writes the same view (docs/cli.md).
"use strict";

const query = new URLSearchParams(location.search);
const statusLine = document.getElementById("status");
function fail(message) { statusLine.textContent = message; throw new Error(message); }

const canvas = document.getElementById("sky");
if (query.has("width")) canvas.width = Number(query.get("width"));
if (query.has("height")) canvas.height = Number(query.get("height"));
const gl = canvas.getContext("webgl2", { antialias: false, preserveDrawingBuffer: true });
if (!gl) fail("WebGL2 is not available in this browser");
// Rendering into a float target needs EXT_color_buffer_float; without it the radiance would be
// clamped to [0, 1] before the exposure.
if (!gl.getExtension("EXT_color_buffer_float")) fail("EXT_color_buffer_float is missing: no float render target");
const floatLinear = gl.getExtension("OES_texture_float_linear") !== null;
const forceManual = query.get("filtering") === "manual";

async function fetchOk(url, as) {
  const r = await fetch(url);
  if (!r.ok) fail(url + ": HTTP " + r.status);
  return as === "json" ? r.json() : as === "text" ? r.text() : r.arrayBuffer();
}

function compile(type, text) {
  const s = gl.createShader(type);
  gl.shaderSource(s, text);
  gl.compileShader(s);
  if (!gl.getShaderParameter(s, gl.COMPILE_STATUS)) fail("shader: " + gl.getShaderInfoLog(s));
  return s;
}
function program(vs, fs) {
  const p = gl.createProgram();
  gl.attachShader(p, compile(gl.VERTEX_SHADER, vs));
  gl.attachShader(p, compile(gl.FRAGMENT_SHADER, fs));
  gl.linkProgram(p);
  if (!gl.getProgramParameter(p, gl.LINK_STATUS)) fail("link: " + gl.getProgramInfoLog(p));
  return p;
}

// One full-screen triangle; the fragment shader reconstructs each pixel's view ray.
const vertexShader = `#version 300 es
void main() {
  vec2 p = vec2(gl_VertexID == 1 ? 3.0 : -1.0, gl_VertexID == 2 ? 3.0 : -1.0);
  gl_Position = vec4(p, 0.0, 1.0);
}`;

// The view ray of pixel (x, y) exactly as `skylut render --projection perspective` builds it
// (render/src/camera_rays.cpp): forward from the view zenith and azimuth, right horizontal,
// up towards the zenith, the image plane at distance 1 spanning tan(fov / 2) over half the width.
function skyShader(runtime, defines) {
  return "#version 300 es\n" + defines.map(d => "#define " + d + "\n").join("") + runtime + `
layout(std140) uniform SkylutBlock { SkylutParams skylut_params; };
uniform sampler2D transmittance_texture;
uniform sampler3D rayleigh_texture;
uniform sampler3D mie_texture;
uniform vec2 image_size_px;
uniform vec3 forward, right_dir, up_dir, sun_dir;
uniform float plane_per_px, altitude_m;
out vec4 radiance;
void main() {
  vec2 p = gl_FragCoord.xy - 0.5 * image_size_px;  // pixel centre from the image centre, +y up
  vec3 d = normalize(forward + plane_per_px * (p.x * right_dir + p.y * up_dir));
  float mu = d.z, mu_s = sun_dir.z, nu = clamp(dot(d, sun_dir), -1.0, 1.0);
  vec3 t;
  vec3 l = skylut_sky_radiance(skylut_params, transmittance_texture, rayleigh_texture, mie_texture,
                               altitude_m, mu, mu_s, nu, t);
  if (!skylut_view_hits_ground(skylut_params, altitude_m, mu))
    l += skylut_sun_disc_radiance_through(skylut_params, nu, t);  // the disc, as render adds it
  radiance = vec4(l, 1.0);
}`;
}

// Display: exposure and the sRGB transfer function (IEC 61966-2-1).
const displayShader = `#version 300 es
precision highp float;
uniform sampler2D radiance_texture;
uniform float exposure_scale;
out vec4 color;
void main() {
  vec3 c = clamp(texelFetch(radiance_texture, ivec2(gl_FragCoord.xy), 0).rgb * exposure_scale, 0.0, 1.0);
  color = vec4(mix(12.92 * c, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(0.0031308, c)), 1.0);
}`;

function texture(unit, entry, bytes) {
  const half = entry.type === "float16";
  const data = half ? new Uint16Array(bytes) : new Float32Array(bytes);
  const target = entry.dimensions === 3 ? gl.TEXTURE_3D : gl.TEXTURE_2D;
  const t = gl.createTexture();
  gl.activeTexture(gl.TEXTURE0 + unit);
  gl.bindTexture(target, t);
  const internal = half ? gl.RGBA16F : gl.RGBA32F, type = half ? gl.HALF_FLOAT : gl.FLOAT;
  gl.pixelStorei(gl.UNPACK_ALIGNMENT, 1);
  if (target === gl.TEXTURE_3D)
    gl.texImage3D(target, 0, internal, entry.width, entry.height, entry.depth, 0, gl.RGBA, type, data);
  else gl.texImage2D(target, 0, internal, entry.width, entry.height, 0, gl.RGBA, type, data);
  // float32 textures are filterable only with OES_texture_float_linear; without it the
  // runtime's SKYLUT_MANUAL_FILTERING interpolates from texelFetch, and NEAREST keeps the
  // textures complete (a LINEAR float texture without the extension samples as black).
  const filter = !forceManual && (half || floatLinear) ? gl.LINEAR : gl.NEAREST;
  gl.texParameteri(target, gl.TEXTURE_MIN_FILTER, filter);
  gl.texParameteri(target, gl.TEXTURE_MAG_FILTER, filter);
  for (const wrap of [gl.TEXTURE_WRAP_S, gl.TEXTURE_WRAP_T, gl.TEXTURE_WRAP_R])
    gl.texParameteri(target, wrap, gl.CLAMP_TO_EDGE);
  return t;
}

function radians(deg) { return deg * Math.PI / 180; }
function spherical(zenith, azimuth) {
  return [Math.sin(zenith) * Math.cos(azimuth), Math.sin(zenith) * Math.sin(azimuth), Math.cos(zenith)];
}

async function main() {
  const dir = query.get("export") || "export";
  const manifest = await fetchOk(dir + "/skylut.json", "json");
  if (manifest.format !== "raw") fail(dir + "/skylut.json: format " + manifest.format + "; expected raw");
  const runtime = await fetchOk(query.get("glsl") || "skylut_glsl300es.glsl", "text");
  const defines = manifest.glsl_defines.slice();
  const anyFloat32 = Object.values(manifest.textures).some(t => t.type === "float32");
  if (forceManual || (anyFloat32 && !floatLinear)) defines.push("SKYLUT_MANUAL_FILTERING");
  const sky = program(vertexShader, skyShader(runtime, defines));
  const display = program(vertexShader, displayShader);

  // The parameter block: the manifest's exact std140 bytes.
  const block = Uint8Array.from(atob(manifest.params_std140_base64), c => c.charCodeAt(0));
  const ubo = gl.createBuffer();
  gl.bindBuffer(gl.UNIFORM_BUFFER, ubo);
  gl.bufferData(gl.UNIFORM_BUFFER, block, gl.STATIC_DRAW);
  gl.uniformBlockBinding(sky, gl.getUniformBlockIndex(sky, "SkylutBlock"), 0);
  gl.bindBufferBase(gl.UNIFORM_BUFFER, 0, ubo);

  gl.useProgram(sky);
  const names = ["transmittance", "scattering_rayleigh", "scattering_mie"];
  const samplers = ["transmittance_texture", "rayleigh_texture", "mie_texture"];
  for (let i = 0; i < 3; ++i) {
    const entry = manifest.textures[names[i]];
    if (entry) texture(i, entry, await fetchOk(dir + "/" + entry.file));
    else {  // a component the bake left out: the runtime's SKYLUT_NO_* define skips it
      gl.activeTexture(gl.TEXTURE0 + i);
      gl.bindTexture(i === 0 ? gl.TEXTURE_2D : gl.TEXTURE_3D, gl.createTexture());
    }
    gl.uniform1i(gl.getUniformLocation(sky, samplers[i]), i);
  }

  // The float target the sky is drawn into, then displayed (and read back for tests).
  const target = gl.createTexture();
  gl.activeTexture(gl.TEXTURE3);
  gl.bindTexture(gl.TEXTURE_2D, target);
  gl.texStorage2D(gl.TEXTURE_2D, 1, gl.RGBA32F, canvas.width, canvas.height);
  const fbo = gl.createFramebuffer();
  gl.bindFramebuffer(gl.FRAMEBUFFER, fbo);
  gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.TEXTURE_2D, target, 0);
  if (gl.checkFramebufferStatus(gl.FRAMEBUFFER) !== gl.FRAMEBUFFER_COMPLETE) fail("the RGBA32F target is incomplete");

  const slider = id => document.getElementById(id);
  const view = {
    zenith: Number(query.get("view_zenith") || 85), azimuth: Number(query.get("view_azimuth") || 0),
    fov: Number(query.get("fov") || 90),
  };
  if (query.has("sun_zenith")) slider("sun_zenith").value = query.get("sun_zenith");
  if (query.has("sun_azimuth")) slider("sun_azimuth").value = query.get("sun_azimuth");
  const fixedAltitude = query.has("altitude") ? Number(query.get("altitude")) : null;

  function draw() {
    const sliderAltitude = Number(slider("altitude").value);
    const altitude = fixedAltitude !== null ? fixedAltitude : (sliderAltitude === 0 ? 0 : Math.pow(10, sliderAltitude));
    const sunZenith = Number(slider("sun_zenith").value), sunAzimuth = Number(slider("sun_azimuth").value);
    const ev = Number(slider("exposure").value);
    slider("sun_zenith_value").textContent = sunZenith.toFixed(1);
    slider("sun_azimuth_value").textContent = sunAzimuth.toFixed(1);
    slider("altitude_value").textContent = altitude.toFixed(0);
    slider("exposure_value").textContent = ev.toFixed(1);
    const theta = radians(view.zenith), phi = radians(view.azimuth);
    gl.useProgram(sky);
    gl.bindFramebuffer(gl.FRAMEBUFFER, fbo);
    gl.viewport(0, 0, canvas.width, canvas.height);
    const u = n => gl.getUniformLocation(sky, n);
    gl.uniform2f(u("image_size_px"), canvas.width, canvas.height);
    gl.uniform3fv(u("forward"), spherical(theta, phi));
    gl.uniform3fv(u("right_dir"), [-Math.sin(phi), Math.cos(phi), 0]);
    gl.uniform3fv(u("up_dir"), [-Math.cos(theta) * Math.cos(phi), -Math.cos(theta) * Math.sin(phi), Math.sin(theta)]);
    gl.uniform3fv(u("sun_dir"), spherical(radians(sunZenith), radians(sunAzimuth)));
    gl.uniform1f(u("plane_per_px"), Math.tan(0.5 * radians(view.fov)) / (0.5 * canvas.width));
    gl.uniform1f(u("altitude_m"), altitude);
    gl.drawArrays(gl.TRIANGLES, 0, 3);
    gl.useProgram(display);
    gl.bindFramebuffer(gl.FRAMEBUFFER, null);
    gl.uniform1i(gl.getUniformLocation(display, "radiance_texture"), 3);
    gl.uniform1f(gl.getUniformLocation(display, "exposure_scale"), Math.pow(2, ev));
    gl.drawArrays(gl.TRIANGLES, 0, 3);
  }
  for (const id of ["sun_zenith", "sun_azimuth", "altitude", "exposure"]) slider(id).addEventListener("input", draw);
  draw();
  statusLine.textContent = "";

  const report = query.get("report");
  if (report) {
    // The linear radiance, rows flipped to top first (readPixels starts at the bottom row).
    gl.bindFramebuffer(gl.FRAMEBUFFER, fbo);
    const w = canvas.width, h = canvas.height;
    const pixels = new Float32Array(w * h * 4);
    gl.readPixels(0, 0, w, h, gl.RGBA, gl.FLOAT, pixels);
    const top = new Float32Array(w * h * 4);
    for (let y = 0; y < h; ++y) top.set(pixels.subarray((h - 1 - y) * w * 4, (h - y) * w * 4), y * w * 4);
    await fetch(report + "/pixels", { method: "POST", body: top.buffer });
    const png = await new Promise(resolve => canvas.toBlob(resolve, "image/png"));
    await fetch(report + "/screenshot", { method: "POST", body: png });
  }
}

main().catch(e => {
  statusLine.textContent = String(e);
  const report = query.get("report");
  if (report) fetch(report + "/error", { method: "POST", body: String(e) });
});
