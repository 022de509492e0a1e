#version 330 core
// The selection outline (ui/selection_mask.h): a one-pixel line around the selected object's
// silhouette, found on the CPU in a mask traced at half the view's resolution, magnified with
// linear filtering (a soft line about two pixels wide) and blended over the tone-mapped image.
// The caller scissors the pass to the outline's bounding rectangle.
in vec2 v_uv;
out vec4 frag_color;

uniform sampler2D u_mask;   // R8 outline coverage, top row first (row 0 at uv.y = 0)
uniform vec4 u_color;       // straight alpha

void main() {
    float a = texture(u_mask, v_uv).r;
    if (a <= 0.0) discard;
    frag_color = vec4(u_color.rgb, a * u_color.a);
}
