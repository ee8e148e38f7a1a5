// The kernels of the trial-stress pass (step/PairTrialStress.cpp), exposed for tst_Kernels: the
// scalar loop and its AVX2 version, which must give the same bits on every pair (the same IEEE
// operations per lane in the same order, no FMA: docs/performance.md "SIMD with runtime
// dispatch"). The pass picks the AVX2 kernel at run time where the CPU has it (cpuHasAvx2()); the
// build targets plain x86-64, so the binaries run on any x86-64.
#pragma once

#include "step/Views.hpp"

#include <cstddef>

#if (defined(__x86_64__) || defined(__i386__)) && defined(__GNUC__)
#define MCA_STEP_AVX2 1
#else
#define MCA_STEP_AVX2 0
#endif

namespace mca::step {

// The pass on pairs [begin, end): vol = 1/3 with the many-body term (0 without), h the hourglass
// coefficient (<= 0: the hourglass forces are left as they are on active pairs).
void trialBlockScalar(PairView p, AutomatonView a, const double* __restrict shear, double vol,
                      double h, std::size_t begin, std::size_t end);

// Whether this CPU (and its OS) runs AVX2; asked once. Always false where MCA_STEP_AVX2 is 0,
// and where the environment sets MCA_SIMD=off (the scalar kernels then run everywhere).
bool cpuHasAvx2();

#if MCA_STEP_AVX2
// The same pass, 4 pairs per vector (the scalar kernel takes the tail). Only where cpuHasAvx2().
void trialBlockAvx2(PairView p, AutomatonView a, const double* __restrict shear, double vol,
                    double h, std::size_t begin, std::size_t end);
#endif

} // namespace mca::step
