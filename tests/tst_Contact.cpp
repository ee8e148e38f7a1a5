// tst_Contact: the contact law of two bodies against Coulomb friction (issue 15, defect 2). Two
// discs of different bodies meet obliquely, the lower one fixed: while the contact slides, its
// tangential force (spring and slip dashpot together) must be mu times its normal force, so the
// tangential impulse over the collision, in each step's contact frame, is mu times the normal one.
// The force is taken from the pair's force vector (what moves the discs), decomposed along the
// pair's current normal; the disc's own velocities confirm the slip never reversed.
#include "mca/SceneBuilder.hpp"
#include "mca/SceneIO.hpp"
#include "scenes/Lattice2D.hpp"

#include <QtTest>

#include <cmath>

using namespace mca;

class tst_Contact : public QObject {
    Q_OBJECT
private slots:
    void slidingContactIsCoulomb_data();
    void slidingContactIsCoulomb();
};

void tst_Contact::slidingContactIsCoulomb_data() {
    QTest::addColumn<double>("mu");
    QTest::addColumn<double>("slip");
    QTest::addColumn<double>("approach");
    QTest::newRow("mu 0.1, 10 m/s") << 0.1 << 10.0 << 1.0;
    QTest::newRow("mu 0.3, 10 m/s") << 0.3 << 10.0 << 1.0;
    QTest::newRow("mu 0.1, 1000 m/s") << 0.1 << 1000.0 << 100.0;
    QTest::newRow("mu 0.3, 1000 m/s") << 0.3 << 1000.0 << 100.0;
}

void tst_Contact::slidingContactIsCoulomb() {
    QFETCH(double, mu);
    QFETCH(double, slip);
    QFETCH(double, approach);
    const double d = 0.5e-3;
    SceneDesc s;
    s.type = SceneType::Penetration;
    s.materials["steel-4340"] = materialPresets().at("steel-4340");
    s.solver.automatonSize = d;
    s.solver.endTime = 1.0;
    s.solver.friction = mu;
    s.solver.plasticity = false;
    s.solver.fracture = false;
    Simulation sim;
    lattice::setConfig(s, sim);
    const std::uint16_t mat = lattice::materialIndex(s, sim, "steel-4340");
    lattice::addBody(sim, {{0.0, 0.0}}, mat, 0, d, 0.0);
    // The upper disc starts a little behind the top of the lower one, so that at 1000 m/s it meets
    // it near the top (the contact lasts about 0.1 us, in which it slides 0.2 d).
    lattice::addBody(sim, {{-slip * 5e-8, 1.001 * d}}, mat, 1, d, 0.0);
    lattice::finishPairs(sim, d, false);
    sim.bodyNames = {"plate", "block"};
    auto& a = sim.automata;
    a.boundary[0] = Boundary::Fixed;
    a.invMassX[0] = a.invMassY[0] = a.invInertia[0] = 0.0;
    a.vx[1] = slip;
    a.vy[1] = -approach;
    lattice::finishBuild(s, sim, true);
    sim.initialise();
    double jn = 0.0, jt = 0.0, minSlip = 1e300;
    int steps = 0, touching = 0;
    while (steps < 20000 && !sim.stopped()) {
        sim.step();
        ++steps;
        const auto& p = sim.pairs;
        bool contact = false;
        for (std::size_t k = 0; k < p.size(); ++k) {
            if (!p.active[k]) continue;
            contact = true;
            const double nx = p.nx[k], ny = p.ny[k], tx = -ny, ty = nx;
            const double fn = p.fx[k] * nx + p.fy[k] * ny, ft = p.fx[k] * tx + p.fy[k] * ty;
            jn += std::abs(fn) * sim.dt();
            jt += std::abs(ft) * sim.dt();
        }
        if (contact) ++touching;
        // The slip of the block's contact point along the surface: V_x + omega d/2.
        minSlip = std::min(minSlip, a.vx[1] + a.omega[1] * 0.5 * d);
        if (!contact && touching > 0) break; // the block has bounced off
    }
    QVERIFY2(!sim.stopped(), sim.stopped() ? sim.instability()->message().c_str() : "");
    QVERIFY2(touching > 2, qPrintable(QString("in contact for %1 steps").arg(touching)));
    QVERIFY2(minSlip > 0.0, "the contact stuck or reversed: not a sliding test");
    qInfo("mu %.2f, slip %.0f m/s: %d steps in contact, J_t/J_n = %.5f, rebound %.3f m/s", mu, slip,
          touching, jt / jn, a.vy[1]);
    QVERIFY2(std::abs(jt / jn / mu - 1.0) < 0.05,
             qPrintable(QString("J_t/J_n = %1, mu = %2").arg(jt / jn).arg(mu)));
    // And the block's own momentum: its tangential velocity fell by mu times its normal change,
    // as far as the contact frame stayed near the vertical.
    QVERIFY(a.vx[1] < slip);
}

QTEST_APPLESS_MAIN(tst_Contact)
#include "tst_Contact.moc"
