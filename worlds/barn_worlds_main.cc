// barn-worlds: inspect, draw, generate and measure world sets.
//   barn-worlds [--worlds SET] [--data DIR] list
//   barn-worlds [--worlds SET] [--data DIR] show N [--png FILE]
//   barn-worlds generate --seed S --count K --out DIR
//   barn-worlds [--worlds SET] [--data DIR] metrics
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/command_line.h"
#include "worlds/barn_dataset.h"
#include "worlds/difficulty_metrics.h"
#include "worlds/sdf_world_file.h"
#include "worlds/world_generator.h"
#include "worlds/world_render.h"
#include "worlds/world_set.h"

namespace barn {
namespace {

struct Arguments {
  std::string worlds = "default";
  std::string data_dir;
  int world = 0;  // show's world number
  std::string png, out;
  int64_t seed = 0, count = 0;
};

WorldSet OpenSet(const Arguments& args) {
  return WorldSet::Parse(args.worlds, BarnDataDirFromEnvironment(args.data_dir));
}

int List(const Arguments& args) {
  const WorldSet set = OpenSet(args);
  std::printf("%-12s %9s %7s %14s %10s\n", "world", "cylinders", "moving", "path_length_m",
              "t_opt_s");
  for (int i = 0; i < set.size(); ++i) {
    const World world = set.Load(i);
    std::printf("%-12s %9zu %7zu %14.3f %10.3f\n", world.id.c_str(), world.cylinders.size(),
                world.moving.size(), world.path.length, world.path.optimal_time);
  }
  return 0;
}

// Whether the set is valid (its name, and the dataset a BARN set needs) without loading a
// world: its size and first and last world ids.
int Check(const Arguments& args) {
  const WorldSet set = OpenSet(args);
  std::printf("%s: %d worlds (%s .. %s)\n", args.worlds.c_str(), set.size(), set.WorldId(0).c_str(),
              set.WorldId(set.size() - 1).c_str());
  return 0;
}

int Show(const Arguments& args) {
  const WorldSet set = OpenSet(args);
  if (args.world >= set.size()) {
    throw UsageError("world number must be an integer in [0, " + std::to_string(set.size() - 1) +
                     "], got " + std::to_string(args.world));
  }
  const int position = args.world;
  const World world = set.Load(position);
  std::printf("world %s (position %d of set %s)\n", world.id.c_str(), position, set.name().c_str());
  std::printf("start (%.3f, %.3f) m, yaw %.3f rad; goal (%.3f, %.3f) m, radius %.2f m\n",
              world.start.x, world.start.y, world.start.yaw, world.goal.x, world.goal.y,
              world.goal_radius);
  std::printf("cylinders %zu, wall faces %zu, moving obstacles %zu\n", world.cylinders.size(),
              world.walls.size(), world.moving.size());
  for (size_t i = 0; i < world.moving.size(); ++i) {
    const ObstacleTrajectory& path = world.moving[i].trajectory;
    std::printf("  moving %zu: radius %.2f m, %s loop of %.2f s through", i, world.moving[i].radius,
                MotionLawName(path.law()), path.period());
    for (size_t k = 0; k < path.points().size(); ++k)
      std::printf(" (%.2f, %.2f)@%.2f", path.points()[k].x, path.points()[k].y, path.times()[k]);
    std::printf("\n");
  }
  std::printf("reference path: %zu cells, length %.3f m, optimal time %.3f s\n",
              world.path.cells.size(), world.path.length, world.path.optimal_time);
  if (world.grid) {
    // The grid drawn as seen from above with +y (travel) up: rows of the picture are
    // columns c from 29 down to 0, characters are rows r. '#' obstacle, '*' path, '.' free.
    std::vector<std::string> picture(world.grid->cols(), std::string(world.grid->rows(), '.'));
    for (int r = 0; r < world.grid->rows(); ++r) {
      for (int c = 0; c < world.grid->cols(); ++c) {
        if (world.grid->Occupied(r, c)) picture[world.grid->cols() - 1 - c][r] = '#';
      }
    }
    for (const GridCell& cell : world.path.cells) {
      if (world.grid->InBounds(cell.r, cell.c))
        picture[world.grid->cols() - 1 - cell.c][cell.r] = '*';
    }
    std::printf("grid (goal side up; '#' obstacle, '*' path):\n");
    for (const std::string& line : picture) std::printf("  %s\n", line.c_str());
    const DifficultyMetrics m = ComputeDifficultyMetrics(world.grid->Dilated(2), world.path.cells);
    const auto values = m.AsArray();
    std::printf("difficulty:");
    for (size_t k = 0; k < values.size(); ++k)
      std::printf(" %s=%.5f", kDifficultyMetricNames[k], values[k]);
    std::printf("\n");
  }
  std::printf("path cells (r, c):");
  for (const GridCell& cell : world.path.cells) std::printf(" (%d,%d)", cell.r, cell.c);
  std::printf("\n");
  if (!args.png.empty()) {
    RenderWorld(world).WritePng(args.png);
    std::printf("wrote %s\n", args.png.c_str());
  }
  return 0;
}

int Generate(const Arguments& args) {
  const int64_t seed = args.seed, count = args.count;
  namespace fs = std::filesystem;
  fs::create_directories(fs::path(args.out) / "path_files");
  fs::create_directories(fs::path(args.out) / "grid_files");
  for (int64_t i = 0; i < count; ++i) {
    const GeneratedWorld generated =
        GenerateBarnWorld(static_cast<uint64_t>(seed), static_cast<uint64_t>(i));
    const World world = MakeBarnWorld("gen", generated.grid, generated.path);
    const std::string n = std::to_string(i);
    WriteSdfWorldFile((fs::path(args.out) / ("world_" + n + ".world")).string(), world.cylinders);
    WritePathCells((fs::path(args.out) / "path_files" / ("path_" + n + ".npy")).string(),
                   world.path.cells);
    generated.grid.WriteNpy((fs::path(args.out) / "grid_files" / ("grid_" + n + ".npy")).string());
    std::printf(
        "world_%s: fill_pct %.2f smooth_iter %d, %zu cylinders, path %.3f m (%d grids drawn)\n",
        n.c_str(), generated.params.fill_pct, generated.params.smooth_iter, world.cylinders.size(),
        world.path.length, generated.attempts);
  }
  std::printf("wrote %lld worlds to %s (BARN layout: world_N.world, path_files/, grid_files/)\n",
              static_cast<long long>(count), args.out.c_str());
  return 0;
}

int Metrics(const Arguments& args) {
  const WorldSet set = OpenSet(args);
  std::printf("%-12s", "world");
  for (const char* name : kDifficultyMetricNames) std::printf(" %24s", name);
  std::printf("\n");
  for (int i = 0; i < set.size(); ++i) {
    const World world = set.Load(i);
    if (!world.grid)
      throw std::runtime_error(world.id + " has no grid file: metrics need grid_N.npy");
    const auto values =
        ComputeDifficultyMetrics(world.grid->Dilated(2), world.path.cells).AsArray();
    std::printf("%-12s", world.id.c_str());
    for (double v : values) std::printf(" %24.5f", v);
    std::printf("\n");
  }
  return 0;
}

}  // namespace
}  // namespace barn

int main(int argc, char** argv) {
  using namespace barn;
  CLI::App app{"Inspect, draw, generate and measure world sets.", "barn-worlds"};
  Arguments args;
  app.add_option("--worlds", args.worlds,
                 "world set: default (embedded generated worlds), barn:all, barn:test, "
                 "barn:train, barn:val, barn:fit, barn:N[,M...], gen:SEED:COUNT, "
                 "dyna:LEVEL:SEED:COUNT[:linear], dyna:all[:SEED:COUNT]")
      ->capture_default_str();
  app.add_option("--data", args.data_dir, "the BARN dataset (default $BARN_DATA_DIR)");
  app.require_subcommand(0, 1);
  app.fallthrough();  // --worlds and --data after the command too
  CLI::App* list = app.add_subcommand("list", "one line per world of the set");
  CLI::App* check =
      app.add_subcommand("check", "whether the set is valid, and its size (loads no world)");
  CLI::App* show = app.add_subcommand("show", "one world of the set as text (and a picture)");
  show->add_option("N", args.world, "the world's position in the set")
      ->required()
      ->check(IntegerIn(0, 99999999));
  show->add_option("--png", args.png, "also draw it into this PNG file");
  CLI::App* generate =
      app.add_subcommand("generate", "write generated worlds in the BARN dataset layout");
  generate->add_option("--seed", args.seed, "generator seed")
      ->required()
      ->check(IntegerIn(0, 9007199254740991L));
  generate->add_option("--count", args.count, "how many worlds")
      ->required()
      ->check(IntegerIn(1, 1000000));
  generate->add_option("--out", args.out, "folder to write them to")->required();
  CLI::App* metrics = app.add_subcommand("metrics", "the five BARN difficulty metrics per world");
  return RunCommandLine(app, argc, argv, [&] {
    if (list->parsed()) return List(args);
    if (check->parsed()) return Check(args);
    if (show->parsed()) return Show(args);
    if (generate->parsed()) return Generate(args);
    if (metrics->parsed()) return Metrics(args);
    throw UsageError("no command given (list, check, show, generate or metrics)");
  });
}
