cmake_minimum_required(VERSION 3.20)
project(barn_gym VERSION 0.1.0 LANGUAGES CXX)
if(POLICY CMP0167)
  cmake_policy(SET CMP0167 NEW)  # Boost (for msgpack-cxx) from its own CMake config
endif()

# Options are prefixed; tests and benchmarks are on only when this is the top-level project.
option(BARN_BUILD_TESTS "Build the GoogleTest suites" ${PROJECT_IS_TOP_LEVEL})
option(BARN_BUILD_BENCHMARKS "Build barn-bench (Google Benchmark)" ${PROJECT_IS_TOP_LEVEL})
option(BARN_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
# Determinism: no fused multiply-add contraction, so results do not depend on how the
# compiler schedules floating-point arithmetic.
add_compile_options(-Wall -Wextra -ffp-contract=off)
# sqrt need not set errno and floating-point operations raise no user-visible traps: this
# lets the hot loops (laser) compile to branch-free vector code. Unlike -ffast-math it
# changes no result: every operation stays IEEE-exact and in source order.
add_compile_options(-fno-math-errno -fno-trapping-math)
if(BARN_WARNINGS_AS_ERRORS)
  add_compile_options(-Werror)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(box2d REQUIRED)
find_package(tinyxml2 REQUIRED)
find_package(ZLIB REQUIRED)
find_package(msgpack REQUIRED)  # msgpack-cxx 4.x: target msgpackc-cxx
find_package(cppzmq REQUIRED)
find_package(spdlog REQUIRED)

# World model, BARN dataset loader, generator, difficulty metrics.
add_library(barn_worlds STATIC
  worlds/random.cc
  worlds/npy.cc
  worlds/occupancy_grid.cc
  worlds/world.cc
  worlds/sdf_world_file.cc
  worlds/reference_path.cc
  worlds/barn_dataset.cc
  worlds/astar_path.cc
  worlds/world_generator.cc
  worlds/difficulty_metrics.cc
  worlds/world_set.cc
  worlds/image.cc
  worlds/world_render.cc
  worlds/command_line.cc
)
target_include_directories(barn_worlds PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(barn_worlds PUBLIC tinyxml2::tinyxml2 ZLIB::ZLIB)

# Robot, physics and sensors.
add_library(barn_envs STATIC
  envs/robot_params.cc
  envs/drive_model.cc
  envs/physics_world.cc
  envs/laser_scanner.cc
  envs/costmap.cc
  envs/global_planner.cc
  envs/teb_params.cc
  envs/banded_cholesky.cc
  envs/timed_elastic_band.cc
  envs/teb_optimizer.cc
  envs/teb_planner.cc
  envs/navigation_config.cc
  envs/controller.cc
  envs/navigation_episode.cc
  envs/evaluation.cc
  envs/env_spec.cc
  envs/env_face.cc
  envs/episode_render.cc
  envs/tuning_face.cc
  envs/compensation_face.cc
  envs/msgpack_value.cc
  envs/policy.cc
  envs/face_observations.cc
  envs/frozen_policies.cc
)
target_link_libraries(barn_envs PUBLIC barn_worlds Eigen3::Eigen box2d::box2d msgpackc-cxx)

add_executable(barn-worlds worlds/barn_worlds_main.cc)
target_link_libraries(barn-worlds PRIVATE barn_worlds)
# The env server: wire format, a worker's env host, the supervising process.
add_library(barn_server STATIC
  server/wire.cc
  server/env_host.cc
  server/supervisor.cc
)
target_link_libraries(barn_server PUBLIC barn_envs cppzmq spdlog::spdlog)

add_executable(barn-server server/barn_server_main.cc)
target_link_libraries(barn-server PRIVATE barn_server)

add_executable(barn-eval envs/barn_eval_main.cc)
target_link_libraries(barn-eval PRIVATE barn_envs)

if(BARN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(BARN_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
