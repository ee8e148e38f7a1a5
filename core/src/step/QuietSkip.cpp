// Quiet automata (Config::skipQuiet; docs/performance.md). A step moves an automaton only if it, a
// neighbour or a neighbour's neighbour is off the reference state (the volume gather, then the pair
// stresses read them), so a block of automata whose blocks within two block hops are all still
// exactly as built would be computed to exactly the same values: it is left out. Exactly as built
// (atReference) means at rest at its reference centre with zero force, eps_v and sigma_m, and every
// pair of it linked, unstrained and unstressed; with r0 = d the round-off strains of the lattice
// disturb every block in the first step, so this only ever skips with the exact reference
// (takeLatticeReference). Disturbed is monotone; contacts disturb both their automata's blocks.
#include "step/Work.hpp"

#include <limits>

namespace mca {

namespace step {

void QuietSkip::setUp(const Pairs& p, std::size_t n, std::size_t latticePairs, bool enabled) {
    const std::size_t nb = (n + kBlock - 1) / kBlock;
    const std::size_t np = (latticePairs + kBlock - 1) / kBlock;
    disturbed.assign(nb, 0);
    skipAutomata.assign(nb, 0);
    nearDisturbed.assign(nb, 0);
    skipPairs.assign(np, 0);
    pairBlockLo.assign(np, std::numeric_limits<std::int32_t>::max());
    pairBlockHi.assign(np, -1);
    std::vector<std::vector<std::int32_t>> adjacent(nb);
    for (std::size_t k = 0; k < latticePairs; ++k) {
        const auto bi = static_cast<std::int32_t>(static_cast<std::size_t>(p.i[k]) / kBlock);
        const auto bj = static_cast<std::int32_t>(static_cast<std::size_t>(p.j[k]) / kBlock);
        const std::size_t c = k / kBlock;
        pairBlockLo[c] = std::min({pairBlockLo[c], bi, bj});
        pairBlockHi[c] = std::max({pairBlockHi[c], bi, bj});
        if (bi == bj) continue;
        adjacent[static_cast<std::size_t>(bi)].push_back(bj);
        adjacent[static_cast<std::size_t>(bj)].push_back(bi);
    }
    blockNbrStart.assign(nb + 1, 0);
    blockNbrList.clear();
    for (std::size_t b = 0; b < nb; ++b) {
        auto& v = adjacent[b];
        std::sort(v.begin(), v.end());
        v.erase(std::unique(v.begin(), v.end()), v.end());
        blockNbrList.insert(blockNbrList.end(), v.begin(), v.end());
        blockNbrStart[b + 1] = static_cast<std::int32_t>(blockNbrList.size());
    }
    undisturbedBlocks = nb;
    tracking = enabled && nb > 0;
    skip = false;
    firstStep = true;
}

bool QuietSkip::disturb(std::size_t block) {
    if (disturbed[block]) return false;
    disturbed[block] = 1;
    --undisturbedBlocks;
    return true;
}

void QuietSkip::update() {
    const std::size_t nb = disturbed.size();
    skip = false;
    if (undisturbedBlocks == 0) { // everything is disturbed for good: stop tracking
        tracking = false;
        std::fill(skipAutomata.begin(), skipAutomata.end(), std::uint8_t{0});
        std::fill(skipPairs.begin(), skipPairs.end(), std::uint8_t{0});
        return;
    }
    // Two hops over the block graph: near (disturbed within one hop), then skip (no near block
    // within one hop).
    auto nearAny = [&](std::size_t b, const std::vector<std::uint8_t>& flag) {
        bool near = flag[b] != 0;
        for (std::int32_t e = blockNbrStart[b]; e < blockNbrStart[b + 1] && !near; ++e)
            near = flag[static_cast<std::size_t>(blockNbrList[e])] != 0;
        return near;
    };
    for (std::size_t b = 0; b < nb; ++b) nearDisturbed[b] = nearAny(b, disturbed);
    for (std::size_t b = 0; b < nb; ++b) {
        const bool near = nearAny(b, nearDisturbed);
        skipAutomata[b] = !near;
        skip = skip || !near;
    }
    for (std::size_t c = 0; c < skipPairs.size(); ++c) {
        bool skipped = pairBlockLo[c] <= pairBlockHi[c];
        for (std::int32_t b = pairBlockLo[c]; b <= pairBlockHi[c] && skipped; ++b)
            skipped = skipAutomata[static_cast<std::size_t>(b)] != 0;
        skipPairs[c] = skipped;
    }
}

} // namespace step

bool Simulation::atReference(std::size_t id) const {
    const auto& a = automata;
    const auto& p = pairs;
    if (!(a.vx[id] == 0.0 && a.vy[id] == 0.0 && a.omega[id] == 0.0 && a.fx[id] == 0.0 &&
          a.fy[id] == 0.0 && a.torque[id] == 0.0 && a.x[id] == a.x0[id] && a.y[id] == a.y0[id] &&
          a.theta[id] == 0.0 && a.epsV[id] == 0.0 && a.dEpsV[id] == 0.0 && a.sigmaM[id] == 0.0 &&
          a.epsP[id] == 0.0 && a.volOffset[id] == 0.0 && a.broken[id] == 0))
        return false;
    // The drift adds its move since the last contact build to the rebuild test: zero only where it
    // sits where that build saw it (a state reset through the API may leave it elsewhere).
    const step::ContactSearchState& cs = work_->contacts;
    if (cs.built && !(a.x[id] == cs.xAtBuild[id] && a.y[id] == cs.yAtBuild[id])) return false;
    bool rest = true;
    work_->lists().forEach(id, [&](std::size_t k, bool) {
        rest = rest && k < latticePairs_ && p.state[k] == PairState::Linked && p.r[k] == p.r0[k] &&
               p.qi[k] == p.q0i[k] && p.qj[k] == p.q0j[k] && p.sI[k] == 0.0 && p.sJ[k] == 0.0 &&
               p.tauI[k] == 0.0 && p.tauJ[k] == 0.0 && p.hgI[k] == 0.0 && p.hgJ[k] == 0.0 &&
               p.sigma[k] == 0.0 && p.tau[k] == 0.0 && p.dEpsI[k] == 0.0 && p.dEpsJ[k] == 0.0 &&
               p.dGamI[k] == 0.0 && p.dGamJ[k] == 0.0;
    });
    return rest;
}

void Simulation::noteDisturbed(bool all) {
    step::QuietSkip& quiet = work_->quiet;
    const std::size_t n = automata.size();
    bool changed = false;
    for (std::size_t b = 0; b < quiet.disturbed.size(); ++b) {
        // A block left out of this step is still as built: nothing to check.
        if (quiet.disturbed[b] || (!all && quiet.skip && quiet.skipAutomata[b])) continue;
        for (std::size_t k = b * step::kBlock; k < std::min(n, (b + 1) * step::kBlock); ++k) {
            if (atReference(k)) continue;
            changed |= quiet.disturb(b);
            break;
        }
    }
    if (changed || all) quiet.update();
}

void Simulation::disturbBlocksOfContacts() {
    step::QuietSkip& quiet = work_->quiet;
    const auto& p = pairs;
    bool changed = false;
    for (std::size_t k = latticePairs_; k < p.size(); ++k) {
        for (const std::int32_t id : {p.i[k], p.j[k]})
            changed |= quiet.disturb(static_cast<std::size_t>(id) / step::kBlock);
    }
    // In the first step every block is computed (its end checks them all): the skip must not
    // start in the middle of it, on blocks that have already drifted.
    if (changed && !quiet.firstStep) quiet.update();
}

std::size_t Simulation::automataLeftOut() const {
    const step::QuietSkip& quiet = work_->quiet;
    if (!quiet.skip) return 0;
    const std::size_t n = automata.size();
    std::size_t count = 0;
    for (std::size_t b = 0; b < quiet.skipAutomata.size(); ++b)
        if (quiet.skipAutomata[b]) count += std::min(n, (b + 1) * step::kBlock) - b * step::kBlock;
    return count;
}

} // namespace mca
