// ThreadWait: how long the solver's OpenMP threads spin at a barrier before they sleep.
//
// A step is several parallel passes, each ending in a barrier. libgomp's default is to spin about
// 300,000 rounds there before sleeping. On idle cores that costs nothing; on cores that other
// processes share (a study's other runs, a compile, the GUI's rendering thread), a spinning thread
// holds the core its partner needs to finish the pass. Measured (docs/performance.md "Threads on
// busy cores"): the plate impact at 2 threads on 2 busy cores took 9.9 s against 1.9 s at 1 thread,
// and 2.2-3.3 s with the spin bounded.
//
// libgomp reads its settings once, when it is loaded, before main() runs; so a program that wants
// another default sets it and executes itself again. Its own settings win: nothing is changed when
// OMP_WAIT_POLICY or GOMP_SPINCOUNT is already set.
#pragma once

#include <string>

namespace mca {

// The spin bound the programs set when the user set none (GOMP_SPINCOUNT, libgomp's rounds).
inline constexpr const char* kDefaultSpinCount = "10000";

// Called first thing in main(): when neither OMP_WAIT_POLICY nor GOMP_SPINCOUNT is set, sets
// GOMP_SPINCOUNT to kDefaultSpinCount and re-executes the program (/proc/self/exe) with the same
// arguments. Returns only when nothing was to be done or the re-execution failed (the program
// then runs with libgomp's defaults). Not under valgrind, whose tools an exec would leave.
void boundThreadSpinning(char** argv);

// What this process's OpenMP threads do at a barrier, as summary.json records it:
// "OMP_WAIT_POLICY=..." and/or "GOMP_SPINCOUNT=..." as set, else "libgomp default".
std::string threadWaitSetting();

} // namespace mca
