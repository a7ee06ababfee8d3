find_package(benchmark REQUIRED)

set(barn_benchmarks_root ${PROJECT_BINARY_DIR}/include/barn_benchmarks)
file(MAKE_DIRECTORY ${barn_benchmarks_root})
file(CREATE_LINK ${PROJECT_SOURCE_DIR}/benchmarks ${barn_benchmarks_root}/benchmarks SYMBOLIC)

add_executable(barn-bench
  barn_bench_main.cc
  bench_worlds.cc
  laser_bench.cc
  physics_bench.cc
  banded_cholesky_bench.cc
  world_generator_bench.cc
  pipeline_bench.cc
  face_bench.cc
)
target_link_libraries(barn-bench PRIVATE barn_faces benchmark::benchmark)
target_include_directories(barn-bench PRIVATE ${barn_benchmarks_root})
target_compile_definitions(barn-bench PRIVATE BARN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
