#include "envs/episode/runs_picture.h"

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "common/bitmap_font.h"

namespace barn {
namespace {

constexpr Rgb kCaptionBackground{255, 255, 255};
constexpr Rgb kTextColor{30, 30, 30};
constexpr Rgb kCollisionColor{230, 20, 20};
constexpr int kMargin = 6, kLineHeight = 11;  // px

std::string Outcome(const RunPicture& run) {
  if (run.success) {
    char text[32];
    std::snprintf(text, sizeof text, "success %.1f s", run.time);
    return text;
  }
  return run.collision ? "collision" : "timeout";
}

// A key: a swatch (a line or a dot) then its label; returns the x after it.
int Key(Image& image, int x, int y, Rgb color, bool dot, const std::string& label) {
  if (dot)
    image.FillCircle(x + 4, y + kGlyphHeight / 2.0, 3.5, color);
  else
    image.DrawLine(x, y + kGlyphHeight / 2.0, x + 12, y + kGlyphHeight / 2.0, 3, color);
  return DrawText(image, x + 16, y, label, kTextColor) + 10;
}

// `text` broken at spaces into lines no wider than `width_px` (a word wider than that stays
// whole on its own line), so that the caption's long lines stay inside a narrow picture.
std::vector<std::string> WrapToWidth(const std::string& text, int width_px) {
  std::vector<std::string> lines;
  std::string line;
  size_t start = 0;
  while (start <= text.size()) {
    const size_t space = std::min(text.find(' ', start), text.size());
    const std::string word = text.substr(start, space - start);
    const std::string longer = line.empty() ? word : line + " " + word;
    if (!line.empty() && TextWidth(longer) > width_px) {
      lines.push_back(line);
      line = word;
    } else {
      line = longer;
    }
    start = space + 1;
  }
  lines.push_back(line);
  return lines;
}

}  // namespace

Rgb RunColor(size_t index) {
  static constexpr Rgb kColors[4] = {{20, 20, 20}, {120, 60, 160}, {30, 140, 140}, {160, 100, 30}};
  return kColors[index % 4];
}

Image RenderRuns(const World& world, const std::vector<RunPicture>& runs, const WorldView& view) {
  const Image map = RenderWorld(world, view);
  Image map_with_runs = map;
  for (size_t r = 0; r < runs.size(); ++r)
    DrawPolyline(map_with_runs, view, runs[r].path, 2, RunColor(r));
  for (const RunPicture& run : runs) {
    if (run.collision) {
      map_with_runs.FillCircle(view.PixelX(run.collision->x), view.PixelY(run.collision->y), 5,
                               kCollisionColor);
    }
  }
  int successes = 0, collisions = 0;
  for (const RunPicture& run : runs) {
    successes += run.success;
    collisions += run.collision.has_value();
  }
  char totals[96];
  std::snprintf(totals, sizeof totals, "%zu run%s: %d success, %d collision, %d timeout",
                runs.size(), runs.size() == 1 ? "" : "s", successes, collisions,
                static_cast<int>(runs.size()) - successes - collisions);
  const std::vector<std::string> totals_lines = WrapToWidth(totals, map.width() - 2 * kMargin);
  const int listed = static_cast<int>(std::min<size_t>(runs.size(), kCaptionRunLines));
  const bool more = static_cast<int>(runs.size()) > listed;
  // title, totals, runs, legend
  const int lines = 1 + static_cast<int>(totals_lines.size()) + listed + (more ? 1 : 0) + 2;
  Image image(map.width(), map.height() + 2 * kMargin + lines * kLineHeight, kCaptionBackground);
  for (int y = 0; y < map.height(); ++y) {
    for (int x = 0; x < map.width(); ++x) image.Set(x, y, map_with_runs.At(x, y));
  }
  int y = map.height() + kMargin;
  DrawText(image, kMargin, y, world.id, kTextColor);
  y += kLineHeight;
  for (const std::string& line : totals_lines) {
    DrawText(image, kMargin, y, line, kTextColor);
    y += kLineHeight;
  }
  for (int r = 0; r < listed; ++r) {
    Key(image, kMargin, y, RunColor(r), false,
        "run " + std::to_string(r + 1) + ": " + Outcome(runs[r]));
    y += kLineHeight;
  }
  if (more) {
    DrawText(image, kMargin, y, "(" + std::to_string(runs.size() - listed) + " more runs)",
             kTextColor);
    y += kLineHeight;
  }
  int x = Key(image, kMargin, y, kReferencePathColor, false, "reference path");
  x = Key(image, x, y, kStartColor, true, "start");
  Key(image, x, y, kGoalColor, true, "goal");
  y += kLineHeight;
  x = Key(image, kMargin, y, kObstacleColor, true, "obstacle");
  x = Key(image, x, y, kCollisionColor, true, "first contact");
  if (!world.moving.empty()) Key(image, x, y, kMovingPathColor, false, "moving obstacle path");
  return image;
}

}  // namespace barn
