gravida_add_gtest(gravida_filters_tests
  SOURCES GrowthCurvesTest.cxx MeshPropertiesTest.cxx ImplicitShapesTest.cxx
    ImplicitSurfaceMesherTest.cxx PartitionMesherTest.cxx MeshVoxelizationTest.cxx PointCloudIndexTest.cxx reconstruction/ReconstructionTest.cxx
    MeshPlaneCutTest.cxx MeshChecksTest.cxx PlaneResamplingTest.cxx VertexClusteringTest.cxx
    reconstruction/PoissonSurfaceTest.cxx reconstruction/vtkGravidaTissueReconstructionTest.cxx
    reconstruction/BoundaryDistanceTest.cxx reconstruction/SliceSubsamplingTest.cxx
    reconstruction/MeshSelfIntersectionTest.cxx reconstruction/ReconstructionStagesTest.cxx
    reconstruction/BoundarySamplingTest.cxx reconstruction/MlsSurfaceTest.cxx
    reconstruction/TissueSamplingTest.cxx reconstruction/TissuePartitionTest.cxx
    reconstruction/ReconstructionReportTest.cxx
  LIBS gravida_filters)
vtk_module_autoinit(TARGETS gravida_filters_tests MODULES ${VTK_LIBRARIES})

# The visual / collision / behaviour representations and their mappings.
gravida_add_gtest(gravida_deformation_tests
  SOURCES deformation/RepresentationsTest.cxx
  LIBS gravida_filters)
vtk_module_autoinit(TARGETS gravida_deformation_tests MODULES ${VTK_LIBRARIES})

# Builds whole phantoms (a few seconds each): labelled slow.
gravida_add_gtest(gravida_phantom_tests
  SOURCES phantom/UteroFetalPhantomTest.cxx
  LIBS gravida_filters
  LABEL slow
  TIMEOUT 900)
vtk_module_autoinit(TARGETS gravida_phantom_tests MODULES ${VTK_LIBRARIES})

# The built-in woman body, her skeleton and the body-frame detection of user meshes.
gravida_add_gtest(gravida_body_tests
  SOURCES phantom/WomanBodyTest.cxx
  LIBS gravida_filters)
vtk_module_autoinit(TARGETS gravida_body_tests MODULES ${VTK_LIBRARIES})

# Paired-point registration: the kernel and its VTK class (about a second).
gravida_add_gtest(gravida_registration_tests
  SOURCES registration/LandmarkRegistrationTest.cxx registration/UterusHostingTest.cxx
  LIBS gravida_filters)
vtk_module_autoinit(TARGETS gravida_registration_tests MODULES ${VTK_LIBRARIES})

# Every tissue of whole phantoms and of two real atlases reconstructed at once: no mesh inside another,
# none crossing itself (about two minutes).
gravida_add_gtest(gravida_nesting_tests
  SOURCES reconstruction/PhantomNestingTest.cxx
  LIBS gravida_io gravida_filters
  LABEL slow
  TIMEOUT 900)
vtk_module_autoinit(TARGETS gravida_nesting_tests MODULES ${VTK_LIBRARIES})

# The physics engine: hexahedral and tetrahedral corotational FEM, sparse lattice and mapping, contact, implicit
# Euler (a few seconds).
gravida_add_gtest(gravida_physics_tests
  SOURCES deformation/HexahedronFemTest.cxx deformation/TetrahedronFemTest.cxx deformation/LatticeTest.cxx
    deformation/ContactTest.cxx deformation/SolverTest.cxx deformation/PostureTest.cxx
  LIBS gravida_filters)
target_include_directories(gravida_physics_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/deformation)
vtk_module_autoinit(TARGETS gravida_physics_tests MODULES ${VTK_LIBRARIES})

# The voxel model: dielectric properties, the labelled grid, its exports.
include(${ITK_USE_FILE})
gravida_add_gtest(gravida_voxelization_tests
  SOURCES voxelization/DielectricTest.cxx voxelization/TissueVoxelizationTest.cxx
    voxelization/ModelVoxelizationTest.cxx voxelization/DebyeFitTest.cxx
  LIBS gravida_io gravida_filters)
vtk_module_autoinit(TARGETS gravida_voxelization_tests MODULES ${VTK_LIBRARIES})

# The fat layer: the sculpting brush against its formula (flat skin, a sphere), the tetrahedra
# (TetGen) against the kernel's integral (a few seconds).
gravida_add_gtest(gravida_fat_tests
  SOURCES fat/FatBrushTest.cxx fat/DefaultFatMarksTest.cxx fat/vtkGravidaFatBrushTest.cxx
    fat/FatVolumeTest.cxx fat/FatSettlingTest.cxx
  LIBS gravida_filters)
vtk_module_autoinit(TARGETS gravida_fat_tests MODULES ${VTK_LIBRARIES})
