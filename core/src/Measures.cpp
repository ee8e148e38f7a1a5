// Measures: damage, the pairs' pressure, the step budget and the end test (Measures.hpp).
#include "mca/Measures.hpp"

#include "mca/Simulation.hpp"

#include <cstdint>
#include <cstdio>

namespace mca {

double automatonDamage(const Automata& a, std::size_t k) {
    return a.linked0[k] ? double(a.broken[k]) / a.linked0[k] : 0.0;
}

void pairPressure(const Simulation& sim, std::vector<double>& out) {
    const std::size_t n = sim.automata.size();
    // Scratch kept between calls on the solver thread: no allocation once the size is stable.
    thread_local std::vector<double> sum;
    thread_local std::vector<std::int32_t> count;
    sum.assign(n, 0.0);
    count.assign(n, 0);
    const Pairs& p = sim.pairs;
    for (std::size_t k = 0; k < p.size(); ++k) {
        sum[static_cast<std::size_t>(p.i[k])] += p.sigma[k];
        sum[static_cast<std::size_t>(p.j[k])] += p.sigma[k];
        ++count[static_cast<std::size_t>(p.i[k])];
        ++count[static_cast<std::size_t>(p.j[k])];
    }
    out.resize(n);
    for (std::size_t k = 0; k < n; ++k) out[k] = count[k] ? -sum[k] / count[k] : 0.0;
}

double estimatedSteps(const SceneDesc& scene, const Simulation& sim) {
    return scene.solver.endTime / sim.dt();
}

std::optional<std::string> stepBudgetProblem(const SceneDesc& scene, const Simulation& sim) {
    const double steps = estimatedSteps(scene, sim);
    if (steps <= scene.solver.maxStepsGuard) return std::nullopt; // NaN is refused too
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "solver.end_time = %g s needs about %.3g steps at dt = %.3g s, more than "
                  "solver.max_steps = %.3g",
                  scene.solver.endTime, steps, sim.dt(), scene.solver.maxStepsGuard);
    return std::string(buf);
}

bool reachedEndTime(const Simulation& sim, double endTime) {
    return !(sim.time() + 0.5 * sim.dt() < endTime); // a NaN time ends it too
}

} // namespace mca
