// The incidence lists of the 2D step (step/Work.hpp): each automaton's pairs in pair order, and
// its lattice neighbours.
#include "step/Work.hpp"

namespace mca {

// The lattice lists (fixed) and the lattice-neighbour table, then the contact lists.
void Simulation::buildIncidence() {
    const auto& a = automata;
    const auto& p = pairs;
    step::IncidenceLists& l = work_->incidence;
    const std::size_t n = a.size();
    l.nbrStart.assign(n + 1, 0);
    for (std::size_t k = 0; k < latticePairs_; ++k) {
        ++l.nbrStart[static_cast<std::size_t>(p.i[k]) + 1];
        ++l.nbrStart[static_cast<std::size_t>(p.j[k]) + 1];
    }
    for (std::size_t k = 0; k < n; ++k) l.nbrStart[k + 1] += l.nbrStart[k];
    l.nbrList.assign(static_cast<std::size_t>(l.nbrStart[n]), 0);
    l.latStart = l.nbrStart;
    l.latList.assign(l.nbrList.size(), 0);
    l.latWeight.assign(l.nbrList.size(), 0.0); // each entry's S q0 / Omega0 (the homogenisation)
    std::vector<std::int32_t> fill(l.nbrStart.begin(), l.nbrStart.end() - 1);
    for (std::size_t k = 0; k < latticePairs_; ++k) {
        const auto i = static_cast<std::size_t>(p.i[k]), j = static_cast<std::size_t>(p.j[k]);
        l.nbrList[static_cast<std::size_t>(fill[i])] = p.j[k];
        l.nbrList[static_cast<std::size_t>(fill[j])] = p.i[k];
        l.latWeight[static_cast<std::size_t>(fill[i])] = p.area[k] * p.q0i[k] / a.volume0[i];
        l.latWeight[static_cast<std::size_t>(fill[j])] = p.area[k] * p.q0j[k] / a.volume0[j];
        l.latList[static_cast<std::size_t>(fill[i]++)] = static_cast<std::int32_t>(2 * k);
        l.latList[static_cast<std::size_t>(fill[j]++)] = static_cast<std::int32_t>(2 * k + 1);
    }
    work_->contacts.cellNext.assign(n, -1);
    buildContactIncidence();
}

// The contact part of the incidence lists, from the pairs after the lattice pairs.
void Simulation::buildContactIncidence() {
    const std::size_t n = automata.size();
    step::IncidenceLists& l = work_->incidence;
    l.conStart.assign(n + 1, 0); // sized once: no allocation after the first call
    const auto& p = pairs;
    for (std::size_t k = latticePairs_; k < p.size(); ++k) {
        ++l.conStart[static_cast<std::size_t>(p.i[k]) + 1];
        ++l.conStart[static_cast<std::size_t>(p.j[k]) + 1];
    }
    for (std::size_t k = 0; k < n; ++k) l.conStart[k + 1] += l.conStart[k];
    l.conList.resize(static_cast<std::size_t>(l.conStart[n]));
    l.conWeight.resize(l.conList.size());
    // Fill in pair order, with each entry its side's weight S q0 / Omega0; the contact search's
    // cellNext (one int per automaton, free outside the search) is the cursor.
    std::vector<std::int32_t>& next = work_->contacts.cellNext;
    for (std::size_t k = 0; k < n; ++k) next[k] = l.conStart[k];
    for (std::size_t k = latticePairs_; k < p.size(); ++k) {
        const auto e = static_cast<std::int32_t>(2 * k);
        const auto i = static_cast<std::size_t>(p.i[k]), j = static_cast<std::size_t>(p.j[k]);
        const auto ei = static_cast<std::size_t>(next[i]++),
                   ej = static_cast<std::size_t>(next[j]++);
        l.conList[ei] = e;
        l.conList[ej] = e + 1;
        l.conWeight[ei] = p.area[k] * p.q0i[k] / automata.volume0[i];
        l.conWeight[ej] = p.area[k] * p.q0j[k] / automata.volume0[j];
    }
}

} // namespace mca
