include(${ITK_USE_FILE})
gravida_add_gtest(gravida_io_tests
  SOURCES ImageIOTest.cxx MeshIOTest.cxx LandmarkIOTest.cxx LabelTableIOTest.cxx BadInputTest.cxx
    TransformIOTest.cxx ModelFolderTest.cxx BvhIOTest.cxx GprMaxIOTest.cxx FatStrokesIOTest.cxx
  LIBS gravida_io ${ITK_LIBRARIES})
# h5dump (hdf5-tools) reads the gprMax export back independently of Gravida's reader.
find_program(GRAVIDA_H5DUMP_EXECUTABLE h5dump)
if(GRAVIDA_H5DUMP_EXECUTABLE)
  target_compile_definitions(gravida_io_tests PRIVATE GRAVIDA_H5DUMP="${GRAVIDA_H5DUMP_EXECUTABLE}")
endif()
target_include_directories(gravida_io_tests SYSTEM PRIVATE ${ITK_INCLUDE_DIRS})
vtk_module_autoinit(TARGETS gravida_io_tests MODULES ${VTK_LIBRARIES})
