// Mpi: `mpirun -np N mca study STUDY.json --out DIR --mpi`. Rank 0 reads the study and hands out
// its runs, one at a time, to every rank (itself included); each rank runs its run as a child
// process (Executor.hpp) and asks for the next when it ends. The ranks share DIR (a cluster's
// shared file system): every run writes its own directory, rank 0 alone writes the study's files.
// MPI is optional at build time (CMake's find_package(MPI); MCA_HAVE_MPI).
#pragma once

#include "Runner.hpp"

namespace mca::study {

bool mpiBuilt(); // this binary was built with MPI

// Initialises MPI, runs the study on rank 0 and serves runs on the others, finalises MPI; the exit
// code on rank 0 (0 on the others). A StudyError reaches the caller on rank 0 after the other
// ranks were told to stop.
int runStudyMpi(const StudyOptions& options, const StudyCallbacks& callbacks);

} // namespace mca::study
