# The workstation's tests: GoogleTest with a QApplication (GuiTestMain.cxx), run under xvfb-run.
include(${ITK_USE_FILE})
function(gravida_add_gui_test name)
  cmake_parse_arguments(T "" "LABEL;TIMEOUT" "SOURCES" ${ARGN})
  add_executable(${name} ${T_SOURCES} GuiTestMain.cxx)
  target_link_libraries(${name} PRIVATE gravida_gui Qt5::Test GTest::gtest)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE GRAVIDA_TEST_DATA="${GRAVIDA_TEST_DATA}"
    GRAVIDA_EXE="$<TARGET_FILE:gravida>" GRAVIDA_WORKSTATION="$<TARGET_FILE:gravida-workstation>")
  add_dependencies(${name} gravida gravida-workstation)
  gravida_target_warnings(${name})
  vtk_module_autoinit(TARGETS ${name} MODULES ${GRAVIDA_GUI_VTK_LIBRARIES})
  gtest_discover_tests(${name} PROPERTIES LABELS ${T_LABEL} TIMEOUT ${T_TIMEOUT} DISCOVERY_TIMEOUT 60)
endfunction()

gravida_add_gui_test(gravida_workstation_tests SOURCES WorkstationTest.cxx LABEL gui TIMEOUT 300)

# The parts that need no display (command line, geometry, slice picture, loader): label unit.
gravida_add_gtest(gravida_workstation_unit_tests
  SOURCES WorkstationUnitTest.cxx
  LIBS gravida_gui)
vtk_module_autoinit(TARGETS gravida_workstation_unit_tests MODULES ${GRAVIDA_GUI_VTK_LIBRARIES})

# Pictures of each view type against their baselines (tests/data/baselines/workstation-*.png).
gravida_add_gui_test(gravida_workstation_image_tests SOURCES ViewImageTest.cxx LABEL image TIMEOUT 300)

# The program itself: bad input refused before any window (no display needed, label unit) ...
gravida_add_gtest(gravida_workstation_bad_input_tests
  SOURCES ProgramBadInputTest.cxx
  LIBS Eigen3::Eigen)
target_compile_definitions(gravida_workstation_bad_input_tests PRIVATE
  GRAVIDA_WORKSTATION="$<TARGET_FILE:gravida-workstation>")
add_dependencies(gravida_workstation_bad_input_tests gravida-workstation)
# ... and its window on a phantom under Xvfb, found with xdotool, grabbed with ImageMagick.
gravida_add_gtest(gravida_workstation_program_tests
  SOURCES ProgramTest.cxx
  LIBS Eigen3::Eigen ${VTK_LIBRARIES}
  LABEL gui
  TIMEOUT 300)
target_compile_definitions(gravida_workstation_program_tests PRIVATE
  GRAVIDA_WORKSTATION="$<TARGET_FILE:gravida-workstation>" GRAVIDA_EXE="$<TARGET_FILE:gravida>")
add_dependencies(gravida_workstation_program_tests gravida-workstation gravida)
vtk_module_autoinit(TARGETS gravida_workstation_program_tests MODULES ${VTK_LIBRARIES})

# Register and embed from the workstation (the library's embedUfu, about a minute): label slow.
gravida_add_gui_test(gravida_workstation_embedding_tests SOURCES EmbeddingGuiTest.cxx LABEL slow TIMEOUT 900)

# The physics tool (step, run, pause, finish, reset) on a small model: label gui.
gravida_add_gui_test(gravida_workstation_posture_tests SOURCES PostureGuiTest.cxx LABEL gui TIMEOUT 300)
target_include_directories(gravida_workstation_posture_tests PRIVATE
  ${PROJECT_SOURCE_DIR}/tests/filters/deformation)

# The voxel tool: a model voxelised in the background, paged, saved (seconds).
gravida_add_gui_test(gravida_workstation_voxel_tests SOURCES VoxelGuiTest.cxx LABEL gui TIMEOUT 300)
target_include_directories(gravida_workstation_voxel_tests PRIVATE
  ${PROJECT_SOURCE_DIR}/tests/filters/deformation)

# Scene files: the session saved and the tools opened back; a scene opened is built (the 8-week
# phantom with its exact surfaces, half a minute) and shown.
gravida_add_gui_test(gravida_workstation_scene_tests SOURCES SceneGuiTest.cxx LABEL gui TIMEOUT 600)
target_include_directories(gravida_workstation_scene_tests PRIVATE
  ${PROJECT_SOURCE_DIR}/tests/filters/deformation)

# The fat tool: a pick in 3-D, strokes, undo, the layer in the background (seconds).
gravida_add_gui_test(gravida_workstation_fat_tests SOURCES FatGuiTest.cxx LABEL gui TIMEOUT 300)
target_include_directories(gravida_workstation_fat_tests PRIVATE
  ${PROJECT_SOURCE_DIR}/tests/filters/deformation)
