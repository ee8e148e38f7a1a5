// Simulation::visitState: every field of the solver's evolving state, in ONE list, saved into and
// loaded from a checkpoint (StateArchive.hpp) by the same code.
//
// A restart builds the scene afresh (materials, configuration, stage list and the scatter drawn by
// the seeded generator come from the scene) and then loads this list over it: what the list holds
// is everything the next step reads. A field that is added to Automata, Pairs, EnergyBalance,
// Simulation or its Work and not listed here makes a restart differ from an uninterrupted run;
// the static_asserts below stop the build at the first such change so that it is listed here
// (then update the count they check), and tst_Results::resumeIsBitExact compares the state hash
// and the whole summary of a killed and resumed run with an uninterrupted one.
#include "mca/Simulation.hpp"
#include "mca/StateArchive.hpp"

#include "step/Work.hpp"

namespace mca {

namespace {

constexpr std::size_t kVec = sizeof(std::vector<double>);

// Added a field? List it in Simulation::visitState below, then update the count here.
static_assert(sizeof(Automata) == 40 * kVec, "Automata changed: list the new array in visitState");
static_assert(sizeof(Pairs) == 35 * kVec, "Pairs changed: list the new array in visitState");
static_assert(sizeof(EnergyBalance) == 10 * sizeof(double),
              "EnergyBalance changed: list the new category in visitLedger");
static_assert(sizeof(step::IncidenceLists) == 8 * kVec,
              "IncidenceLists changed: list the new array in visitState");
static_assert(sizeof(step::QuietSkip) == 8 * kVec + 16,
              "QuietSkip changed: list the new field in visitState");

void visitLedger(StateArchive& ar, EnergyBalance& e) {
    ar("kinetic", e.kinetic);
    ar("elastic", e.elastic);
    ar("side_path", e.sidePath);
    ar("viscous", e.viscous);
    ar("plastic", e.plastic);
    ar("fracture", e.fracture);
    ar("friction", e.friction);
    ar("damping", e.damping);
    ar("boundary_work", e.boundaryWork);
    ar("initial", e.initial);
}

} // namespace

void visitEnergyBalance(StateArchive& ar, EnergyBalance& e) {
    visitLedger(ar, e);
}

void Simulation::visitState(StateArchive& ar) {
    // Added a member to Work (step/Work.hpp)? List it below (under "work"), then update this.
    static_assert(sizeof(Work) == 1384, "Simulation::Work changed: list the new member here");
    // Added a member to Simulation itself? List it under "simulation" below, then update this.
    static_assert(sizeof(Simulation) == 2344, "Simulation changed: list the new member here");
    static_assert(sizeof(step::ContactSearchState) == 592, "ContactSearchState changed: list it");
    {
        StateArchive::Scope s(ar, "automata");
        Automata& a = automata;
        // The doubles by name, in forEachDoubleArray's order (so that a new double array there
        // is saved too): their names are their order, checked against the list on load.
        std::size_t n = 0;
        Automata::forEachDoubleArray(
            a, [&](std::vector<double>& v, double) { ar("double_" + std::to_string(n++), v); });
        std::size_t doubles = n;
        ar("double_arrays", doubles);
        if (doubles != n)
            throw StateArchiveError("the checkpoint holds " + std::to_string(doubles) +
                                    " automaton arrays of doubles, this solver " +
                                    std::to_string(n));
        ar("material", a.material);
        ar("body", a.body);
        ar("boundary", a.boundary);
        ar("edge", a.edge);
        ar("capped_once", a.cappedOnce);
        ar("linked0", a.linked0);
        ar("broken", a.broken);
    }
    {
        StateArchive::Scope s(ar, "pairs");
        Pairs& p = pairs;
        ar("i", p.i);
        ar("j", p.j);
        std::size_t n = 0;
        for (auto* v : p.doubleArrays()) ar("double_" + std::to_string(n++), *v);
        ar("state", p.state);
        ar("active", p.active);
    }
    {
        StateArchive::Scope s(ar, "simulation");
        ar("time", time_);
        ar("dt", dt_);
        ar("dt_stable", dtStable_);
        ar("steps", steps_);
        ar("max_compression_rate", maxCompressionRate_);
        ar("stiffest_at_update", stiffestAtUpdate_);
        ar("stiffest_1d", stiffest1D_);
        ar("broken_pairs", brokenPairs_);
        ar("lattice_pairs", latticePairs_);
        ar("negative_returns", negativeReturns_);
        ar("most_negative_return", mostNegativeReturn_);
        ar("deferred_returns", deferredReturns_);
        ar("viscous_power", viscousPower_);
        ar("last_driven_power", lastDrivenPower_);
        ar("capped_count", cappedCount_);
        ar("capped_warning", cappedWarning_);
        ar("driven", driven_);
        std::vector<double> stageSeconds;
        for (const Stage& st : stages) stageSeconds.push_back(st.seconds);
        ar("stage_seconds", stageSeconds);
        if (stageSeconds.size() != stages.size())
            throw StateArchiveError("the checkpoint's stage list has " +
                                    std::to_string(stageSeconds.size()) + " stages, this scene " +
                                    std::to_string(stages.size()));
        for (std::size_t k = 0; k < stages.size(); ++k) stages[k].seconds = stageSeconds[k];
        StateArchive::Scope l(ar, "ledger");
        visitLedger(ar, ledger_);
    }
    Work& w = *work_;
    {
        StateArchive::Scope s(ar, "incidence");
        auto& in = w.incidence;
        ar("nbr_start", in.nbrStart);
        ar("nbr_list", in.nbrList);
        ar("lat_start", in.latStart);
        ar("lat_list", in.latList);
        ar("con_start", in.conStart);
        ar("con_list", in.conList);
        ar("lat_weight", in.latWeight);
        ar("con_weight", in.conWeight);
    }
    {
        // The contact search: its grid and candidates persist between searches; `found`, the
        // per-part lists and the rebuild's scratch are filled and used within one search.
        StateArchive::Scope s(ar, "contact_search");
        auto& c = w.contacts;
        ar("cell_head", c.cellHead);
        ar("cell_next", c.cellNext);
        ar("candidates", c.candidates);
        ar("candidate", c.candidate);
        ar("cell_of_automaton", c.cellOfAutomaton);
        ar("candidate_now", c.candidateNow);
        ar("x_at_build", c.xAtBuild);
        ar("y_at_build", c.yAtBuild);
        ar("max_move2", c.maxMove2);
        ar("built", c.built);
    }
    {
        StateArchive::Scope s(ar, "quiet_skip");
        auto& q = w.quiet;
        ar("disturbed", q.disturbed);
        ar("skip_automata", q.skipAutomata);
        ar("skip_pairs", q.skipPairs);
        ar("block_nbr_start", q.blockNbrStart);
        ar("block_nbr_list", q.blockNbrList);
        ar("pair_block_lo", q.pairBlockLo);
        ar("pair_block_hi", q.pairBlockHi);
        ar("near_disturbed", q.nearDisturbed);
        ar("undisturbed_blocks", q.undisturbedBlocks);
        ar("tracking", q.tracking);
        ar("skip", q.skip);
        ar("first_step", q.firstStep);
    }
    {
        StateArchive::Scope s(ar, "work");
        ar("impedance", w.impedance);
        ar("shear", w.shear);
        ar("broke_now", w.brokeNow);
        ar("n0x", w.n0x);
        ar("n0y", w.n0y);
        ar("shift", w.shift);
    }
    // The blocks' sums (bounds included) start from their defaults in every pass
    // (step::forBlocks), energyBodies' per-block slots in every energy(), and brokenList in every
    // force pass: not state.
    if (!ar.saving()) instability_.reset();
}

} // namespace mca
