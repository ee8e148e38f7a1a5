// AutomataLayer: the automata of a Snapshot as coloured discs in a VTK renderer, with the
// annotations that make a picture readable on its own: a scalar bar with the field's unit, a time
// label and a scale bar.
//
// Discs are point sprites (vtkPointGaussianMapper with a disc splat shader and a per-automaton
// radius array): on software OpenGL this is about 7 times cheaper than polygon glyphs
// (docs/architecture.md). The VTK arrays are made once and updated in place on every snapshot (same
// arrays, Modified()); only a change in the automaton count resizes them.
//
// Two optional overlays, drawn as lines in world coordinates just above the discs and updated in
// place with the discs: velocity arrows (from the centres of at most kMaxArrows automata, every
// ceil(n / kMaxArrows)-th one so the choice is the same on every snapshot; the fastest automaton's
// arrow is arrowFullLength() long and the others in proportion to their speed; a legend states
// the scale) and cracks (Snapshot::cracks, the faces of the broken lattice pairs, in kCrackColour).
//
// One layer belongs to one render window: 2D actors shared between windows corrupt their layout,
// so the live view and the offscreen exporter each make their own. Values are SI; the layer picks
// a readable unit for display (MPa or GPa for a stress, mm for the scale bar) and says which.
#pragma once

#include "mca/Snapshot.hpp"

#include <QColor>
#include <QRgb>
#include <QPointF>
#include <QString>

#include <memory>

class vtkRenderer;

namespace mca::ui {

// The colour scale's range, SI. Automatic: the snapshot's minimum and maximum of the field.
struct ColourRange {
    bool automatic = true;
    double min = 0.0;
    double max = 1.0;
};

// A unit for display: value_display = value_SI * scale, written with `label`.
struct DisplayUnit {
    double scale = 1.0;
    QString label; // "MPa", "m/s", "" for dimensionless
};
// The unit in which a field's values of magnitude up to `maxAbs` (SI) read best.
DisplayUnit displayUnitFor(Field f, double maxAbs);
// "12.5 us" style formatting of a simulated time, s.
QString formatTime(double seconds);
// "10 mm" style formatting of a length, m.
QString formatLength(double metres);

class AutomataLayer {
public:
    static constexpr std::size_t kMaxArrows = 3000;
    static constexpr QRgb kArrowColour = 0xff33ff33; // bright green: in neither colour map
    static constexpr QRgb kCrackColour = 0xffffff00; // yellow

    // Adds the layer's actors to `renderer` (which the caller keeps alive longer than the layer).
    explicit AutomataLayer(vtkRenderer* renderer);
    ~AutomataLayer();
    AutomataLayer(const AutomataLayer&) = delete;
    AutomataLayer& operator=(const AutomataLayer&) = delete;

    // Copies positions, radii and field `f` of `s` into the VTK arrays and sets the colour scale.
    // A field the snapshot does not carry is drawn as zeros (and says so in the time label).
    void setSnapshot(const Snapshot& s, Field f, const ColourRange& range);

    // Places the camera so that every automaton is in view, clear of the scalar bar and labels.
    void fitCamera(int widthPx, int heightPx);
    // Re-lays the size-dependent annotations (scale bar length, font sizes) for a window of this
    // size with the current camera; call before each render.
    void updateAnnotations(int widthPx, int heightPx);

    bool empty() const;
    std::size_t automata() const;
    // The colour scale now, SI (after an automatic range was resolved).
    double rangeMin() const;
    double rangeMax() const;
    // The colour the scale gives a value (SI), as drawn at the centre of a disc.
    QColor colourFor(double value) const;
    // The scalar bar's title ("Pressure (MPa)").
    QString barTitle() const;
    // The time label's text.
    QString timeText() const;
    // Text shown instead of the time and step ("" shows them again), e.g. "Scene preview: ...".
    void setCaption(const QString& caption);
    // Overlays; take effect at the next setSnapshot. Arrows need the VelocityX and VelocityY
    // fields in the snapshot, cracks its crack segments (FieldMask::withCracks).
    void setShowArrows(bool on);
    void setShowCracks(bool on);
    bool showArrows() const;
    bool showCracks() const;
    std::size_t arrowCount() const;  // arrows drawn now
    std::size_t crackCount() const;  // crack segments drawn now
    double arrowFullLength() const;  // m: the length of the fastest automaton's arrow
    double arrowMaxSpeed() const;    // m/s: that automaton's speed
    QString arrowLegend() const;     // "arrows: 1.2 mm = 350 m/s" ("" when not shown)
    void setBackground(const QColor& c);
    QColor background() const;

private:
    void updateOverlays(const Snapshot& s);
    struct Impl;
    std::unique_ptr<Impl> d_;
};

} // namespace mca::ui
