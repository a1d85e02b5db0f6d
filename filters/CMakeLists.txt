# gravida_filters: the data model and the algorithms (kernels on Eigen plus thin VTK wrappers).
add_library(gravida_filters
  LabelHistogram.cxx
  LabelTable.cxx
  TriangleMesh.cxx
  VtkMeshConversion.cxx
  phantom/GrowthCurves.cxx
  phantom/ImplicitShapes.cxx
  phantom/UteroFetalPhantom.cxx
  phantom/WomanBody.cxx
  phantom/PelvisSkeleton.cxx
  phantom/PhantomImaging.cxx
  fat/FatBrush.cxx
  fat/DefaultFatMarks.cxx
  fat/FatVolume.cxx
  fat/FatSettling.cxx
  fat/FatLayer.cxx
  fat/vtkGravidaFatBrush.cxx
  ImplicitSurfaceMesher.cxx
  PartitionMesher.cxx
  voxelization/MeshVoxelization.cxx
  voxelization/DebyeFit.cxx
  voxelization/TissueProperties.cxx
  voxelization/TissueVoxelization.cxx
  voxelization/ModelVoxelization.cxx
  MeshPlaneCut.cxx
  VertexClustering.cxx
  PlaneResampling.cxx
  reconstruction/BoundarySampling.cxx
  reconstruction/MlsSurface.cxx
  reconstruction/PointCloudIndex.cxx
  reconstruction/SliceSubsampling.cxx
  reconstruction/TissueReconstruction.cxx
  reconstruction/ReconstructionOptions.cxx
  reconstruction/TissueSampling.cxx
  reconstruction/FarFromPoints.cxx
  reconstruction/TissueMeshing.cxx
  reconstruction/StrayPieces.cxx
  reconstruction/ReconstructionReport.cxx
  reconstruction/VoxelSurfaces.cxx
  reconstruction/BoundaryDistance.cxx
  reconstruction/vtkGravidaTissueReconstruction.cxx
  registration/LandmarkRegistration.cxx
  registration/vtkGravidaLandmarkRegistration.cxx
  registration/BodyFrameDetection.cxx
  deformation/BvhMotion.cxx
  registration/UfuEmbedding.cxx
  registration/UterusHosting.cxx
  MeshGeometry.cxx
  MeshChecks.cxx
  deformation/CollisionModel.cxx
  deformation/CorotationalHexahedronFem.cxx
  deformation/CorotationalTetrahedronFem.cxx
  deformation/HexahedronElement.cxx
  deformation/ImplicitEulerSolver.cxx
  deformation/LatticeBehaviour.cxx
  deformation/LatticeMapping.cxx
  deformation/LatticeMultigrid.cxx
  deformation/MechanicalSystem.cxx
  deformation/ParallelSparseOperator.cxx
  deformation/PenaltyContact.cxx
  deformation/PostureSimulation.cxx
  deformation/SparseBlockMatrix.cxx
  deformation/SparseGrid.cxx
  deformation/ProgressiveHull.cxx
  deformation/RigidBehaviour.cxx
  deformation/RigidMapping.cxx
  deformation/SceneComponent.cxx
  deformation/TriangleMeshDistance.cxx
  deformation/vtkGravidaPostureDeformation.cxx
)
# CGAL in its own object library: its headers are heavy and want -frounding-math, which the
# other kernels do not need. Linking it below adds its objects and CGAL's libraries only.
add_library(gravida_filters_cgal OBJECT reconstruction/PoissonSurface.cxx
  reconstruction/MeshSelfIntersection.cxx)
target_include_directories(gravida_filters_cgal PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/reconstruction)
target_link_libraries(gravida_filters_cgal PRIVATE CGAL::CGAL CGAL::Eigen3_support Eigen3::Eigen
  ${VTK_LIBRARIES})
gravida_target_warnings(gravida_filters_cgal)

target_include_directories(gravida_filters PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/phantom
  ${CMAKE_CURRENT_SOURCE_DIR}/reconstruction ${CMAKE_CURRENT_SOURCE_DIR}/registration
  ${CMAKE_CURRENT_SOURCE_DIR}/deformation ${CMAKE_CURRENT_SOURCE_DIR}/voxelization
  ${CMAKE_CURRENT_SOURCE_DIR}/fat)
# TetGen (libtet1.5-dev): the fat layer's tetrahedra (fat/FatVolume.cxx), as a library
# (TETLIBRARY: errors are thrown, not exit()).
find_path(TETGEN_INCLUDE_DIR tetgen.h REQUIRED)
find_library(TETGEN_LIBRARY tet REQUIRED)
target_link_libraries(gravida_filters PUBLIC Eigen3::Eigen ${VTK_LIBRARIES}
  PRIVATE nanoflann::nanoflann gravida_filters_cgal ${TETGEN_LIBRARY})
target_include_directories(gravida_filters PRIVATE ${TETGEN_INCLUDE_DIR})
gravida_target_warnings(gravida_filters)
vtk_module_autoinit(TARGETS gravida_filters MODULES ${VTK_LIBRARIES})
