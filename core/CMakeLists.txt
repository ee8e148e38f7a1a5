# mca_core: the MCA solver. No Qt, no VTK.

# The material library is embedded so that the solver needs no resource path at run time.
set(MCA_MATERIALS_JSON ${MCA_RESOURCE_DIR}/materials.json)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${MCA_MATERIALS_JSON})
file(READ ${MCA_MATERIALS_JSON} MCA_MATERIALS_TEXT)
configure_file(src/EmbeddedResources.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/EmbeddedResources.cpp @ONLY)

add_library(mca_core
  src/SceneIO.cpp
  src/MaterialLibrary.cpp
  src/Simulation.cpp
  src/SimulationState.cpp
  src/StateArchive.cpp
  src/SceneBuilder.cpp
  src/ChainProbe.cpp
  src/PenetrationProbe.cpp
  src/TateEstimate.cpp
  src/Run.cpp
  src/ThreadWait.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/EmbeddedResources.cpp
)
target_include_directories(mca_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(mca_core PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
                                      OpenMP::OpenMP_CXX Threads::Threads)
target_compile_definitions(mca_core PRIVATE MCA_VERSION="${PROJECT_VERSION}")
if(MCA_EXPENSIVE_CHECKS)
  target_compile_definitions(mca_core PUBLIC MCA_EXPENSIVE_CHECKS=1)
endif()
mca_set_warnings(mca_core)
# Bit-neutral: sqrt without the errno branch, and conditional arithmetic that the vectoriser may
# compute unconditionally (no program here reads the errno of a math call or traps on FP flags).
target_compile_options(mca_core PRIVATE -fno-math-errno -fno-trapping-math)

# The runner and its snapshots (the GUI issue): kept in their own block, apart from the solver's list.
target_sources(mca_core PRIVATE src/Snapshot.cpp src/SolverRunner.cpp)

# The scene kinds (one file per scene type, SceneKind.hpp), their schema tables and the measures
# the run drivers share.
target_sources(mca_core PRIVATE
  src/scenes/Schema.cpp
  src/scenes/Materials.cpp
  src/scenes/Solver.cpp
  src/scenes/Lattice2D.cpp
  src/scenes/Chain.cpp
  src/scenes/Compression.cpp
  src/scenes/Penetration.cpp
  src/scenes/PlateImpact.cpp
  src/scenes/SceneKinds.cpp
  src/Measures.cpp)

# The stages of the step, one file per stage (core/src/step/); the laws they call are headers in
# include/mca/laws/.
target_sources(mca_core PRIVATE
  src/step/Chain1D.cpp
  src/step/HalfKickDrift2D.cpp
  src/step/ContactSearch.cpp
  src/step/PairKinematics2D.cpp
  src/step/AutomatonVolume.cpp
  src/step/PairTrialStress.cpp
  src/step/AutomatonStress.cpp
  src/step/PairForces2D.cpp
  src/step/HalfKickBoundaries2D.cpp
  src/step/Incidence.cpp
  src/step/Initialise2D.cpp
  src/step/QuietSkip.cpp
  src/step/TimeStep.cpp
  src/step/Energy.cpp)

# Resource limits (issue 20): the memory estimate of a scene and what the machine has.
target_sources(mca_core PRIVATE src/Resources.cpp)
set_property(SOURCE src/Resources.cpp APPEND PROPERTY COMPILE_DEFINITIONS
             MCA_SOURCE_RESOURCE_DIR="${MCA_RESOURCE_DIR}")
