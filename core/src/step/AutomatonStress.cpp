// Steps 6-7 of the 2D step (docs/formulation.md 3.1 steps 1-5): per automaton its stress tensor
// recomputed from its linked pairs, and the radial return (laws/RadialReturn.hpp): if sigma_int >
// sigma_Y, the deviator T is brought to M T with M = sigma_Y / sigma_int by scaling every side of
// its linked pairs by M and adding the side shift B (laws::SideMap) that takes out (1 - M) of the
// part the sides cannot scale (below), so the stress the pairs transmit lands exactly on the yield
// surface; sigma_m is not changed, and Delta eps_p = (sigma_int - sigma_Y)/(3G + H).
#include "step/Work.hpp"

#include "mca/laws/RadialReturn.hpp"

namespace mca {

namespace {

// The stress tensor of automaton k as its linked pairs transmit it (docs/formulation.md 3.1 steps
// 1-3): the Cauchy virial of its sides in the current geometry, sigma = sum_j (S q_j / Omega)
// (sigma_j n(x)n + tau_j sym(n(x)t)) with sigma_j = sigma_m + s_j + h_j (Omega = Omega0 (1 +
// eps_v), q_j the current arm), less sigma_m (A0 - I), A0 = sum_j (S q0_j / Omega0) n0(x)n0 over
// the same pairs in the reference state (I for an interior automaton, docs/formulation.md 6.5). The
// second term keeps what the pressure does at a free surface, where fewer pairs leave A0 != I, out
// of the shear [CHOICE]; in the current geometry the mean stress along the pairs is no longer
// isotropic, sum_j (S q_j / Omega) n(x)n != A0 (in uniaxial strain at eps = -0.094, 0.974 along
// the strain and 1.131 across it), and that part, G = sigma_m (A - A0) + the hourglass terms, is
// part of the deviator the return sees (it was not: behind a plastic shock the pairs transmitted
// about 2/3 Y less shear than the homogenised sides held, docs/physics-notes.md). Plane strain:
// sigma_zz = 3 sigma_m - sigma_xx - sigma_yy (the mean stress is the volume response's). Sets
// the deviator T = S + G and G.

struct Geometric {
    double xx = 0.0, yy = 0.0, xy = 0.0;
};
struct Homogenised {
    double xx, yy, xy; // T
    Geometric g;
};

Homogenised homogenisedOne(const Pairs& p, const Automata& a, const step::Incidence& inc,
                           const double* n0x, const double* n0y, bool manyBody, std::size_t k) {
    double dxx = 0.0, dyy = 0.0, dxy = 0.0, gxx = 0.0, gyy = 0.0, gxy = 0.0;
    const double sm = manyBody ? a.sigmaM[k] : 0.0; // without the term no side carries sigma_m
    const double jac = 1.0 + a.epsV[k];
    const double perVolume = 1.0 / (a.volume0[k] * (jac > 0.0 ? jac : 1.0));
    // w0: the side's S q0 / Omega0 (computed where the incidence lists are built). Linked pairs
    // only, so the lattice list (a contact is never linked): a contact's s and tau are the state
    // of its contact law (capped at the overlap's elastic force and by friction), not part of the
    // automaton's stress.
    inc.forEachLattice(k, [&](std::size_t q, bool sideJ, double w0) {
        if (!p.active[q] || p.state[q] != PairState::Linked) return;
        const double nx = p.nx[q], ny = p.ny[q], tx = -ny, ty = nx;
        const double nnxx = nx * nx, nnyy = ny * ny, nnxy = nx * ny;
        const double ntxx = nx * tx, ntyy = ny * ty, ntxy = 0.5 * (nx * ty + ny * tx);
        const double w = p.area[q] * (sideJ ? p.qj[q] : p.qi[q]) * perVolume;
        const double s = sideJ ? p.sJ[q] : p.sI[q], tau = sideJ ? p.tauJ[q] : p.tauI[q];
        const double c = sm + (sideJ ? p.hgJ[q] : p.hgI[q]);
        dxx += w * (s * nnxx + tau * ntxx);
        dyy += w * (s * nnyy + tau * ntyy);
        dxy += w * (s * nnxy + tau * ntxy);
        const double mx = n0x[q], my = n0y[q];
        gxx += w * c * nnxx - w0 * sm * mx * mx;
        gyy += w * c * nnyy - w0 * sm * my * my;
        gxy += w * c * nnxy - w0 * sm * mx * my;
    });
    return {dxx + gxx, dyy + gyy, dxy + gxy, {gxx, gyy, gxy}};
}

// Sets automaton k's dxx, dyy, dxy and vonMises from its pairs; returns G.
Geometric homogeniseOne(const Pairs& p, Automata& a, const step::Incidence& inc, const double* n0x,
                        const double* n0y, bool manyBody, std::size_t k) {
    const Homogenised h = homogenisedOne(p, a, inc, n0x, n0y, manyBody, k);
    a.dxx[k] = h.xx;
    a.dyy[k] = h.yy;
    a.dxy[k] = h.xy;
    a.vonMises[k] = laws::vonMisesPlaneStrain(h.xx, h.yy, h.xy);
    return h.g;
}

// The side shift of automaton k's return by M: B with F(B) = -(1 - M) G over its linked sides at
// their current weights (laws::SideMap). False where the sides cannot represent it.
bool sideShift(const Pairs& p, const Automata& a, const step::Incidence& inc, std::size_t k,
               const Geometric& g, double M, double* b) {
    const double jac = 1.0 + a.epsV[k];
    const double perVolume = 1.0 / (a.volume0[k] * (jac > 0.0 ? jac : 1.0));
    laws::SideMap map;
    inc.forEachLattice(k, [&](std::size_t q, bool sideJ) {
        if (!p.active[q] || p.state[q] != PairState::Linked) return;
        map.add(p.area[q] * (sideJ ? p.qj[q] : p.qi[q]) * perVolume, p.nx[q], p.ny[q]);
    });
    const double delta[3] = {-(1.0 - M) * g.xx, -(1.0 - M) * g.yy, -(1.0 - M) * g.xy};
    return map.solve(delta, b);
}

} // namespace

bool Simulation::needsDeviator() const {
    if (config.plasticity) return true;
    if (!config.fracture) return false;
    for (const auto& m : materials) // the Drucker-Prager criterion reads the von Mises stress
        if (m.compressiveStrength > 0.0) return true;
    return false;
}

void Simulation::homogeniseStress() {
    const std::size_t n = automata.size();
    if (work_->incidence.latStart.size() != n + 1) buildIncidence(); // not initialised yet
    const step::Incidence inc = work_->lists();
    step::forBlocks(work_->none, n, [&](step::NoSums&, std::size_t begin, std::size_t end) {
        for (std::size_t k = begin; k < end; ++k)
            homogeniseOne(pairs, automata, inc, work_->n0x.data(), work_->n0y.data(),
                          config.manyBody, k);
    });
}

void Simulation::vonMisesFromPairs(std::vector<double>& out) const {
    const std::size_t n = automata.size();
    out.assign(n, 0.0);
    if (work_->incidence.latStart.size() != n + 1) return; // not initialised: no stress yet
    const step::Incidence inc = work_->lists();
    double* const v = out.data();
    std::vector<step::NoSums> blocks; // outside the step: its own scratch
    step::forBlocks(blocks, n, [&](step::NoSums&, std::size_t begin, std::size_t end) {
        for (std::size_t k = begin; k < end; ++k) {
            const Homogenised h = homogenisedOne(pairs, automata, inc, work_->n0x.data(),
                                                 work_->n0y.data(), config.manyBody, k);
            v[k] = laws::vonMisesPlaneStrain(h.xx, h.yy, h.xy);
        }
    });
}

void Simulation::stageAutomatonStress() {
    auto& a = automata;
    const bool plastic = config.plasticity, manyBody = config.manyBody;
    const step::Incidence inc = work_->lists();
    const double* const n0x = work_->n0x.data();
    const double* const n0y = work_->n0y.data();
    double* const shift = work_->shift.data();
    const std::size_t nb = step::forBlocks(
        work_->plastic, a.size(), [&](step::ReturnSums& s, std::size_t begin, std::size_t end) {
            if (work_->quiet.skipsAutomata(begin)) return;
            for (std::size_t k = begin; k < end; ++k) {
                Geometric g = homogeniseOne(pairs, a, inc, n0x, n0y, manyBody, k);
                if (!plastic) continue;
                const MaterialModel& m = materials[a.material[k]];
                const double yield =
                    laws::yieldStress(a.xi[k], m.yieldStress, m.hardeningModulus, a.epsP[k]);
                // An automaton that is not an intact interior one (a free surface, a broken pair:
                // few sides, or sides about to be released) keeps the sides alone in its return,
                // as before [CHOICE]: there a shift would store energy in sides that fight the
                // geometry, released as fracture energy when they break.
                if (a.broken[k] > 0 || a.linked0[k] < step::kFullyLinked) {
                    a.dxx[k] -= g.xx;
                    a.dyy[k] -= g.yy;
                    a.dxy[k] -= g.xy;
                    a.vonMises[k] = laws::vonMisesPlaneStrain(a.dxx[k], a.dyy[k], a.dxy[k]);
                    g = Geometric{};
                }
                const laws::ReturnResult r =
                    laws::radialReturn(a.vonMises[k], yield, m.shearModulus, m.hardeningModulus);
                a.returnFactor[k] = r.factor;
                double* const b = shift + 3 * k;
                b[0] = b[1] = b[2] = 0.0;
                if (!r.yielded) continue;
                // Without a shift (sides in too few directions) the sides alone are scaled.
                if (!sideShift(pairs, a, inc, k, g, r.factor, b)) b[0] = b[1] = b[2] = 0.0;
                double w = returnDissipation(k, r.factor, b);
                // A return dissipates [CHOICE]: where the whole shift would store more in the
                // sides than the return takes out of them (a lattice distorted far past the shock's
                // few per cent, where G is large), only the part lambda B that keeps the
                // dissipation >= 0 is added, and that automaton's deviator stays above the yield
                // surface by (1 - lambda)(1 - M) G. The dissipation is concave in lambda (the
                // shift enters as (a + lambda beta)(c - lambda beta)): three values give it.
                if (w < 0.0) {
                    const double full[3] = {b[0], b[1], b[2]};
                    const double none[3] = {0.0, 0.0, 0.0};
                    const double half[3] = {0.5 * b[0], 0.5 * b[1], 0.5 * b[2]};
                    const double w0 = returnDissipation(k, r.factor, none);
                    const double wh = returnDissipation(k, r.factor, half);
                    const double lambda = laws::largestNonNegative(w0, wh, w);
                    for (int c = 0; c < 3; ++c) b[c] = lambda * full[c];
                    w = lambda > 0.0 ? returnDissipation(k, r.factor, b) : w0;
                }
                // Where even the sides alone book a negative dissipation [CHOICE]: a side whose
                // stress reverses within the step (sOld + M sT of the other sign than sT), as at
                // a surface or next to a broken pair, where the trapezoid of the step's work
                // falls below what the return takes out of storage: the integrator would create
                // that energy. The return is then cut short to the factor 1 - mu (1 - M) with the
                // largest mu in [0, 1] that books >= 0 (the dissipation is 0 at mu = 0 and, as
                // above, concave in mu), and Delta eps_p with it; the rest of the return is left
                // to the next step, when the reversal is over. The automaton stays above the yield
                // surface for that step, as the shift's lambda leaves it. Round-off (1e-9 of
                // Omega0 Y^2/2G) is let through.
                const double scale = a.volume0[k] * yield * yield / (2.0 * m.shearModulus);
                double M = r.factor, dEpsP = r.dEpsP;
                if (w < -1e-9 * scale) {
                    b[0] = b[1] = b[2] = 0.0;
                    const double half = 1.0 - 0.5 * (1.0 - r.factor);
                    const double wh = returnDissipation(k, half, b);
                    const double mu = laws::largestNonNegative(0.0, wh, w);
                    M = 1.0 - mu * (1.0 - r.factor);
                    dEpsP = mu * r.dEpsP;
                    w = returnDissipation(k, M, b);
                    a.returnFactor[k] = M;
                    ++s.deferred;
                }
                s.plasticWork += w;
                // Plastic dissipation >= 0 per automaton, checked (beyond round-off).
                if (w < -1e-9 * scale) {
                    ++s.negative;
                    s.mostNegative = std::min(s.mostNegative, w / scale);
                }
                a.epsP[k] += dEpsP;
                a.dxx[k] = M * (a.dxx[k] - g.xx) + g.xx + b[0];
                a.dyy[k] = M * (a.dyy[k] - g.yy) + g.yy + b[1];
                a.dxy[k] = M * (a.dxy[k] - g.xy) + g.xy + b[2];
                a.vonMises[k] = laws::vonMisesPlaneStrain(a.dxx[k], a.dyy[k], a.dxy[k]);
            }
        });
    for (std::size_t b = 0; b < nb; ++b) {
        const step::ReturnSums& s = work_->plastic[b];
        ledger_.plastic += s.plasticWork;
        negativeReturns_ += s.negative;
        mostNegativeReturn_ = std::min(mostNegativeReturn_, s.mostNegative);
        deferredReturns_ += s.deferred;
    }
}

// What the radial return of automaton k (factor M) dissipates in this step, booked as the
// integrator sees it: the work its sides' stresses do over the step, at the stresses the forces
// use (the returned s_old at the start, s_new = M s_trial + the shift at the end: velocity
// Verlet's trapezoid), less the change of the energy stored in them (energy(): (s^2 + tau^2)/4G
// per side and the side's path share, which the return scales by M^2 with the rest of the
// deviator). Per side and channel this is S q0 (s_old + s_new)(s_trial - s_new) / 4G, the mean
// stress times the plastic strain increment; without a return it is zero. Booking the deviatoric
// energy above the yield surface instead, Omega0 (sigma_int^2 - sigma_Y^2)/6G, missed that the
// sides' energies do not add up to the homogenised deviator's (non-affine parts) and that the trial
// stores more than the returned forces do work (docs/physics-notes.md).
double Simulation::returnDissipation(std::size_t k, double M, const double* b) const {
    const auto& a = automata;
    const auto& p = pairs;
    const double G = materials[a.material[k]].shearModulus;
    if (!(G > 0.0)) return 0.0;
    const double vol = config.manyBody ? step::kThird : 0.0;
    const double dEpsV = a.dEpsV[k];
    double side = 0.0, path = 0.0;
    work_->lists().forEachLattice(k, [&](std::size_t q, bool sideJ) {
        if (!p.active[q] || p.state[q] != PairState::Linked) return;
        const double S = p.area[q], q0 = sideJ ? p.q0j[q] : p.q0i[q],
                     arm = sideJ ? p.qj[q] : p.qi[q];
        const double sT = sideJ ? p.sJ[q] : p.sI[q], tT = sideJ ? p.tauJ[q] : p.tauI[q];
        const double ds = 2.0 * G * ((sideJ ? p.dEpsJ[q] : p.dEpsI[q]) - vol * dEpsV);
        const double dGam = sideJ ? p.dGamJ[q] : p.dGamI[q];
        const double sOld = sT - ds, tOld = tT - 2.0 * G * dGam;
        const double nx = p.nx[q], ny = p.ny[q];
        const double sNew = M * sT + laws::shiftNormal(b, nx, ny);
        const double tNew = M * tT + laws::shiftTangential(b, nx, ny);
        side += S * q0 * ((sOld + sNew) * (sT - sNew) + (tOld + tNew) * (tT - tNew));
        // The path-integrated share (stagePairTrialStress): its work at the returned stresses,
        // less what the trial stored, less what the return removes of it, (1 - M^2) E.
        const double mean = 0.5 * (sOld + sNew) - (sOld + 0.5 * ds);
        const double meanT = 0.5 * (tOld + tNew) - (tOld + G * dGam);
        const double stored = sideJ ? p.pathJ[q] : p.pathI[q];
        path += S * (vol * q0 * mean * dEpsV + (arm - q0) * meanT * dGam) - (M * M - 1.0) * stored;
    });
    return side / (4.0 * G) + path;
}

} // namespace mca
