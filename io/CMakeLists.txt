# gravida_io: readers and writers. Knows file formats, not algorithms.
include(${ITK_USE_FILE})
add_library(gravida_io
  AtomicFile.cxx
  BvhIO.cxx
  FatStrokesIO.cxx
  FileFormat.cxx
  GprMaxIO.cxx
  ImageIO.cxx
  ItkMessage.cxx
  LabelTableIO.cxx
  LandmarkIO.cxx
  ModelFolder.cxx
  MeshIO.cxx
  TissuePropertiesIO.cxx
  TransformIO.cxx
  VolumeMeshIO.cxx
)
target_include_directories(gravida_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# Debian's ITK uses the system GDCM; its UID generator names DICOM series we write.
find_path(GDCM_INCLUDE_DIR gdcmUIDGenerator.h PATH_SUFFIXES gdcm-3.0 REQUIRED)
find_library(GDCM_COMMON_LIBRARY gdcmCommon REQUIRED)
find_library(GDCM_MSFF_LIBRARY gdcmMSFF REQUIRED)
target_include_directories(gravida_io SYSTEM PRIVATE ${ITK_INCLUDE_DIRS} ${GDCM_INCLUDE_DIR})
# HDF5 (the C library, serial) for gprMax's geometry files.
find_package(HDF5 REQUIRED COMPONENTS C)
target_include_directories(gravida_io SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
target_link_libraries(gravida_io
  PUBLIC gravida_filters
  PRIVATE ${ITK_LIBRARIES} ${GDCM_MSFF_LIBRARY} ${GDCM_COMMON_LIBRARY} nlohmann_json::nlohmann_json gravida_resources ZLIB::ZLIB
    ${HDF5_C_LIBRARIES})
gravida_target_warnings(gravida_io)
