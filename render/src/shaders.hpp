#pragma once
// GLSL 4.50 core sources. Everything is placed in pixels (GL convention: origin at the
// bottom left) and antialiased analytically, one instanced quad per disc, segment or
// glyph. Colours arrive straight and leave premultiplied (blend ONE, ONE_MINUS_SRC_ALPHA).

namespace formation::render::detail::shaders {

inline const char* kDiscVertex = R"(#version 450 core
layout(location = 0) in vec2 corner;
layout(location = 1) in vec4 disc;    // centre x, y, radius, stroke width (px)
layout(location = 2) in vec4 fill;
layout(location = 3) in vec4 stroke;
uniform vec2 viewport;
out vec2 local;
flat out vec4 d;
flat out vec4 f;
flat out vec4 s;
void main() {
  local = corner * (disc.z + 1.0);
  d = disc; f = fill; s = stroke;
  gl_Position = vec4((disc.xy + local) / viewport * 2.0 - 1.0, 0.0, 1.0);
}
)";

inline const char* kDiscFragment = R"(#version 450 core
in vec2 local;
flat in vec4 d;
flat in vec4 f;
flat in vec4 s;
out vec4 color;
void main() {
  float r = length(local);
  float outer = clamp(d.z + 0.5 - r, 0.0, 1.0);
  float inner = clamp(d.z - d.w + 0.5 - r, 0.0, 1.0);
  color = vec4(f.rgb * f.a, f.a) * inner + vec4(s.rgb * s.a, s.a) * (outer - inner);
  if (color.a <= 0.0) discard;
}
)";

inline const char* kSegmentVertex = R"(#version 450 core
layout(location = 0) in vec2 corner;
layout(location = 1) in vec4 ends;    // x0, y0, x1, y1 (px)
layout(location = 2) in float half_width;
layout(location = 3) in vec4 col;
uniform vec2 viewport;
out vec2 pos;
flat out vec4 e;
flat out float hw;
flat out vec4 c;
void main() {
  vec2 a = ends.xy, b = ends.zw, dir = b - a;
  float len = length(dir);
  vec2 t = len > 1e-6 ? dir / len : vec2(1.0, 0.0);
  vec2 n = vec2(-t.y, t.x);
  float ext = half_width + 1.0;
  pos = mix(a - t * ext, b + t * ext, corner.x * 0.5 + 0.5) + n * corner.y * ext;
  e = ends; hw = half_width; c = col;
  gl_Position = vec4(pos / viewport * 2.0 - 1.0, 0.0, 1.0);
}
)";

inline const char* kSegmentFragment = R"(#version 450 core
in vec2 pos;
flat in vec4 e;
flat in float hw;
flat in vec4 c;
out vec4 color;
void main() {
  vec2 pa = pos - e.xy, ba = e.zw - e.xy;
  float bb = dot(ba, ba);
  float h = bb > 0.0 ? clamp(dot(pa, ba) / bb, 0.0, 1.0) : 0.0;
  float cover = clamp(hw + 0.5 - length(pa - ba * h), 0.0, 1.0) * c.a;
  if (cover <= 0.0) discard;
  color = vec4(c.rgb * cover, cover);
}
)";

inline const char* kGlyphVertex = R"(#version 450 core
layout(location = 0) in vec2 corner;
layout(location = 1) in vec4 rect;    // x0, y0 (bottom left), x1, y1 (px)
layout(location = 2) in vec4 texels;  // atlas u at x0, v at y1 (top), u at x1, v at y0
layout(location = 3) in vec4 col;
uniform vec2 viewport;
out vec2 uv;
flat out vec4 c;
void main() {
  vec2 q = corner * 0.5 + 0.5;
  vec2 p = vec2(mix(rect.x, rect.z, q.x), mix(rect.y, rect.w, q.y));
  uv = vec2(mix(texels.x, texels.z, q.x), mix(texels.w, texels.y, q.y));
  c = col;
  gl_Position = vec4(p / viewport * 2.0 - 1.0, 0.0, 1.0);
}
)";

inline const char* kGlyphFragment = R"(#version 450 core
in vec2 uv;
flat in vec4 c;
uniform sampler2D atlas;
out vec4 color;
void main() {
  float a = texelFetch(atlas, ivec2(floor(uv)), 0).r * c.a;
  if (a <= 0.0) discard;
  color = vec4(c.rgb * a, a);
}
)";

// A layer (premultiplied) laid over the whole frame, texel for pixel.
inline const char* kCompositeVertex = R"(#version 450 core
void main() {
  vec2 p = vec2(float((gl_VertexID & 1) << 2) - 1.0, float((gl_VertexID & 2) << 1) - 1.0);
  gl_Position = vec4(p, 0.0, 1.0);
}
)";

inline const char* kCompositeFragment = R"(#version 450 core
uniform sampler2D layer;
out vec4 color;
void main() { color = texelFetch(layer, ivec2(gl_FragCoord.xy), 0); }
)";

// The potential heat map over the plot: values in [0, 1] per cell, interpolated,
// coloured along viridis' anchors, with a contour line every 1/levels.
inline const char* kHeatVertex = R"(#version 450 core
uniform vec4 rect;  // plot x0, y0, x1, y1 (px)
uniform vec2 viewport;
out vec2 uv;
void main() {
  vec2 q = vec2(float(gl_VertexID & 1), float((gl_VertexID >> 1) & 1));
  uv = q;
  gl_Position = vec4(mix(rect.xy, rect.zw, q) / viewport * 2.0 - 1.0, 0.0, 1.0);
}
)";

inline const char* kHeatFragment = R"(#version 450 core
in vec2 uv;
uniform sampler2D field;
uniform float levels;
out vec4 color;
vec3 viridis(float t) {
  const vec3 c0 = vec3(0.267, 0.005, 0.329), c1 = vec3(0.231, 0.322, 0.545),
             c2 = vec3(0.129, 0.569, 0.549), c3 = vec3(0.369, 0.788, 0.384), c4 = vec3(0.992, 0.906, 0.145);
  t = clamp(t, 0.0, 1.0) * 4.0;
  if (t < 1.0) return mix(c0, c1, t);
  if (t < 2.0) return mix(c1, c2, t - 1.0);
  if (t < 3.0) return mix(c2, c3, t - 2.0);
  return mix(c3, c4, t - 3.0);
}
void main() {
  float v = texture(field, uv).r;
  float f = v * levels;
  float fw = max(fwidth(f), 1e-6);
  float line = 1.0 - clamp(abs(fract(f + 0.5) - 0.5) / fw, 0.0, 1.0);
  // No lines where the map saturates, nor where they would crowd closer than a pixel.
  line *= step(0.5 / levels, v) * step(v, 1.0 - 0.5 / levels) * clamp(2.0 - fw * 2.0, 0.0, 1.0);
  vec3 rgb = mix(mix(vec3(1.0), viridis(v), 0.8), vec3(0.1), 0.45 * line);
  color = vec4(rgb, 1.0);
}
)";

}  // namespace formation::render::detail::shaders
