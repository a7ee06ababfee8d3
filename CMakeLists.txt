cmake_minimum_required(VERSION 3.20)
# The version is written once, in the client package (barn_gym.__version__, which its
# pyproject.toml reads too); the server reports it in hello.
file(STRINGS client_py/barn_gym/__init__.py barn_version_line REGEX "^__version__ = ")
string(REGEX REPLACE "^__version__ = \"([0-9.]+)\".*" "\\1" barn_version "${barn_version_line}")
project(barn_gym VERSION ${barn_version} LANGUAGES CXX)
if(POLICY CMP0167)
  cmake_policy(SET CMP0167 NEW)  # Boost (for msgpack-cxx) from its own CMake config
endif()

# Options are prefixed; tests and benchmarks are on only when this is the top-level project.
option(BARN_BUILD_TESTS "Build the GoogleTest suites" ${PROJECT_IS_TOP_LEVEL})
option(BARN_BUILD_BENCHMARKS "Build barn-bench (Google Benchmark)" ${PROJECT_IS_TOP_LEVEL})
option(BARN_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
# AddressSanitizer + UndefinedBehaviorSanitizer over everything (make test-sanitize).
option(BARN_SANITIZE "Build with ASan and UBSan" OFF)
# The libFuzzer targets of tests/fuzz (make fuzz): clang, everything instrumented for
# coverage and built with ASan and UBSan.
option(BARN_BUILD_FUZZERS "Build the libFuzzer targets (needs clang)" OFF)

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
if(BARN_SANITIZE OR BARN_BUILD_FUZZERS)
  # Any undefined behaviour fails the run instead of printing and going on.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(BARN_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "BARN_BUILD_FUZZERS needs clang (CXX=clang++)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(box2d REQUIRED)
find_package(tinyxml2 REQUIRED)
find_package(ZLIB REQUIRED)
find_package(msgpack REQUIRED)  # msgpack-cxx 4.x: target msgpackc-cxx
find_package(cppzmq REQUIRED)
find_package(spdlog REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 2.1 REQUIRED)
find_package(PNG REQUIRED)

# One static library per folder, each linked only to the layers below it:
#   barn_common -> barn_worlds -> barn_robot -> barn_planning -> barn_costmap
#   -> barn_global_planner, barn_teb, barn_dwa (side by side) -> barn_move_base -> barn_episode
#   -> barn_faces -> barn_server
# A library's headers are reachable ("envs/robot/x.h") only through an include root of its
# own that links just its folder's headers (not its subfolders, which are libraries of their
# own), so including a higher layer's header, or a sibling's (TEB <-> DWA), fails to compile
# (tests/cpp/layering_probe_*.cc check that it does).
function(barn_add_library name folder)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPENDS" ${ARGN})
  set(root ${PROJECT_BINARY_DIR}/include/${name})
  # A build tree made when the include root linked the whole folder: remove that link
  # first, or the header links below would land in the source folder.
  if(IS_SYMLINK ${root}/${folder})
    file(REMOVE ${root}/${folder})
  endif()
  file(MAKE_DIRECTORY ${root}/${folder})
  file(GLOB headers CONFIGURE_DEPENDS RELATIVE ${PROJECT_SOURCE_DIR}/${folder}
       ${PROJECT_SOURCE_DIR}/${folder}/*.h)
  foreach(header IN LISTS headers)
    if(NOT EXISTS ${root}/${folder}/${header})
      file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${folder}/${header} ${root}/${folder}/${header}
           SYMBOLIC)
    endif()
  endforeach()
  list(TRANSFORM ARG_SOURCES PREPEND ${folder}/)
  add_library(${name} STATIC ${ARG_SOURCES})
  target_include_directories(${name} PUBLIC ${root})
  target_link_libraries(${name} PUBLIC ${ARG_DEPENDS})
endfunction()

# Small utilities every layer uses: geometry, the seeded generator, .npy, images, msgpack
# reading, command lines.
barn_add_library(barn_common common
  SOURCES random.cc npy.cc image.cc msgpack_value.cc command_line.cc number_text.cc
          bitmap_font.cc
  DEPENDS ZLIB::ZLIB PNG::PNG msgpackc-cxx CLI11::CLI11)
# World model, BARN dataset loader, generator, difficulty metrics, world sets.
barn_add_library(barn_worlds worlds
  SOURCES occupancy_grid.cc moving_obstacle.cc world.cc sdf_world_file.cc reference_path.cc barn_dataset.cc
          dyna_generator.cc
          astar_path.cc world_generator.cc difficulty_metrics.cc world_set.cc world_render.cc
  DEPENDS barn_common tinyxml2::tinyxml2 ZLIB::ZLIB)
# The robot: parameters, drive model, Box2D physics, laser, and what localises it (wheel
# odometry, IMU, the EKF).
barn_add_library(barn_robot envs/robot
  SOURCES robot_params.cc drive_model.cc physics_world.cc laser_params.cc laser_scanner.cc
          localization_params.cc wheel_odometry.cc imu.cc ekf_localizer.cc
  DEPENDS barn_worlds Eigen3::Eigen box2d::box2d)
# Planning, one library per ROS package it ports. The root holds the vocabulary they share:
# the timed trajectory every local planner produces and the 50 Hz controller's interface.
barn_add_library(barn_planning envs/planning
  SOURCES timed_trajectory.cc controller.cc
  DEPENDS barn_robot)
# costmap_2d: the laser-built costmap with its inflation, the padded footprint's cost, the
# rolling window.
barn_add_library(barn_costmap envs/planning/costmap
  SOURCES costmap_params.cc polygon_cells.cc costmap.cc footprint.cc rolling_window.cc
  DEPENDS barn_planning)
# global_planner: navfn's cost minimised by A*.
barn_add_library(barn_global_planner envs/planning/global_planner
  SOURCES global_planner_params.cc global_planner.cc
  DEPENDS barn_costmap)
# teb_local_planner: the band, its solver, homotopy classes, failure handling.
barn_add_library(barn_teb envs/planning/teb
  SOURCES teb_params.cc banded_cholesky.cc timed_elastic_band.cc teb_optimizer.cc
          point_buckets.cc h_signature.cc h_signature_term_cache.cc roadmap_graph.cc
          failure_detector.cc homotopy_class_planner.cc teb_local_planner.cc
  DEPENDS barn_costmap Eigen3::Eigen)
# base_local_planner's TrajectoryPlanner as BARN's DWA baseline runs it.
barn_add_library(barn_dwa envs/planning/dwa
  SOURCES dwa_params.cc distance_grid.cc trajectory_planner.cc dwa_local_planner.cc
  DEPENDS barn_costmap)
# move_base: its state machine, patience and recoveries (it drives whichever local planner
# through the episode, so it includes neither).
barn_add_library(barn_move_base envs/planning/move_base
  SOURCES move_base_params.cc planner_thread.cc move_base.cc recovery_behaviors.cc
  DEPENDS barn_costmap)
# One navigation episode: its configuration and parameters, the navigation stack, the
# three-rate pipeline, rendering, the BARN evaluation.
barn_add_library(barn_episode envs/episode
  SOURCES fidelity_params.cc rc50_params.cc navigation_config.cc parameter_registry.cc
          navigation_stack.cc infeasible_spans.cc navigation_episode.cc
          episode_render.cc runs_picture.cc evaluation.cc
  DEPENDS barn_global_planner barn_teb barn_dwa barn_move_base nlohmann_json::nlohmann_json)
# The env faces: specs, faces, observations, frozen policies, the face registry.
barn_add_library(barn_faces envs/faces
  SOURCES env_spec.cc env_face.cc face_observations.cc policy.cc frozen_policies.cc
          tuning_spec.cc tuning_face.cc compensation_spec.cc compensation_face.cc face_registry.cc
          episode_policies.cc
  DEPENDS barn_episode Eigen3::Eigen msgpackc-cxx)
# The env server: wire format, a worker's env host, the limits, the request handlers and
# the workers they reach (processes or in-process), the connection gate, the supervisor.
barn_add_library(barn_server server
  SOURCES wire.cc env_host.cc worker_main.cc worker_pool.cc in_process_workers.cc
          server_limits.cc data_roots.cc world_set_check.cc reply_ledger.cc request_stats.cc
          worker_replies.cc group_queue.cc job_table.cc request_handlers.cc request_dispatch.cc
          connection_gate.cc supervisor.cc curve_auth.cc bind_endpoint.cc
  DEPENDS barn_faces cppzmq spdlog::spdlog)
target_compile_definitions(barn_server PRIVATE BARN_VERSION="${PROJECT_VERSION}")

add_executable(barn-worlds worlds/barn_worlds_main.cc)
target_link_libraries(barn-worlds PRIVATE barn_worlds)
add_executable(barn-eval envs/faces/barn_eval_main.cc)
target_link_libraries(barn-eval PRIVATE barn_faces)
# Runs a frozen policy on recorded inputs (the exporter's PyTorch-vs-C++ check).
add_executable(barn-policy envs/faces/barn_policy_main.cc)
target_link_libraries(barn-policy PRIVATE barn_faces)
add_executable(barn-server server/barn_server_main.cc)
target_link_libraries(barn-server PRIVATE barn_server)

if(BARN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(BARN_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(BARN_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()
