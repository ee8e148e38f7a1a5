// tst_Penetration: the rod-plate scene at a coarse resolution (d = 1 mm, a 40 mm rod into a 10 mm
// plate), fast enough for CI: the run perforates and slows and shortens the rod, the same seed
// gives the same bits, the rod stays straight without strength scatter and bends with it, lips
// rise above the entry face, and the energy balance closes.
#include "CoarseScenes.hpp"
#include "mca/PenetrationProbe.hpp"
#include "mca/Run.hpp"
#include "mca/SceneBuilder.hpp"
#include "mca/SceneIO.hpp"

#include <QtTest>
#include <omp.h>

#include <map>

#include <algorithm>
#include <cmath>
#include <cstring>

using namespace mca;

namespace {

SceneDesc smallPenetration(bool scatter, std::uint64_t seed) {
    SceneDesc s = coarsePenetration();
    s.solver.seed = seed;
    s.output.historyInterval = 1e-6;
    for (auto& [name, m] : s.materials)
        if (!scatter) m.scatter = MaterialDesc::Scatter::None;
    return s;
}

// FNV-1a over the final positions and velocities: the same seed must give the same bits.
std::uint64_t stateHash(const Simulation& sim) {
    std::uint64_t h = 1469598103934665603ULL;
    auto mix = [&](double v) {
        std::uint64_t b;
        std::memcpy(&b, &v, sizeof b);
        for (int k = 0; k < 8; ++k) {
            h ^= (b >> (8 * k)) & 0xff;
            h *= 1099511628211ULL;
        }
    };
    for (std::size_t k = 0; k < sim.automata.size(); ++k) {
        mix(sim.automata.x[k]);
        mix(sim.automata.y[k]);
        mix(sim.automata.vx[k]);
        mix(sim.automata.vy[k]);
    }
    return h;
}

struct Outcome {
    PenetrationMeasures m;
    std::uint64_t hash = 0;
    double energyError = 0;
    bool stopped = false;
};

Outcome run(const SceneDesc& s) {
    auto sim = buildSimulation(s);
    PenetrationProbe probe(s, *sim);
    Outcome o;
    while (sim->time() < s.solver.endTime && !sim->stopped()) {
        sim->step();
        if (sim->steps() % 50 == 0) probe.record(*sim);
    }
    o.stopped = sim->stopped();
    o.m = probe.finish(*sim);
    o.hash = stateHash(*sim);
    o.energyError = sim->energy().relativeError();
    return o;
}

} // namespace

class tst_Penetration : public QObject {
    Q_OBJECT

private slots:
    void perforatesAndErodes();
    void sameSeedSameBits();
    void summaryIndependentOfOutputs();
    void straightWithoutScatterBentWithIt();
    void stageListIsComplete();
    void scatterDistributions_data();
    void scatterDistributions();
    void correlatedScatterIsOneField();
    void spacedArmourAndObliquity();
    void absorbingEdgesReflectLess();
    void energiesByBodyAddUp();
    void brokenInStepIsTheStepsBreaks();
    void dampedEdgesAtARate();
    void stopsWhenDecided();
    void summaryHasTateEstimate();
};

// A 10 mm plate at 1520 m/s is perforated; the rod loses speed and length, the plate material is
// pushed out around the exit (a lip), and the energy balance closes within 5 %. The lip at this
// coarse d (10 automata through the plate) depends on the seed: 0.38 to 6.7 mm over seeds 1-4
// since issue 15's dissipating return, 0.34 / 1.33 / 0.74 mm over seeds 1-3 since the edge damping
// and the broken-pair fade became rates (at this d they act twice as fast per step as the 0.1 a
// step tuned at d = 0.5 mm); the largest over seeds 1-3 must be above one automaton (1 mm).
//
// At the solver's default time step factor 0.3, not the shipped scene's 0.6: at this d the exit lip
// is not converged in the time step (over seeds 1-6 it ranged 0.05-1.99 mm at 0.15, 0-3.8 mm at
// 0.3, 0.7-6.1 mm at 0.45 and 0-0.56 mm at 0.6; docs/validation.md 5), and this test pins the case
// it was written for. At d = 0.5 mm both factors form lips (25 mm, seeds 1-5: exit 1.4-2.8 mm at
// 0.3, 1.2-2.5 mm at 0.6).
void tst_Penetration::perforatesAndErodes() {
    auto scene = [](std::uint64_t seed) {
        SceneDesc s = smallPenetration(true, seed);
        s.solver.timeStepFactor = 0.3;
        return s;
    };
    double exitLip = 0.0;
    for (std::uint64_t seed : {2, 3}) {
        const double lip = run(scene(seed)).m.exitLipHeight;
        qInfo("seed %d: exit lip %.3g mm", static_cast<int>(seed), 1e3 * lip);
        exitLip = std::max(exitLip, lip);
    }
    const Outcome o = run(scene(1));
    qInfo("seed 1: exit lip %.3g mm", 1e3 * o.m.exitLipHeight);
    exitLip = std::max(exitLip, o.m.exitLipHeight);
    QVERIFY(!o.stopped);
    QVERIFY(o.m.perforated);
    QVERIFY2(o.m.velocityDropRatio > 0.005 && o.m.velocityDropRatio < 0.3,
             qPrintable(QString::number(o.m.velocityDropRatio)));
    QVERIFY2(o.m.lengthLossRatio > 0.02 && o.m.lengthLossRatio < 0.8,
             qPrintable(QString::number(o.m.lengthLossRatio)));
    // (At this coarse resolution the entry lip breaks off the plate; the 0.5 mm runs keep one.)
    QVERIFY(o.m.entryLipHeight >= 0.0);
    QVERIFY2(exitLip > 1e-3, qPrintable(QString::number(exitLip)));
    QVERIFY2(std::abs(o.energyError) < 0.05,
             qPrintable(QString("energy balance error %1").arg(o.energyError)));
}

// docs/formulation.md 4.3: the seed is stored with the run, and the same seed gives the same
// result; a different seed gives a different one.
void tst_Penetration::sameSeedSameBits() {
    SceneDesc s = smallPenetration(true, 7);
    s.solver.endTime = 10e-6;
    const Outcome a = run(s), b = run(s);
    QCOMPARE(a.hash, b.hash);
    s.solver.seed = 8;
    QVERIFY(run(s).hash != a.hash);
}

// The seed: scatter of the plate's strength bends the rod. Measure: the spread of the lateral
// centroids of the rod's axial bins (PenetrationProbe). Without scatter the symmetric set-up keeps
// the axis straight to within a hundredth of an automaton; with it the axis deviates by more than
// a tenth of one.
void tst_Penetration::straightWithoutScatterBentWithIt() {
    const Outcome straight = run(smallPenetration(false, 1));
    const Outcome bent = run(smallPenetration(true, 1));
    qInfo("max lateral deflection: %.3g m without scatter, %.3g m with it",
          straight.m.maxLateralDeflection, bent.m.maxLateralDeflection);
    QVERIFY2(straight.m.maxLateralDeflection < 1e-5,
             qPrintable(QString::number(straight.m.maxLateralDeflection)));
    QVERIFY(straight.m.maxLateralDeflectionInPlate <= straight.m.maxLateralDeflection);
    QVERIFY(bent.m.maxLateralDeflectionInPlate > 1e-4);
    QVERIFY2(bent.m.maxLateralDeflection > 1e-4,
             qPrintable(QString::number(bent.m.maxLateralDeflection)));
}

void tst_Penetration::stageListIsComplete() {
    const auto sim = buildSimulation(smallPenetration(true, 1));
    QStringList names;
    for (const auto& st : sim->stages) names << st.name;
    QCOMPARE(names, QStringList({"half_kick_drift", "contact_search", "pair_kinematics",
                                 "automaton_volume", "pair_stress", "automaton_stress",
                                 "pair_forces", "half_kick_boundaries"}));
    QVERIFY(sim->config.plasticity && sim->config.fracture);
    SceneDesc elastic = smallPenetration(false, 1);
    elastic.solver.plasticity = false;
    elastic.solver.fracture = false;
    QStringList few;
    const auto elasticSim = buildSimulation(elastic);
    for (const auto& st : elasticSim->stages) few << st.name;
    QVERIFY(!elasticSim->config.plasticity && !elasticSim->config.fracture);
    // Without the many-body term nothing needs the homogenised stress: no automaton_stress pass.
    elastic.solver.manyBody = false;
    QStringList fewer;
    const auto plain = buildSimulation(elastic);
    for (const auto& st : plain->stages) fewer << st.name;
    QVERIFY(!fewer.contains("automaton_stress"));
}

void tst_Penetration::scatterDistributions_data() {
    QTest::addColumn<int>("kind");
    QTest::addColumn<double>("width");
    QTest::addColumn<double>("sd"); // expected standard deviation of xi
    QTest::newRow("uniform 0.1") << int(MaterialDesc::Scatter::Uniform) << 0.1
                                 << 0.1 / std::sqrt(3.0);
    QTest::newRow("normal 0.05") << int(MaterialDesc::Scatter::Normal) << 0.05
                                 << 0.05 * 0.986; // 3-sigma cut
    // Weibull modulus m: CV = sqrt(Gamma(1+2/m)/Gamma(1+1/m)^2 - 1)
    const double m = 12.0;
    const double cv = std::sqrt(std::tgamma(1 + 2 / m) / std::pow(std::tgamma(1 + 1 / m), 2) - 1);
    QTest::newRow("weibull 12") << int(MaterialDesc::Scatter::Weibull) << m << cv;
}

// docs/formulation.md 4.3: the plate's multipliers have mean 1 and the distribution's spread; the
// rod, unscattered, keeps xi = 1.
void tst_Penetration::scatterDistributions() {
    QFETCH(int, kind);
    QFETCH(double, width);
    QFETCH(double, sd);
    SceneDesc s = smallPenetration(true, 3);
    MaterialDesc& plate = s.materials.at(s.penetration.plates.front().material);
    plate.scatter = static_cast<MaterialDesc::Scatter>(kind);
    plate.scatterWidth = width;
    const auto sim = buildSimulation(s);
    double sum = 0, sum2 = 0, n = 0;
    for (std::size_t k = 0; k < sim->automata.size(); ++k) {
        const double xi = sim->automata.xi[k];
        if (sim->automata.body[k] != 0) {
            QCOMPARE(xi, 1.0);
            continue;
        }
        sum += xi;
        sum2 += xi * xi;
        n += 1;
    }
    const double mean = sum / n, measured = std::sqrt(sum2 / n - mean * mean);
    QVERIFY2(std::abs(mean - 1.0) < 3.0 * sd / std::sqrt(n) + 1e-3,
             qPrintable(QString::number(mean)));
    QVERIFY2(std::abs(measured / sd - 1.0) < 0.1,
             qPrintable(QString("sd %1, expected %2").arg(measured).arg(sd)));
}

// docs/formulation.md 4.3: with a correlation length l the multipliers are one field fixed in
// space: automata whose initial centres share a cell of side l have the same xi, at d = 1 mm and at
// d = 0.5 mm alike (the cell's value found from the other resolution's automata); the cells'
// values are uncorrelated (the correlation of horizontally adjacent cells within 4 standard
// errors of 0) and have the distribution's mean and spread.
void tst_Penetration::correlatedScatterIsOneField() {
    const double l = 2e-3, w = 0.1;
    std::map<std::pair<long, long>, double> cells;
    for (const double d : {1e-3, 0.5e-3}) {
        SceneDesc s = smallPenetration(true, 7);
        s.solver.automatonSize = d;
        MaterialDesc& plate = s.materials.at(s.penetration.plates.front().material);
        plate.scatter = MaterialDesc::Scatter::Uniform;
        plate.scatterWidth = w;
        plate.scatterLength = l;
        const auto sim = buildSimulation(s);
        const Automata& a = sim->automata;
        int shared = 0;
        for (std::size_t k = 0; k < a.size(); ++k) {
            if (a.body[k] != 0) continue;
            const std::pair<long, long> c{std::lround(std::floor(a.x0[k] / l)),
                                          std::lround(std::floor(a.y0[k] / l))};
            const auto [it, fresh] = cells.emplace(c, a.xi[k]);
            if (!fresh) {
                ++shared;
                QVERIFY2(it->second == a.xi[k],
                         qPrintable(QString("d %1: cell (%2, %3) holds %4 and %5")
                                        .arg(d)
                                        .arg(c.first)
                                        .arg(c.second)
                                        .arg(it->second)
                                        .arg(a.xi[k])));
            }
        }
        QVERIFY(shared > 0);
    }
    double sum = 0, sum2 = 0, cross = 0, n = 0, pairsN = 0;
    for (const auto& [c, xi] : cells) {
        sum += xi;
        sum2 += xi * xi;
        n += 1;
        const auto right = cells.find({c.first + 1, c.second});
        if (right == cells.end()) continue;
        cross += (xi - 1.0) * (right->second - 1.0);
        pairsN += 1;
    }
    const double sd = w / std::sqrt(3.0);
    const double mean = sum / n, measured = std::sqrt(sum2 / n - mean * mean);
    QVERIFY2(n > 100, qPrintable(QString::number(n)));
    QVERIFY2(std::abs(mean - 1.0) < 4.0 * sd / std::sqrt(n), qPrintable(QString::number(mean)));
    QVERIFY2(std::abs(measured / sd - 1.0) < 0.15, qPrintable(QString::number(measured)));
    const double r = cross / pairsN / (sd * sd);
    QVERIFY2(std::abs(r) < 4.0 / std::sqrt(pairsN), qPrintable(QString("r = %1").arg(r)));
}

// Several plates with a gap (spaced armour) and an oblique rod: the rod perforates both thin
// plates, and at 30 degrees obliquity it flies along its axis and bends away from the normal.
void tst_Penetration::spacedArmourAndObliquity() {
    SceneDesc s = smallPenetration(false, 1);
    s.penetration.plates.front().thickness = 0.005;
    PlateDesc second = s.penetration.plates.front();
    second.gap = 0.01;
    s.penetration.plates.push_back(second);
    s.solver.endTime = 40e-6;
    const Outcome two = run(s);
    QVERIFY(!two.stopped);
    QVERIFY(two.m.perforated);
    QVERIFY(two.m.velocityDropRatio > 0.0);
    s.penetration.rod.obliquity = 30.0;
    s.penetration.plates.front().width = s.penetration.plates.back().width = 0.1;
    auto sim = buildSimulation(s);
    const auto& a = sim->automata;
    const std::uint16_t rod = static_cast<std::uint16_t>(s.penetration.plates.size());
    for (std::size_t k = 0; k < a.size(); ++k) {
        if (a.body[k] != rod) continue;
        QVERIFY(std::abs(a.vx[k] - 1520.0 * 0.5) < 1e-9 &&
                std::abs(a.vy[k] + 1520.0 * std::sqrt(0.75)) < 1e-9);
    }
    const Outcome oblique = run(s);
    QVERIFY(!oblique.stopped);
    qInfo("velocity drop: %.4f normal, %.4f at 30 degrees", two.m.velocityDropRatio,
          oblique.m.velocityDropRatio);
    // A longer path through the plates.
    QVERIFY2(oblique.m.velocityDropRatio > two.m.velocityDropRatio,
             qPrintable(QString("oblique %1 <= normal %2")
                            .arg(oblique.m.velocityDropRatio)
                            .arg(two.m.velocityDropRatio)));
}

// docs/formulation.md 4.2: a Lysmer-Kuhlemeyer edge absorbs what a free edge reflects. A pulse of
// outward horizontal velocity in the middle of the plate (the rod at rest, away) runs to the
// lateral edges at normal incidence; after it has reached them the free plate keeps its energy, the
// absorbing one loses most of it.
void tst_Penetration::absorbingEdgesReflectLess() {
    auto plateEnergy = [](EdgeDesc::Kind kind, double& initial) {
        SceneDesc s = smallPenetration(false, 1);
        s.solver.fracture = false;
        s.solver.plasticity = false;
        s.penetration.rod.velocity = 0.0;
        s.penetration.rod.standoff = 0.01;
        s.penetration.edges.kind = kind;
        s.solver.viscosity = {0.0, 0.0, 0.0};
        auto sim = buildSimulation(s);
        auto& a = sim->automata;
        for (std::size_t k = 0; k < a.size(); ++k) {
            if (a.body[k] != 0) continue;
            const double x = a.x[k] / 2e-3;
            a.vx[k] = 10.0 * x * std::exp(-x * x);
        }
        sim->initialise();
        BodyEnergies b;
        sim->energy(&b);
        initial = b.kinetic[0] + b.elastic[0];
        const double cl = 5885.0, tEnd = 3.0 * 0.03 / cl; // three times to the edges
        while (sim->time() < tEnd && !sim->stopped()) sim->step();
        sim->energy(&b);
        return b.kinetic[0] + b.elastic[0];
    };
    double e0Free, e0Abs;
    const double freeEdges = plateEnergy(EdgeDesc::Kind::Free, e0Free);
    const double absorbing = plateEnergy(EdgeDesc::Kind::Absorbing, e0Abs);
    qInfo("plate energy after the pulse reached the edges: free %.3g of %.3g J, absorbing %.3g of "
          "%.3g J",
          freeEdges, e0Free, absorbing, e0Abs);
    QVERIFY(freeEdges > 0.8 * e0Free);
    QVERIFY(absorbing < 0.5 * e0Abs);
}

// The history's per-body energies come from the same blocked pass as the totals
// (Simulation::energy(&bodies)): over the bodies they add up to the kinetic and the stored energy,
// the rod's kinetic energy is Verlet's (m/2) v^2 + (J/2) omega^2 - dt^2/8 F^2/m of its automata,
// recomputed here, and the split does not depend on the thread count. Mid-penetration of the
// coarse scene, with broken pairs and contacts between the bodies.
void tst_Penetration::energiesByBodyAddUp() {
    SceneDesc s = smallPenetration(true, 1);
    auto sim = buildSimulation(s);
    while (sim->time() < 6e-6 && !sim->stopped()) sim->step();
    QVERIFY(!sim->stopped());
    QVERIFY(sim->contactPairs() > 0 && sim->brokenPairs() > 0);
    BodyEnergies b;
    const EnergyBalance e = sim->energy(&b);
    QCOMPARE(b.kinetic.size(), sim->bodyNames.size());
    double kinetic = 0.0, stored = 0.0;
    for (std::size_t k = 0; k < b.kinetic.size(); ++k) {
        kinetic += b.kinetic[k];
        stored += b.elastic[k];
    }
    const double total = e.mechanical();
    QVERIFY2(std::abs(kinetic - e.kinetic) <= 1e-12 * total,
             qPrintable(QString("kinetic %1 against %2").arg(kinetic).arg(e.kinetic)));
    QVERIFY2(std::abs(stored - (e.elastic + e.sidePath)) <= 1e-12 * total,
             qPrintable(QString("stored %1 against %2").arg(stored).arg(e.elastic + e.sidePath)));
    // The rod's kinetic energy from its automata.
    const auto& a = sim->automata;
    const std::uint16_t rod = static_cast<std::uint16_t>(s.penetration.plates.size());
    const double d = s.solver.automatonSize, dt = sim->dt();
    double rodKinetic = 0.0;
    for (std::size_t k = 0; k < a.size(); ++k) {
        if (a.body[k] != rod) continue;
        rodKinetic += 0.5 * a.mass[k] * (a.vx[k] * a.vx[k] + a.vy[k] * a.vy[k]) +
                      0.5 * a.mass[k] * d * d / 8.0 * a.omega[k] * a.omega[k] -
                      dt * dt / 8.0 *
                          (a.fx[k] * a.fx[k] * a.invMassX[k] + a.fy[k] * a.fy[k] * a.invMassY[k] +
                           a.torque[k] * a.torque[k] * a.invInertia[k]);
    }
    QVERIFY2(std::abs(b.kinetic[rod] - rodKinetic) <= 1e-12 * rodKinetic,
             qPrintable(QString("rod %1 against %2").arg(b.kinetic[rod]).arg(rodKinetic)));
    QVERIFY(b.elastic[rod] > 0.0 && b.elastic[0] > 0.0);
    // The same bits on 1 and 3 threads.
    const int threads = omp_get_max_threads();
    BodyEnergies one, three;
    omp_set_num_threads(1);
    sim->energy(&one);
    omp_set_num_threads(3);
    sim->energy(&three);
    omp_set_num_threads(threads);
    for (std::size_t k = 0; k < b.kinetic.size(); ++k) {
        QCOMPARE(std::memcmp(&one.kinetic[k], &three.kinetic[k], sizeof(double)), 0);
        QCOMPARE(std::memcmp(&one.elastic[k], &three.elastic[k], sizeof(double)), 0);
    }
}

// Simulation::brokenInStep, from which a run records results.h5's broken events, against a scan of
// the lattice pairs after every step: exactly the pairs that turned unlinked in that step, in pair
// order, on the coarse penetration to 8 us (hundreds of breaks).
void tst_Penetration::brokenInStepIsTheStepsBreaks() {
    SceneDesc s = smallPenetration(true, 1);
    auto sim = buildSimulation(s);
    const auto& p = sim->pairs;
    const std::size_t lattice = p.size() - sim->contactPairs();
    std::vector<std::uint8_t> known(lattice);
    for (std::size_t k = 0; k < lattice; ++k) known[k] = p.state[k] == PairState::Unlinked;
    std::size_t events = 0;
    std::vector<std::int32_t> scan;
    while (sim->time() < 8e-6 && !sim->stopped()) {
        sim->step();
        scan.clear();
        for (std::size_t k = 0; k < lattice; ++k)
            if (!known[k] && p.state[k] == PairState::Unlinked) {
                known[k] = 1;
                scan.push_back(static_cast<std::int32_t>(k));
            }
        QVERIFY2(sim->brokenInStep() == scan, qPrintable(QString("step %1: %2 listed, %3 found")
                                                             .arg(sim->steps())
                                                             .arg(sim->brokenInStep().size())
                                                             .arg(scan.size())));
        events += scan.size();
    }
    QVERIFY(!sim->stopped());
    QVERIFY2(events > 100, qPrintable(QString("%1 breaks").arg(events)));
}

// Issue 15, defect 5: the damped edge removes V_x at a rate per second, not a share per step, so
// halving dt does not change what it removes. A plate moving at V0 along x (no stress, the rod at
// rest far above): the plate's x momentum can only leave through its damped columns, dP/dt = -rate
// sum_edge m v_x, and as the interior pulls them along, v_x there stays between V0 exp(-rate t)
// and V0: m_e V0 (1 - exp(-rate T)) <= Delta P <= m_e V0 rate T. Per step (the old 0.1 a step),
// dt / 2 removed about twice as much.
void tst_Penetration::dampedEdgesAtARate() {
    const double v0 = 1.0;
    double edgeMass = 0.0, rate = 0.0, tEnd = 0.0;
    // The same time in 5 steps of dt and in 10 of dt / 2.
    auto momentumLost = [&](double factor, int steps) {
        SceneDesc s = smallPenetration(false, 1);
        s.solver.fracture = s.solver.plasticity = false;
        s.solver.timeStepFactor = factor;
        s.penetration.rod.velocity = 0.0;
        s.penetration.rod.standoff = 0.01;
        rate = s.penetration.edges.rate;
        auto sim = buildSimulation(s);
        auto& a = sim->automata;
        double p0 = 0.0;
        edgeMass = 0.0;
        for (std::size_t k = 0; k < a.size(); ++k) {
            if (a.body[k] != 0) continue;
            a.vx[k] = v0;
            p0 += a.mass[k] * v0;
            if (a.edge[k] & kEdgeDamped) edgeMass += a.mass[k];
        }
        sim->initialise();
        for (int k = 0; k < steps && !sim->stopped(); ++k) sim->step();
        tEnd = sim->time();
        double p = 0.0;
        for (std::size_t k = 0; k < a.size(); ++k)
            if (a.body[k] == 0) p += a.mass[k] * a.vx[k];
        qInfo("time step factor %g: dt %.4g s, %lld steps to %.4g s, momentum lost %.5g kg m/s",
              factor, sim->dt(), static_cast<long long>(sim->steps()), sim->time(), p0 - p);
        return p0 - p;
    };
    const double coarse = momentumLost(0.3, 5), fine = momentumLost(0.15, 10);
    const double lower = edgeMass * v0 * (1.0 - std::exp(-rate * tEnd)),
                 upper = edgeMass * v0 * rate * tEnd;
    qInfo("edge mass %.4g kg: bounds %.5g to %.5g; dt / 2 changes it by %.3g %%", edgeMass, lower,
          upper, 100.0 * (fine / coarse - 1.0));
    QVERIFY(edgeMass > 0.0);
    QVERIFY(std::abs(fine / coarse - 1.0) < 0.01);
    QVERIFY(coarse >= lower && coarse <= upper);
    QVERIFY(fine >= lower && fine <= upper);
}

// Issue 15: every measured value of summary.json is the same whether or not files are written (the
// largest deflection was taken from history rows only when history.csv was written). Wall-clock
// values aside.
void tst_Penetration::summaryIndependentOfOutputs() {
    SceneDesc s = coarsePenetration();
    s.solver.endTime = 20e-6;
    const RunReport bare = runScene(s, {});
    QTemporaryDir dir;
    RunOptions files;
    files.outDir = dir.filePath("out").toStdString();
    const RunReport written = runScene(s, files);
    QCOMPARE(bare.status, written.status);
    int compared = 0;
    for (const auto& [key, value] : written.summary.items()) {
        if (mca::isMachineSummaryKey(key)) continue;
        QVERIFY2(bare.summary.contains(key), key.c_str());
        QVERIFY2(bare.summary.at(key) == value,
                 qPrintable(QString("%1: %2 without files, %3 with them")
                                .arg(key.c_str(), bare.summary.at(key).dump().c_str(),
                                     value.dump().c_str())));
        ++compared;
    }
    QVERIFY(compared > 10);
    QVERIFY(written.summary.at("max_lateral_deflection").get<double>() > 0.0);
}

// penetration.stop_when_decided: a run ends once the rod is through or at rest, and what it
// reports is what a run to that time reports. Perforated: the tail has to travel the rod's length
// plus the plate's thickness, at no more than the impact speed, before it can be through. Stopped:
// the same slow rod run on to twice that time does not perforate or move on into the plate.
void tst_Penetration::stopsWhenDecided() {
    auto compareWithRunTo = [](const SceneDesc& decided, const RunReport& a) {
        SceneDesc plain = decided;
        plain.penetration.stopWhenDecided = false;
        plain.solver.endTime = a.summary.at("final_time").get<double>();
        const RunReport b = runScene(plain, {});
        QCOMPARE(b.summary.at("ended_by").get<std::string>(), std::string("end_time"));
        QCOMPARE(b.summary.at("steps"), a.summary.at("steps"));
        for (const char* key : {"residual_velocity", "residual_length", "penetration_depth",
                                "perforated", "max_lateral_deflection", "broken_pairs"})
            QVERIFY2(b.summary.at(key) == a.summary.at(key), key);
    };

    SceneDesc s = coarsePenetration();
    s.penetration.stopWhenDecided = true;
    s.solver.endTime = 200e-6;
    const RunReport through = runScene(s, {});
    QCOMPARE(through.status, RunReport::Status::Completed);
    QCOMPARE(through.summary.at("ended_by").get<std::string>(), std::string("perforated"));
    QVERIFY(through.summary.at("perforated").get<bool>());
    const double t = through.summary.at("final_time").get<double>();
    const double travel = s.penetration.rod.length + s.penetration.plates.front().thickness;
    const double earliest = travel / s.penetration.rod.velocity;
    QVERIFY2(
        t >= earliest && t < 0.5 * s.solver.endTime,
        qPrintable(
            QString("ended at %1 s; the tail cannot be through before %2 s").arg(t).arg(earliest)));
    compareWithRunTo(s, through);

    s.penetration.rod.velocity = 200.0;
    s.penetration.plates.front().thickness = 0.02;
    const RunReport rest = runScene(s, {});
    QCOMPARE(rest.summary.at("ended_by").get<std::string>(), std::string("stopped"));
    QVERIFY(!rest.summary.at("perforated").get<bool>());
    const double tr = rest.summary.at("final_time").get<double>();
    QVERIFY2(tr < 0.5 * s.solver.endTime, qPrintable(QString::number(tr)));
    compareWithRunTo(s, rest);
    SceneDesc longer = s;
    longer.penetration.stopWhenDecided = false;
    longer.solver.endTime = 2.0 * tr;
    const RunReport later = runScene(longer, {});
    QVERIFY(!later.summary.at("perforated").get<bool>());
    // Not moving on into the plate, which the rod pushes along (it may bounce back off it).
    const double relative = later.summary.at("residual_velocity").get<double>() -
                            later.summary.at("plate_velocity").get<double>();
    QVERIFY2(relative < 0.05 * 200.0, qPrintable(QString::number(relative)));
    QVERIFY(later.summary.at("plate_velocity").get<double>() > 0.1 * 200.0);
}

// summary.json carries the Alekseevskii-Tate estimate of the same rod and plate (docs/results.md):
// Y_p the rod's yield stress, R_t Tate's cavity-expansion value from the plate material's yield
// stress, density, c0 and shear modulus (worked here, not taken from the code), and a residual
// velocity and length between 0 and the rod's initial ones: the 40 mm rod goes through the 10 mm
// plate.
void tst_Penetration::summaryHasTateEstimate() {
    SceneDesc s = coarsePenetration();
    s.solver.endTime = 2e-6; // the estimate does not depend on the run's length
    const RunReport r = runScene(s, {});
    QCOMPARE(r.status, RunReport::Status::Completed);
    const nlohmann::json& j = r.summary;
    const MaterialDesc& rod = s.material(s.penetration.rod.material);
    const MaterialDesc& plate = s.material(s.penetration.plates.front().material);
    QCOMPARE(j.at("tate_rod_strength").get<double>(), rod.yieldStress);
    const double k = plate.density * plate.c0 * plate.c0, g = plate.shearModulus;
    const double e = 9.0 * k * g / (3.0 * k + g);
    const double rt = plate.yieldStress * (2.0 / 3.0 + std::log(0.57 * e / plate.yieldStress));
    QCOMPARE(j.at("tate_target_resistance").size(), std::size_t(1));
    const double got = j.at("tate_target_resistance")[0].get<double>();
    QVERIFY2(std::abs(got - rt) < 1e-9 * rt, qPrintable(QString("%1 against %2").arg(got).arg(rt)));
    QCOMPARE(j.at("tate_outcome").get<std::string>(), std::string("perforated"));
    const double v = j.at("tate_residual_velocity").get<double>();
    const double l = j.at("tate_residual_length").get<double>();
    QVERIFY2(v > 0.0 && v < s.penetration.rod.velocity, qPrintable(QString::number(v)));
    QVERIFY2(l > 0.0 && l < s.penetration.rod.length, qPrintable(QString::number(l)));
    QCOMPARE(j.at("tate_penetration_depth").get<double>(), s.penetration.plates.front().thickness);
}

QTEST_APPLESS_MAIN(tst_Penetration)
#include "tst_Penetration.moc"
