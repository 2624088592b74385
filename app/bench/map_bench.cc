// evacsim bench map: offline-map builds (median of repeats) and route
// queries between random points of the largest free component.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

#include "app/bench/bench.h"
#include "app/seed_option.h"
#include "engine/common/statistics.h"
#include "engine/maps/map_generators.h"
#include "engine/maps/map_server.h"
#include "guidance/mapping/offline_map.h"

namespace evacsim::app {
namespace {

struct MapTiming {
  double build_s;
  std::vector<double> query_ms;
  nlohmann::ordered_json facts;
};

// Builds the offline map `repeats` times (median), then times route queries
// between random free points of one free component.
MapTiming TimeMap(const guidance::OccupancyGrid& grid, int repeats, int queries,
                  std::uint64_t seed) {
  std::vector<double> build_s;
  std::unique_ptr<guidance::OfflineMap> map;
  for (int i = 0; i < repeats; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    map = std::make_unique<guidance::OfflineMap>(grid, guidance::OfflineMapParams{});
    build_s.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  std::vector<Eigen::Vector2d> covered;  // free cells inside an ellipse of the largest component
  std::vector<int> size(map->components(), 0);
  for (int y = 0; y < grid.height; ++y) {
    for (int x = 0; x < grid.width; ++x) {
      if (map->OwnerOf(x, y) >= 0) ++size[map->ComponentOf(map->OwnerOf(x, y))];
    }
  }
  const int main = int(std::max_element(size.begin(), size.end()) - size.begin());
  for (int y = 0; y < grid.height; ++y) {
    for (int x = 0; x < grid.width; ++x) {
      const int o = map->OwnerOf(x, y);
      if (o >= 0 && map->ComponentOf(o) == main) covered.push_back(grid.CellCenter(x, y));
    }
  }
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<size_t> pick(0, covered.size() - 1);
  MapTiming t;
  int failed = 0;
  for (int i = 0; i < queries; ++i) {
    const Eigen::Vector2d a = covered[pick(rng)], b = covered[pick(rng)];
    const auto t0 = std::chrono::steady_clock::now();
    const guidance::RouteQuery q = map->Query(a, b);
    t.query_ms.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    failed += q.status == guidance::RouteStatus::kOk ? 0 : 1;
  }
  t.build_s = engine::Median(build_s);
  t.facts = {{"ellipses", map->ellipses().size()},
             {"nodes", map->nodes().size()},
             {"edges", map->edges().size()},
             {"coverage", map->coverage()},
             {"components", map->components()},
             {"turns", map->turns().size()},
             {"query_p99_ms", engine::Percentile(t.query_ms, 0.99)},
             {"failed_queries", failed}};
  return t;
}

void RunMapBench(const std::string& file, int repeats, int queries, std::uint64_t seed) {
  std::fprintf(stderr, "bench map: map %s, maze seed %llu, %d builds and %d queries each\n",
               file.c_str(), static_cast<unsigned long long>(seed), repeats, queries);
  const MapTiming d = TimeMap(engine::LoadMapServerMap(file), repeats, queries, seed);
  const MapTiming m = TimeMap(engine::GenerateMaze(seed), repeats, queries, seed);
  std::vector<double> all = d.query_ms;
  all.insert(all.end(), m.query_ms.begin(), m.query_ms.end());
  const nlohmann::ordered_json out = {
      {"bench", "map"},
      {"map_file", file},
      {"map_s", d.build_s},
      {"maze_s", m.build_s},
      {"route_query_ms", engine::Median(all)},
      {"route_query_p99_ms", engine::Percentile(all, 0.99)},
      {"map", d.facts},
      {"maze", m.facts},
  };
  std::cout << out.dump() << std::endl;
}

}  // namespace

void AddMapBench(CLI::App* bench) {
  CLI::App* map =
      bench->add_subcommand("map", "Offline-map build of a map and a 54 m maze, and route queries");
  // The project's own office floor; the real depot is ../shared/data/maps/depot.yaml.
  static std::string file = "scenes/maps/simple.yaml";
  static int repeats = 5, queries = 1000;
  static std::uint64_t map_seed = 1;
  map->add_option("--map", file, "map_server YAML of the first map")->capture_default_str();
  map->add_option("--repeats", repeats, "Builds per map (median)")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  map->add_option("--queries", queries, "Route queries per map")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000000));
  AddSeedOption(map, &map_seed, "Seed of the maze and the query points")->capture_default_str();
  map->callback([] { RunMapBench(file, repeats, queries, map_seed); });
}

}  // namespace evacsim::app
