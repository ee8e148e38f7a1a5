#include "mca/ThreadWait.hpp"

#include <cstdlib>
#include <cstring>
#include <unistd.h>

namespace mca {

void boundThreadSpinning(char** argv) {
    if (std::getenv("OMP_WAIT_POLICY") || std::getenv("GOMP_SPINCOUNT")) return;
    const char* preload = std::getenv("LD_PRELOAD");
    if (preload && std::strstr(preload, "vgpreload")) return; // under valgrind
    if (setenv("GOMP_SPINCOUNT", kDefaultSpinCount, 1) != 0) return;
    execv("/proc/self/exe", argv);
    // The exec failed: go on with libgomp's defaults (the variable set now does nothing).
}

std::string threadWaitSetting() {
    std::string s;
    for (const char* name : {"OMP_WAIT_POLICY", "GOMP_SPINCOUNT"})
        if (const char* v = std::getenv(name)) {
            if (!s.empty()) s.push_back(' ');
            s.append(name).push_back('=');
            s.append(v);
        }
    return s.empty() ? "libgomp default" : s;
}

} // namespace mca
