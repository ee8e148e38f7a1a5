// OffscreenRenderer: a Snapshot rendered into a picture of a chosen size, off the screen.
//
// It has its own offscreen vtkRenderWindow (SetOffScreenRendering) with its own AutomataLayer, so
// an export at 3000x2000 never disturbs the live view and never goes through
// vtkWindowToImageFilter's scale factor (broken on the generic window, docs/architecture.md traps).
// Debian's VTK needs an X display for this (Xvfb is enough): check haveXDisplay() first, VTK aborts
// without one.
//
// The picture is deep-copied out of VTK, mirrored to top-row-first, in an opaque RGB format (VTK's
// background alpha is 0).
#pragma once

#include "AutomataLayer.hpp"

#include <QImage>
#include <QPointF>
#include <QSize>
#include <QString>

#include <memory>

namespace mca::ui {

class OffscreenRenderer {
public:
    OffscreenRenderer();
    ~OffscreenRenderer();
    OffscreenRenderer(const OffscreenRenderer&) = delete;
    OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

    // Renders `s` coloured by `f`, fitted to the picture, with scalar bar, time and scale bar.
    // `fit` false keeps the camera of the previous render (an image sequence's frames).
    QImage render(const Snapshot& s, Field f, const ColourRange& range, QSize size,
                  bool fit = true);

    // The overlays (AutomataLayer::setShowArrows, setShowCracks) of the next renders.
    void setOverlays(bool arrows, bool cracks);

    // Where world point (x, y), m, lies in the last picture (pixels, top-left origin).
    QPointF worldToPixel(double x, double y) const;
    const AutomataLayer& layer() const;

private:
    struct Impl;
    std::unique_ptr<Impl> d_;
};

// Writes `image` as PNG through a temporary file in the same folder that is renamed into place
// (QSaveFile): `path` never holds a partial picture. An existing file is refused unless
// `overwrite`. On failure returns false with the reason in `error`.
bool writePngAtomically(const QImage& image, const QString& path, bool overwrite, QString* error);

} // namespace mca::ui
