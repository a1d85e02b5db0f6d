# gravida_pipeline: the stages strung together, progress and reports; the `gravida` program.
add_library(gravida_pipeline
  BodyCommand.cxx
  BuildCommand.cxx
  BuildReport.cxx
  CohortCommand.cxx
  ContentHash.cxx
  ConvertCommand.cxx
  DielectricCommand.cxx
  EmbedCommand.cxx
  InfoCommand.cxx
  PhantomCommand.cxx
  ReconstructCommand.cxx
  RegisterCommand.cxx
  SimulateCommand.cxx
  CheckCommand.cxx
  FatCommand.cxx
  SnapshotCommand.cxx
  VoxelizeCommand.cxx
  MeshRender.cxx
  SceneFile.cxx
  TerminalProgress.cxx
)
target_include_directories(gravida_pipeline PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gravida_pipeline PUBLIC gravida_io gravida_filters
  PRIVATE nlohmann_json::nlohmann_json)
gravida_target_warnings(gravida_pipeline)
set_source_files_properties(ContentHash.cxx PROPERTIES COMPILE_DEFINITIONS
  GRAVIDA_VERSION="${PROJECT_VERSION}")

add_executable(gravida gravida.cxx)
target_link_libraries(gravida PRIVATE gravida_pipeline CLI11::CLI11)
gravida_target_warnings(gravida)
set_target_properties(gravida PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
# The object factories (OpenGL render window, ...) register where VTK headers are included.
vtk_module_autoinit(TARGETS gravida_pipeline gravida MODULES ${VTK_LIBRARIES})
