// Simulation2D: the stages of the 2D MCA step (PHYSICS.md 2-5) on the hexagonal lattice.
//
// Per step, in order: half-kick and drift (with rotation); contact search (cell list with a skin);
// pair kinematics (Delta h from positions, Delta l from the slip at the contact point, the split of
// both between the two sides so that their specific forces stay equal, 2.2); automaton volume
// (eps_v in total form, the mean stress f_EOS + q, 2.3 and 4.1); trial pair stresses; radial return
// on the homogenised stress (3.1); fracture (3.2); forces and torques with exact action-reaction,
// the contact law and Coulomb friction for unlinked pairs (2.4, 3.3); half-kick and boundaries.
// Every stage is a pass over contiguous arrays in a fixed order; none allocates except the contact
// search when the number of contacts grows past what was reserved.
#include "mca/Simulation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <unordered_map>

namespace mca {

namespace {
constexpr double kThird = 1.0 / 3.0;

inline double wrap(double dx, double period) {
    return period > 0.0 ? dx - period * std::nearbyint(dx / period) : dx;
}
} // namespace

// Steps 1-2: V, omega += a dt/2; R, theta += V dt.
void Simulation::stageHalfKickDrift2D() {
    auto& a = automata;
    const double h = 0.5 * dt_;
    const std::size_t n = a.size();
    for (std::size_t k = 0; k < n; ++k) {
        a.vx[k] += h * a.fx[k] * a.invMassX[k];
        a.vy[k] += h * a.fy[k] * a.invMassY[k];
        a.omega[k] += h * a.torque[k] * a.invInertia[k];
        a.x[k] += dt_ * a.vx[k];
        a.y[k] += dt_ * a.vy[k];
        a.theta[k] += dt_ * a.omega[k];
    }
    if (config.periodicWidth > 0.0) {
        // Keep centres inside the period so that positions stay small; pairs use minimum images.
        const double w = config.periodicWidth;
        for (std::size_t k = 0; k < n; ++k) {
            if (a.x[k] < 0.0) a.x[k] += w;
            else if (a.x[k] >= w) a.x[k] -= w;
        }
    }
}

// Step 3: contacts between automata that are not lattice neighbours, from a uniform cell grid with
// cell size d (1 + skin). Candidates within that range are kept as unlinked pairs, so contact
// history (s, tau) persists while they stay near; the grid is rebuilt when an automaton moved more
// than skin/2 since the last build.
void Simulation::stageContactSearch() {
    auto& a = automata;
    const std::size_t n = a.size();
    const double d = config.referenceSize;
    const double skin = config.contactSkin * d;
    const double cut = d + skin;
    if (contactsBuilt_) {
        double maxMove2 = 0.0;
        for (std::size_t k = 0; k < n; ++k) {
            const double dx = a.x[k] - xAtBuild_[k], dy = a.y[k] - yAtBuild_[k];
            maxMove2 = std::max(maxMove2, dx * dx + dy * dy);
        }
        if (maxMove2 < 0.25 * skin * skin) return;
    }
    contactsBuilt_ = true;
    xAtBuild_ = a.x;
    yAtBuild_ = a.y;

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
    const std::size_t cells = static_cast<std::size_t>(nxCells * nyCells);
    cellStart_.assign(cells, -1);
    cellNext_.assign(n, -1);
    auto cellOf = [&](std::size_t k, std::int64_t& cx, std::int64_t& cy) {
        cx = std::min<std::int64_t>(nxCells - 1, static_cast<std::int64_t>((a.x[k] - xmin) / cut));
        cy = std::min<std::int64_t>(nyCells - 1, static_cast<std::int64_t>((a.y[k] - ymin) / cut));
    };
    for (std::size_t k = n; k-- > 0;) {
        std::int64_t cx, cy;
        cellOf(k, cx, cy);
        const std::size_t c = static_cast<std::size_t>(cy * nxCells + cx);
        cellNext_[k] = cellStart_[c];
        cellStart_[c] = static_cast<std::int32_t>(k);
    }

    // Existing contacts by key, to keep their history.
    std::unordered_map<std::uint64_t, std::size_t> previous;
    previous.reserve(2 * (pairs.size() - latticePairs_) + 1);
    auto key = [](std::int32_t i, std::int32_t j) {
        return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(i)) << 32) |
               static_cast<std::uint32_t>(j);
    };
    for (std::size_t k = latticePairs_; k < pairs.size(); ++k) previous.emplace(key(pairs.i[k], pairs.j[k]), k);

    // Build the new contact list into scratch copies of the contact part of the pair arrays.
    Pairs fresh;
    std::vector<std::size_t> carried; // index in the old list, or SIZE_MAX for new contacts
    auto isLatticeNeighbour = [&](std::int32_t i, std::int32_t j) {
        for (std::int32_t e = nbrStart_[i]; e < nbrStart_[i + 1]; ++e)
            if (nbrList_[e] == j) return true;
        return false;
    };
    const double cut2 = cut * cut;
    for (std::size_t k = 0; k < n; ++k) {
        std::int64_t cx, cy;
        cellOf(k, cx, cy);
        for (std::int64_t oy = -1; oy <= 1; ++oy) {
            for (std::int64_t ox = -1; ox <= 1; ++ox) {
                const std::int64_t ux = cx + ox, uy = cy + oy;
                if (ux < 0 || uy < 0 || ux >= nxCells || uy >= nyCells) continue;
                for (std::int32_t m = cellStart_[static_cast<std::size_t>(uy * nxCells + ux)]; m >= 0;
                     m = cellNext_[m]) {
                    if (m <= static_cast<std::int32_t>(k)) continue;
                    const double dx = a.x[m] - a.x[k], dy = a.y[m] - a.y[k];
                    if (dx * dx + dy * dy > cut2) continue;
                    const auto i = static_cast<std::int32_t>(k);
                    if (isLatticeNeighbour(i, m)) continue;
                    const auto it = previous.find(key(i, m));
                    carried.push_back(it == previous.end() ? SIZE_MAX : it->second);
                    fresh.i.push_back(i);
                    fresh.j.push_back(m);
                }
            }
        }
    }
    // Replace the contact part of the pair list, keeping the history of carried contacts.
    const std::size_t base = latticePairs_;
    Pairs& p = pairs;
    Pairs old;
    // Copy the old contact block out (only what the carried contacts need).
    auto copyOut = [&](auto& dst, const auto& src) {
        dst.assign(src.begin() + static_cast<std::ptrdiff_t>(base), src.end());
    };
    copyOut(old.r, p.r); copyOut(old.qi, p.qi); copyOut(old.qj, p.qj); copyOut(old.sI, p.sI);
    copyOut(old.sJ, p.sJ); copyOut(old.tauI, p.tauI); copyOut(old.tauJ, p.tauJ);
    copyOut(old.active, p.active); copyOut(old.nx, p.nx); copyOut(old.ny, p.ny);
    const std::size_t total = base + fresh.i.size();
    for (auto* v : {&p.r0, &p.area, &p.r, &p.eps, &p.epsRate, &p.sigma, &p.sigmaVisc, &p.nx, &p.ny,
                    &p.q0i, &p.q0j, &p.qi, &p.qj, &p.dEpsI, &p.dEpsJ, &p.dGamI, &p.dGamJ, &p.sI,
                    &p.sJ, &p.tauI, &p.tauJ, &p.tau, &p.slipRate, &p.hgI, &p.hgJ})
        v->resize(total, 0.0);
    p.i.resize(total);
    p.j.resize(total);
    p.state.resize(total, PairState::Unlinked);
    p.active.resize(total, 0);
    for (std::size_t c = 0; c < fresh.i.size(); ++c) {
        const std::size_t k = base + c;
        const std::int32_t i = fresh.i[c], j = fresh.j[c];
        p.i[k] = i;
        p.j[k] = j;
        p.state[k] = PairState::Unlinked;
        p.r0[k] = d;
        p.area[k] = d / std::sqrt(3.0);
        p.q0i[k] = p.q0j[k] = 0.5 * d;
        p.sigma[k] = p.tau[k] = p.slipRate[k] = 0.0;
        p.dEpsI[k] = p.dEpsJ[k] = p.dGamI[k] = p.dGamJ[k] = 0.0;
        if (carried[c] != SIZE_MAX) {
            const std::size_t o = carried[c] - base;
            p.r[k] = old.r[o];
            p.qi[k] = old.qi[o];
            p.qj[k] = old.qj[o];
            p.sI[k] = old.sI[o];
            p.sJ[k] = old.sJ[o];
            p.tauI[k] = old.tauI[o];
            p.tauJ[k] = old.tauJ[o];
            p.active[k] = old.active[o];
            p.nx[k] = old.nx[o];
            p.ny[k] = old.ny[o];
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
}

// sigma_i(j) (sideJ false) or sigma_j(i) (sideJ true): sigma_m + s, or s alone without the
// many-body term.
double Simulation::sideStress(std::size_t k, bool sideJ) const {
    const std::int32_t id = sideJ ? pairs.j[k] : pairs.i[k];
    const double s = sideJ ? pairs.sJ[k] : pairs.sI[k];
    const double hg = sideJ ? pairs.hgJ[k] : pairs.hgI[k];
    return (config.manyBody ? automata.sigmaM[id] + s : s) + hg;
}

// Step 4 (PHYSICS.md 2.2): Delta h from positions, Delta l from the slip at the contact point, and
// their split between the sides so that the specific forces stay equal, with the lagged sigma_m and
// Delta eps_v (SRC-3). An unlinked pair carries force only while it overlaps (h < 0); when it
// starts to, its state is reset to the current geometry (3.3).
void Simulation::stagePairKinematics2D() {
    auto& p = pairs;
    const auto& a = automata;
    const double period = config.periodicWidth;
    const std::size_t n = p.size();
    for (std::size_t k = 0; k < n; ++k) {
        const std::int32_t i = p.i[k], j = p.j[k];
        const double dx = wrap(a.x[j] - a.x[i], period), dy = a.y[j] - a.y[i];
        const double r = std::sqrt(dx * dx + dy * dy);
        const double nx = dx / r, ny = dy / r;
        const double dh = r - p.r[k];
        p.r[k] = r;
        p.nx[k] = nx;
        p.ny[k] = ny;
        const bool linked = p.state[k] == PairState::Linked;
        if (!linked) {
            if (r >= p.r0[k]) { // apart: no force, no history
                p.active[k] = 0;
                p.qi[k] = p.q0i[k] * r / p.r0[k];
                p.qj[k] = p.q0j[k] * r / p.r0[k];
                p.sI[k] = p.sJ[k] = p.tauI[k] = p.tauJ[k] = 0.0;
                p.dEpsI[k] = p.dEpsJ[k] = p.dGamI[k] = p.dGamJ[k] = 0.0;
                p.slipRate[k] = 0.0;
                continue;
            }
            if (!p.active[k]) { // contact opens: reset to the current geometry
                p.active[k] = 1;
                const double f = r / p.r0[k];
                p.qi[k] = p.q0i[k] * f;
                p.qj[k] = p.q0j[k] * f;
                p.sI[k] = p.sJ[k] = p.tauI[k] = p.tauJ[k] = 0.0;
                p.dEpsI[k] = p.dEpsJ[k] = p.dGamI[k] = p.dGamJ[k] = 0.0;
                p.slipRate[k] = 0.0;
                continue;
            }
        }
        const double tx = -ny, ty = nx;
        const double slip = (a.vx[j] - a.vx[i]) * tx + (a.vy[j] - a.vy[i]) * ty -
                            a.omega[i] * p.qi[k] - a.omega[j] * p.qj[k];
        const double dl = slip * dt_;
        p.slipRate[k] = slip;
        const double Gi = materials[a.material[i]].shearModulus;
        const double Gj = materials[a.material[j]].shearModulus;
        const double ai = p.q0i[k], aj = p.q0j[k];
        // Mismatch of the known (lagged) parts of the two sides' central forces.
        const double R = config.splitRelaxation *
                         (config.manyBody
                              ? (a.sigmaM[j] + p.sJ[k] - 2.0 * Gj * a.dEpsV[j] * kThird) -
                                    (a.sigmaM[i] + p.sI[k] - 2.0 * Gi * a.dEpsV[i] * kThird)
                              : p.sJ[k] - p.sI[k]);
        // Two sides without shear stiffness (shear_modulus 0 is allowed) have no split by G: they
        // take the same strain (den would be 0 and the split 0/0, a NaN at the first step).
        const double den = 2.0 * Gi * aj + 2.0 * Gj * ai;
        const double dEi = den > 0.0 ? (2.0 * Gj * dh + aj * R) / den : dh / (ai + aj);
        const double dEj = den > 0.0 ? (2.0 * Gi * dh - ai * R) / den : dh / (ai + aj);
        p.dEpsI[k] = dEi;
        p.dEpsJ[k] = dEj;
        p.qi[k] += ai * dEi;
        p.qj[k] += aj * dEj;
        const double Rt = config.splitRelaxation * (p.tauJ[k] - p.tauI[k]);
        const double qi = p.qi[k], qj = p.qj[k];
        const double denT = 2.0 * Gi * qj + 2.0 * Gj * qi;
        p.dGamI[k] = denT > 0.0 ? (2.0 * Gj * dl + qj * Rt) / denT : dl / (qi + qj);
        p.dGamJ[k] = denT > 0.0 ? (2.0 * Gi * dl - qi * Rt) / denT : dl / (qi + qj);
    }
}

// volSum = sum_j S (q_ij - q0_ij) over the pairs that carry force, per automaton (seed eq 3).
void Simulation::sumPairVolumes() {
    auto& a = automata;
    const auto& p = pairs;
    std::fill(a.volSum.begin(), a.volSum.end(), 0.0);
    for (std::size_t k = 0; k < p.size(); ++k) {
        if (!p.active[k]) continue;
        a.volSum[p.i[k]] += p.area[k] * (p.qi[k] - p.q0i[k]);
        a.volSum[p.j[k]] += p.area[k] * (p.qj[k] - p.q0j[k]);
    }
}

// Step 5 (PHYSICS.md 2.3, 4.1): eps_v = (1/Omega0) sum_j S (q_ij - q0_ij) over the pairs that carry
// force (total form: no drift), its increment and rate, and sigma_m = f_EOS(eps_v) + q.
void Simulation::stageAutomatonVolume() {
    auto& a = automata;
    const std::size_t n = a.size();
    sumPairVolumes();
    // A pair that broke open leaves its last S (q - q0) > 0 in the automaton's volume: dropping it
    // at once would jump eps_v, and sigma_m with it, by up to K'/6 in one step (an impulse that drove
    // the impact zone unstable). The offset fades by 10 % a step while it keeps the automaton in
    // tension, never past eps_v = 0, and the strain energy it releases is booked as fracture
    // energy (docs/physics-notes.md); it never adds compression, so it never creates energy.
    for (std::size_t k = 0; k < n; ++k) {
        if (a.volOffset[k] <= 0.0) continue;
        const double before = a.volSum[k] + a.volOffset[k];
        if (before > 0.0) {
            const double faded = std::max(0.9 * a.volOffset[k], -a.volSum[k]);
            const VolumeResponse& law = materials[a.material[k]].response;
            const double om = a.volume0[k];
            fractureWork_ += om * (law.energy(before / om) - law.energy((a.volSum[k] + faded) / om));
            a.volOffset[k] = std::max(0.0, faded);
        }
        a.volSum[k] += a.volOffset[k];
    }
    const double d = config.referenceSize;
    const double cq2d2 = config.viscosity.quadratic * config.viscosity.quadratic * d * d;
    const double cld = config.viscosity.linear * d;
    const double invDt = 1.0 / dt_;
    double maxRate = 0.0, viscPower = 0.0, maxTangent = 0.0;
    std::int64_t collapsed = -1;
    for (std::size_t k = 0; k < n; ++k) {
        const MaterialModel& m = materials[a.material[k]];
        const double ev = a.volSum[k] / a.volume0[k];
        if (ev < 0.0) maxTangent = std::max(maxTangent, m.response.tangent(ev) / m.density);
        const double dev = ev - a.epsV[k];
        a.dEpsV[k] = dev;
        a.epsV[k] = ev;
        const double rate = dev * invDt;
        double q = 0.0;
        if (rate < 0.0) {
            q = -m.density * rate * (cq2d2 * rate - cld * m.c0);
            maxRate = std::max(maxRate, -rate);
            viscPower += q * rate * a.volume0[k];
        }
        a.viscQ[k] = q;
        a.sigmaM[k] = m.response.stress(ev) + q;
        if (ev <= -1.0 && collapsed < 0) collapsed = static_cast<std::int64_t>(k);
        if (m.response.capped(ev)) noteCapped(k, ev, m.response.kMax);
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

// Hourglass control [CHOICE] (PHYSICS.md 5 flags it: the volumetric term barely resists
// short-wavelength modes, only the 2G pair springs do, and at K'/G >> 1 the lattice folds). For
// every automaton the strain tensor E that best fits its pairs' central strains (least squares of
// eps_i(j) = n.E.n) is found; each side then carries h K'(eps_v) (eps_i(j) - n.E.n). For any affine
// deformation the residual is zero, so Hooke's law, the wave speeds and the HEL are untouched;
// non-affine modes (checkerboard, a pressurised automaton pushing a stretched neighbour away) meet
// a stiffness h K'.
void Simulation::stageHourglass() {
    auto& a = automata;
    auto& p = pairs;
    const std::size_t n = a.size();
    std::fill(a.fit.begin(), a.fit.end(), 0.0);
    auto accumulate = [&](std::int32_t id, double gx, double gy, double gxy, double e) {
        double* f = &a.fit[9 * static_cast<std::size_t>(id)];
        f[0] += gx * gx; f[1] += gx * gy; f[2] += gx * gxy;
        f[3] += gy * gy; f[4] += gy * gxy; f[5] += gxy * gxy;
        f[6] += gx * e; f[7] += gy * e; f[8] += gxy * e;
    };
    for (std::size_t k = 0; k < p.size(); ++k) {
        if (!p.active[k] || p.state[k] != PairState::Linked) continue;
        const double nx = p.nx[k], ny = p.ny[k];
        const double gx = nx * nx, gy = ny * ny, gxy = 2.0 * nx * ny;
        accumulate(p.i[k], gx, gy, gxy, p.qi[k] / p.q0i[k] - 1.0);
        accumulate(p.j[k], gx, gy, gxy, p.qj[k] / p.q0j[k] - 1.0);
    }
    for (std::size_t k = 0; k < n; ++k) {
        const double* f = &a.fit[9 * k];
        // Solve the symmetric 3x3 system by Cramer's rule; too few directions: no fit, no control.
        const double m00 = f[0], m01 = f[1], m02 = f[2], m11 = f[3], m12 = f[4], m22 = f[5];
        const double c00 = m11 * m22 - m12 * m12, c01 = m02 * m12 - m01 * m22, c02 = m01 * m12 - m02 * m11;
        const double det = m00 * c00 + m01 * c01 + m02 * c02;
        if (!(std::abs(det) > 1e-6 * (m00 + m11 + m22) * (m00 + m11 + m22) * (m00 + m11 + m22))) {
            a.exx[k] = a.eyy[k] = a.exy[k] = NAN;
            continue;
        }
        const double c11 = m00 * m22 - m02 * m02, c12 = m01 * m02 - m00 * m12, c22 = m00 * m11 - m01 * m01;
        const double b0 = f[6], b1 = f[7], b2 = f[8];
        a.exx[k] = (c00 * b0 + c01 * b1 + c02 * b2) / det;
        a.eyy[k] = (c01 * b0 + c11 * b1 + c12 * b2) / det;
        a.exy[k] = (c02 * b0 + c12 * b1 + c22 * b2) / det;
    }
    const double h = config.hourglass;
    for (std::size_t k = 0; k < p.size(); ++k) {
        if (!p.active[k] || p.state[k] != PairState::Linked) {
            p.hgI[k] = p.hgJ[k] = 0.0;
            continue;
        }
        const double nx = p.nx[k], ny = p.ny[k];
        const double gx = nx * nx, gy = ny * ny, gxy = 2.0 * nx * ny;
        for (int side = 0; side < 2; ++side) {
            const std::int32_t id = side ? p.j[k] : p.i[k];
            double& out = side ? p.hgJ[k] : p.hgI[k];
            if (std::isnan(a.exx[id])) {
                out = 0.0;
                continue;
            }
            const double e = side ? p.qj[k] / p.q0j[k] - 1.0 : p.qi[k] / p.q0i[k] - 1.0;
            const double fitted = gx * a.exx[id] + gy * a.eyy[id] + gxy * a.exy[id];
            out = h * materials[a.material[id]].response.tangent(a.epsV[id]) * (e - fitted);
        }
    }
}

// Step 6 (PHYSICS.md 2.3): elastic trial of the side forces, Delta s = 2G (Delta eps - Delta eps_v/3)
// (2G Delta eps without the many-body term) and Delta tau = 2G Delta gamma.
void Simulation::stagePairTrialStress() {
    auto& p = pairs;
    const auto& a = automata;
    const double vol = config.manyBody ? kThird : 0.0;
    auto& tr = automata.traceEnergy;
    for (std::size_t k = 0; k < p.size(); ++k) {
        if (!p.active[k]) continue;
        const std::int32_t i = p.i[k], j = p.j[k];
        const double Gi = materials[a.material[i]].shearModulus;
        const double Gj = materials[a.material[j]].shearModulus;
        const double dsI = 2.0 * Gi * (p.dEpsI[k] - vol * a.dEpsV[i]);
        const double dsJ = 2.0 * Gj * (p.dEpsJ[k] - vol * a.dEpsV[j]);
        if (p.state[k] == PairState::Linked) { // the work of s on eps_v/3 (see energy())
            tr[i] += p.area[k] * vol * p.q0i[k] * (p.sI[k] + 0.5 * dsI) * a.dEpsV[i];
            tr[j] += p.area[k] * vol * p.q0j[k] * (p.sJ[k] + 0.5 * dsJ) * a.dEpsV[j];
        }
        p.sI[k] += dsI;
        p.sJ[k] += dsJ;
        p.tauI[k] += 2.0 * Gi * p.dGamI[k];
        p.tauJ[k] += 2.0 * Gj * p.dGamJ[k];
    }
}

// PHYSICS.md 3.1 steps 1-3. The deviator is homogenised from the pairs' deviatoric parts alone,
// D = (1/Omega0) sum S q0 (s n(x)n + tau sym(n(x)t)): for an interior automaton this equals
// sigma_bar - sigma_m I exactly (the lattice identity of 6.5), and at a free surface, where fewer
// pairs leave sum S q0 n(x)n != Omega0 I, it avoids counting the pressure as shear [CHOICE].
// Plane strain: s_zz = -(s_xx + s_yy).
void Simulation::homogeniseStress() {
    auto& a = automata;
    const auto& p = pairs;
    std::fill(a.dxx.begin(), a.dxx.end(), 0.0);
    std::fill(a.dyy.begin(), a.dyy.end(), 0.0);
    std::fill(a.dxy.begin(), a.dxy.end(), 0.0);
    for (std::size_t k = 0; k < p.size(); ++k) {
        // Linked pairs only: a contact's s and tau are the state of its contact law (capped at the
        // overlap's elastic force and by friction), not part of the automaton's stress.
        if (!p.active[k] || p.state[k] != PairState::Linked) continue;
        const double nx = p.nx[k], ny = p.ny[k], tx = -ny, ty = nx;
        const double nnxx = nx * nx, nnyy = ny * ny, nnxy = nx * ny;
        const double ntxx = nx * tx, ntyy = ny * ty, ntxy = 0.5 * (nx * ty + ny * tx);
        const std::int32_t i = p.i[k], j = p.j[k];
        const double wi = p.area[k] * p.q0i[k] / a.volume0[i];
        const double wj = p.area[k] * p.q0j[k] / a.volume0[j];
        a.dxx[i] += wi * (p.sI[k] * nnxx + p.tauI[k] * ntxx);
        a.dyy[i] += wi * (p.sI[k] * nnyy + p.tauI[k] * ntyy);
        a.dxy[i] += wi * (p.sI[k] * nnxy + p.tauI[k] * ntxy);
        a.dxx[j] += wj * (p.sJ[k] * nnxx + p.tauJ[k] * ntxx);
        a.dyy[j] += wj * (p.sJ[k] * nnyy + p.tauJ[k] * ntyy);
        a.dxy[j] += wj * (p.sJ[k] * nnxy + p.tauJ[k] * ntxy);
    }
    for (std::size_t k = 0; k < a.size(); ++k) {
        const double zz = -(a.dxx[k] + a.dyy[k]);
        a.vonMises[k] = std::sqrt(1.5 * (a.dxx[k] * a.dxx[k] + a.dyy[k] * a.dyy[k] + zz * zz +
                                         2.0 * a.dxy[k] * a.dxy[k]));
    }
}

// Step 7 (PHYSICS.md 3.1 steps 4-5): if sigma_int > sigma_Y, every side of the automaton's pairs is
// scaled by M = sigma_Y / sigma_int; the homogenisation is linear, so sigma_bar lands exactly on
// the yield surface. sigma_m is not scaled. Delta eps_p = (sigma_int - sigma_Y)/(3G + H).
void Simulation::stagePlasticity() {
    homogeniseStress();
    auto& a = automata;
    double work = 0.0;
    for (std::size_t k = 0; k < a.size(); ++k) {
        const MaterialModel& m = materials[a.material[k]];
        const double yield = a.xi[k] * m.yieldStress + m.hardeningModulus * a.epsP[k];
        const double sInt = a.vonMises[k];
        if (sInt > yield) {
            // The deviatoric energy sigma_int^2 / 6G of the automaton above the yield surface is
            // what the return dissipates.
            work += a.volume0[k] * (sInt * sInt - yield * yield) / (6.0 * m.shearModulus);
            a.returnFactor[k] = yield / sInt;
            // The whole deviator scales by M, its out-of-plane share of the energy too.
            a.traceEnergy[k] *= a.returnFactor[k] * a.returnFactor[k];
            a.epsP[k] += (sInt - yield) / (3.0 * m.shearModulus + m.hardeningModulus);
            a.vonMises[k] = yield;
            a.dxx[k] *= a.returnFactor[k];
            a.dyy[k] *= a.returnFactor[k];
            a.dxy[k] *= a.returnFactor[k];
        } else {
            a.returnFactor[k] = 1.0;
        }
    }
    auto& p = pairs;
    for (std::size_t k = 0; k < p.size(); ++k) {
        if (!p.active[k] || p.state[k] != PairState::Linked) continue;
        const double Mi = a.returnFactor[p.i[k]], Mj = a.returnFactor[p.j[k]];
        p.sI[k] *= Mi;
        p.tauI[k] *= Mi;
        p.sJ[k] *= Mj;
        p.tauJ[k] *= Mj;
    }
    plasticWork_ += work;
}

// Step 8 (PHYSICS.md 3.2): a linked pair switches to unlinked when (a) its central stress reaches
// sigma_t, (b) the mean plastic strain of its automata reaches eps_f, or (c) the Drucker-Prager
// equivalent stress reaches sigma_c; each threshold scaled by min(xi_i, xi_j). The switch zeroes
// s and tau at once; from then on the pair acts only in compression, as a contact.
void Simulation::stageFracture() {
    auto& p = pairs;
    auto& a = automata;
    for (std::size_t k = 0; k < latticePairs_; ++k) {
        if (p.state[k] != PairState::Linked) continue;
        const std::int32_t i = p.i[k], j = p.j[k];
        const MaterialModel& mi = materials[a.material[i]];
        const MaterialModel& mj = materials[a.material[j]];
        const double weakest = std::min(a.xi[i], a.xi[j]);
        const double sigma = 0.5 * (sideStress(k, false) + sideStress(k, true));
        const double st = std::min(mi.tensileStrength, mj.tensileStrength);
        const double ef = std::min(mi.failureStrain, mj.failureStrain);
        const double sc = std::min(mi.compressiveStrength, mj.compressiveStrength);
        bool broken = st > 0.0 && sigma >= st * weakest;
        broken = broken || (ef > 0.0 && 0.5 * (a.epsP[i] + a.epsP[j]) >= ef * weakest);
        if (!broken && sc > 0.0) {
            const double alpha = st > 0.0 ? sc / st : 1.0;
            const double eq = 0.5 * (alpha + 1.0) * 0.5 * (a.vonMises[i] + a.vonMises[j]) +
                              1.5 * (alpha - 1.0) * 0.5 * (a.sigmaM[i] + a.sigmaM[j]);
            broken = eq >= sc * weakest;
        }
        if (!broken) continue;
        p.state[k] = PairState::Unlinked;
        ++brokenPairs_;
        ++a.broken[i];
        ++a.broken[j];
        fractureWork_ += p.area[k] * (p.q0i[k] * sideEnergyDensity(p.sI[k], p.tauI[k], mi.shearModulus) +
                                      p.q0j[k] * sideEnergyDensity(p.sJ[k], p.tauJ[k], mj.shearModulus));
        p.sI[k] = p.sJ[k] = p.tauI[k] = p.tauJ[k] = 0.0;
        if (p.r[k] >= p.r0[k]) { // open: no compression to carry
            p.active[k] = 0;
            a.volOffset[i] += p.area[k] * (p.qi[k] - p.q0i[k]);
            a.volOffset[j] += p.area[k] * (p.qj[k] - p.q0j[k]);
        }
    }
}

// Step 9 (PHYSICS.md 2.4, 3.3, 4.1): sigma_ij = (sigma_i(j) + sigma_j(i))/2 and tau likewise, the
// same on both automata (exact action-reaction); unlinked pairs push only (sigma <= 0) and their
// tau is capped at mu |sigma| (slip); a small dashpot on the slip rate damps rotational ringing.
// F on i = S (sigma n + tau t), on j the opposite; torques q_i S tau on i and q_j S tau on j.
void Simulation::stagePairForces2D() {
    auto& a = automata;
    auto& p = pairs;
    std::fill(a.fx.begin(), a.fx.end(), 0.0);
    std::fill(a.fy.begin(), a.fy.end(), 0.0);
    std::fill(a.torque.begin(), a.torque.end(), 0.0);
    const double mu = config.friction;
    const double zeta = config.viscosity.shear;
    double dashPower = 0.0;
    for (std::size_t k = 0; k < p.size(); ++k) {
        if (!p.active[k]) {
            p.sigma[k] = p.tau[k] = 0.0;
            continue;
        }
        const std::int32_t i = p.i[k], j = p.j[k];
        double sigma = 0.5 * (sideStress(k, false) + sideStress(k, true));
        double tau = 0.5 * (p.tauI[k] + p.tauJ[k]);
        if (p.state[k] != PairState::Linked) {
            // Compression only; and never more than an elastic uniaxial strain of the contact's
            // own overlap would give, M' (h / r0) with M' = K'(eps_v) + 4G/3 [CHOICE]: the
            // automata's pressure then cannot jump onto a contact the moment it closes (at 1.5 km/s
            // that impulse drove the rod-plate interface unstable).
            const MaterialModel& ci = materials[a.material[i]];
            const MaterialModel& cj = materials[a.material[j]];
            const double stiff = 0.5 * (ci.response.tangent(a.epsV[i]) + cj.response.tangent(a.epsV[j]) +
                                        4.0 * (ci.shearModulus + cj.shearModulus) / 3.0);
            const double h = p.r[k] - p.r0[k];
            const double capped = std::min(std::max(sigma, stiff * h / p.r0[k]), 0.0);
            if (capped != sigma) {
                // Keep the sides consistent with the force the contact carries, so that s does not
                // grow without bound behind the cap (it would count as stored and plastic energy).
                const double shift = capped - sigma;
                p.sI[k] += shift;
                p.sJ[k] += shift;
                sigma = capped;
            }
            const double cap = mu * -sigma;
            if (std::abs(tau) > cap) {
                const double f = std::abs(tau) > 0.0 ? cap / std::abs(tau) : 0.0;
                p.tauI[k] *= f;
                p.tauJ[k] *= f;
                tau *= f;
            }
        }
        const MaterialModel& mi = materials[a.material[i]];
        const MaterialModel& mj = materials[a.material[j]];
        const double damp = zeta * 0.5 * (mi.density * mi.shearSpeed() + mj.density * mj.shearSpeed()) *
                            p.slipRate[k];
        dashPower += damp * p.slipRate[k] * p.area[k];
        tau += damp;
        p.sigma[k] = sigma;
        p.tau[k] = tau;
        const double S = p.area[k];
        const double fx = S * (sigma * p.nx[k] - tau * p.ny[k]);
        const double fy = S * (sigma * p.ny[k] + tau * p.nx[k]);
        a.fx[i] += fx;
        a.fy[i] += fy;
        a.fx[j] -= fx;
        a.fy[j] -= fy;
        a.torque[i] += p.qi[k] * S * tau;
        a.torque[j] += p.qj[k] * S * tau;
    }
    viscousPower_ += dashPower;
}

// Step 10: V, omega += a dt/2; damped edges V_x <- (1 - kappa) V_x and absorbing edges (a viscous
// force -rho0 c S V) last; then the bookkeeping of the step and the non-finite check.
void Simulation::stageHalfKickBoundaries2D() {
    auto& a = automata;
    const double h = 0.5 * dt_;
    const std::size_t n = a.size();
    const double kappa = config.edgeDamping;
    const double edgeArea = 0.5 * std::sqrt(3.0) * config.referenceSize; // row spacing x 1 m
    double removed = 0.0;
    bool finite = true;
    for (std::size_t k = 0; k < n; ++k) {
        if (a.edge[k] & kEdgeAbsorbing) {
            const MaterialModel& m = materials[a.material[k]];
            const double cl = std::sqrt((m.response.K + 4.0 * m.shearModulus / 3.0) / m.density);
            const double fx = -m.density * cl * edgeArea * a.vx[k];
            const double fy = -m.density * m.shearSpeed() * edgeArea * a.vy[k];
            a.fx[k] += fx;
            a.fy[k] += fy;
            removed -= (fx * a.vx[k] + fy * a.vy[k]) * dt_;
        }
        a.vx[k] += h * a.fx[k] * a.invMassX[k];
        a.vy[k] += h * a.fy[k] * a.invMassY[k];
        a.omega[k] += h * a.torque[k] * a.invInertia[k];
        if (a.edge[k] & kEdgeDamped) {
            const double v = a.vx[k];
            a.vx[k] = (1.0 - kappa) * v;
            removed += 0.5 * a.mass[k] * (v * v - a.vx[k] * a.vx[k]);
        }
        finite &= std::isfinite(a.vx[k]) && std::isfinite(a.vy[k]) && std::isfinite(a.omega[k]);
    }
    dampingWork_ += removed;
    viscousWork_ += viscousPower_ * dt_;
    const double power = drivenPower();
    boundaryWork_ += 0.5 * (power + lastDrivenPower_) * dt_;
    lastDrivenPower_ = power;
    if (!finite) {
        for (std::size_t k = 0; k < n; ++k) {
            if (!std::isfinite(a.vx[k]) || !std::isfinite(a.vy[k]) || !std::isfinite(a.omega[k])) {
                stop(Instability::Kind::NonFinite, static_cast<std::int64_t>(k), "velocity",
                     std::isfinite(a.vx[k]) ? a.vy[k] : a.vx[k], time_ + dt_);
                break;
            }
        }
    }
}

// State at t = 0 from the positions: geometry of every pair, eps_v and sigma_m, the forces, and the
// lattice-neighbour table the contact search uses.
void Simulation::initialise2D() {
    auto& a = automata;
    auto& p = pairs;
    const std::size_t n = a.size();
    nbrStart_.assign(n + 1, 0);
    for (std::size_t k = 0; k < latticePairs_; ++k) {
        ++nbrStart_[static_cast<std::size_t>(p.i[k]) + 1];
        ++nbrStart_[static_cast<std::size_t>(p.j[k]) + 1];
    }
    for (std::size_t k = 0; k < n; ++k) nbrStart_[k + 1] += nbrStart_[k];
    nbrList_.assign(static_cast<std::size_t>(nbrStart_[n]), 0);
    std::vector<std::int32_t> fill(nbrStart_.begin(), nbrStart_.end() - 1);
    // Counted afresh, so that initialise() may be called again after the state was changed
    // through the API (a velocity field, a time-step factor).
    std::fill(a.linked0.begin(), a.linked0.end(), std::uint8_t{0});
    for (std::size_t k = 0; k < latticePairs_; ++k) {
        nbrList_[static_cast<std::size_t>(fill[p.i[k]]++)] = p.j[k];
        nbrList_[static_cast<std::size_t>(fill[p.j[k]]++)] = p.i[k];
        if (p.state[k] == PairState::Linked) {
            ++a.linked0[p.i[k]];
            ++a.linked0[p.j[k]];
        }
    }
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
    }
    stagePairForces2D();
    viscousPower_ = 0.0;
}

// PHYSICS.md 5, 2D: dt_stable = min(d0/(2 sqrt2 c_s), 0.9 d0/c_L') with c_L' from the largest K'
// over the automata, lowered by sqrt(1+z^2) - z for the viscosity.
void Simulation::updateTimeStep2D() {
    const auto& a = automata;
    double maxTangent = 0.0; // max (K' + 4G/3)/rho
    for (std::size_t k = 0; k < a.size(); ++k) {
        const MaterialModel& m = materials[a.material[k]];
        maxTangent = std::max(maxTangent, (m.response.tangent(a.epsV[k]) +
                                           4.0 * m.shearModulus / 3.0) / m.density);
    }
    double rotLimit = 1e300, maxC0 = 0.0;
    for (const auto& m : materials) {
        rotLimit = std::min(rotLimit, config.referenceSize / (2.0 * std::sqrt(2.0) * m.shearSpeed()));
        maxC0 = std::max(maxC0, m.c0);
    }
    stiffestAtUpdate_ = 0.0;
    for (std::size_t k = 0; k < a.size(); ++k)
        if (a.epsV[k] < 0.0)
            stiffestAtUpdate_ = std::max(stiffestAtUpdate_, materials[a.material[k]].response.tangent(a.epsV[k]) /
                                                                 materials[a.material[k]].density);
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
