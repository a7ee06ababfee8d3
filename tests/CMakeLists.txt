find_package(GTest REQUIRED)
include(GoogleTest)

# One executable per test file; the file mirrors a source file (worlds/x.cc <->
# tests/cpp/worlds/x_test.cc) or names what it proves (*_align_test, *_deterministic_test).
function(barn_add_test source library)
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE ${library} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE BARN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

foreach(test IN ITEMS
    npy_test occupancy_grid_test sdf_world_file_test reference_path_test barn_dataset_test
    astar_path_test world_generator_test difficulty_metrics_align_test world_align_test
    world_set_test image_test random_test)
  barn_add_test(cpp/worlds/${test}.cc barn_worlds)
endforeach()
foreach(test IN ITEMS drive_model_test physics_world_test physics_deterministic_test laser_scanner_test
    teb_planner_test navigation_episode_test costmap_test global_planner_test banded_cholesky_test
    evaluation_deterministic_test env_spec_test tuning_face_test compensation_face_test policy_test
    frozen_policies_test episode_render_test)
  barn_add_test(cpp/envs/${test}.cc barn_envs)
endforeach()
foreach(test IN ITEMS wire_test env_host_test)
  barn_add_test(cpp/server/${test}.cc barn_server)
endforeach()
