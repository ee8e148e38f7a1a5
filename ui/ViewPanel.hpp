// ViewPanel: the live view of the automata (VtkView + AutomataLayer), with its controls: the field
// to colour by, the colour range (automatic for each frame, automatic over the run so far, or
// fixed between two values typed in the field's display unit: GPa for stresses; any of them
// optionally symmetric about zero) and a readout of the automaton under the pointer (its index,
// position and every field the snapshot carries).
//
// showSnapshot() copies the snapshot into the layer's arrays and schedules one repaint: one render
// per new snapshot, on the GUI thread. Rendering is paced so that the GUI thread is never busy
// drawing more than about half the time: after a frame that took T, the next starts no sooner
// than T later (a newer snapshot arriving meanwhile replaces the waiting one). On software OpenGL
// with a large scene this keeps the window answering clicks and keys between frames. The camera
// follows the automata (fitted before each frame) until the user pans or zooms; "Fit" goes back to
// following.
//
// In scene-setup mode the window shows a preview of the scene's lattice (a snapshot of the built,
// unstepped scene) and the panel's SceneHandles draw the bodies' outlines with drag handles over
// it (move the rod, stretch a plate); the view hands left-button drags that start on a handle to
// them, and pans otherwise. A caption (setCaption) replaces the time label, e.g. for the preview.
//
// The panel keeps a pointer to the snapshot last shown (RunController's, valid until its next
// tick); clear() must be called before that run is discarded.
//
// Two overlays can be switched on: velocity arrows and the cracks (broken lattice pairs), see
// AutomataLayer. Cracks are asked of the solver only while shown (fieldMask()).
//
// The readout never asks for room: however long its line, the panel's width (and so the docks'
// beside it) stays what the window gave it; the line is cut, its whole text is the tooltip.
// A notice above the view (setNotice) says when what is shown is not the scene being edited.
//
// Object names: "fieldCombo", "autoRange", "rangeMin", "rangeMax", "fitView", "hoverReadout",
// "vtkView", "showArrows", "showCracks", "viewNotice", "runRange", "symmetricRange".
#pragma once

#include "AutomataLayer.hpp"

#include "mca/Snapshot.hpp"

#include <QElapsedTimer>
#include <QTimer>
#include <QWidget>

#include <memory>
#include <optional>

class QCheckBox;
class QComboBox;
class QLabel;
class QLineEdit;

namespace mca::ui {

class MeasureTool;
class SceneHandles;
class VtkView;

class ViewPanel : public QWidget {
    Q_OBJECT

public:
    explicit ViewPanel(QWidget* parent = nullptr);
    ~ViewPanel() override;

    VtkView* view() const { return view_; }
    SceneHandles* handles() const { return handles_.get(); }
    // The ruler (MeasurePanel switches it on); off, left drags go to the handles.
    MeasureTool* measureTool() const { return measure_.get(); }
    // The snapshot shown (the run's or the preview's), or null.
    const Snapshot* snapshot() const { return snapshot_; }
    // Text shown instead of the time label ("" restores the time label).
    void setCaption(const QString& caption);
    // A line above the view ("" hides it), e.g. that the results are out of date.
    void setNotice(const QString& text);
    QString notice() const;
    // When the snapshot shown does not have the field coloured by (a new scene of another type),
    // colours by pressure instead; returns whether it switched.
    bool chooseAvailableField();
    const AutomataLayer& layer() const { return *layer_; }
    Field field() const { return field_; }
    void setField(Field f);
    bool arrowsShown() const;
    bool cracksShown() const;
    void setShowArrows(bool on);
    void setShowCracks(bool on);
    ColourRange range() const;
    // The fields the live view asks the solver for: all of them, since the readout shows every
    // field of the automaton under the pointer (copying them costs far less than a frame), and
    // the cracks while they are shown.
    FieldMask fieldMask() const;

    // Shows `s` at the next paced frame, or at once with `now` (a run's final state: the view
    // then agrees with the progress and the plots when the run's end is signalled).
    void showSnapshot(const Snapshot* s, bool now = false);
    // The range of the field coloured by over the snapshots of the run noted so far (each
    // snapshot of the live run: noteRunSnapshot, since resetRunRange at its start), or nothing
    // before the first; with `wholeRun`, only when the field has not changed during the run.
    void noteRunSnapshot(const Snapshot& s);
    void resetRunRange();
    std::optional<ColourRange> runRange(bool wholeRun) const;
    // The unit the fixed range is typed in (GPa for the stresses, else the field's SI unit).
    DisplayUnit rangeUnit() const;
    void clear();
    // Follow the automata again (after a new run, or the Fit button).
    void fitToAutomata();

    // The automaton whose disc contains world point (x, y), m, or -1.
    int automatonAt(double x, double y) const;
    // The readout text for automaton k of the current snapshot.
    QString readout(int k) const;
    QString hoverText() const;

signals:
    void fieldChanged(mca::Field f);
    void fieldMaskChanged(); // fieldMask() changed (the cracks were switched on or off)

private:
    void hover(double x, double y);
    void rerender();
    void renderNow();
    void updateFieldList();

    VtkView* view_ = nullptr;
    std::unique_ptr<AutomataLayer> layer_;
    std::unique_ptr<SceneHandles> handles_; // before the view's renderer goes, like layer_
    std::unique_ptr<MeasureTool> measure_;  // the view's drag handler; before handles_ goes
    QComboBox* fieldCombo_ = nullptr;
    QCheckBox* autoRange_ = nullptr;
    QCheckBox* overRun_ = nullptr;
    QCheckBox* symmetric_ = nullptr;
    QLineEdit* min_ = nullptr;
    QLineEdit* max_ = nullptr;
    QLabel* unit_ = nullptr;
    QCheckBox* arrows_ = nullptr;
    QCheckBox* cracks_ = nullptr;
    QLabel* readout_ = nullptr;
    QLabel* notice_ = nullptr;
    double runMin_ = 0.0, runMax_ = 0.0;
    bool runRanged_ = false, runValid_ = false, runWhole_ = false;
    Field runField_ = Field::Pressure;
    const Snapshot* snapshot_ = nullptr;
    Field field_ = Field::Pressure;
    QTimer paceTimer_; // a paced render waiting for its turn
    QElapsedTimer clock_;
    qint64 nextFrameAtMs_ = 0; // earliest start of the next render, on clock_
    bool follow_ = true;
    bool pointerInside_ = false;
    double pointerX_ = 0.0, pointerY_ = 0.0;
};

} // namespace mca::ui
