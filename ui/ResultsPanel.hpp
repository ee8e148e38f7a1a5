// ResultsPanel: the run's key results, live while it runs and, once it has ended, the values of
// its summary.json (Snapshot::summary, the batch run's own summarizeResults of the same state).
//
// One row per result of the scene's kind: the penetration's perforation, residual velocity and
// length, dU/U0 and dl/l0, depth, lip heights, rod deflection and broken pairs; the chain's
// deformation, first plateau stress, wave speed and stair period; the compression specimen's
// driven-end and peak stress and its plastic automata; for every kind the energy ledger and its
// balance error. Each in its display unit (mm, us, MPa, MJ for the chain, MJ/m for the 2D scenes:
// plane strain, energy per metre of depth). While the run goes, the rows the time series carries
// are filled from its last row (a maximum from all rows); the others wait for the end.
//
// Where the scene is the seed's Table 1 setup (one plate of 15 to 40 mm, the 10 x 100 mm rod at
// 1520 m/s, normal impact), the seed's MCA value stands beside dU/U0 and dl/l0.
//
// Object names: the table "resultsTable", the note under it "resultsNote".
#pragma once

#include "mca/SceneDesc.hpp"
#include "mca/Snapshot.hpp"

#include <QWidget>

#include <optional>

class QLabel;
class QTableWidget;

namespace mca::ui {

// The seed's MCA row of Table 1 (dU/U0, dl/l0) for a scene that is its setup, else nothing.
struct Table1Row {
    int thicknessMm;
    double velocityDrop, lengthLoss;
};
std::optional<Table1Row> seedTable1(const SceneDesc& scene);

class ResultsPanel : public QWidget {
    Q_OBJECT

public:
    explicit ResultsPanel(QWidget* parent = nullptr);

    void clear();
    // The results of the run of `scene` so far: `history` its series, `last` its newest snapshot
    // (its summary, when it has one, gives the final values).
    void showRun(const SceneDesc& scene, const SeriesHistory& history, const Snapshot* last);

    // What a row shows (its key is summary.json's: "residual_velocity", "energy.kinetic"), or ""
    // when the panel has no such row.
    QString valueText(const QString& key) const;
    QString seedText(const QString& key) const;
    QStringList keys() const;
    // The values are the run's final ones (from its summary).
    bool isFinal() const { return final_; }

    QSize sizeHint() const override { return {420, 220}; }

private:
    struct Row;
    void build(const SceneDesc& scene);

    QTableWidget* table_ = nullptr;
    QLabel* note_ = nullptr;
    QString builtFor_;
    bool final_ = false;
};

} // namespace mca::ui
