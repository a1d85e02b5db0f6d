include(${ITK_USE_FILE})
# Runs the `gravida` program as a user would; the phantom runs take seconds each: label slow.
gravida_add_gtest(gravida_cli_tests
  SOURCES CliTest.cxx
  LIBS gravida_io ${ITK_LIBRARIES} nlohmann_json::nlohmann_json
  LABEL slow
  TIMEOUT 900)
target_include_directories(gravida_cli_tests SYSTEM PRIVATE ${ITK_INCLUDE_DIRS})
target_compile_definitions(gravida_cli_tests PRIVATE GRAVIDA_EXE="$<TARGET_FILE:gravida>")
add_dependencies(gravida_cli_tests gravida)

# First-trimester embedding end to end, with its picture compared with a stored baseline
# (tests/data/baselines/): label image, under xvfb-run.
gravida_add_gtest(gravida_embed_tests
  SOURCES EmbedTest.cxx
  LIBS gravida_io gravida_filters nlohmann_json::nlohmann_json
  LABEL image
  TIMEOUT 900
  ONE_PROCESS)
target_compile_definitions(gravida_embed_tests PRIVATE GRAVIDA_EXE="$<TARGET_FILE:gravida>")
add_dependencies(gravida_embed_tests gravida)
vtk_module_autoinit(TARGETS gravida_embed_tests MODULES ${VTK_LIBRARIES})

# Second- and third-trimester embedding end to end: 20-, 32- and 38-week phantoms (a few minutes):
# label slow.
gravida_add_gtest(gravida_hosting_tests
  SOURCES HostingTest.cxx
  LIBS gravida_io gravida_filters nlohmann_json::nlohmann_json
  LABEL slow
  TIMEOUT 1200)
target_compile_definitions(gravida_hosting_tests PRIVATE GRAVIDA_EXE="$<TARGET_FILE:gravida>")
add_dependencies(gravida_hosting_tests gravida)
vtk_module_autoinit(TARGETS gravida_hosting_tests MODULES ${VTK_LIBRARIES})

# The scene format and the build's plan (dry runs, no stage runs): label unit.
gravida_add_gtest(gravida_scene_tests
  SOURCES SceneTest.cxx
  LIBS gravida_pipeline nlohmann_json::nlohmann_json)

# `gravida build` of the 13-week scene end to end, its cache, a failed stage, a killed build
# (about a minute and a half): label slow.
gravida_add_gtest(gravida_build_tests
  SOURCES BuildTest.cxx
  LIBS gravida_io gravida_filters nlohmann_json::nlohmann_json
  LABEL slow
  TIMEOUT 900
  ONE_PROCESS)
target_compile_definitions(gravida_build_tests PRIVATE GRAVIDA_EXE="$<TARGET_FILE:gravida>"
  GRAVIDA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(gravida_build_tests gravida)

# `gravida cohort`: the example expanded and planned by Snakemake, a refusal, and a small cohort
# built by Snakemake (a minute): label slow.
gravida_add_gtest(gravida_cohort_tests
  SOURCES CohortTest.cxx
  LIBS gravida_pipeline nlohmann_json::nlohmann_json
  LABEL slow
  TIMEOUT 900)
target_compile_definitions(gravida_cohort_tests PRIVATE GRAVIDA_EXE="$<TARGET_FILE:gravida>"
  GRAVIDA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(gravida_cohort_tests gravida)

# `gravida register` on small landmark files (well under a second a run): label unit.
gravida_add_gtest(gravida_register_tests
  SOURCES RegisterCommandTest.cxx
  LIBS gravida_io ${ITK_LIBRARIES} nlohmann_json::nlohmann_json)
target_include_directories(gravida_register_tests SYSTEM PRIVATE ${ITK_INCLUDE_DIRS})
target_compile_definitions(gravida_register_tests PRIVATE GRAVIDA_EXE="$<TARGET_FILE:gravida>")
add_dependencies(gravida_register_tests gravida)

# The standing posture and the fat layer end to end on the 12-week model (a minute or two; the
# tests share the model, one process): label slow.
gravida_add_gtest(gravida_simulate_tests
  SOURCES SimulateTest.cxx FatTest.cxx
  LIBS gravida_io gravida_filters nlohmann_json::nlohmann_json
  LABEL slow
  TIMEOUT 1200
  ONE_PROCESS)
target_compile_definitions(gravida_simulate_tests PRIVATE GRAVIDA_EXE="$<TARGET_FILE:gravida>"
  GRAVIDA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(gravida_simulate_tests gravida)
vtk_module_autoinit(TARGETS gravida_simulate_tests MODULES ${VTK_LIBRARIES})

# `gravida voxelize` on small model folders of spheres (seconds): label unit.
gravida_add_gtest(gravida_voxelize_tests
  SOURCES VoxelizeTest.cxx
  LIBS gravida_io gravida_filters nlohmann_json::nlohmann_json
  ONE_PROCESS)
target_compile_definitions(gravida_voxelize_tests PRIVATE GRAVIDA_EXE="$<TARGET_FILE:gravida>")
add_dependencies(gravida_voxelize_tests gravida)
vtk_module_autoinit(TARGETS gravida_voxelize_tests MODULES ${VTK_LIBRARIES})
