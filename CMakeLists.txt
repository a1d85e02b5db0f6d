cmake_minimum_required(VERSION 3.18)
# C is needed: ITK's HDF5 module runs a C check at configure time.
project(Gravida VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(GRAVIDA_BUILD_TESTS "Build the unit, image and benchmark programs" ON)
option(GRAVIDA_WERROR "Treat warnings in Gravida's own targets as errors" ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(GravidaWarnings)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nanoflann REQUIRED)
find_package(ZLIB REQUIRED)
# Poisson reconstruction (header-only CGAL 5; GMP and MPFR come with Debian's libcgal-dev).
find_package(CGAL 5.5 REQUIRED)
include(CGAL_Eigen3_support)
# Name ITK's modules: a plain find_package(ITK) links FFTW libraries Debian does not install.
find_package(ITK REQUIRED COMPONENTS
  ITKCommon ITKIOImageBase ITKIONIFTI ITKIONRRD ITKIOMeta ITKIOGDCM
  ITKIOTransformBase ITKIOTransformInsightLegacy ITKIOTransformHDF5 ITKHDF5 ITKTransform)
# Qt before VTK: VTK's GUISupportQt target (used by gui/) links Qt5::OpenGL.
find_package(Qt5 5.12 REQUIRED COMPONENTS Widgets OpenGL Test)
find_package(VTK REQUIRED COMPONENTS
  CommonCore CommonDataModel CommonExecutionModel CommonTransforms
  FiltersCore FiltersGeneral FiltersModeling FiltersSources
  IOGeometry IOPLY IOXML IOLegacy
  RenderingCore RenderingOpenGL2 RenderingFreeType InteractionStyle IOImage
  ImagingStencil) # the voxelisation benchmark's comparison

enable_testing()

add_subdirectory(resources)
add_subdirectory(filters)
add_subdirectory(io)
add_subdirectory(pipeline)
add_subdirectory(gui)
if(GRAVIDA_BUILD_TESTS)
  add_subdirectory(tests)
endif()
