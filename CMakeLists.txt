# MCA Studio: Movable Cellular Automaton solver (mca_core), command-line solver (mca) and tests.
cmake_minimum_required(VERSION 3.25)
project(MCAStudio VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Movable Cellular Automaton simulation of high-rate loading")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(MCA_WERROR "Treat compiler warnings as errors (CI turns this on)" OFF)
option(MCA_BUILD_TESTS "Build the QtTest suites" ON)
option(MCA_BUILD_GUI "Build mca_ui and mca-studio (Qt6 Widgets + VTK)" ON)
option(MCA_MPI "Build `mca study --mpi` when MPI is found (OpenMPI: libopenmpi-dev)" ON)
option(MCA_EXPENSIVE_CHECKS "NaN scans and pair-symmetry checks inside the step" OFF)
option(MCA_FUZZ "libFuzzer targets of the scene and results readers (clang; fuzz/)" OFF)

# Warnings are set per target, never globally, so third-party code is not affected.
function(mca_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
                                           -Wcast-align -Wunused -Woverloaded-virtual)
  if(MCA_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(Threads REQUIRED)
# MPI (optional): only `mca study --mpi` uses it (study/Mpi.cpp).
set(MCA_WITH_MPI OFF)
if(MCA_MPI)
  find_package(MPI COMPONENTS C)
  if(MPI_C_FOUND)
    set(MCA_WITH_MPI ON)
  endif()
endif()
message(STATUS "mca study --mpi: ${MCA_WITH_MPI}")

set(MCA_RESOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/resources)

add_subdirectory(core)
add_subdirectory(results)
add_subdirectory(study)
if(MCA_BUILD_GUI)
  add_subdirectory(ui)
endif()
add_subdirectory(bench)
add_subdirectory(cli)
add_subdirectory(app)
if(MCA_FUZZ)
  add_subdirectory(fuzz)
endif()

if(MCA_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  add_subdirectory(tests/study)
endif()

include(packaging/CPackConfig.cmake)
