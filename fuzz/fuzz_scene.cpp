// fuzz_scene: libFuzzer target for the scene reader (issue 20): JSON text to SceneDesc with every
// field's validation, the --set overrides, the resolved scene written back, the kinds' cost and
// memory estimates and, for a scene small enough, its build.
//
// Input: the scene text, optionally followed by a line "#set" and one override (KEY=VALUE) per
// line. Every problem with the input must be a SceneError (or, for a valid scene the lattice
// cannot hold, the builder's std::invalid_argument): any other exception, a crash, a sanitizer
// report or a broken round trip (parseScene(sceneToJson(s)) must give the same text back) is a
// finding. Regression inputs live in tests/data/fuzz/scene/; docs/robustness.md has the figures.
#include "mca/Resources.hpp"
#include "mca/SceneBuilder.hpp"
#include "mca/SceneIO.hpp"
#include "mca/SceneKind.hpp"

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace {

// Builds only what a fuzzer can afford thousands of times a second.
constexpr double kMaxBuiltAutomata = 2000.0;

[[noreturn]] void finding(const char* what, const std::string& detail) {
    std::fprintf(stderr, "fuzz_scene: %s\n%s\n", what, detail.c_str());
    std::abort();
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view input(reinterpret_cast<const char*>(data), size);
    std::string text(input);
    std::vector<std::string> overrides;
    if (const std::size_t at = input.find("\n#set\n"); at != std::string_view::npos) {
        text = std::string(input.substr(0, at));
        std::string_view rest = input.substr(at + 6);
        while (!rest.empty()) {
            const std::size_t nl = rest.find('\n');
            overrides.emplace_back(rest.substr(0, nl));
            if (nl == std::string_view::npos) break;
            rest.remove_prefix(nl + 1);
        }
    }
    mca::SceneDesc scene;
    try {
        scene = mca::parseScene(text, "<fuzz>", overrides);
    } catch (const mca::SceneError& e) {
        if (std::string_view(e.what()).find("<fuzz>") != 0)
            finding("a SceneError that does not start with its origin", e.what());
        return 0;
    }
    const std::string json = mca::sceneToJson(scene);
    try {
        const mca::SceneDesc again = mca::parseScene(json, "<round-trip>");
        if (mca::sceneToJson(again) != json)
            finding("the resolved scene reads back otherwise", json);
    } catch (const mca::SceneError& e) {
        finding("the resolved scene does not read back", std::string(e.what()) + "\n" + json);
    }
    const mca::MemoryEstimate memory = mca::estimateMemory(scene);
    if (!(memory.bytes > 0)) finding("a memory estimate that is not positive", json);
    (void)mca::memoryProblem(scene, 1e9);
    if (memory.automata <= kMaxBuiltAutomata && memory.pairs <= 4 * kMaxBuiltAutomata) {
        try {
            const auto sim = mca::buildSimulation(scene);
            if (!sim) finding("buildSimulation returned nothing", json);
        } catch (const std::invalid_argument&) { // a valid scene the lattice cannot hold
        }
    }
    return 0;
}
