#pragma once
// Colours and their opacity: the renderer's look in one place.
#include <cmath>
#include <cstdint>

namespace formation::render::detail {

struct Rgba {
  std::uint8_t r, g, b, a = 255;
};

inline constexpr Rgba kBackground{255, 255, 255};
inline constexpr Rgba kGrid{236, 236, 236};
inline constexpr Rgba kAxis{40, 40, 40};
inline constexpr Rgba kText{25, 25, 25};
inline constexpr Rgba kObstacleFill{150, 150, 150};
inline constexpr Rgba kObstacleStroke{70, 70, 70};
inline constexpr Rgba kRangeFill{120, 120, 120, 24};
inline constexpr Rgba kRangeStroke{120, 120, 120, 110};
inline constexpr Rgba kCorrection{230, 120, 0};  // a safety filter's correction arrows
inline constexpr Rgba kGoal{44, 160, 44};
inline constexpr Rgba kGoalFill{44, 160, 44, 45};
inline constexpr Rgba kLeader{214, 39, 40};
inline constexpr Rgba kLeaderStroke{110, 15, 15};
inline constexpr Rgba kFollower{31, 119, 180};
inline constexpr Rgba kFollowerStroke{12, 55, 95};
inline constexpr Rgba kLeaderTrail{240, 165, 165};
inline constexpr Rgba kFollowerTrail{160, 198, 228};
inline constexpr Rgba kLink{90, 90, 90, 140};
inline constexpr Rgba kSlot{110, 60, 160, 150};
inline constexpr Rgba kBody{110, 60, 160};
inline constexpr Rgba kVirtualFill{200, 120, 40, 40};
inline constexpr Rgba kVirtualStroke{200, 120, 40, 200};
inline constexpr Rgba kFailed{60, 60, 60};
inline constexpr Rgba kCut{200, 40, 40, 200};
// The leader's path (docs/paths.md), dashed in the leader's red, and its carrot.
inline constexpr Rgba kPath{214, 39, 40, 200};
inline constexpr Rgba kCarrot{110, 15, 15};
inline constexpr Rgba kSensing{40, 130, 90, 150};
inline constexpr Rgba kLegendFill{255, 255, 255, 235};
inline constexpr Rgba kLegendStroke{190, 190, 190};

// A translucent colour as it shows over the background, opaque.
inline Rgba over_background(Rgba c) {
  auto mix = [&](std::uint8_t f, std::uint8_t b) {
    return static_cast<std::uint8_t>((f * c.a + b * (255 - c.a) + 127) / 255);
  };
  return Rgba{mix(c.r, kBackground.r), mix(c.g, kBackground.g), mix(c.b, kBackground.b), 255};
}

inline Rgba faded(Rgba c, double alpha) {
  c.a = static_cast<std::uint8_t>(std::lround(c.a * alpha));
  return c;
}

}  // namespace formation::render::detail
