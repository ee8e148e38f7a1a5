// Benchmark suites of `mca bench` (DESIGN.md "Benchmarks"): speed and accuracy are measured here,
// never asserted by wall time in a test.
#pragma once

#include <string>

namespace mca::bench {

std::string suiteNames();
// Runs suite `name` ("" runs all), prints its table, writes it as CSV to csvPath if not empty.
// Returns the process exit code (2 for an unknown suite).
int run(const std::string& name, const std::string& csvPath, bool quick);

} // namespace mca::bench
