// MaterialEditor: edits one material of the scene over the preset library, with a small plot of
// its pressure against compression for the linear law and the shock adiabat
// (docs/formulation.md 2.3).
//
// The material shown follows the scene's material field (chain.material) unless another is picked.
// Its values are the scene's own where the scene sets them (materials.<name>.<key>) and the
// preset's otherwise (the override rule of docs/scene-format.md); an edit writes the one key into
// the document, as one undoable step, and "Reset to preset" removes the scene's overrides. Values
// are shown in display units (GPa, MPa) and stored in SI; a bad value is marked with the scene's
// own message, as in the scene panel.
//
// Object names: the material chooser "materialName", each editor "material." + key (e.g.
// "material.density"), its message "error:material." + key, the charts "pressureStrainChart" and
// "scatterChart" (the density of the strength multiplier xi).
#pragma once

#include "SceneDocument.hpp"

#include <QWidget>

class QComboBox;
class QFormLayout;
class QLabel;
class QLineEdit;
class QChart;
class QLineSeries;
class QValueAxis;

namespace mca::ui {

class MaterialEditor : public QWidget {
    Q_OBJECT

public:
    explicit MaterialEditor(SceneDocument* doc, QWidget* parent = nullptr);

    QString materialName() const;
    // The current values in SI, as the editor resolves them (scene override, else preset).
    double resolvedValue(const QString& key) const;
    // The plotted curves: pressure (Pa) at compression (-eps), for the linear law and the adiabat.
    QList<QPointF> linearCurve() const;
    QList<QPointF> adiabatCurve() const;
    // The strength scatter as shown: the distribution's name, its width, and the plotted density
    // of xi (points of xi in [0, 2]).
    QString scatterDistribution() const;
    double scatterWidth() const;
    QList<QPointF> scatterDensity() const;

private:
    struct Row {
        FieldSpec spec;
        QLineEdit* edit = nullptr;
        QLabel* error = nullptr;
    };
    void refresh();
    void updateChart();
    void updateScatterChart();
    QString keyPath(const QString& key) const;

    SceneDocument* doc_;
    QComboBox* name_ = nullptr;
    QList<Row> rows_;
    QLabel* description_ = nullptr;
    QChart* chart_ = nullptr;
    QLineSeries* linear_ = nullptr;
    QLineSeries* adiabat_ = nullptr;
    QValueAxis* axisX_ = nullptr;
    QValueAxis* axisY_ = nullptr;
    QChart* scatterChart_ = nullptr;
    QLineSeries* density_ = nullptr;
    QValueAxis* scatterX_ = nullptr;
    QValueAxis* scatterY_ = nullptr;
    bool followScene_ = true;
    bool refreshing_ = false;
};

} // namespace mca::ui
