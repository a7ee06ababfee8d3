find_package(benchmark REQUIRED)

add_executable(barn-bench
  barn_bench_main.cc
  bench_worlds.cc
  laser_bench.cc
  physics_bench.cc
  world_generator_bench.cc
  pipeline_bench.cc
  face_bench.cc
)
target_link_libraries(barn-bench PRIVATE barn_envs benchmark::benchmark)
target_compile_definitions(barn-bench PRIVATE BARN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
