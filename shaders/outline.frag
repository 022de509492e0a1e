#version 330 core
// The selection outline: edge detection of the selection mask (ui/selection_mask.h: 1 where
// the selected object is the first hit, traced at half the view's resolution). A pixel is on
// the outline when the ring of mask samples around it holds both inside and outside; the
// linearly filtered mask makes the line's edges soft. Blended over the tone-mapped image.
in vec2 v_uv;
out vec4 frag_color;

uniform sampler2D u_mask;   // R8, top row first (row 0 at uv.y = 0), linear filtering
uniform vec2 u_view_size;   // viewport size in pixels
uniform float u_radius;     // half the line width, viewport pixels
uniform vec4 u_color;       // straight alpha

void main() {
    float c = texture(u_mask, v_uv).r;
    float lo = c, hi = c;
    const int n = 12;
    for (int i = 0; i < n; ++i) {
        float a = 6.2831853 * float(i) / float(n);
        vec2 o = vec2(cos(a), sin(a)) * u_radius / u_view_size;
        float m = texture(u_mask, v_uv + o).r;
        lo = min(lo, m);
        hi = max(hi, m);
    }
    float edge = smoothstep(0.15, 0.6, hi - lo);
    frag_color = vec4(u_color.rgb, edge * u_color.a);
}
