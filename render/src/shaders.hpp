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

inline const char* kTriangleVertex = R"(#version 450 core
layout(location = 0) in vec2 p;       // px
layout(location = 1) in vec4 col;
uniform vec2 viewport;
flat out vec4 c;
void main() {
  c = col;
  gl_Position = vec4(p / viewport * 2.0 - 1.0, 0.0, 1.0);
}
)";

inline const char* kTriangleFragment = R"(#version 450 core
flat in vec4 c;
out vec4 color;
void main() { color = vec4(c.rgb * c.a, c.a); }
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

// A triangle that covers the whole viewport.
inline const char* kFullScreenVertex = R"(#version 450 core
void main() {
  vec2 p = vec2(float((gl_VertexID & 1) << 2) - 1.0, float((gl_VertexID & 2) << 1) - 1.0);
  gl_Position = vec4(p, 0.0, 1.0);
}
)";


// The heat map's values, one fragment per cell of the heat texture: log(1 + U), U the
// potential (docs/model.md) robot i would feel at the cell's centre, every other body where
// it is, from potential_terms.glsl (kPotentialTerms, placed before this), the formulas
// the controller evaluates in double. Positions are metres from an origin near the
// view, and distances are taken in double.
inline const char* kHeatValuesPrelude = R"(#version 450 core
#define FORMATION_FN
#define real float
const float CLEARANCE_EPSILON = 1e-6;
)";

inline const char* kHeatValuesFragment = R"(
// The bodies near each tile of tile_cells x tile_cells cells: list[t] to list[t + 1]
// (t = row * tiles.x + col) delimit indices into body, which come after the
// tiles.x * tiles.y + 1 offsets; only these can repel a cell of the tile.
// Doubles arrive through the buffer (OSMesa exports no glUniform*d): area (x0, y0 of the
// mapped area and its width, height, m), cells (the heat texture's size), spread (the
// other robots' mean x, y, m, their count, sum |p_j - mean|^2, m^2), then the bodies.
layout(std430, binding = 0) readonly buffer Bodies {
  dvec4 area;
  dvec4 cells;
  dvec4 spread;
  dvec4 body[];                 // per body two: a.x, a.y, b.x, b.y (m), then its radius (m),
                                // 0 robot / 1 obstacle / 2 escape disc, its group, 0
};
layout(std430, binding = 1) readonly buffer Tiles { int list[]; };
uniform ivec2 tiles;
uniform int tile_cells;
uniform float r_i;              // the robot's radius (m)
uniform vec3 robot_terms;       // alpha, beta, rho0 between robots
uniform vec4 obstacle_terms;    // beta, rho0, sigma of obstacles; the goal gain (0 for a follower)
uniform vec2 escape_terms;      // beta, rho0 of a stall's escape discs (a plain barrier)
uniform vec2 goal;
uniform vec2 scale;             // maps v to clamp((v - scale.x) * scale.y, 0, 1), unless scale.y == 0
out vec4 value;                 // the cell's colour (viridis' anchors, lightened) and v; v alone, raw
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
  // Distances in double, so that a clearance of a millimetre keeps its digits; the
  // terms in float.
  dvec2 at = area.xy + dvec2(gl_FragCoord.xy) / cells.xy * area.zw;
  // Attraction to every other robot: sum_j |at - p_j|^2 = n |at - mean|^2 + sum_j |p_j - mean|^2.
  dvec2 m = at - spread.xy;
  float u = attraction_potential(robot_terms.x, float(spread.z * dot(m, m) + spread.w));
  float rho_g = float(length(dvec2(goal) - at));
  ivec2 t = ivec2(gl_FragCoord.xy) / tile_cells;
  int k = t.y * tiles.x + t.x;
  // A body's term once its group ends: the least distance over the group's capsules
  // (one obstacle's), so one term per obstacle at its nearest point.
  double best = 0.0, kind = -1.0, group = -1.0;
  for (int e = list[k]; e <= list[k + 1]; ++e) {
    dvec4 ends = e < list[k + 1] ? body[2 * list[e]] : dvec4(0.0);
    dvec4 tag = e < list[k + 1] ? body[2 * list[e] + 1] : dvec4(0.0, -1.0, -2.0, 0.0);
    if (tag.z != group && kind >= 0.0) {
      float s = float(best) - r_i;
      if (kind == 0.0) u += barrier_potential(robot_terms.y, s, robot_terms.z);
      else if (kind == 1.0) u += obstacle_potential(obstacle_terms.x, s, obstacle_terms.y, rho_g, obstacle_terms.z);
      else u += barrier_potential(escape_terms.x, s, escape_terms.y);
      kind = -1.0;
    }
    if (e == list[k + 1]) break;
    dvec2 a = ends.xy, ab = ends.zw - ends.xy;
    double l2 = dot(ab, ab);
    double h = l2 > 0.0 ? clamp(dot(at - a, ab) / l2, 0.0, 1.0) : 0.0;
    double d = length(at - (a + h * ab)) - tag.x;
    if (kind < 0.0 || d < best) best = d;
    kind = tag.y;
    group = tag.z;
  }
  vec2 g = vec2(at - dvec2(goal));
  u += attraction_potential(obstacle_terms.w, dot(g, g));
  float v = log(1.0 + max(u, 0.0));
  if (scale.y == 0.0) {
    value = vec4(0.0, 0.0, 0.0, v);
  } else {
    v = clamp((v - scale.x) * scale.y, 0.0, 1.0);
    value = vec4(mix(vec3(1.0), viridis(v), 0.8), v);
  }
}
)";

// A heat-map frame's base over the plot's clip rectangle (outside it the static layer is
// opaque): the map inside the plot (colours and values in [0, 1] per cell, interpolated,
// with a contour line every 1/levels) and the background on the rectangle's edge pixels
// beyond it, drawn *under* the static layer already in the frame (blend
// ONE_MINUS_DST_ALPHA, ONE), which saves reading that layer in the shader.
inline const char* kHeatFragment = R"(#version 450 core
uniform sampler2D field;
uniform vec4 rect;  // plot x0, y0, x1, y1 (px)
uniform vec3 background;
uniform float levels;
out vec4 color;
void main() {
  vec2 uv = (gl_FragCoord.xy - rect.xy) / (rect.zw - rect.xy);
  vec4 cell = texture(field, uv);
  float v = cell.a;
  float f = v * levels;
  float fw = max(fwidth(f), 1e-6);
  float line = 1.0 - clamp(abs(fract(f + 0.5) - 0.5) / fw, 0.0, 1.0);
  // No lines where the map saturates, nor where they would crowd closer than a pixel.
  line *= step(0.5 / levels, v) * step(v, 1.0 - 0.5 / levels) * clamp(2.0 - fw * 2.0, 0.0, 1.0);
  bool inside = all(greaterThanEqual(gl_FragCoord.xy, rect.xy)) && all(lessThan(gl_FragCoord.xy, rect.zw));
  color = vec4(inside ? mix(cell.rgb, vec3(0.1), 0.45 * line) : background, 1.0);
}
)";

}  // namespace formation::render::detail::shaders
