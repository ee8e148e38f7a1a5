// Step 3 of the 2D step (docs/formulation.md 3.3): contacts between automata that are not lattice
// neighbours, from a uniform cell grid with cell size d (1 + skin). Candidates within that range
// are kept as unlinked pairs, so contact history (s, tau) persists while they stay near; the list
// is rebuilt when an automaton moved more than skin/2 since the last build.
//
// Only automata with a free side (fewer than six linked pairs: a body's surface, or a broken pair)
// take part [CHOICE, measured]: an automaton with all six neighbours linked has every other
// automaton at sqrt3 d or more, beyond the search range, unless its own lattice is crushed by a
// third, which breaks pairs first (an automaton crushed or deformed that far without a broken pair
// takes part all the same: kCrushedStrain, kCrushedPlastic). The grid geometry and the
// order of the list are those of the search over all automata (config.fullContactSearch; a test
// checks that both give the same bits).
#include "step/Work.hpp"

#include <omp.h>

namespace mca {

namespace {

using Found = step::ContactSearchState::Found;

// An automaton this crushed or this deformed takes part in the search even with all its pairs
// linked: its lattice no longer keeps the others out of range.
constexpr double kCrushedStrain = -0.1; // eps_v
constexpr double kCrushedPlastic = 0.1; // eps_p
// A grid of more cells than this many per automaton (plus a fixed allowance) means something
// flew off: an instability the other checks have not caught yet.
constexpr double kMaxCellsPerAutomaton = 64.0;
constexpr double kMaxCellsAllowance = 1e6;
constexpr std::size_t kParallelSearchMin = 1024; // fewer candidates: one thread

struct Grid {
    double xmin, ymin, cut;
    std::int64_t nx, ny;
    std::pair<std::int64_t, std::int64_t> cellOf(double x, double y) const {
        const auto cx = std::min<std::int64_t>(nx - 1, static_cast<std::int64_t>((x - xmin) / cut));
        const auto cy = std::min<std::int64_t>(ny - 1, static_cast<std::int64_t>((y - ymin) / cut));
        return {cx, cy};
    }
};

bool isLatticeNeighbour(const step::IncidenceLists& l, std::int32_t i, std::int32_t j) {
    for (std::int32_t e = l.nbrStart[i]; e < l.nbrStart[i + 1]; ++e)
        if (l.nbrList[e] == j) return true;
    return false;
}

// Each contact (i < j) once: from i, or from j where i is no candidate. Its place in the list is
// that of the search over all automata: by i, then by the neighbour cell of j (row by row), then
// by j. Candidates c0..c1, into out.
void searchFrom(const Automata& a, const step::ContactSearchState& cs,
                const step::IncidenceLists& l, const Grid& g, std::size_t c0, std::size_t c1,
                std::vector<Found>& out) {
    const double cut2 = g.cut * g.cut;
    for (std::size_t c = c0; c < c1; ++c) {
        const std::int32_t k32 = cs.candidates[c];
        const auto k = static_cast<std::size_t>(k32);
        const auto [cx, cy] = g.cellOf(a.x[k], a.y[k]);
        for (std::int64_t oy = -1; oy <= 1; ++oy) {
            for (std::int64_t ox = -1; ox <= 1; ++ox) {
                const std::int64_t ux = cx + ox, uy = cy + oy;
                if (ux < 0 || uy < 0 || ux >= g.nx || uy >= g.ny) continue;
                for (std::int32_t m = cs.cellHead[static_cast<std::size_t>(uy * g.nx + ux)]; m >= 0;
                     m = cs.cellNext[static_cast<std::size_t>(m)]) {
                    const bool fromI = m > k32;
                    if (m == k32 || (!fromI && cs.candidateNow[static_cast<std::size_t>(m)]))
                        continue;
                    const double dx = a.x[m] - a.x[k], dy = a.y[m] - a.y[k];
                    if (dx * dx + dy * dy > cut2) continue;
                    if (isLatticeNeighbour(l, k32, m)) continue;
                    // Cell offset of j seen from i: 0..8, row by row.
                    const auto offset = static_cast<std::uint32_t>(fromI ? (oy + 1) * 3 + (ox + 1)
                                                                         : (1 - oy) * 3 + (1 - ox));
                    out.push_back({fromI ? k32 : m, fromI ? m : k32, offset});
                }
            }
        }
    }
}

// Sort by (i, offset, j): most come in order already (insertion sort, no allocation).
void sortFound(std::vector<Found>& found) {
    auto before = [](const Found& u, const Found& v) {
        return u.i != v.i ? u.i < v.i : u.offset != v.offset ? u.offset < v.offset : u.j < v.j;
    };
    for (std::size_t c = 1; c < found.size(); ++c) {
        const Found f = found[c];
        std::size_t e = c;
        for (; e > 0 && before(f, found[e - 1]); --e) found[e] = found[e - 1];
        found[e] = f;
    }
}

} // namespace

void Simulation::stageContactSearch() {
    auto& a = automata;
    step::ContactSearchState& cs = work_->contacts;
    const std::size_t n = a.size();
    const double skin = config.contactSkin * config.referenceSize;
    const double cut = config.referenceSize + skin;
    if (cs.built && cs.maxMove2 < 0.25 * skin * skin) return;
    if (n == 0) return; // nothing to search (no builder makes an empty scene)
    cs.built = true;
    cs.maxMove2 = 0.0;
    // The positions at this build and the box of the centres, in parallel (min and max do not
    // depend on the order; the lists below are built serially, so the bits are those of one
    // thread).
    const std::size_t nb = step::forBlocks(
        work_->bounds, n, [&](step::BoundsSums& s, std::size_t begin, std::size_t end) {
            for (std::size_t k = begin; k < end; ++k) {
                const double x = a.x[k], y = a.y[k];
                cs.xAtBuild[k] = x;
                cs.yAtBuild[k] = y;
                if (!(std::isfinite(x) && std::isfinite(y))) {
                    ++s.nonFinite;
                    continue;
                }
                s.xmin = std::min(s.xmin, x);
                s.xmax = std::max(s.xmax, x);
                s.ymin = std::min(s.ymin, y);
                s.ymax = std::max(s.ymax, y);
            }
        });
    step::BoundsSums box;
    for (std::size_t b = 0; b < nb; ++b) {
        const step::BoundsSums& s = work_->bounds[b];
        box.nonFinite += s.nonFinite;
        box.xmin = std::min(box.xmin, s.xmin);
        box.xmax = std::max(box.xmax, s.xmax);
        box.ymin = std::min(box.ymin, s.ymin);
        box.ymax = std::max(box.ymax, s.ymax);
    }
    if (box.nonFinite > 0) {
        contactGridUnusable(0.0); // stops, naming the first non-finite centre
        return;
    }
    if (contactGridUnusable(((box.xmax - box.xmin) / cut + 1.0) *
                            ((box.ymax - box.ymin) / cut + 1.0)))
        return;
    const Grid g{box.xmin, box.ymin, cut,
                 static_cast<std::int64_t>((box.xmax - box.xmin) / cut) + 1,
                 static_cast<std::int64_t>((box.ymax - box.ymin) / cut) + 1};
    const auto cells = static_cast<std::size_t>(g.nx * g.ny);
    if (cs.cellHead.size() < cells) cs.cellHead.assign(cells + cells / 4, -1); // grows only
    // Every automaton in the grid (lists in increasing automaton order), the search from the
    // candidates only. Each automaton's cell and whether it is a candidate are kept for the
    // search and the clean-up (scratch sized at initialise): found in parallel, linked serially.
    const bool all = config.fullContactSearch;
    step::forBlocks(work_->none, n, [&](step::NoSums&, std::size_t begin, std::size_t end) {
        for (std::size_t k = begin; k < end; ++k) {
            const auto [cx, cy] = g.cellOf(a.x[k], a.y[k]);
            cs.cellOfAutomaton[k] = static_cast<std::size_t>(cy * g.nx + cx);
            cs.candidateNow[k] =
                all || cs.candidate[k] || a.epsV[k] < kCrushedStrain || a.epsP[k] > kCrushedPlastic;
        }
    });
    for (std::size_t k = n; k-- > 0;) {
        const std::size_t cell = cs.cellOfAutomaton[k];
        cs.cellNext[k] = cs.cellHead[cell];
        cs.cellHead[cell] = static_cast<std::int32_t>(k);
    }
    cs.candidates.clear();
    for (std::size_t k = 0; k < n; ++k)
        if (cs.candidateNow[k]) cs.candidates.push_back(static_cast<std::int32_t>(k));
    // In parallel over contiguous runs of the candidates, one buffer per run, joined in order:
    // the list is the serial one for any number of threads.
    const std::size_t nc = cs.candidates.size();
    const auto parts = static_cast<std::size_t>(std::max(1, omp_get_max_threads()));
    if (cs.foundPart.size() < parts)
        cs.foundPart.resize(parts); // the first search with more threads
#pragma omp parallel for schedule(static, 1) if (nc >= kParallelSearchMin)
    for (std::int64_t t = 0; t < static_cast<std::int64_t>(parts); ++t) {
        auto& out = cs.foundPart[static_cast<std::size_t>(t)];
        out.clear();
        const auto part = static_cast<std::size_t>(t);
        searchFrom(a, cs, work_->incidence, g, nc * part / parts, nc * (part + 1) / parts, out);
    }
    cs.found.clear();
    for (std::size_t t = 0; t < parts; ++t)
        cs.found.insert(cs.found.end(), cs.foundPart[t].begin(), cs.foundPart[t].end());
    for (std::size_t k = 0; k < n; ++k)
        cs.cellHead[cs.cellOfAutomaton[k]] = -1; // empty for the next
    sortFound(cs.found);
    rebuildContacts();
    buildContactIncidence();
    if (work_->quiet.tracking) disturbBlocksOfContacts();
}

// A position that is not finite (NaN forces at t = 0, say) makes no grid, and a grid far larger
// than the automata need means something flew off: stop rather than build it, naming the automaton
// (the first non-finite one, or the one farthest from its reference centre).
bool Simulation::contactGridUnusable(double spanCells) {
    const auto& a = automata;
    const std::size_t n = a.size();
    for (std::size_t k = 0; k < n; ++k) {
        if (std::isfinite(a.x[k]) && std::isfinite(a.y[k])) continue;
        stop(Instability::Kind::NonFinite, static_cast<std::int64_t>(k), "position (m)",
             std::isfinite(a.x[k]) ? a.y[k] : a.x[k], time_ + dt_);
        return true;
    }
    if (spanCells <= kMaxCellsPerAutomaton * static_cast<double>(n) + kMaxCellsAllowance)
        return false;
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
    return true;
}

// Replaces the contact part of the pair list by the contacts found, keeping the history of those
// that were already there. The old contacts are sorted by i: a cursor finds the block of each i's
// old contacts.
void Simulation::rebuildContacts() {
    step::ContactSearchState& cs = work_->contacts;
    Pairs& p = pairs;
    const std::size_t base = latticePairs_;
    const std::size_t oldEnd = p.size();
    std::size_t cursor = base;
    cs.freshI.clear();
    cs.freshJ.clear();
    cs.carried.clear();
    for (const Found& f : cs.found) {
        while (cursor < oldEnd && p.i[cursor] < f.i) ++cursor;
        std::int64_t from = -1;
        for (std::size_t o = cursor; o < oldEnd && p.i[o] == f.i; ++o)
            if (p.j[o] == f.j) from = static_cast<std::int64_t>(o);
        cs.carried.push_back(from);
        cs.freshI.push_back(f.i);
        cs.freshJ.push_back(f.j);
    }
    // What a contact carries over a rebuild (the applied tau for the friction work's trapezoid).
    std::vector<double>* kept[step::kCarriedArrays] = {&p.r,    &p.qi,   &p.qj, &p.sI, &p.sJ,
                                                       &p.tauI, &p.tauJ, &p.nx, &p.ny, &p.tau};
    for (int f = 0; f < step::kCarriedArrays; ++f)
        cs.oldContact[f].assign(kept[f]->begin() + static_cast<std::ptrdiff_t>(base),
                                kept[f]->end());
    cs.oldActive.assign(p.active.begin() + static_cast<std::ptrdiff_t>(base), p.active.end());
    const std::size_t total = base + cs.freshI.size();
    for (auto* v : p.doubleArrays()) v->resize(total, 0.0);
    p.i.resize(total);
    p.j.resize(total);
    p.state.resize(total, PairState::Unlinked);
    p.active.resize(total, 0);
    const double d = config.referenceSize;
    const double area = d / std::sqrt(3.0);
    // Each contact's slot on its own (in parallel: a slot reads only its old contact's copy).
    auto fill = [&](std::size_t c) {
        const std::size_t k = base + c;
        const std::int32_t i = cs.freshI[c], j = cs.freshJ[c];
        p.i[k] = i;
        p.j[k] = j;
        p.state[k] = PairState::Unlinked;
        p.r0[k] = d;
        p.area[k] = area;
        p.q0i[k] = p.q0j[k] = 0.5 * d;
        p.sigma[k] = p.tau[k] = p.slipRate[k] = 0.0;
        p.dEpsI[k] = p.dEpsJ[k] = p.dGamI[k] = p.dGamJ[k] = 0.0;
        p.hgI[k] = p.hgJ[k] = 0.0;
        if (cs.carried[c] >= 0) {
            const auto o = static_cast<std::size_t>(cs.carried[c]) - base;
            for (int f = 0; f < step::kCarriedArrays; ++f) (*kept[f])[k] = cs.oldContact[f][o];
            p.active[k] = cs.oldActive[o];
        } else { // a new contact, from the current geometry
            const double dx = step::wrap(automata.x[j] - automata.x[i], config.periodicWidth);
            const double dy = automata.y[j] - automata.y[i];
            const double r = std::sqrt(dx * dx + dy * dy);
            p.r[k] = r;
            p.qi[k] = p.qj[k] = 0.5 * r;
            p.sI[k] = p.sJ[k] = p.tauI[k] = p.tauJ[k] = 0.0;
            p.active[k] = 0;
            const double inv = 1.0 / r; // as the kinematics computes the axis
            p.nx[k] = dx * inv;
            p.ny[k] = dy * inv;
        }
    };
    step::forBlocks(work_->none, cs.freshI.size(),
                    [&](step::NoSums&, std::size_t c0, std::size_t c1) {
                        for (std::size_t c = c0; c < c1; ++c) fill(c);
                    });
}

} // namespace mca
