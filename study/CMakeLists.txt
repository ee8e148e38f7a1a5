# mca_study: `mca study` (docs/studies.md): study files, their runs as child processes of the mca
# binary, locally or handed out over MPI, study.csv, the ballistic-limit search and fit, and PNG
# plots (zlib). Free of Qt and VTK; the GUI's Study panel uses it too. MPI is optional: found with
# find_package(MPI) at the top level (MCA_HAVE_MPI).
find_package(ZLIB REQUIRED)
add_library(mca_study STATIC Study.cpp LambertJonas.cpp Plot.cpp Executor.cpp Runner.cpp Mpi.cpp)
target_include_directories(mca_study PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mca_study PUBLIC mca_core PRIVATE ZLIB::ZLIB)
if(MCA_WITH_MPI)
  # The C API from C++: without the (deprecated) C++ bindings OpenMPI's mpi.h would pull in.
  target_compile_definitions(mca_study PRIVATE MCA_HAVE_MPI=1 OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
  target_link_libraries(mca_study PRIVATE MPI::MPI_C)
endif()
mca_set_warnings(mca_study)
