find_package(GTest REQUIRED)
include(GoogleTest)

# The tests' own headers (tests/cpp/test_data.h, ...) through an include root that holds
# only tests/, so that a test sees the layers it links and nothing else.
set(barn_tests_root ${PROJECT_BINARY_DIR}/include/barn_tests)
file(MAKE_DIRECTORY ${barn_tests_root})
file(CREATE_LINK ${PROJECT_SOURCE_DIR}/tests ${barn_tests_root}/tests SYMBOLIC)

# One executable per test file; the file mirrors a source file (worlds/x.cc <->
# tests/cpp/worlds/x_test.cc) or names what it proves (*_align_test, *_deterministic_test).
function(barn_add_test source library)
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE ${library} GTest::gtest GTest::gtest_main GTest::gmock)
  target_include_directories(${name} PRIVATE ${barn_tests_root})
  target_compile_definitions(${name} PRIVATE BARN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

# Each folder's tests link that folder's library only.
function(barn_add_tests folder library)
  foreach(test IN LISTS ARGN)
    barn_add_test(cpp/${folder}/${test}.cc ${library})
  endforeach()
endfunction()

barn_add_tests(common barn_common random_test npy_test image_test msgpack_value_test
  number_text_test bitmap_font_test)
barn_add_tests(worlds barn_worlds
  occupancy_grid_test sdf_world_file_test reference_path_test barn_dataset_test astar_path_test
  world_generator_test difficulty_metrics_align_test world_align_test world_set_test
  world_render_test moving_obstacle_test dyna_generator_test)
barn_add_tests(envs/robot barn_robot
  drive_model_test physics_world_test physics_deterministic_test laser_scanner_test
  wheel_odometry_test imu_test ekf_localizer_test)
barn_add_tests(envs/planning barn_planning timed_trajectory_test controller_test)
barn_add_tests(envs/planning/costmap barn_costmap polygon_cells_test costmap_test footprint_test
  rolling_window_test)
barn_add_tests(envs/planning/global_planner barn_global_planner global_planner_test)
barn_add_tests(envs/planning/teb barn_teb
  banded_cholesky_test timed_elastic_band_test teb_optimizer_test point_buckets_test
  failure_detector_test
  h_signature_test h_signature_term_cache_test homotopy_class_planner_test roadmap_graph_test
  teb_local_planner_test)
barn_add_tests(envs/planning/dwa barn_dwa
  distance_grid_test trajectory_planner_test dwa_local_planner_test)
barn_add_tests(envs/planning/move_base barn_move_base planner_thread_test move_base_test
  recovery_behaviors_test)
barn_add_tests(envs/episode barn_episode
  parameter_registry_test navigation_stack_test infeasible_spans_test navigation_episode_test
  gazebo_profile_test
  evaluation_deterministic_test episode_render_test runs_picture_test dwa_episode_test dyna_episode_test
  navigation_config_test)
barn_add_tests(envs/faces barn_faces
  env_spec_test env_face_test tuning_face_test compensation_face_test policy_test frozen_policies_test
  face_registry_test episode_policies_test)
barn_add_tests(server barn_server
  wire_test env_host_test curve_auth_test request_handlers_test request_stats_test
  worker_replies_test group_queue_test job_table_test data_roots_test reply_ledger_test
  connection_gate_test bind_endpoint_test)

# The layering holds: a file that includes a header of a layer above its own, or of a
# sibling library (TEB and DWA, ports of two packages that know nothing of each other), does
# not compile. Each probe is built on its own and must fail for the header's absence.
function(barn_add_layering_probe name library header)
  add_executable(${name} EXCLUDE_FROM_ALL cpp/${name}.cc)
  target_link_libraries(${name} PRIVATE ${library})
  add_test(NAME LayeringTest.${name}
           COMMAND ${CMAKE_COMMAND} --build ${PROJECT_BINARY_DIR} --target ${name})
  string(REPLACE "." "\\." header_pattern ${header})
  set_tests_properties(LayeringTest.${name} PROPERTIES
    PASS_REGULAR_EXPRESSION "${header_pattern}: No such file or directory")
endfunction()
barn_add_layering_probe(layering_probe_robot_includes_faces barn_robot envs/faces/env_spec.h)
barn_add_layering_probe(layering_probe_teb_includes_dwa barn_teb
  envs/planning/dwa/trajectory_planner.h)
barn_add_layering_probe(layering_probe_dwa_includes_teb barn_dwa
  envs/planning/teb/teb_local_planner.h)
barn_add_layering_probe(layering_probe_planning_includes_teb barn_planning
  envs/planning/teb/timed_elastic_band.h)
