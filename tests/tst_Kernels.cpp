// The SIMD kernels against the scalar ones they replace (docs/performance.md "SIMD with runtime
// dispatch"): the AVX2 trial-stress kernel must give the bits of the scalar loop on every pair,
// whatever its state (active or not, linked or not, an automaton without a strain fit), for any
// block start and length (the scalar loop takes the tail), with and without the hourglass forces
// and the many-body term. Two sources of pairs: synthetic blocks that hold every combination, and
// the state of the penetration scene after the impact (contacts, broken pairs). Skipped on a CPU
// without AVX2 (there the pass runs the scalar kernel alone).
#include "mca/SceneBuilder.hpp"
#include "mca/SceneIO.hpp"
#include "step/TrialKernels.hpp"

#include <QtTest>

#include <cmath>
#include <cstring>
#include <iterator>
#include <limits>
#include <random>
#include <tuple>
#include <vector>

using namespace mca;

namespace {

// Pairs written by the pass, compared bit for bit (and those it only reads, which must not move).
bool sameBits(const std::vector<double>& a, const std::vector<double>& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

// Index of the first pair where a and b differ, for the message.
std::size_t firstDifference(const std::vector<double>& a, const std::vector<double>& b) {
    for (std::size_t k = 0; k < a.size(); ++k)
        if (std::memcmp(&a[k], &b[k], sizeof(double)) != 0) return k;
    return a.size();
}

// The names of Pairs::doubleArrays(), in its order, for the messages.
const char* const kArrayNames[] = {
    "r0",    "area", "r",   "eps",     "epsRate", "sigma", "sigmaVisc", "nx",
    "ny",    "q0i",  "q0j", "qi",      "qj",      "dEpsI", "dEpsJ",     "dGamI",
    "dGamJ", "sI",   "sJ",  "tauI",    "tauJ",    "tau",   "slipRate",  "hgI",
    "hgJ",   "fx",   "fy",  "torqueI", "torqueJ", "pathI", "pathJ"};
static_assert(std::size(kArrayNames) == std::tuple_size_v<decltype(Pairs().doubleArrays())>);

// Runs both kernels on copies of (pairs, automata) and compares every per-pair array.
void compareKernels(const Pairs& pairs, const Automata& automata, const std::vector<double>& shear,
                    double vol, double h, std::size_t begin, std::size_t end) {
    Pairs scalar = pairs, simd = pairs;
    Automata as = automata, av = automata;
    step::trialBlockScalar(step::PairView(scalar), step::AutomatonView(as), shear.data(), vol, h,
                           begin, end);
    step::trialBlockAvx2(step::PairView(simd), step::AutomatonView(av), shear.data(), vol, h, begin,
                         end);
    const auto a = scalar.doubleArrays(), b = simd.doubleArrays();
    Pairs original = pairs;
    const auto before = original.doubleArrays();
    bool changed = false;
    for (std::size_t n = 0; n < a.size(); ++n) {
        if (!sameBits(*a[n], *b[n])) {
            const std::size_t k = firstDifference(*a[n], *b[n]);
            QFAIL(qPrintable(QString("Pairs::%1 differs at pair %2: scalar "
                                     "%3, AVX2 %4 (block %5-%6, vol %7, h %8)")
                                 .arg(kArrayNames[n])
                                 .arg(k)
                                 .arg((*a[n])[k], 0, 'g', 17)
                                 .arg((*b[n])[k], 0, 'g', 17)
                                 .arg(begin)
                                 .arg(end)
                                 .arg(vol)
                                 .arg(h)));
        }
        changed = changed || !sameBits(*a[n], *before[n]);
    }
    QVERIFY2(changed, "the scalar kernel changed nothing: the comparison would prove nothing");
    QVERIFY(scalar.state == simd.state && scalar.active == simd.active);
}

// Synthetic pairs on a few automata: every combination of active (0, 1, 2), state and NaN fit, in
// a random order, with values over several decades and both signs.
void synthetic(std::size_t n, std::uint32_t seed, Pairs& p, Automata& a,
               std::vector<double>& shear) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0), pos(0.5, 2.0);
    auto scaled = [&](double scale) { return scale * u(rng) * std::pow(10.0, 2.0 * u(rng)); };
    const std::size_t na = 37;
    a.resize(na);
    shear.resize(na);
    for (std::size_t m = 0; m < na; ++m) {
        shear[m] = 80e9 * pos(rng);
        a.dEpsV[m] = scaled(1e-4);
        a.tangentK[m] = 160e9 * pos(rng);
        const bool fit = m % 5 != 0;
        a.exx[m] = fit ? scaled(1e-3) : std::numeric_limits<double>::quiet_NaN();
        a.eyy[m] = fit ? scaled(1e-3) : std::numeric_limits<double>::quiet_NaN();
        a.exy[m] = fit ? scaled(1e-3) : std::numeric_limits<double>::quiet_NaN();
    }
    p.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
        p.i[k] = static_cast<std::int32_t>(rng() % na);
        p.j[k] = static_cast<std::int32_t>(rng() % na);
        p.active[k] = static_cast<std::uint8_t>(rng() % 3); // 2 counts as active, as in the loop
        p.state[k] = rng() % 3 == 0 ? PairState::Unlinked : PairState::Linked;
        const double angle = 3.2 * u(rng);
        p.nx[k] = std::cos(angle);
        p.ny[k] = std::sin(angle);
        p.area[k] = 0.5e-3 * pos(rng);
        p.q0i[k] = 0.25e-3 * pos(rng);
        p.q0j[k] = 0.25e-3 * pos(rng);
        p.qi[k] = p.q0i[k] * (1.0 + scaled(1e-3));
        p.qj[k] = p.q0j[k] * (1.0 + scaled(1e-3));
        for (auto* v : {&p.dEpsI, &p.dEpsJ, &p.dGamI, &p.dGamJ}) (*v)[k] = scaled(1e-4);
        for (auto* v : {&p.sI, &p.sJ, &p.tauI, &p.tauJ, &p.hgI, &p.hgJ}) (*v)[k] = scaled(1e8);
        for (auto* v : {&p.pathI, &p.pathJ}) (*v)[k] = scaled(1e-3);
    }
}

} // namespace

class tst_Kernels : public QObject {
    Q_OBJECT
private slots:
    void init();
    void trialSyntheticBlocks_data();
    void trialSyntheticBlocks();
    void trialPenetrationState();
};

void tst_Kernels::init() {
#if !MCA_STEP_AVX2
    QSKIP("not an x86 build: no AVX2 kernel");
#else
    if (!step::cpuHasAvx2())
        QSKIP("no AVX2 on this CPU (or MCA_SIMD=off): the passes run the scalar kernels");
#endif
}

void tst_Kernels::trialSyntheticBlocks_data() {
    QTest::addColumn<double>("vol");
    QTest::addColumn<double>("h");
    for (const double vol : {1.0 / 3.0, 0.0})
        for (const double h : {0.1, 0.0, -0.5, 1.0})
            QTest::addRow("vol %g, h %g", vol, h) << vol << h;
}

void tst_Kernels::trialSyntheticBlocks() {
#if MCA_STEP_AVX2
    QFETCH(double, vol);
    QFETCH(double, h);
    Pairs p;
    Automata a;
    std::vector<double> shear;
    synthetic(1031, 7u, p, a, shear);
    // Starts on and off the vector width, tails of 0-3 pairs, a block shorter than one vector.
    const std::size_t spans[][2] = {{0, 1031}, {1, 1030}, {3, 515}, {512, 1024}, {5, 7}, {8, 8}};
    for (const auto& s : spans) {
        if (s[0] == s[1]) continue;
        compareKernels(p, a, shear, vol, h, s[0], s[1]);
        if (QTest::currentTestFailed()) return;
    }
#endif
}

// The state of the penetration scene (d = 1 mm) some way into the impact: plastic, broken and
// contact pairs, the many-body term and the hourglass forces of the shipped scene.
void tst_Kernels::trialPenetrationState() {
#if MCA_STEP_AVX2
    SceneDesc scene = loadScene(MCA_SOURCE_DIR "/resources/scenes/penetration.json");
    scene.solver.automatonSize = 1e-3;
    auto sim = buildSimulation(scene);
    for (int k = 0; k < 400 && !sim->stopped(); ++k) sim->step();
    QVERIFY(!sim->stopped());
    QVERIFY2(sim->brokenPairs() > 0 && sim->contactPairs() > 0,
             "the state should hold broken and contact pairs");
    QVERIFY(sim->config.hourglass > 0.0 && sim->config.manyBody);
    std::vector<double> shear(sim->automata.size());
    for (std::size_t m = 0; m < shear.size(); ++m)
        shear[m] = sim->materials[sim->automata.material[m]].shearModulus;
    compareKernels(sim->pairs, sim->automata, shear, 1.0 / 3.0, sim->config.hourglass, 0,
                   sim->pairs.size());
    compareKernels(sim->pairs, sim->automata, shear, 1.0 / 3.0, 0.0, 0, sim->pairs.size());
#endif
}

QTEST_GUILESS_MAIN(tst_Kernels)
#include "tst_Kernels.moc"
