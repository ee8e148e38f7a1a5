// The arrays of the state as plain restrict pointers, for the hot loops of the 2D stages. A pass
// hands one view per block BY VALUE to a kernel function of its own ([[gnu::noinline]]): GCC
// honours the restrict of the pointers in a by-value parameter, but not of a local copy or a
// reference, and then nothing is reloaded after a store and the compiler may overlap pairs
// (callgrind: about 4 % fewer instructions per automaton-step than views held locally). Every
// pointer names its own array; a kernel must not reach the same array by another way while it
// holds a view.
#pragma once

#include "mca/State.hpp"

#include <cstdint>

namespace mca::step {

struct PairView {
    const std::int32_t* __restrict i;
    const std::int32_t* __restrict j;
    PairState* __restrict state;
    std::uint8_t* __restrict active;
    const double* __restrict r0;
    const double* __restrict area;
    const double* __restrict q0i;
    const double* __restrict q0j;
    double* __restrict r;
    double* __restrict nx;
    double* __restrict ny;
    double* __restrict qi;
    double* __restrict qj;
    double* __restrict dEpsI;
    double* __restrict dEpsJ;
    double* __restrict dGamI;
    double* __restrict dGamJ;
    double* __restrict sI;
    double* __restrict sJ;
    double* __restrict tauI;
    double* __restrict tauJ;
    double* __restrict hgI;
    double* __restrict hgJ;
    double* __restrict sigma;
    double* __restrict tau;
    double* __restrict slipRate;
    double* __restrict fx;
    double* __restrict fy;
    double* __restrict torqueI;
    double* __restrict torqueJ;
    double* __restrict pathI;
    double* __restrict pathJ;

    explicit PairView(Pairs& p)
        : i(p.i.data()), j(p.j.data()), state(p.state.data()), active(p.active.data()),
          r0(p.r0.data()), area(p.area.data()), q0i(p.q0i.data()), q0j(p.q0j.data()), r(p.r.data()),
          nx(p.nx.data()), ny(p.ny.data()), qi(p.qi.data()), qj(p.qj.data()), dEpsI(p.dEpsI.data()),
          dEpsJ(p.dEpsJ.data()), dGamI(p.dGamI.data()), dGamJ(p.dGamJ.data()), sI(p.sI.data()),
          sJ(p.sJ.data()), tauI(p.tauI.data()), tauJ(p.tauJ.data()), hgI(p.hgI.data()),
          hgJ(p.hgJ.data()), sigma(p.sigma.data()), tau(p.tau.data()), slipRate(p.slipRate.data()),
          fx(p.fx.data()), fy(p.fy.data()), torqueI(p.torqueI.data()), torqueJ(p.torqueJ.data()),
          pathI(p.pathI.data()), pathJ(p.pathJ.data()) {}
};

struct AutomatonView {
    double* __restrict x;
    double* __restrict y;
    double* __restrict vx;
    double* __restrict vy;
    double* __restrict fx;
    double* __restrict fy;
    double* __restrict theta;
    double* __restrict omega;
    double* __restrict torque;
    const double* __restrict mass;
    const double* __restrict invMassX;
    const double* __restrict invMassY;
    const double* __restrict invInertia;
    const double* __restrict volume0;
    const std::uint16_t* __restrict material;
    const std::uint8_t* __restrict edge;
    std::uint8_t* __restrict cappedOnce;
    double* __restrict epsV;
    double* __restrict dEpsV;
    double* __restrict sigmaM;
    double* __restrict viscousQ;
    double* __restrict volSum;
    double* __restrict volOffset;
    double* __restrict returnFactor;
    double* __restrict vonMises;
    double* __restrict epsP;
    const double* __restrict xi;
    double* __restrict exx;
    double* __restrict eyy;
    double* __restrict exy;
    double* __restrict tangentK;

    explicit AutomatonView(Automata& a)
        : x(a.x.data()), y(a.y.data()), vx(a.vx.data()), vy(a.vy.data()), fx(a.fx.data()),
          fy(a.fy.data()), theta(a.theta.data()), omega(a.omega.data()), torque(a.torque.data()),
          mass(a.mass.data()), invMassX(a.invMassX.data()), invMassY(a.invMassY.data()),
          invInertia(a.invInertia.data()), volume0(a.volume0.data()), material(a.material.data()),
          edge(a.edge.data()), cappedOnce(a.cappedOnce.data()), epsV(a.epsV.data()),
          dEpsV(a.dEpsV.data()), sigmaM(a.sigmaM.data()), viscousQ(a.viscousQ.data()),
          volSum(a.volSum.data()), volOffset(a.volOffset.data()),
          returnFactor(a.returnFactor.data()), vonMises(a.vonMises.data()), epsP(a.epsP.data()),
          xi(a.xi.data()), exx(a.exx.data()), eyy(a.eyy.data()), exy(a.exy.data()),
          tangentK(a.tangentK.data()) {}
};

} // namespace mca::step
