#version 330 core
// Display transform of the linear float film: exposure (EV), tone mapping, sRGB encoding and
// dither. Must match renderer/image/tonemap.cpp and to_srgb8 in renderer/image/image_io.cpp (the viewer's
// GL test renders a ramp through both and compares).
in vec2 v_uv;
out vec4 frag_color;

uniform sampler2D u_film;    // RGB32F, top row first (row 0 at uv.y = 0)
uniform float u_exposure;    // EV
uniform int u_tonemap;       // 0 none, 1 Reinhard, 2 ACES fitted, 3 Khronos PBR Neutral, 4 AgX
uniform int u_dither;        // 0 or 1
uniform vec2 u_film_size;    // texels

vec3 pbr_neutral(vec3 c) {
    const float start = 0.8 - 0.04;
    const float desat = 0.15;
    float x = min(c.r, min(c.g, c.b));
    float offset = x < 0.08 ? x - 6.25 * x * x : 0.04;
    c -= offset;
    float peak = max(c.r, max(c.g, c.b));
    if (peak < start) return c;
    const float d = 1.0 - start;
    float new_peak = 1.0 - d * d / (peak + d - start);
    c *= new_peak / peak;
    float g = 1.0 - 1.0 / (desat * (peak - new_peak) + 1.0);
    return mix(c, vec3(new_peak), g);
}

vec3 aces_fitted(vec3 c) {
    const mat3 m_in = mat3(0.59719, 0.07600, 0.02840, 0.35458, 0.90834, 0.13383, 0.04823, 0.01566,
                           0.83777);
    const mat3 m_out = mat3(1.60475, -0.10208, -0.00327, -0.53108, 1.10813, -0.07276, -0.07367,
                            -0.00605, 1.07602);
    c = m_in * c;
    vec3 a = c * (c + 0.0245786) - 0.000090537;
    vec3 b = c * (0.983729 * c + 0.4329510) + 0.238081;
    c = a / b;
    return m_out * c;
}

// AgX (Troy Sobotka), the minimal polynomial fit by Benjamin Wrensch; the same in tonemap.cpp.
vec3 agx(vec3 c) {
    const mat3 inset = mat3(0.842479062253094, 0.0423282422610123, 0.0423756549057051,
                            0.0784335999999992, 0.878468636469772, 0.0784336,
                            0.0792237451477643, 0.0791661274605434, 0.879142973793104);
    const mat3 outset = mat3(1.19687900512017, -0.0528968517574562, -0.0529716355144438,
                             -0.0980208811401368, 1.15190312990417, -0.0980434501171241,
                             -0.0990297440797205, -0.0989611768448433, 1.15107367264116);
    const float min_ev = -12.47393, max_ev = 4.026069;
    c = inset * c;
    c = clamp(log2(max(c, vec3(1e-10))), min_ev, max_ev);
    c = (c - min_ev) / (max_ev - min_ev);
    vec3 x2 = c * c, x4 = x2 * x2;
    c = 15.5 * x4 * x2 - 40.14 * x4 * c + 31.96 * x4 - 6.868 * x2 * c + 0.4298 * x2 + 0.1191 * c - 0.00232;
    c = outset * c;
    // The curve's output is display-encoded (gamma 2.2); return linear for the sRGB step.
    return pow(max(c, vec3(0.0)), vec3(2.2));
}

float srgb_encode(float x) {
    x = clamp(x, 0.0, 1.0);
    return x <= 0.0031308 ? 12.92 * x : 1.055 * pow(x, 1.0 / 2.4) - 0.055;
}

bool finite(float x) { return !(isnan(x) || isinf(x)); }

void main() {
    ivec2 px = ivec2(min(v_uv * u_film_size, u_film_size - 1.0));
    vec3 c = texelFetch(u_film, px, 0).rgb;
    if (!finite(c.r)) c.r = 0.0;
    if (!finite(c.g)) c.g = 0.0;
    if (!finite(c.b)) c.b = 0.0;
    c = max(c, vec3(0.0)) * exp2(u_exposure);
    if (u_tonemap == 1) c = c / (vec3(1.0) + c);
    else if (u_tonemap == 2) c = aces_fitted(c);
    else if (u_tonemap == 3) c = pbr_neutral(c);
    else if (u_tonemap == 4) c = agx(c);
    c = clamp(c, vec3(0.0), vec3(1.0));
    // The PNG writer's dither: +-0.5 LSB from a hash of the film pixel.
    uint h = uint(px.x) * 0x8da6b343u ^ uint(px.y) * 0xd8163841u;
    h ^= h >> 13u; h *= 0x9e3779b1u; h ^= h >> 16u;
    float d = u_dither != 0 ? (float(h >> 8u) * (1.0 / 16777216.0) - 0.5) : 0.0;
    vec3 v = vec3(srgb_encode(c.r), srgb_encode(c.g), srgb_encode(c.b)) * 255.0 + d;
    // The framebuffer rounds to the nearest of 256 levels, as floor(v + 0.5) does on the CPU.
    frag_color = vec4(clamp(v, 0.0, 255.0) / 255.0, 1.0);
}
