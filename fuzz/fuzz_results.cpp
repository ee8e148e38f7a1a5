// fuzz_results: libFuzzer target for the results-file reader (issue 20): the bytes as results.h5,
// opened by ResultsReader (which checks that it is ours, of this schema version and whole) and,
// when it opens, every dataset read back the way mca export and the GUI's replay read them.
//
// Every problem with the file must be a ResultsError naming it; any other exception, a crash or a
// sanitizer report in our code is a finding. HDF5 itself (Debian's libhdf5, not instrumented) is
// what parses the container: a crash inside it is reported upstream's, not fixed here
// (docs/robustness.md). Regression inputs live in tests/data/fuzz/results/.
#include "Results.hpp"

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <unistd.h>

namespace {

std::string scratchPath() {
    const char* dir = std::getenv("TMPDIR");
    return std::string(dir && *dir ? dir : "/tmp") + "/fuzz_results-" + std::to_string(getpid()) +
           ".h5";
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const std::string path = scratchPath();
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (!f) std::abort();
    if (size > 0 && std::fwrite(data, 1, size, f) != size) std::abort();
    std::fclose(f);
    try {
        mca::results::ResultsReader r(path);
        (void)r.finalStateHash();
        const std::size_t frames = r.frames();
        (void)r.frameTimes();
        (void)r.frameSteps();
        for (const auto& field : r.fields())
            for (std::size_t k : {std::size_t{0}, frames / 2, frames ? frames - 1 : 0})
                if (k < frames) (void)r.read(field.name, k);
        (void)r.body();
        (void)r.bodyNames();
        (void)r.material();
        (void)r.materialNames();
        (void)r.radius();
        for (const std::string& c : r.historyColumns()) (void)r.history(c);
        (void)r.pairs();
        (void)r.brokenStep();
    } catch (const mca::results::ResultsError&) {
    }
    return 0;
}
