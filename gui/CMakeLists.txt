# gravida_gui: the workstation's views, panels and tools (Qt 5 widgets, VTK's QVTKOpenGLNativeWidget);
# gravida-workstation: its program. It composes the library (filters/, io/, pipeline/).
# The Qt-side VTK modules, for these targets only: the library's module list (and its object
# factories' autoinit) stays as the top level has it.
set(GRAVIDA_GUI_VTK_LIBRARIES ${VTK_LIBRARIES} VTK::GUISupportQt VTK::RenderingAnnotation
  PARENT_SCOPE)
set(GRAVIDA_GUI_VTK_LIBRARIES ${VTK_LIBRARIES} VTK::GUISupportQt VTK::RenderingAnnotation)

add_library(gravida_gui
  BackgroundJob.cxx
  DataLoader.cxx
  DataPanel.cxx
  DisplayPanel.cxx
  EmbeddingPanel.cxx
  LandmarkPanel.cxx
  PhantomDialog.cxx
  PosturePanel.cxx
  FatPanel.cxx
  ReconstructionPanel.cxx
  LandmarkCommands.cxx
  MainWindow.cxx
  Scene.cxx
  SceneModel.cxx
  SceneSession.cxx
  SceneObject.cxx
  SliceComposer.cxx
  SliceGeometry.cxx
  SliceView.cxx
  ViewGrid.cxx
  VoxelPanel.cxx
  VolumeView.cxx
  WorkstationArguments.cxx
)
set_target_properties(gravida_gui PROPERTIES AUTOMOC ON)
target_include_directories(gravida_gui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gravida_gui
  PUBLIC gravida_pipeline gravida_io gravida_filters Qt5::Widgets ${GRAVIDA_GUI_VTK_LIBRARIES}
  PRIVATE CLI11::CLI11 nlohmann_json::nlohmann_json)
gravida_target_warnings(gravida_gui)

add_executable(gravida-workstation main.cxx)
target_link_libraries(gravida-workstation PRIVATE gravida_gui)
gravida_target_warnings(gravida-workstation)
set_target_properties(gravida-workstation PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
vtk_module_autoinit(TARGETS gravida_gui gravida-workstation MODULES ${GRAVIDA_GUI_VTK_LIBRARIES})
