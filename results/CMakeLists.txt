# mca_results: results.h5, checkpoints and their export (HDF5: Debian's serial libhdf5). Linked by
# the CLI and the GUI; mca_core stays free of HDF5.
#
# Debian installs two HDF5 builds side by side (VTK pulls in the OpenMPI one): the serial one's
# headers are in /usr/include/hdf5/serial and its libraries in
# /usr/lib/x86_64-linux-gnu/hdf5/serial. HDF5_PREFER_PARALLEL off makes FindHDF5 pick them.
set(HDF5_PREFER_PARALLEL OFF)
find_package(HDF5 REQUIRED COMPONENTS C HL)
if(HDF5_IS_PARALLEL)
  message(FATAL_ERROR "mca_results needs the serial HDF5 (libhdf5-dev), found a parallel one: "
                      "${HDF5_INCLUDE_DIRS}")
endif()

add_library(mca_results STATIC H5.cpp ResultsWriter.cpp ResultsReader.cpp Export.cpp)
target_include_directories(mca_results PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(mca_results SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
target_compile_definitions(mca_results PRIVATE ${HDF5_DEFINITIONS})
target_link_libraries(mca_results PUBLIC mca_core PRIVATE ${HDF5_C_LIBRARIES} Threads::Threads)
mca_set_warnings(mca_results)
