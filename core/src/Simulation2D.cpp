// Simulation2D: the stages of the 2D MCA step (PHYSICS.md 2-5) on the hexagonal lattice.
//
// Per step, in order: half-kick and drift (with rotation); contact search (cell list with a skin,
// among the automata with a free side); pair kinematics (Delta h from positions, Delta l from the
// slip at the contact point, the split of both between the two sides so that their specific forces
// stay equal, 2.2); automaton volume (eps_v in total form, the mean stress f_EOS + q, 2.3 and 4.1,
// and the hourglass fit); trial pair stresses (and the hourglass side forces); the homogenised
// stress and the radial return (3.1); the pair forces (the return applied to the sides, fracture
// 3.2, the contact law and Coulomb friction 2.4, 3.3); half-kick and boundaries.
//
// Parallel and deterministic: a pair pass writes only its own pair's data; an automaton pass
// gathers its pairs' results in pair order (the incidence lists are sorted), which is exactly the
// order in which a serial scatter over the pairs would add them. Sums over many elements (energy
// bookkeeping) are added per fixed-size block and then block by block. So the bits of a run do not
// depend on the number of threads. Nothing allocates inside a step unless a scratch array has to
// grow past what was reserved at initialise() (the contact list, the contact grid).
#include "mca/Simulation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <type_traits>

#include <omp.h>

namespace mca {

namespace {
constexpr double kThird = 1.0 / 3.0;
constexpr std::size_t kBlock = 512;        // elements per block of the ordered reductions
constexpr std::size_t kParallelMin = 4096; // fewer elements: one thread (fork costs more)

inline double wrap(double dx, double period) {
    return period > 0.0 ? dx - period * std::nearbyint(dx / period) : dx;
}

// A centre that left [0, period) by less than a period, put back (the drift does it every step).
inline double intoPeriod(double x, double period) {
    if (x < 0.0) return x + period;
    return x >= period ? x - period : x;
}
} // namespace

// The incidence lists (CSR, entry 2k + side) as plain pointers, read once per pass: an automaton
// pass gathers through them without reloading the vectors after every store.
struct Simulation::Incidence {
    const std::int32_t* latStart;
    const std::int32_t* latList;
    const double* latWeight;
    const std::int32_t* conStart;
    const std::int32_t* conList;
    const double* conWeight;
    // f(pairIndex, sideJ) for every pair of automaton `id`, in pair order (lattice pairs first).
    // An f that takes a third argument also gets the side's weight S q0 / Omega0.
    template <class F> void forEach(std::size_t id, F&& f) const {
        constexpr bool weighted = std::is_invocable_v<F&, std::size_t, bool, double>;
        for (std::int32_t e = latStart[id], last = latStart[id + 1]; e < last; ++e) {
            if constexpr (weighted)
                f(static_cast<std::size_t>(latList[e] >> 1), (latList[e] & 1) != 0, latWeight[e]);
            else
                f(static_cast<std::size_t>(latList[e] >> 1), (latList[e] & 1) != 0);
        }
        for (std::int32_t e = conStart[id], last = conStart[id + 1]; e < last; ++e) {
            if constexpr (weighted)
                f(static_cast<std::size_t>(conList[e] >> 1), (conList[e] & 1) != 0, conWeight[e]);
            else
                f(static_cast<std::size_t>(conList[e] >> 1), (conList[e] & 1) != 0);
        }
    }
};

Simulation::Incidence Simulation::incidence() const {
    return {latStart_.data(), latList_.data(), latWeight_.data(),
            conStart_.data(), conList_.data(), conWeight_.data()};
}

// Runs body(block, begin, end) over fixed blocks of [0, n), in parallel; returns the block count.
// blocks_[b] is zeroed before body runs on block b.
template <class F> std::size_t Simulation::forBlocks(std::size_t n, F&& body) {
    const std::size_t nb = (n + kBlock - 1) / kBlock;
    if (blocks_.size() < nb) blocks_.resize(nb + nb / 2 + 1); // grows with the contact list only
    const auto count = static_cast<std::int64_t>(nb);
#pragma omp parallel for schedule(static) if (n >= kParallelMin)
    for (std::int64_t b = 0; b < count; ++b) {
        BlockSums& s = blocks_[static_cast<std::size_t>(b)];
        s = BlockSums{{0.0, 0.0, 0.0}, {0.0, 0.0}, -1, 0, -1};
        const std::size_t begin = static_cast<std::size_t>(b) * kBlock;
        body(s, begin, std::min(n, begin + kBlock));
    }
    return nb;
}

// f(pairIndex, sideJ) for every pair of automaton `id`, in pair order (lattice pairs come first,
// contacts after them).
template <class F> void Simulation::forEachPairOf(std::size_t id, F&& f) const {
    incidence().forEach(id, f);
}

// Steps 1-2: V, omega += a dt/2; R, theta += V dt. With contacts, the largest displacement since
// the contact list was built comes along.
void Simulation::stageHalfKickDrift2D() {
    auto& a = automata;
    const double h = 0.5 * dt_;
    const double dt = dt_;
    const std::size_t n = a.size();
    const double w = config.periodicWidth;
    const bool track = contactsBuilt_;
    const std::size_t nb = forBlocks(n, [&](BlockSums& s, std::size_t begin, std::size_t end) {
        if (quietSkip_ && skipAutomata_[begin / kBlock]) return; // quiet (updateQuietSkip)
        // Locals and restrict pointers, as in stagePairKinematics2D (the same operations).
        const double hk = h, dtk = dt, wk = w;
        const bool trackk = track;
        const double* __restrict fx = a.fx.data();
        const double* __restrict fy = a.fy.data();
        const double* __restrict torque = a.torque.data();
        const double* __restrict invMassX = a.invMassX.data();
        const double* __restrict invMassY = a.invMassY.data();
        const double* __restrict invInertia = a.invInertia.data();
        const double* __restrict xAtBuild = xAtBuild_.data();
        const double* __restrict yAtBuild = yAtBuild_.data();
        double* __restrict vx = a.vx.data();
        double* __restrict vy = a.vy.data();
        double* __restrict omega = a.omega.data();
        double* __restrict x = a.x.data();
        double* __restrict y = a.y.data();
        double* __restrict theta = a.theta.data();
        double move2 = 0.0;
        for (std::size_t k = begin; k < end; ++k) {
            vx[k] += hk * fx[k] * invMassX[k];
            vy[k] += hk * fy[k] * invMassY[k];
            omega[k] += hk * torque[k] * invInertia[k];
            x[k] += dtk * vx[k];
            y[k] += dtk * vy[k];
            theta[k] += dtk * omega[k];
            // Keep centres inside the period so that positions stay small; pairs use minimum
            // images.
            if (wk > 0.0) x[k] = intoPeriod(x[k], wk);
            if (trackk) {
                const double dx = x[k] - xAtBuild[k], dy = y[k] - yAtBuild[k];
                move2 = std::max(move2, dx * dx + dy * dy);
            }
        }
        s.max[0] = move2;
    });
    maxMove2_ = 0.0;
    for (std::size_t b = 0; b < nb; ++b) maxMove2_ = std::max(maxMove2_, blocks_[b].max[0]);
}

// The contact part of the incidence lists, from the pairs after the lattice pairs.
void Simulation::buildContactIncidence() {
    const std::size_t n = automata.size();
    conStart_.assign(n + 1, 0); // sized once: no allocation after the first call
    const auto& p = pairs;
    for (std::size_t k = latticePairs_; k < p.size(); ++k) {
        ++conStart_[static_cast<std::size_t>(p.i[k]) + 1];
        ++conStart_[static_cast<std::size_t>(p.j[k]) + 1];
    }
    for (std::size_t k = 0; k < n; ++k) conStart_[k + 1] += conStart_[k];
    conList_.resize(static_cast<std::size_t>(conStart_[n]));
    conWeight_.resize(conList_.size());
    // Fill in pair order; cellNext_ (one int per automaton, free outside the search) is the cursor.
    // With each entry its side's weight S q0 / Omega0 (homogeniseOne).
    for (std::size_t k = 0; k < n; ++k) cellNext_[k] = conStart_[k];
    for (std::size_t k = latticePairs_; k < p.size(); ++k) {
        const auto e = static_cast<std::int32_t>(2 * k);
        const auto i = static_cast<std::size_t>(p.i[k]), j = static_cast<std::size_t>(p.j[k]);
        const auto ei = static_cast<std::size_t>(cellNext_[i]++), ej = static_cast<std::size_t>(cellNext_[j]++);
        conList_[ei] = e;
        conList_[ej] = e + 1;
        conWeight_[ei] = p.area[k] * p.q0i[k] / automata.volume0[i];
        conWeight_[ej] = p.area[k] * p.q0j[k] / automata.volume0[j];
    }
}

// Step 3: contacts between automata that are not lattice neighbours, from a uniform cell grid with
// cell size d (1 + skin). Candidates within that range are kept as unlinked pairs, so contact
// history (s, tau) persists while they stay near; the list is rebuilt when an automaton moved more
// than skin/2 since the last build.
//
// Only automata with a free side (fewer than six linked pairs: a body's surface, or a broken pair)
// take part [CHOICE, measured]: an automaton with all six neighbours linked has every other
// automaton at sqrt3 d or more, beyond the search range, unless its own lattice is crushed by a
// third, which breaks pairs first. The grid geometry and the order of the list are those of the
// search over all automata (config.fullContactSearch; a test checks that both give the same bits).
void Simulation::stageContactSearch() {
    auto& a = automata;
    const std::size_t n = a.size();
    const double d = config.referenceSize;
    const double skin = config.contactSkin * d;
    const double cut = d + skin;
    if (contactsBuilt_ && maxMove2_ < 0.25 * skin * skin) return;
    contactsBuilt_ = true;
    std::copy(a.x.begin(), a.x.end(), xAtBuild_.begin());
    std::copy(a.y.begin(), a.y.end(), yAtBuild_.begin());
    maxMove2_ = 0.0;

    double xmin = a.x[0], xmax = a.x[0], ymin = a.y[0], ymax = a.y[0];
    for (std::size_t k = 1; k < n; ++k) {
        xmin = std::min(xmin, a.x[k]);
        xmax = std::max(xmax, a.x[k]);
        ymin = std::min(ymin, a.y[k]);
        ymax = std::max(ymax, a.y[k]);
    }
    // A grid far larger than the automata need means something flew off (an instability the
    // other checks have not caught yet): stop rather than allocate it.
    const double spanCells = ((xmax - xmin) / cut + 1.0) * ((ymax - ymin) / cut + 1.0);
    if (!(spanCells <= 64.0 * static_cast<double>(n) + 1e6)) {
        std::size_t far = 0;
        double worst = -1.0;
        for (std::size_t k = 0; k < n; ++k) {
            const double r = std::abs(a.x[k] - a.x0[k]) + std::abs(a.y[k] - a.y0[k]);
            if (!(r <= worst)) {
                worst = r;
                far = k;
            }
        }
        stop(Instability::Kind::Runaway, static_cast<std::int64_t>(far), "displacement (m)", worst,
             time_ + dt_);
        return;
    }
    const auto nxCells = static_cast<std::int64_t>((xmax - xmin) / cut) + 1;
    const auto nyCells = static_cast<std::int64_t>((ymax - ymin) / cut) + 1;
    const auto cells = static_cast<std::size_t>(nxCells * nyCells);
    if (cellHead_.size() < cells) cellHead_.assign(cells + cells / 4, -1); // grows only
    auto cellOf = [&](std::size_t k) {
        const auto cx = std::min<std::int64_t>(nxCells - 1, static_cast<std::int64_t>((a.x[k] - xmin) / cut));
        const auto cy = std::min<std::int64_t>(nyCells - 1, static_cast<std::int64_t>((a.y[k] - ymin) / cut));
        return std::pair<std::int64_t, std::int64_t>{cx, cy};
    };
    // Every automaton in the grid (lists in increasing automaton order), the search from the
    // candidates only. Each automaton's cell and whether it is a candidate are kept for the
    // search and the clean-up (scratch sized at initialise).
    for (std::size_t k = n; k-- > 0;) {
        const auto [cx, cy] = cellOf(k);
        const auto cell = static_cast<std::size_t>(cy * nxCells + cx);
        cellOfAutomaton_[k] = cell;
        cellNext_[k] = cellHead_[cell];
        cellHead_[cell] = static_cast<std::int32_t>(k);
    }
    auto isCandidate = [&](std::size_t k) {
        return config.fullContactSearch || contactCandidate_[k] || a.epsV[k] < -0.1 || a.epsP[k] > 0.1;
    };
    candidates_.clear();
    for (std::size_t k = 0; k < n; ++k) {
        const bool candidate = isCandidate(k);
        candidateNow_[k] = candidate;
        if (candidate) candidates_.push_back(static_cast<std::int32_t>(k));
    }
    auto isLatticeNeighbour = [&](std::int32_t i, std::int32_t j) {
        for (std::int32_t e = nbrStart_[i]; e < nbrStart_[i + 1]; ++e)
            if (nbrList_[e] == j) return true;
        return false;
    };
    // Each contact (i < j) once: from i, or from j where i is no candidate. Its place in the list
    // is that of the search over all automata: by i, then by the neighbour cell of j (row by row),
    // then by j.
    // In parallel over contiguous runs of the candidates, one buffer per run, joined in order:
    // the list is the serial one for any number of threads.
    const double cut2 = cut * cut;
    auto searchFrom = [&](std::size_t c0, std::size_t c1, std::vector<FoundContact>& out) {
        for (std::size_t c = c0; c < c1; ++c) {
            const std::int32_t k32 = candidates_[c];
            const auto k = static_cast<std::size_t>(k32);
            const auto [cx, cy] = cellOf(k);
            for (std::int64_t oy = -1; oy <= 1; ++oy) {
                for (std::int64_t ox = -1; ox <= 1; ++ox) {
                    const std::int64_t ux = cx + ox, uy = cy + oy;
                    if (ux < 0 || uy < 0 || ux >= nxCells || uy >= nyCells) continue;
                    for (std::int32_t m = cellHead_[static_cast<std::size_t>(uy * nxCells + ux)]; m >= 0;
                         m = cellNext_[static_cast<std::size_t>(m)]) {
                        const bool fromI = m > k32;
                        if (m == k32 || (!fromI && candidateNow_[static_cast<std::size_t>(m)])) continue;
                        const double dx = a.x[m] - a.x[k], dy = a.y[m] - a.y[k];
                        if (dx * dx + dy * dy > cut2) continue;
                        if (isLatticeNeighbour(k32, m)) continue;
                        // Cell offset of j seen from i: 0..8, row by row.
                        const auto offset = static_cast<std::uint32_t>(fromI ? (oy + 1) * 3 + (ox + 1)
                                                                            : (1 - oy) * 3 + (1 - ox));
                        const std::int32_t i = fromI ? k32 : m, j = fromI ? m : k32;
                        out.push_back({i, j, offset});
                    }
                }
            }
        }
    };
    const std::size_t nc = candidates_.size();
    const auto parts = static_cast<std::size_t>(std::max(1, omp_get_max_threads()));
    if (foundPart_.size() < parts) foundPart_.resize(parts); // the first search with more threads
#pragma omp parallel for schedule(static, 1) if (nc >= 1024)
    for (std::int64_t t = 0; t < static_cast<std::int64_t>(parts); ++t) {
        auto& out = foundPart_[static_cast<std::size_t>(t)];
        out.clear();
        searchFrom(nc * static_cast<std::size_t>(t) / parts, nc * (static_cast<std::size_t>(t) + 1) / parts, out);
    }
    found_.clear();
    for (std::size_t t = 0; t < parts; ++t) found_.insert(found_.end(), foundPart_[t].begin(), foundPart_[t].end());
    for (std::size_t k = 0; k < n; ++k) cellHead_[cellOfAutomaton_[k]] = -1; // empty for the next search
    // Sort by (i, offset, j): most come in order already (insertion sort, no allocation).
    auto before = [](const FoundContact& u, const FoundContact& v) {
        return u.i != v.i ? u.i < v.i : u.offset != v.offset ? u.offset < v.offset : u.j < v.j;
    };
    for (std::size_t c = 1; c < found_.size(); ++c) {
        const FoundContact f = found_[c];
        std::size_t e = c;
        for (; e > 0 && before(f, found_[e - 1]); --e) found_[e] = found_[e - 1];
        found_[e] = f;
    }
    // The old contacts are sorted by i: a cursor finds the block of each i's old contacts, to
    // carry their history.
    Pairs& p = pairs;
    const std::size_t base = latticePairs_;
    const std::size_t oldEnd = p.size();
    std::size_t cursor = base;
    freshI_.clear();
    freshJ_.clear();
    carried_.clear();
    for (const FoundContact& f : found_) {
        while (cursor < oldEnd && p.i[cursor] < f.i) ++cursor;
        std::int64_t from = -1;
        for (std::size_t o = cursor; o < oldEnd && p.i[o] == f.i; ++o)
            if (p.j[o] == f.j) from = static_cast<std::int64_t>(o);
        carried_.push_back(from);
        freshI_.push_back(f.i);
        freshJ_.push_back(f.j);
    }

    // Replace the contact part of the pair list, keeping the history of carried contacts.
    std::vector<double>* kept[9] = {&p.r, &p.qi, &p.qj, &p.sI, &p.sJ, &p.tauI, &p.tauJ, &p.nx, &p.ny};
    for (int f = 0; f < 9; ++f)
        oldContact_[f].assign(kept[f]->begin() + static_cast<std::ptrdiff_t>(base), kept[f]->end());
    oldActive_.assign(p.active.begin() + static_cast<std::ptrdiff_t>(base), p.active.end());
    const std::size_t total = base + freshI_.size();
    for (auto* v : p.doubleArrays()) v->resize(total, 0.0);
    p.i.resize(total);
    p.j.resize(total);
    p.state.resize(total, PairState::Unlinked);
    p.active.resize(total, 0);
    const double area = d / std::sqrt(3.0);
    for (std::size_t c = 0; c < freshI_.size(); ++c) {
        const std::size_t k = base + c;
        const std::int32_t i = freshI_[c], j = freshJ_[c];
        p.i[k] = i;
        p.j[k] = j;
        p.state[k] = PairState::Unlinked;
        p.r0[k] = d;
        p.area[k] = area;
        p.q0i[k] = p.q0j[k] = 0.5 * d;
        p.sigma[k] = p.tau[k] = p.slipRate[k] = 0.0;
        p.dEpsI[k] = p.dEpsJ[k] = p.dGamI[k] = p.dGamJ[k] = 0.0;
        p.hgI[k] = p.hgJ[k] = 0.0;
        if (carried_[c] >= 0) {
            const auto o = static_cast<std::size_t>(carried_[c]) - base;
            p.r[k] = oldContact_[0][o];
            p.qi[k] = oldContact_[1][o];
            p.qj[k] = oldContact_[2][o];
            p.sI[k] = oldContact_[3][o];
            p.sJ[k] = oldContact_[4][o];
            p.tauI[k] = oldContact_[5][o];
            p.tauJ[k] = oldContact_[6][o];
            p.nx[k] = oldContact_[7][o];
            p.ny[k] = oldContact_[8][o];
            p.active[k] = oldActive_[o];
        } else {
            const double dx = wrap(a.x[j] - a.x[i], config.periodicWidth), dy = a.y[j] - a.y[i];
            const double r = std::sqrt(dx * dx + dy * dy);
            p.r[k] = r;
            p.qi[k] = p.qj[k] = 0.5 * r;
            p.sI[k] = p.sJ[k] = p.tauI[k] = p.tauJ[k] = 0.0;
            p.active[k] = 0;
            p.nx[k] = dx / r;
            p.ny[k] = dy / r;
        }
    }
    buildContactIncidence();
    if (quietTracking_) disturbBlocksOfContacts();
}

// sigma_i(j) (sideJ false) or sigma_j(i) (sideJ true): sigma_m + s, or s alone without the
// many-body term.
double Simulation::sideStress(std::size_t k, bool sideJ) const {
    const std::int32_t id = sideJ ? pairs.j[k] : pairs.i[k];
    const double s = sideJ ? pairs.sJ[k] : pairs.sI[k];
    const double hg = sideJ ? pairs.hgJ[k] : pairs.hgI[k];
    return (config.manyBody ? automata.sigmaM[id] + s : s) + hg;
}

bool Simulation::needsDeviator() const {
    if (config.plasticity) return true;
    if (!config.fracture) return false;
    for (const auto& m : materials) // the Drucker-Prager criterion reads the von Mises stress
        if (m.compressiveStrength > 0.0) return true;
    return false;
}

// Step 4 (PHYSICS.md 2.2): Delta h from positions, Delta l from the slip at the contact point, and
// their split between the sides so that the specific forces stay equal, with the lagged sigma_m and
// Delta eps_v (SRC-3). An unlinked pair carries force only while it overlaps (h < 0); when it
// starts to, its state is reset to the current geometry (3.3).
void Simulation::stagePairKinematics2D() {
    auto& p = pairs;
    const auto& a = automata;
    forBlocks(p.size(), [&](BlockSums&, std::size_t begin, std::size_t end) {
        if (quietSkip_ && end <= latticePairs_ && skipPairs_[begin / kBlock]) return; // quiet
        // Everything the loops read through locals, the arrays through restrict pointers (they
        // never overlap): nothing is reloaded after each store or the atan2 call. The same
        // operations in the same order as written out: the same bits.
        const double period = config.periodicWidth;
        const double dt = dt_;
        const double relax = config.splitRelaxation;
        const bool manyBody = config.manyBody;
        const double* __restrict shear = shear_.data();
        const std::int32_t* __restrict pi = p.i.data();
        const std::int32_t* __restrict pj = p.j.data();
        const PairState* __restrict state = p.state.data();
        std::uint8_t* __restrict active = p.active.data();
        const double* __restrict r0 = p.r0.data();
        const double* __restrict q0i = p.q0i.data();
        const double* __restrict q0j = p.q0j.data();
        double* __restrict pr = p.r.data();
        double* __restrict pnx = p.nx.data();
        double* __restrict pny = p.ny.data();
        double* __restrict pqi = p.qi.data();
        double* __restrict pqj = p.qj.data();
        double* __restrict sI = p.sI.data();
        double* __restrict sJ = p.sJ.data();
        double* __restrict tauI = p.tauI.data();
        double* __restrict tauJ = p.tauJ.data();
        double* __restrict dEpsI = p.dEpsI.data();
        double* __restrict dEpsJ = p.dEpsJ.data();
        double* __restrict dGamI = p.dGamI.data();
        double* __restrict dGamJ = p.dGamJ.data();
        double* __restrict slipRate = p.slipRate.data();
        const double* __restrict ax = a.x.data();
        const double* __restrict ay = a.y.data();
        const double* __restrict omega = a.omega.data();
        const double* __restrict sigmaM = a.sigmaM.data();
        const double* __restrict dEpsV = a.dEpsV.data();
        // Two loops over the block: the geometry (Delta h and Delta phi into block scratch), then
        // the split. Each pair only reads and writes its own data, so this is the one loop's
        // result; short loop bodies let the processor overlap more pairs.
        double dhOf[kBlock], dPhiOf[kBlock];
        for (std::size_t k = begin; k < end; ++k) {
            const std::int32_t i = pi[k], j = pj[k];
            const double dx = wrap(ax[j] - ax[i], period), dy = ay[j] - ay[i];
            const double r = std::sqrt(dx * dx + dy * dy);
            const double nx = dx / r, ny = dy / r;
            const double nxOld = pnx[k], nyOld = pny[k];
            dhOf[k - begin] = r - pr[k];
            pr[k] = r;
            pnx[k] = nx;
            pny[k] = ny;
            // Rotation of the pair axis over the step, from its directions before and after: only
            // where it is used (not for a contact that is apart or opens, below). An axis that did
            // not turn at all (both automata at rest) has sine +-0 and cosine > 0, and atan2 of
            // that is the sine itself (C Annex F): no call.
            if (state[k] == PairState::Linked || (!(r >= r0[k]) && active[k])) {
                const double sine = nxOld * ny - nyOld * nx, cosine = nxOld * nx + nyOld * ny;
                dPhiOf[k - begin] = sine == 0.0 && cosine > 0.0 ? sine : std::atan2(sine, cosine);
            }
        }
        // The split (Delta eps per side, the new q) of the pairs that carry force; then their
        // slip (Delta l, Delta gamma), from the mid-step q kept in block scratch.
        double qiMidOf[kBlock], qjMidOf[kBlock];
        bool slips[kBlock];
        for (std::size_t k = begin; k < end; ++k) {
            const std::int32_t i = pi[k], j = pj[k];
            const double r = pr[k];
            const double dh = dhOf[k - begin];
            const bool linked = state[k] == PairState::Linked;
            slips[k - begin] = false;
            if (!linked) {
                if (r >= r0[k]) { // apart: no force, no history
                    active[k] = 0;
                    pqi[k] = q0i[k] * r / r0[k];
                    pqj[k] = q0j[k] * r / r0[k];
                    sI[k] = sJ[k] = tauI[k] = tauJ[k] = 0.0;
                    dEpsI[k] = dEpsJ[k] = dGamI[k] = dGamJ[k] = 0.0;
                    slipRate[k] = 0.0;
                    continue;
                }
                if (!active[k]) { // contact opens: reset to the current geometry
                    active[k] = 1;
                    const double f = r / r0[k];
                    pqi[k] = q0i[k] * f;
                    pqj[k] = q0j[k] * f;
                    sI[k] = sJ[k] = tauI[k] = tauJ[k] = 0.0;
                    dEpsI[k] = dEpsJ[k] = dGamI[k] = dGamJ[k] = 0.0;
                    slipRate[k] = 0.0;
                    continue;
                }
            }
            slips[k - begin] = true;
            const double qiOld = pqi[k], qjOld = pqj[k];
            const double Gi = shear[i];
            const double Gj = shear[j];
            const double ai = q0i[k], aj = q0j[k];
            // Mismatch of the known (lagged) parts of the two sides' central forces.
            const double R = relax * (manyBody ? (sigmaM[j] + sJ[k] - 2.0 * Gj * dEpsV[j] * kThird) -
                                                     (sigmaM[i] + sI[k] - 2.0 * Gi * dEpsV[i] * kThird)
                                               : sJ[k] - sI[k]);
            // Two sides without shear stiffness (shear_modulus 0 is allowed) have no split by G:
            // they take the same strain (den would be 0 and the split 0/0, a NaN at the first step).
            const double den = 2.0 * Gi * aj + 2.0 * Gj * ai;
            const double dEi = den > 0.0 ? (2.0 * Gj * dh + aj * R) / den : dh / (ai + aj);
            const double dEj = den > 0.0 ? (2.0 * Gi * dh - ai * R) / den : dh / (ai + aj);
            dEpsI[k] = dEi;
            dEpsJ[k] = dEj;
            const double qi = qiOld + ai * dEi, qj = qjOld + aj * dEj;
            pqi[k] = qi;
            pqj[k] = qj;
            qiMidOf[k - begin] = 0.5 * (qiOld + qi);
            qjMidOf[k - begin] = 0.5 * (qjOld + qj);
        }
        for (std::size_t k = begin; k < end; ++k) {
            if (!slips[k - begin]) continue;
            const std::int32_t i = pi[k], j = pj[k];
            const double Gi = shear[i];
            const double Gj = shear[j];
            const double dPhi = dPhiOf[k - begin];
            const double qi = pqi[k], qj = pqj[k];
            // Delta l = [(V_j - V_i).t - omega_i q_ij - omega_j q_ji] Delta t (PHYSICS.md 2.2) as a
            // midpoint quadrature over the step: (V_j - V_i).t Delta t is r Delta phi, and the lever
            // arms are the mid-step q. With t and q taken at the end of the step instead, each step
            // was off by Delta phi Delta h / r, a first-order error that built up a spurious tau
            // and an energy drift growing as (t dt)^2 (issue 6, the long run: 1.05e-4 at 1e6 steps
            // from this alone; docs/physics-notes.md).
            const double qiMid = qiMidOf[k - begin], qjMid = qjMidOf[k - begin];
            const double dl = (qi + qj) *
                              (dPhi - (omega[i] * qiMid + omega[j] * qjMid) * dt / (qiMid + qjMid));
            slipRate[k] = dl / dt;
            const double Rt = relax * (tauJ[k] - tauI[k]);
            const double denT = 2.0 * Gi * qj + 2.0 * Gj * qi;
            dGamI[k] = denT > 0.0 ? (2.0 * Gj * dl + qj * Rt) / denT : dl / (qi + qj);
            dGamJ[k] = denT > 0.0 ? (2.0 * Gi * dl - qi * Rt) / denT : dl / (qi + qj);
        }
    });
}

// volSum = sum_j S (q_ij - q0_ij) over the pairs that carry force, per automaton (seed eq 3).
void Simulation::sumPairVolumes() {
    auto& a = automata;
    const auto& p = pairs;
    std::fill(a.volSum.begin(), a.volSum.end(), 0.0);
    for (std::size_t k = 0; k < latticePairs_; ++k) {
        if (!p.active[k]) continue;
        a.volSum[p.i[k]] += p.area[k] * (p.qi[k] - p.q0i[k]);
        a.volSum[p.j[k]] += p.area[k] * (p.qj[k] - p.q0j[k]);
    }
}

// Step 5 (PHYSICS.md 2.3, 4.1): eps_v = (1/Omega0) sum_j S (q_ij - q0_ij) over the pairs that carry
// force (total form: no drift), its increment and rate, sigma_m = f_EOS(eps_v) + q and K'(eps_v).
//
// With hourglass control [CHOICE] (PHYSICS.md 5 flags it: the volumetric term barely resists
// short-wavelength modes, only the 2G pair springs do, and at K'/G >> 1 the lattice folds), also
// the strain tensor E that best fits the automaton's linked pairs' central strains (least squares
// of eps_i(j) = n.E.n); the next stage gives each side h K'(eps_v) (eps_i(j) - n.E.n). For any
// affine deformation the residual is zero, so Hooke's law, the wave speeds and the HEL are
// untouched; non-affine modes (checkerboard, a pressurised automaton pushing a stretched neighbour
// away) meet a stiffness h K'.
void Simulation::stageAutomatonVolume() {
    auto& a = automata;
    const auto& p = pairs;
    const std::size_t n = a.size();
    // sum[0]: fracture energy of fading offsets, sum[1]: viscous power; max[0]: compression rate,
    // max[1]: K'/rho of compressed automata; first: first newly capped automaton, count: how many;
    // other: first collapsed automaton.
    const std::size_t nb = forBlocks(n, [&](BlockSums& s, std::size_t begin, std::size_t end) {
        if (quietSkip_ && skipAutomata_[begin / kBlock]) return; // quiet (updateQuietSkip)
        // Locals and restrict pointers, as in stagePairKinematics2D (the same operations).
        const double d = config.referenceSize;
        const double cq2d2 = config.viscosity.quadratic * config.viscosity.quadratic * d * d;
        const double cld = config.viscosity.linear * d;
        const double invDt = 1.0 / dt_;
        const bool hourglass = config.hourglass > 0.0;
        const std::size_t lattice = latticePairs_;
        const MaterialModel* const mat = materials.data();
        const Incidence inc = incidence();
        const PairState* __restrict state = p.state.data();
        const std::uint8_t* __restrict active = p.active.data();
        const double* __restrict area = p.area.data();
        const double* __restrict q0i = p.q0i.data();
        const double* __restrict q0j = p.q0j.data();
        const double* __restrict pqi = p.qi.data();
        const double* __restrict pqj = p.qj.data();
        const double* __restrict pnx = p.nx.data();
        const double* __restrict pny = p.ny.data();
        const std::uint16_t* __restrict material = a.material.data();
        const double* __restrict volume0 = a.volume0.data();
        double* __restrict volOffset = a.volOffset.data();
        double* __restrict volSum = a.volSum.data();
        double* __restrict tangentK = a.tangentK.data();
        double* __restrict epsV = a.epsV.data();
        double* __restrict dEpsV = a.dEpsV.data();
        double* __restrict viscQ = a.viscQ.data();
        double* __restrict sigmaM = a.sigmaM.data();
        std::uint8_t* __restrict cappedOnce = a.cappedOnce.data();
        double* __restrict exx = a.exx.data();
        double* __restrict eyy = a.eyy.data();
        double* __restrict exy = a.exy.data();
        // The block's sums and maxima in registers, stored once at the end (the same sequence of
        // operations as on s itself).
        double fadeWork = 0.0, viscPower = 0.0, maxRate = 0.0, maxStiff = 0.0;
        for (std::size_t k = begin; k < end; ++k) {
            double vol = 0.0;
            double f0 = 0, f1 = 0, f2 = 0, f3 = 0, f4 = 0, f5 = 0, f6 = 0, f7 = 0, f8 = 0;
            inc.forEach(k, [&](std::size_t q, bool sideJ) {
                // The lattice's pairs, linked or broken; a contact keeps its own energy.
                if (!active[q] || q >= lattice) return;
                const double* __restrict qs = sideJ ? pqj : pqi;
                const double* __restrict q0s = sideJ ? q0j : q0i;
                vol += area[q] * (qs[q] - q0s[q]);
                if (!hourglass || state[q] != PairState::Linked) return;
                const double nx = pnx[q], ny = pny[q];
                const double gx = nx * nx, gy = ny * ny, gxy = 2.0 * nx * ny;
                const double e = qs[q] / q0s[q] - 1.0;
                f0 += gx * gx; f1 += gx * gy; f2 += gx * gxy;
                f3 += gy * gy; f4 += gy * gxy; f5 += gxy * gxy;
                f6 += gx * e; f7 += gy * e; f8 += gxy * e;
            });
            const MaterialModel& m = mat[material[k]];
            // A pair that broke open leaves its last S (q - q0) > 0 in the automaton's volume:
            // dropping it at once would jump eps_v, and sigma_m with it, by up to K'/6 in one step
            // (an impulse that drove the impact zone unstable). The offset fades by 10 % a step
            // while it keeps the automaton in tension, never past eps_v = 0, and the strain energy
            // it releases is booked as fracture energy (docs/physics-notes.md); it never adds
            // compression, so it never creates energy.
            if (volOffset[k] > 0.0) {
                const double before = vol + volOffset[k];
                if (before > 0.0) {
                    const double faded = std::max(0.9 * volOffset[k], -vol);
                    const double om = volume0[k];
                    fadeWork += om * (m.response.energy(before / om) - m.response.energy((vol + faded) / om));
                    volOffset[k] = std::max(0.0, faded);
                }
                vol += volOffset[k];
            }
            volSum[k] = vol;
            const double ev = vol / volume0[k];
            const double tangent = m.response.tangent(ev);
            tangentK[k] = tangent;
            if (ev < 0.0) maxStiff = std::max(maxStiff, tangent / m.density);
            const double dev = ev - epsV[k];
            dEpsV[k] = dev;
            epsV[k] = ev;
            const double rate = dev * invDt;
            double q = 0.0;
            if (rate < 0.0) {
                q = -m.density * rate * (cq2d2 * rate - cld * m.c0);
                maxRate = std::max(maxRate, -rate);
                viscPower += q * rate * volume0[k];
            }
            viscQ[k] = q;
            sigmaM[k] = m.response.stress(ev) + q;
            if (ev <= -1.0 && s.other < 0) s.other = static_cast<std::int64_t>(k);
            if (m.response.capped(ev) && !cappedOnce[k]) {
                cappedOnce[k] = 1;
                if (s.first < 0) s.first = static_cast<std::int64_t>(k);
                ++s.count;
            }
            if (!hourglass) continue;
            // Solve the symmetric 3x3 system by Cramer's rule; too few directions: no fit.
            const double c00 = f3 * f5 - f4 * f4, c01 = f2 * f4 - f1 * f5, c02 = f1 * f4 - f2 * f3;
            const double det = f0 * c00 + f1 * c01 + f2 * c02;
            const double tr = f0 + f3 + f5;
            if (!(std::abs(det) > 1e-6 * tr * tr * tr)) {
                exx[k] = eyy[k] = exy[k] = NAN;
                continue;
            }
            const double c11 = f0 * f5 - f2 * f2, c12 = f1 * f2 - f0 * f4, c22 = f0 * f3 - f1 * f1;
            exx[k] = (c00 * f6 + c01 * f7 + c02 * f8) / det;
            eyy[k] = (c01 * f6 + c11 * f7 + c12 * f8) / det;
            exy[k] = (c02 * f6 + c12 * f7 + c22 * f8) / det;
        }
        s.sum[0] = fadeWork;
        s.sum[1] = viscPower;
        s.max[0] = maxRate;
        s.max[1] = maxStiff;
    });
    double maxRate = 0.0, viscPower = 0.0, maxTangent = 0.0;
    std::int64_t collapsed = -1;
    for (std::size_t b = 0; b < nb; ++b) {
        const BlockSums& s = blocks_[b];
        fractureWork_ += s.sum[0];
        viscPower += s.sum[1];
        maxRate = std::max(maxRate, s.max[0]);
        maxTangent = std::max(maxTangent, s.max[1]);
        if (collapsed < 0 && s.other >= 0) collapsed = s.other;
        if (s.count > 0) {
            const auto first = static_cast<std::size_t>(s.first);
            a.cappedOnce[first] = 0; // noteCapped marks it again and makes the warning
            noteCapped(first, a.epsV[first], materials[a.material[first]].response.kMax);
            cappedCount_ += s.count - 1;
        }
    }
    maxCompressionRate_ = maxRate;
    viscousPower_ = viscPower;
    // The stable dt is recomputed every few steps; a sudden stiffening (an impact driving automata
    // up the shock adiabat) must not wait for that: shrink at once when K' outgrew the last dt.
    if (maxTangent > stiffestAtUpdate_ * 1.1) updateTimeStep2D();
    if (collapsed >= 0)
        stop(Instability::Kind::VolumeCollapse, collapsed, "volumetric strain", a.epsV[collapsed],
             time_ + dt_);
}

// Step 6 (PHYSICS.md 2.3): elastic trial of the side forces, Delta s = 2G (Delta eps - Delta eps_v/3)
// (2G Delta eps without the many-body term) and Delta tau = 2G Delta gamma; the part of the work
// done on a linked side that (s^2 + tau^2)/4G over S q0 leaves out (pathI, pathJ: see energy());
// and the hourglass side forces h K' (eps - n.E.n).
void Simulation::stagePairTrialStress() {
    auto& p = pairs;
    const auto& a = automata;
    forBlocks(p.size(), [&](BlockSums&, std::size_t begin, std::size_t end) {
        if (quietSkip_ && end <= latticePairs_ && skipPairs_[begin / kBlock]) return; // quiet
        // Locals and restrict pointers, as in stagePairKinematics2D (the same operations).
        const double vol = config.manyBody ? kThird : 0.0;
        const double h = config.hourglass;
        const double* __restrict shear = shear_.data();
        const std::int32_t* __restrict pi = p.i.data();
        const std::int32_t* __restrict pj = p.j.data();
        const PairState* __restrict state = p.state.data();
        const std::uint8_t* __restrict active = p.active.data();
        const double* __restrict area = p.area.data();
        const double* __restrict q0i = p.q0i.data();
        const double* __restrict q0j = p.q0j.data();
        const double* __restrict pqi = p.qi.data();
        const double* __restrict pqj = p.qj.data();
        const double* __restrict pnx = p.nx.data();
        const double* __restrict pny = p.ny.data();
        const double* __restrict dEpsI = p.dEpsI.data();
        const double* __restrict dEpsJ = p.dEpsJ.data();
        const double* __restrict dGamI = p.dGamI.data();
        const double* __restrict dGamJ = p.dGamJ.data();
        double* __restrict sI = p.sI.data();
        double* __restrict sJ = p.sJ.data();
        double* __restrict tauI = p.tauI.data();
        double* __restrict tauJ = p.tauJ.data();
        double* __restrict pathI = p.pathI.data();
        double* __restrict pathJ = p.pathJ.data();
        double* __restrict hgI = p.hgI.data();
        double* __restrict hgJ = p.hgJ.data();
        const double* __restrict dEpsV = a.dEpsV.data();
        const double* __restrict exx = a.exx.data();
        const double* __restrict eyy = a.eyy.data();
        const double* __restrict exy = a.exy.data();
        const double* __restrict tangentK = a.tangentK.data();
        for (std::size_t k = begin; k < end; ++k) {
            const bool linked = state[k] == PairState::Linked;
            if (!active[k] || !linked) pathI[k] = pathJ[k] = 0.0;
            if (!active[k]) {
                hgI[k] = hgJ[k] = 0.0;
                continue;
            }
            const std::int32_t i = pi[k], j = pj[k];
            const double Gi = shear[i];
            const double Gj = shear[j];
            const double dsI = 2.0 * Gi * (dEpsI[k] - vol * dEpsV[i]);
            const double dsJ = 2.0 * Gj * (dEpsJ[k] - vol * dEpsV[j]);
            const double sIOld = sI[k], sJOld = sJ[k], tauIOld = tauI[k], tauJOld = tauJ[k];
            if (linked) {
                // The work of s on the eps_v/3 part of the side's strain (the out-of-plane
                // deviator of plane strain), and of tau over the arm's change: Delta gamma is
                // Delta l over the current arms q (PHYSICS.md 2.2), the work S q tau Delta gamma,
                // of which (s^2 + tau^2)/4G over S q0 holds S q0 tau Delta gamma.
                const double S = area[k];
                pathI[k] += S * (vol * q0i[k] * (sIOld + 0.5 * dsI) * dEpsV[i] +
                                 (pqi[k] - q0i[k]) * (tauIOld + Gi * dGamI[k]) * dGamI[k]);
                pathJ[k] += S * (vol * q0j[k] * (sJOld + 0.5 * dsJ) * dEpsV[j] +
                                 (pqj[k] - q0j[k]) * (tauJOld + Gj * dGamJ[k]) * dGamJ[k]);
            }
            sI[k] = sIOld + dsI;
            sJ[k] = sJOld + dsJ;
            tauI[k] = tauIOld + 2.0 * Gi * dGamI[k];
            tauJ[k] = tauJOld + 2.0 * Gj * dGamJ[k];
            if (h <= 0.0) continue;
            if (!linked) {
                hgI[k] = hgJ[k] = 0.0;
                continue;
            }
            const double nx = pnx[k], ny = pny[k];
            const double gx = nx * nx, gy = ny * ny, gxy = 2.0 * nx * ny;
            // h K' (eps - n.E.n) of the side of automaton id with central strain e (0 without a
            // fit).
            auto side = [&](std::int32_t id, double e) {
                if (std::isnan(exx[id])) return 0.0;
                const double fitted = gx * exx[id] + gy * eyy[id] + gxy * exy[id];
                return h * tangentK[id] * (e - fitted);
            };
            hgI[k] = side(i, pqi[k] / q0i[k] - 1.0);
            hgJ[k] = side(j, pqj[k] / q0j[k] - 1.0);
        }
    });
}

// The homogenised deviator of automaton k from its linked pairs' parts (PHYSICS.md 3.1 steps 1-3),
// D = (1/Omega0) sum S q0 (s n(x)n + tau sym(n(x)t)): for an interior automaton this equals
// sigma_bar - sigma_m I exactly (the lattice identity of 6.5), and at a free surface, where fewer
// pairs leave sum S q0 n(x)n != Omega0 I, it avoids counting the pressure as shear [CHOICE]. Plane
// strain: s_zz = -(s_xx + s_yy). Sets dxx, dyy, dxy and vonMises.
namespace {
template <class ForEach>
void homogeniseOne(const Pairs& p, Automata& a, std::size_t k, ForEach&& forEach) {
    double dxx = 0.0, dyy = 0.0, dxy = 0.0;
    // w: the side's S q0 / Omega0 (Simulation::latWeight_, computed where the lists are built).
    forEach([&](std::size_t q, bool sideJ, double w) {
        // Linked pairs only: a contact's s and tau are the state of its contact law (capped at the
        // overlap's elastic force and by friction), not part of the automaton's stress.
        if (!p.active[q] || p.state[q] != PairState::Linked) return;
        const double nx = p.nx[q], ny = p.ny[q], tx = -ny, ty = nx;
        const double nnxx = nx * nx, nnyy = ny * ny, nnxy = nx * ny;
        const double ntxx = nx * tx, ntyy = ny * ty, ntxy = 0.5 * (nx * ty + ny * tx);
        const double s = sideJ ? p.sJ[q] : p.sI[q], tau = sideJ ? p.tauJ[q] : p.tauI[q];
        dxx += w * (s * nnxx + tau * ntxx);
        dyy += w * (s * nnyy + tau * ntyy);
        dxy += w * (s * nnxy + tau * ntxy);
    });
    a.dxx[k] = dxx;
    a.dyy[k] = dyy;
    a.dxy[k] = dxy;
    const double zz = -(dxx + dyy);
    a.vonMises[k] = std::sqrt(1.5 * (dxx * dxx + dyy * dyy + zz * zz + 2.0 * dxy * dxy));
}
} // namespace

void Simulation::homogeniseStress() {
    const std::size_t n = automata.size();
    if (latStart_.size() != n + 1) buildIncidence(); // not initialised: the pair lists do not exist yet
    forBlocks(n, [&](BlockSums&, std::size_t begin, std::size_t end) {
        for (std::size_t k = begin; k < end; ++k)
            homogeniseOne(pairs, automata, k, [&](auto&& f) { forEachPairOf(k, f); });
    });
}

// Steps 6-7 (PHYSICS.md 3.1 steps 1-5), per automaton: the homogenised deviator; and if
// sigma_int > sigma_Y, the return factor M = sigma_Y / sigma_int by which every side of its linked
// pairs is scaled in the force stage (the homogenisation is linear, so sigma_bar lands exactly on
// the yield surface; sigma_m is not scaled), Delta eps_p = (sigma_int - sigma_Y)/(3G + H).
void Simulation::stageAutomatonStress() {
    auto& a = automata;
    const auto& p = pairs;
    const bool plastic = config.plasticity;
    const std::size_t nb = forBlocks(a.size(), [&](BlockSums& s, std::size_t begin, std::size_t end) {
        if (quietSkip_ && skipAutomata_[begin / kBlock]) return; // quiet (updateQuietSkip)
        for (std::size_t k = begin; k < end; ++k) {
            homogeniseOne(p, a, k, [&](auto&& f) { forEachPairOf(k, f); });
            if (!plastic) continue;
            const MaterialModel& m = materials[a.material[k]];
            const double yield = a.xi[k] * m.yieldStress + m.hardeningModulus * a.epsP[k];
            const double sInt = a.vonMises[k];
            if (sInt > yield) {
                const double M = yield / sInt;
                a.returnFactor[k] = M;
                s.sum[0] += returnDissipation(k, M);
                a.epsP[k] += (sInt - yield) / (3.0 * m.shearModulus + m.hardeningModulus);
                a.vonMises[k] = yield;
                a.dxx[k] *= M;
                a.dyy[k] *= M;
                a.dxy[k] *= M;
            } else {
                a.returnFactor[k] = 1.0;
            }
        }
    });
    for (std::size_t b = 0; b < nb; ++b) plasticWork_ += blocks_[b].sum[0];
}

// What the radial return of automaton k (factor M) dissipates in this step, booked as the
// integrator sees it: the work its sides' stresses do over the step, at the stresses the forces
// use (the returned s_old at the start, M s_trial at the end: velocity Verlet's trapezoid), less
// the change of the energy stored in them (energy(): (s^2 + tau^2)/4G per side and the side's
// path share, which the return scales by M^2 with the rest of the deviator). Per side and
// channel this is S q0 (s_old + M s_trial)(1 - M) s_trial / 4G, the mean stress times the plastic
// strain increment; without a return it is zero. Booking the deviatoric energy above the yield
// surface instead, Omega0 (sigma_int^2 - sigma_Y^2)/6G, missed that the sides' energies do not add
// up to the homogenised deviator's (non-affine parts) and that the trial stores more than the
// returned forces do work (docs/physics-notes.md).
double Simulation::returnDissipation(std::size_t k, double M) const {
    const auto& a = automata;
    const auto& p = pairs;
    const double G = materials[a.material[k]].shearModulus;
    if (!(G > 0.0)) return 0.0;
    const double vol = config.manyBody ? kThird : 0.0;
    const double dEpsV = a.dEpsV[k];
    double side = 0.0, path = 0.0;
    forEachPairOf(k, [&](std::size_t q, bool sideJ) {
        if (!p.active[q] || p.state[q] != PairState::Linked) return;
        const double S = p.area[q], q0 = sideJ ? p.q0j[q] : p.q0i[q], arm = sideJ ? p.qj[q] : p.qi[q];
        const double sT = sideJ ? p.sJ[q] : p.sI[q], tT = sideJ ? p.tauJ[q] : p.tauI[q];
        const double ds = 2.0 * G * ((sideJ ? p.dEpsJ[q] : p.dEpsI[q]) - vol * dEpsV);
        const double dGam = sideJ ? p.dGamJ[q] : p.dGamI[q];
        const double sOld = sT - ds, tOld = tT - 2.0 * G * dGam;
        side += S * q0 * ((sOld + M * sT) * sT + (tOld + M * tT) * tT);
        // The path-integrated share (stagePairTrialStress): its work at the returned stresses,
        // less what the trial stored, less what the return removes of it, (1 - M^2) E.
        const double mean = 0.5 * (sOld + M * sT) - (sOld + 0.5 * ds);
        const double meanT = 0.5 * (tOld + M * tT) - (tOld + G * dGam);
        const double stored = sideJ ? p.pathJ[q] : p.pathI[q];
        path += S * (vol * q0 * mean * dEpsV + (arm - q0) * meanT * dGam) - (M * M - 1.0) * stored;
    });
    return side * (1.0 - M) / (4.0 * G) + path;
}

// Steps 7-9 per pair. The radial return scales the sides of linked pairs by their automaton's M.
// Fracture (PHYSICS.md 3.2): a linked pair switches to unlinked when (a) its central stress
// reaches sigma_t, (b) the mean plastic strain of its automata reaches eps_f, or (c) the
// Drucker-Prager equivalent stress reaches sigma_c; each threshold scaled by min(xi_i, xi_j). The
// switch zeroes s and tau at once; from then on the pair acts only in compression, as a contact.
// Forces (2.4, 3.3, 4.1): sigma_ij = (sigma_i(j) + sigma_j(i))/2 and tau likewise, the same on both
// automata (exact action-reaction); unlinked pairs push only (sigma <= 0) and their tau is capped
// at mu |sigma| (slip); a small dashpot on the slip rate damps rotational ringing. F on i =
// S (sigma n + tau t), on j the opposite; torques q_i S tau on i and q_j S tau on j.
void Simulation::stagePairForces2D() {
    auto& a = automata;
    auto& p = pairs;
    const std::size_t lattice = latticePairs_;
    if (brokeNow_.size() < lattice) brokeNow_.assign(lattice, 0);
    const std::size_t nb = forBlocks(p.size(), [&](BlockSums& s, std::size_t begin, std::size_t end) {
        if (quietSkip_ && end <= latticePairs_ && skipPairs_[begin / kBlock]) return; // quiet
        // Locals and restrict pointers, as in stagePairKinematics2D (the same operations). state
        // and active are read by hourglassSideEnergy too: plain pointers.
        const double mu = config.friction;
        const double zeta = config.viscosity.shear;
        const bool plastic = config.plasticity, fracture = config.fracture;
        const bool manyBody = config.manyBody;
        const double dt = dt_;
        const MaterialModel* const mat = materials.data();
        const double* __restrict impedance = impedance_.data();
        std::uint8_t* __restrict brokeNow = brokeNow_.data();
        const std::int32_t* __restrict pi = p.i.data();
        const std::int32_t* __restrict pj = p.j.data();
        PairState* const state = p.state.data();
        std::uint8_t* const active = p.active.data();
        const double* __restrict area = p.area.data();
        const double* __restrict r0 = p.r0.data();
        const double* __restrict pr = p.r.data();
        const double* __restrict q0i = p.q0i.data();
        const double* __restrict q0j = p.q0j.data();
        const double* __restrict pqi = p.qi.data();
        const double* __restrict pqj = p.qj.data();
        const double* __restrict pnx = p.nx.data();
        const double* __restrict pny = p.ny.data();
        const double* __restrict hgI = p.hgI.data();
        const double* __restrict hgJ = p.hgJ.data();
        const double* __restrict slipRate = p.slipRate.data();
        const double* __restrict dGamI = p.dGamI.data();
        const double* __restrict dGamJ = p.dGamJ.data();
        double* __restrict sI = p.sI.data();
        double* __restrict sJ = p.sJ.data();
        double* __restrict tauI = p.tauI.data();
        double* __restrict tauJ = p.tauJ.data();
        double* __restrict pathI = p.pathI.data();
        double* __restrict pathJ = p.pathJ.data();
        double* __restrict psigma = p.sigma.data();
        double* __restrict ptau = p.tau.data();
        double* __restrict pfx = p.fx.data();
        double* __restrict pfy = p.fy.data();
        double* __restrict torqueI = p.torqueI.data();
        double* __restrict torqueJ = p.torqueJ.data();
        const double* __restrict sigmaM = a.sigmaM.data();
        const double* __restrict returnFactor = a.returnFactor.data();
        const double* __restrict xi = a.xi.data();
        const double* __restrict epsP = a.epsP.data();
        const double* __restrict vonMises = a.vonMises.data();
        const double* __restrict tangentK = a.tangentK.data();
        const std::uint16_t* __restrict material = a.material.data();
        // sideStress(k, false) + sideStress(k, true), halved: sigma_m + s (s alone without the
        // many-body term) plus the hourglass part, per side.
        auto central = [&](std::size_t k, std::int32_t i, std::int32_t j) {
            return 0.5 * (((manyBody ? sigmaM[i] + sI[k] : sI[k]) + hgI[k]) +
                          ((manyBody ? sigmaM[j] + sJ[k] : sJ[k]) + hgJ[k]));
        };
        double dashPower = 0.0;
        for (std::size_t k = begin; k < end; ++k) {
            if (!active[k]) {
                psigma[k] = ptau[k] = 0.0;
                continue;
            }
            const std::int32_t i = pi[k], j = pj[k];
            const MaterialModel& mi = mat[material[i]];
            const MaterialModel& mj = mat[material[j]];
            bool sigmaKnown = false; // the fracture test's sigma is the force's where nothing broke
            double sigma = 0.0;
            if (state[k] == PairState::Linked) {
                if (plastic) {
                    const double Mi = returnFactor[i], Mj = returnFactor[j];
                    sI[k] *= Mi;
                    tauI[k] *= Mi;
                    sJ[k] *= Mj;
                    tauJ[k] *= Mj;
                    // The whole deviator scales by M, the path share of the side's energy too.
                    pathI[k] *= Mi * Mi;
                    pathJ[k] *= Mj * Mj;
                }
                if (fracture && k < lattice) {
                    const double weakest = std::min(xi[i], xi[j]);
                    sigma = central(k, i, j);
                    sigmaKnown = true;
                    const double st = std::min(mi.tensileStrength, mj.tensileStrength);
                    const double ef = std::min(mi.failureStrain, mj.failureStrain);
                    const double sc = std::min(mi.compressiveStrength, mj.compressiveStrength);
                    bool broken = st > 0.0 && sigma >= st * weakest;
                    broken = broken || (ef > 0.0 && 0.5 * (epsP[i] + epsP[j]) >= ef * weakest);
                    if (!broken && sc > 0.0) {
                        const double alpha = st > 0.0 ? sc / st : 1.0;
                        const double eq = 0.5 * (alpha + 1.0) * 0.5 * (vonMises[i] + vonMises[j]) +
                                          1.5 * (alpha - 1.0) * 0.5 * (sigmaM[i] + sigmaM[j]);
                        broken = eq >= sc * weakest;
                    }
                    if (broken) {
                        brokeNow[k] = 1;
                        ++s.count;
                        // Its stored energy is released: the sides' (with their path shares) and the
                        // hourglass terms' (which still act in this step's force, then vanish).
                        s.sum[1] += area[k] * (q0i[k] * sideEnergyDensity(sI[k], tauI[k], mi.shearModulus) +
                                               q0j[k] * sideEnergyDensity(sJ[k], tauJ[k], mj.shearModulus)) +
                                    pathI[k] + pathJ[k] + hourglassSideEnergy(k);
                        state[k] = PairState::Unlinked;
                        sI[k] = sJ[k] = tauI[k] = tauJ[k] = 0.0;
                        pathI[k] = pathJ[k] = 0.0;
                        sigmaKnown = false;
                        if (pr[k] >= r0[k]) { // open: no compression to carry
                            active[k] = 0;
                            psigma[k] = ptau[k] = 0.0;
                            continue;
                        }
                    }
                }
            }
            double tau = 0.5 * (tauI[k] + tauJ[k]);
            if (k >= lattice) {
                // A contact found by the search (PHYSICS.md 3.3 [CHOICE]): the stress of the two
                // materials in uniaxial strain at its own overlap, f(eps) + 4G eps/3 at
                // eps = h/r0, their mean. A function of h alone, so it gives back what it took up
                // (contactEnergy()); it starts from 0 when the contact closes, so the automata's
                // pressure cannot jump onto it (at 1.5 km/s that impulse drove the rod-plate
                // interface unstable); and its overlap is not in the automata's eps_v (a capped
                // force with the overlap in eps_v created energy: 2.3 % of E0 at 5000 m/s).
                const double eps = (pr[k] - r0[k]) / r0[k];
                sigma = 0.5 * (mi.contactStress(eps) + mj.contactStress(eps));
                sI[k] = sJ[k] = 0.0;
            } else if (!sigmaKnown) {
                sigma = central(k, i, j);
            }
            if (state[k] != PairState::Linked) {
                if (k < lattice) {
                    // A broken pair of the lattice keeps the central law (its overlap stays in
                    // eps_v), compression only, and never more than an elastic uniaxial strain of
                    // its own overlap would give, M' (h / r0) with M' = K'(eps_v) + 4G/3 [CHOICE]:
                    // a pair that broke open and closes again does not take the automata's
                    // pressure at once. The cap does less work than eps_v stores: it creates a
                    // little energy (0.26 % of E0 at 5000 m/s; docs/physics-notes.md).
                    const double stiff = 0.5 * (tangentK[i] + tangentK[j] +
                                                4.0 * (mi.shearModulus + mj.shearModulus) / 3.0);
                    const double h = pr[k] - r0[k];
                    const double capped = std::min(std::max(sigma, stiff * h / r0[k]), 0.0);
                    if (capped != sigma) {
                        // Keep the sides consistent with the force the pair carries, so that s
                        // does not grow without bound behind the cap (it would count as stored
                        // and plastic energy).
                        const double shift = capped - sigma;
                        sI[k] += shift;
                        sJ[k] += shift;
                        sigma = capped;
                    }
                }
                // The tangential force at the start of the step (the sides before this step's
                // trial), for the friction work below.
                const double tauOld = tau - (mi.shearModulus * dGamI[k] + mj.shearModulus * dGamJ[k]);
                const double cap = mu * -sigma;
                if (std::abs(tau) > cap) {
                    const double f = std::abs(tau) > 0.0 ? cap / std::abs(tau) : 0.0;
                    tauI[k] *= f;
                    tauJ[k] *= f;
                    tau *= f;
                }
                // Friction: the work of a contact's tangential force over the slip (velocity
                // Verlet's trapezoid). A contact stores nothing (energy()): what its tangential
                // spring takes up before it slides is given back only while it stays closed, and
                // is lost when it opens.
                s.sum[2] += area[k] * 0.5 * (tauOld + tau) * slipRate[k] * dt;
            }
            const double damp = zeta * 0.5 * (impedance[material[i]] + impedance[material[j]]) *
                                slipRate[k];
            dashPower += damp * slipRate[k] * area[k];
            tau += damp;
            psigma[k] = sigma;
            ptau[k] = tau;
            const double S = area[k];
            pfx[k] = S * (sigma * pnx[k] - tau * pny[k]);
            pfy[k] = S * (sigma * pny[k] + tau * pnx[k]);
            torqueI[k] = pqi[k] * S * tau;
            torqueJ[k] = pqj[k] * S * tau;
        }
        s.sum[0] = dashPower;
    });
    double dash = 0.0;
    for (std::size_t b = 0; b < nb; ++b) {
        const BlockSums& s = blocks_[b];
        dash += s.sum[0];
        frictionWork_ += s.sum[2];
        if (s.count == 0) continue;
        // The automaton side of the pairs that broke, in pair order.
        fractureWork_ += s.sum[1];
        const std::size_t end = std::min(lattice, (b + 1) * kBlock);
        for (std::size_t k = b * kBlock; k < end; ++k) {
            if (!brokeNow_[k]) continue;
            brokeNow_[k] = 0;
            ++brokenPairs_;
            ++a.broken[p.i[k]];
            ++a.broken[p.j[k]];
            for (const std::int32_t id : {p.i[k], p.j[k]}) {
                contactCandidate_[static_cast<std::size_t>(id)] = 1;
                for (std::int32_t e = nbrStart_[id]; e < nbrStart_[id + 1]; ++e)
                    contactCandidate_[static_cast<std::size_t>(nbrList_[e])] = 1;
            }
            if (!p.active[k]) { // broke open: its volume fades out (stageAutomatonVolume)
                a.volOffset[p.i[k]] += p.area[k] * (p.qi[k] - p.q0i[k]);
                a.volOffset[p.j[k]] += p.area[k] * (p.qj[k] - p.q0j[k]);
            }
        }
    }
    viscousPower_ += dash;
}

// Step 10: the forces of each automaton's pairs; V, omega += a dt/2; damped edges
// V_x <- (1 - kappa) V_x and absorbing edges (a viscous force -rho0 c S V) last; then the
// bookkeeping of the step and the non-finite check.
void Simulation::stageHalfKickBoundaries2D() {
    auto& a = automata;
    const auto& p = pairs;
    const double dt = dt_;
    const std::size_t n = a.size();
    // sum[0]: energy removed at the edges; count: non-finite automata.
    const std::size_t nb = forBlocks(n, [&](BlockSums& s, std::size_t begin, std::size_t end) {
        if (quietSkip_ && skipAutomata_[begin / kBlock]) return; // quiet (updateQuietSkip)
        // Locals and restrict pointers, as in stagePairKinematics2D (the same operations).
        const double h = 0.5 * dt_;
        const double kappa = config.edgeDamping;
        const double d0 = config.referenceSize;
        const double edgeArea = 0.5 * std::sqrt(3.0) * config.referenceSize; // row spacing x 1 m
        const Incidence inc = incidence();
        const std::uint8_t* __restrict active = p.active.data();
        const double* __restrict pfx = p.fx.data();
        const double* __restrict pfy = p.fy.data();
        const double* __restrict torqueI = p.torqueI.data();
        const double* __restrict torqueJ = p.torqueJ.data();
        const std::uint8_t* __restrict edge = a.edge.data();
        const double* __restrict invMassX = a.invMassX.data();
        const double* __restrict invMassY = a.invMassY.data();
        const double* __restrict invInertia = a.invInertia.data();
        const double* __restrict mass = a.mass.data();
        double* __restrict afx = a.fx.data();
        double* __restrict afy = a.fy.data();
        double* __restrict atorque = a.torque.data();
        double* __restrict vx = a.vx.data();
        double* __restrict vy = a.vy.data();
        double* __restrict omega = a.omega.data();
        for (std::size_t k = begin; k < end; ++k) {
            double fx = 0.0, fy = 0.0, torque = 0.0;
            inc.forEach(k, [&](std::size_t q, bool sideJ) {
                if (!active[q]) return;
                if (sideJ) {
                    fx -= pfx[q];
                    fy -= pfy[q];
                    torque += torqueJ[q];
                } else {
                    fx += pfx[q];
                    fy += pfy[q];
                    torque += torqueI[q];
                }
            });
            if (edge[k] & kEdgeAbsorbing) {
                const MaterialModel& m = materials[a.material[k]];
                const double cl = std::sqrt((m.response.K + 4.0 * m.shearModulus / 3.0) / m.density);
                const double ax = -m.density * cl * edgeArea * vx[k];
                const double ay = -m.density * m.shearSpeed() * edgeArea * vy[k];
                fx += ax;
                fy += ay;
                s.sum[0] -= (ax * vx[k] + ay * vy[k]) * dt;
            }
            afx[k] = fx;
            afy[k] = fy;
            atorque[k] = torque;
            vx[k] += h * fx * invMassX[k];
            vy[k] += h * fy * invMassY[k];
            omega[k] += h * torque * invInertia[k];
            if (edge[k] & kEdgeDamped) {
                const double v = vx[k];
                vx[k] = (1.0 - kappa) * v;
                s.sum[0] += 0.5 * mass[k] * (v * v - vx[k] * vx[k]);
            }
            // Non-finite, or faster than any valid scene can make an automaton (kMaxSpeed): a
            // blow-up caught here, before its energies overflow into the outputs.
            if (!(std::abs(vx[k]) <= kMaxSpeed && std::abs(vy[k]) <= kMaxSpeed &&
                  std::abs(omega[k]) * d0 <= kMaxSpeed))
                ++s.count;
        }
    });
    bool finite = true;
    for (std::size_t b = 0; b < nb; ++b) {
        dampingWork_ += blocks_[b].sum[0];
        finite &= blocks_[b].count == 0;
    }
    if (quietTracking_) {
        noteDisturbed(quietFirstStep_);
        quietFirstStep_ = false;
    }
    viscousWork_ += viscousPower_ * dt_;
    const double power = drivenPower();
    boundaryWork_ += 0.5 * (power + lastDrivenPower_) * dt_;
    lastDrivenPower_ = power;
    if (!finite) {
        std::int64_t fastest = -1;
        double top = -1.0;
        for (std::size_t k = 0; k < n; ++k) {
            if (!std::isfinite(a.vx[k]) || !std::isfinite(a.vy[k]) || !std::isfinite(a.omega[k])) {
                stop(Instability::Kind::NonFinite, static_cast<std::int64_t>(k), "velocity",
                     std::isfinite(a.vx[k]) ? a.vy[k] : a.vx[k], time_ + dt_);
                return;
            }
            const double v = std::max({std::abs(a.vx[k]), std::abs(a.vy[k]),
                                       std::abs(a.omega[k]) * config.referenceSize});
            if (v > top) {
                top = v;
                fastest = static_cast<std::int64_t>(k);
            }
        }
        stop(Instability::Kind::EnergyBlowUp, fastest, "speed (m/s), over 1e6", top, time_ + dt_);
    }
}

// State at t = 0 from the positions: geometry of every pair, eps_v and sigma_m, the forces, the
// lattice-neighbour table the contact search uses, the incidence lists, and the scratch of the
// step sized once.
void Simulation::buildIncidence() {
    auto& a = automata;
    const auto& p = pairs;
    const std::size_t n = a.size();
    nbrStart_.assign(n + 1, 0);
    for (std::size_t k = 0; k < latticePairs_; ++k) {
        ++nbrStart_[static_cast<std::size_t>(p.i[k]) + 1];
        ++nbrStart_[static_cast<std::size_t>(p.j[k]) + 1];
    }
    for (std::size_t k = 0; k < n; ++k) nbrStart_[k + 1] += nbrStart_[k];
    nbrList_.assign(static_cast<std::size_t>(nbrStart_[n]), 0);
    latStart_ = nbrStart_;
    latList_.assign(nbrList_.size(), 0);
    latWeight_.assign(nbrList_.size(), 0.0); // each entry's S q0 / Omega0 (homogeniseOne)
    std::vector<std::int32_t> fill(nbrStart_.begin(), nbrStart_.end() - 1);
    for (std::size_t k = 0; k < latticePairs_; ++k) {
        const auto i = static_cast<std::size_t>(p.i[k]), j = static_cast<std::size_t>(p.j[k]);
        nbrList_[static_cast<std::size_t>(fill[i])] = p.j[k];
        nbrList_[static_cast<std::size_t>(fill[j])] = p.i[k];
        latWeight_[static_cast<std::size_t>(fill[i])] = p.area[k] * p.q0i[k] / a.volume0[i];
        latWeight_[static_cast<std::size_t>(fill[j])] = p.area[k] * p.q0j[k] / a.volume0[j];
        latList_[static_cast<std::size_t>(fill[i]++)] = static_cast<std::int32_t>(2 * k);
        latList_[static_cast<std::size_t>(fill[j]++)] = static_cast<std::int32_t>(2 * k + 1);
    }
    cellNext_.assign(n, -1);
    buildContactIncidence();
}

void Simulation::takeLatticeReference() {
    auto& a = automata;
    auto& p = pairs;
    // Centres inside the period first, as the drift keeps them (a periodic builder may put a centre
    // on x = period, which the first drift moves to 0, changing its pairs' lengths by round-off).
    const double w = config.periodicWidth;
    for (std::size_t k = 0; k < a.size() && w > 0.0; ++k) a.x[k] = a.x0[k] = intoPeriod(a.x[k], w);
    for (std::size_t k = 0; k < latticePairs_; ++k) {
        const double dx = wrap(a.x[p.j[k]] - a.x[p.i[k]], config.periodicWidth);
        const double dy = a.y[p.j[k]] - a.y[p.i[k]];
        p.r0[k] = std::sqrt(dx * dx + dy * dy);
        p.q0i[k] = p.q0j[k] = 0.5 * p.r0[k];
    }
}

// Quiet automata (Config::skipQuiet; docs/performance.md). A step moves an automaton only if it, a
// neighbour or a neighbour's neighbour is off the reference state (the volume gather, then the pair
// stresses read them), so a block of automata whose blocks within two block hops are all still
// exactly as built would be computed to exactly the same values: it is left out. Exactly as built
// (atReference) means at rest at its reference centre with zero force, eps_v and sigma_m, and every
// pair of it linked, unstrained and unstressed; with r0 = d the round-off strains of the lattice
// disturb every block in the first step, so this only ever skips with the exact reference
// (takeLatticeReference). Disturbed is monotone; contacts disturb both their automata's blocks.
void Simulation::setUpQuietSkip() {
    const auto& p = pairs;
    const std::size_t n = automata.size();
    const std::size_t nb = (n + kBlock - 1) / kBlock;
    const std::size_t np = (latticePairs_ + kBlock - 1) / kBlock;
    disturbed_.assign(nb, 0);
    skipAutomata_.assign(nb, 0);
    nearDisturbed_.assign(nb, 0);
    skipPairs_.assign(np, 0);
    pairBlockLo_.assign(np, std::numeric_limits<std::int32_t>::max());
    pairBlockHi_.assign(np, -1);
    std::vector<std::vector<std::int32_t>> adjacent(nb);
    for (std::size_t k = 0; k < latticePairs_; ++k) {
        const auto bi = static_cast<std::int32_t>(static_cast<std::size_t>(p.i[k]) / kBlock);
        const auto bj = static_cast<std::int32_t>(static_cast<std::size_t>(p.j[k]) / kBlock);
        const std::size_t c = k / kBlock;
        pairBlockLo_[c] = std::min({pairBlockLo_[c], bi, bj});
        pairBlockHi_[c] = std::max({pairBlockHi_[c], bi, bj});
        if (bi == bj) continue;
        adjacent[static_cast<std::size_t>(bi)].push_back(bj);
        adjacent[static_cast<std::size_t>(bj)].push_back(bi);
    }
    blockNbrStart_.assign(nb + 1, 0);
    blockNbrList_.clear();
    for (std::size_t b = 0; b < nb; ++b) {
        auto& v = adjacent[b];
        std::sort(v.begin(), v.end());
        v.erase(std::unique(v.begin(), v.end()), v.end());
        blockNbrList_.insert(blockNbrList_.end(), v.begin(), v.end());
        blockNbrStart_[b + 1] = static_cast<std::int32_t>(blockNbrList_.size());
    }
    undisturbedBlocks_ = nb;
    quietTracking_ = config.skipQuiet && nb > 0;
    quietSkip_ = false;
    quietFirstStep_ = true;
}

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
    if (contactsBuilt_ && !(a.x[id] == xAtBuild_[id] && a.y[id] == yAtBuild_[id])) return false;
    bool rest = true;
    forEachPairOf(id, [&](std::size_t k, bool) {
        rest = rest && k < latticePairs_ && p.state[k] == PairState::Linked && p.r[k] == p.r0[k] &&
               p.qi[k] == p.q0i[k] && p.qj[k] == p.q0j[k] && p.sI[k] == 0.0 && p.sJ[k] == 0.0 &&
               p.tauI[k] == 0.0 && p.tauJ[k] == 0.0 && p.hgI[k] == 0.0 && p.hgJ[k] == 0.0 &&
               p.sigma[k] == 0.0 && p.tau[k] == 0.0 && p.dEpsI[k] == 0.0 && p.dEpsJ[k] == 0.0 &&
               p.dGamI[k] == 0.0 && p.dGamJ[k] == 0.0;
    });
    return rest;
}

bool Simulation::disturb(std::size_t block) {
    if (disturbed_[block]) return false;
    disturbed_[block] = 1;
    --undisturbedBlocks_;
    return true;
}

void Simulation::noteDisturbed(bool all) {
    const std::size_t n = automata.size();
    bool changed = false;
    for (std::size_t b = 0; b < disturbed_.size(); ++b) {
        // A block left out of this step is still as built: nothing to check.
        if (disturbed_[b] || (!all && quietSkip_ && skipAutomata_[b])) continue;
        for (std::size_t k = b * kBlock; k < std::min(n, (b + 1) * kBlock); ++k) {
            if (atReference(k)) continue;
            changed |= disturb(b);
            break;
        }
    }
    if (changed || all) updateQuietSkip();
}

void Simulation::disturbBlocksOfContacts() {
    const auto& p = pairs;
    bool changed = false;
    for (std::size_t k = latticePairs_; k < p.size(); ++k) {
        for (const std::int32_t id : {p.i[k], p.j[k]})
            changed |= disturb(static_cast<std::size_t>(id) / kBlock);
    }
    // In the first step every block is computed (its end checks them all): the skip must not
    // start in the middle of it, on blocks that have already drifted.
    if (changed && !quietFirstStep_) updateQuietSkip();
}

std::size_t Simulation::automataLeftOut() const {
    if (!quietSkip_) return 0;
    const std::size_t n = automata.size();
    std::size_t count = 0;
    for (std::size_t b = 0; b < skipAutomata_.size(); ++b)
        if (skipAutomata_[b]) count += std::min(n, (b + 1) * kBlock) - b * kBlock;
    return count;
}

void Simulation::updateQuietSkip() {
    const std::size_t nb = disturbed_.size();
    quietSkip_ = false;
    if (undisturbedBlocks_ == 0) { // everything is disturbed for good: stop tracking
        quietTracking_ = false;
        std::fill(skipAutomata_.begin(), skipAutomata_.end(), std::uint8_t{0});
        std::fill(skipPairs_.begin(), skipPairs_.end(), std::uint8_t{0});
        return;
    }
    // Two hops over the block graph: near (disturbed within one hop), then skip (no near block
    // within one hop).
    for (std::size_t b = 0; b < nb; ++b) {
        bool near = disturbed_[b] != 0;
        for (std::int32_t e = blockNbrStart_[b]; e < blockNbrStart_[b + 1] && !near; ++e)
            near = disturbed_[static_cast<std::size_t>(blockNbrList_[e])] != 0;
        nearDisturbed_[b] = near;
    }
    for (std::size_t b = 0; b < nb; ++b) {
        bool near = nearDisturbed_[b] != 0;
        for (std::int32_t e = blockNbrStart_[b]; e < blockNbrStart_[b + 1] && !near; ++e)
            near = nearDisturbed_[static_cast<std::size_t>(blockNbrList_[e])] != 0;
        skipAutomata_[b] = !near;
        quietSkip_ = quietSkip_ || !near;
    }
    for (std::size_t c = 0; c < skipPairs_.size(); ++c) {
        bool skip = pairBlockLo_[c] <= pairBlockHi_[c];
        for (std::int32_t b = pairBlockLo_[c]; b <= pairBlockHi_[c] && skip; ++b)
            skip = skipAutomata_[static_cast<std::size_t>(b)] != 0;
        skipPairs_[c] = skip;
    }
}

void Simulation::initialise2D() {
    auto& a = automata;
    auto& p = pairs;
    const std::size_t n = a.size();
    buildIncidence();
    setUpQuietSkip();
    impedance_.resize(materials.size()); // rho0 c_s per material, for the slip dashpot
    for (std::size_t m = 0; m < materials.size(); ++m)
        impedance_[m] = materials[m].density * materials[m].shearSpeed();
    shear_.resize(n);
    for (std::size_t k = 0; k < n; ++k) shear_[k] = materials[a.material[k]].shearModulus;
    // Counted afresh, so that initialise() may be called again after the state was changed
    // through the API (a velocity field, a time-step factor).
    std::fill(a.linked0.begin(), a.linked0.end(), std::uint8_t{0});
    for (std::size_t k = 0; k < latticePairs_; ++k) {
        if (p.state[k] == PairState::Linked) {
            ++a.linked0[p.i[k]];
            ++a.linked0[p.j[k]];
        }
    }
    // Scratch of the step, sized once (a contact list longer than this grows it).
    const std::size_t contactReserve = std::max<std::size_t>(1024, 2 * n);
    for (auto* v : p.doubleArrays()) v->reserve(latticePairs_ + contactReserve);
    p.i.reserve(latticePairs_ + contactReserve);
    p.j.reserve(latticePairs_ + contactReserve);
    p.state.reserve(latticePairs_ + contactReserve);
    p.active.reserve(latticePairs_ + contactReserve);
    for (auto& v : oldContact_) v.reserve(contactReserve);
    oldActive_.reserve(contactReserve);
    freshI_.reserve(contactReserve);
    freshJ_.reserve(contactReserve);
    carried_.reserve(contactReserve);
    conList_.reserve(2 * contactReserve);
    conWeight_.reserve(2 * contactReserve);
    candidates_.reserve(n);
    found_.reserve(contactReserve);
    foundPart_.resize(static_cast<std::size_t>(std::max(1, omp_get_max_threads())));
    for (auto& part : foundPart_) part.reserve(contactReserve);
    // Contact candidates: a free side (a body's surface) or a lattice neighbour with one; pairs
    // that break add their automata and neighbours (stagePairForces2D).
    contactCandidate_.assign(n, 0);
    for (std::size_t k = 0; k < n; ++k) {
        if (a.linked0[k] >= 6) continue;
        contactCandidate_[k] = 1;
        for (std::int32_t e = nbrStart_[k]; e < nbrStart_[k + 1]; ++e) contactCandidate_[nbrList_[e]] = 1;
    }
    xAtBuild_.assign(n, 0.0);
    yAtBuild_.assign(n, 0.0);
    cellOfAutomaton_.assign(n, 0);
    candidateNow_.assign(n, 0);
    brokeNow_.assign(latticePairs_, 0);
    blocks_.resize((latticePairs_ + contactReserve) / kBlock + 2);
    for (std::size_t k = 0; k < p.size(); ++k) {
        const double dx = wrap(a.x[p.j[k]] - a.x[p.i[k]], config.periodicWidth);
        const double dy = a.y[p.j[k]] - a.y[p.i[k]];
        p.r[k] = std::sqrt(dx * dx + dy * dy);
        p.nx[k] = dx / p.r[k];
        p.ny[k] = dy / p.r[k];
        const double f = p.r[k] / p.r0[k];
        p.qi[k] = p.q0i[k] * f;
        p.qj[k] = p.q0j[k] * f;
        p.active[k] = p.state[k] == PairState::Linked || f < 1.0;
    }
    sumPairVolumes();
    for (std::size_t k = 0; k < n; ++k) {
        a.epsV[k] = a.volSum[k] / a.volume0[k];
        a.dEpsV[k] = 0.0;
        a.sigmaM[k] = materials[a.material[k]].response.stress(a.epsV[k]);
        a.tangentK[k] = materials[a.material[k]].response.tangent(a.epsV[k]);
    }
    // The forces at t = 0: no return (M = 1), no fracture yet.
    const bool plastic = config.plasticity, fracture = config.fracture;
    config.plasticity = config.fracture = false;
    stagePairForces2D();
    config.plasticity = plastic;
    config.fracture = fracture;
    for (std::size_t k = 0; k < n; ++k) {
        double fx = 0.0, fy = 0.0, torque = 0.0;
        forEachPairOf(k, [&](std::size_t q, bool sideJ) {
            if (!p.active[q]) return;
            fx += sideJ ? -p.fx[q] : p.fx[q];
            fy += sideJ ? -p.fy[q] : p.fy[q];
            torque += sideJ ? p.torqueJ[q] : p.torqueI[q];
        });
        a.fx[k] = fx;
        a.fy[k] = fy;
        a.torque[k] = torque;
    }
    viscousPower_ = 0.0;
}

// PHYSICS.md 5, 2D: dt_stable = min(d0/(2 sqrt2 c_s), 0.9 d0/c_L') with c_L' from the largest K'
// over the automata, lowered by sqrt(1+z^2) - z for the viscosity.
void Simulation::updateTimeStep2D() {
    const auto& a = automata;
    double maxTangent = 0.0; // max (K' + 4G/3)/rho
    stiffestAtUpdate_ = 0.0;  // max K'/rho over compressed automata
    for (std::size_t k = 0; k < a.size(); ++k) {
        const MaterialModel& m = materials[a.material[k]];
        maxTangent = std::max(maxTangent, (a.tangentK[k] + 4.0 * m.shearModulus / 3.0) / m.density);
        if (a.epsV[k] < 0.0) stiffestAtUpdate_ = std::max(stiffestAtUpdate_, a.tangentK[k] / m.density);
    }
    double rotLimit = 1e300, maxC0 = 0.0;
    for (const auto& m : materials) {
        rotLimit = std::min(rotLimit, config.referenceSize / (2.0 * std::sqrt(2.0) * m.shearSpeed()));
        maxC0 = std::max(maxC0, m.c0);
    }
    const double cl = std::sqrt(maxTangent);
    const double d0 = config.referenceSize;
    const double zeta = (config.viscosity.linear * maxC0 + config.viscosity.quadratic *
                                                                config.viscosity.quadratic * d0 *
                                                                maxCompressionRate_) / cl;
    dtStable_ = std::min(rotLimit, 0.9 * d0 / cl) * (std::sqrt(1.0 + zeta * zeta) - zeta);
    const double target = config.timeStepFactor * dtStable_;
    dt_ = (dt_ > 0.0) ? std::min(target, 1.05 * dt_) : target;
}

} // namespace mca
