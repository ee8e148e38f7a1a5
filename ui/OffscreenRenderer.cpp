// OffscreenRenderer: its own offscreen render window, the layer, and the pixel read-back.
#include "OffscreenRenderer.hpp"

#include <QFileInfo>
#include <QSaveFile>

#include <vtkCamera.h>
#include <vtkNew.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkUnsignedCharArray.h>

#include <cstring>

namespace mca::ui {

struct OffscreenRenderer::Impl {
    vtkNew<vtkRenderWindow> window;
    vtkNew<vtkRenderer> renderer;
    std::unique_ptr<AutomataLayer> layer;
    QSize size;
};

OffscreenRenderer::OffscreenRenderer() : d_(std::make_unique<Impl>()) {
    d_->window->SetOffScreenRendering(1);
    d_->window->SetMultiSamples(0);
    d_->window->AddRenderer(d_->renderer);
    d_->layer = std::make_unique<AutomataLayer>(d_->renderer);
}

OffscreenRenderer::~OffscreenRenderer() {
    d_->layer.reset();
    d_->window->Finalize();
}

const AutomataLayer& OffscreenRenderer::layer() const {
    return *d_->layer;
}

void OffscreenRenderer::setOverlays(bool arrows, bool cracks) {
    d_->layer->setShowArrows(arrows);
    d_->layer->setShowCracks(cracks);
}

QImage OffscreenRenderer::render(const Snapshot& s, Field f, const ColourRange& range, QSize size,
                                 bool fit) {
    const int w = std::max(1, size.width()), h = std::max(1, size.height());
    d_->size = QSize(w, h);
    d_->window->SetSize(w, h);
    d_->layer->setSnapshot(s, f, range);
    if (fit) d_->layer->fitCamera(w, h);
    d_->layer->updateAnnotations(w, h);
    d_->window->Render();

    vtkNew<vtkUnsignedCharArray> rgb;
    d_->window->GetPixelData(0, 0, w - 1, h - 1, 0, rgb); // back buffer, RGB, bottom row first
    QImage image(w, h, QImage::Format_RGB888);
    const unsigned char* src = rgb->GetPointer(0);
    for (int row = 0; row < h; ++row)
        std::memcpy(image.scanLine(h - 1 - row), src + static_cast<std::size_t>(row) * w * 3,
                    static_cast<std::size_t>(w) * 3);
    return image;
}

QPointF OffscreenRenderer::worldToPixel(double x, double y) const {
    vtkCamera* cam = d_->renderer->GetActiveCamera();
    double focal[3];
    cam->GetFocalPoint(focal);
    const double h = d_->size.height(), w = d_->size.width();
    const double perPx = 2.0 * cam->GetParallelScale() / h;
    return {0.5 * w + (x - focal[0]) / perPx, 0.5 * h - (y - focal[1]) / perPx};
}

bool writePngAtomically(const QImage& image, const QString& path, bool overwrite, QString* error) {
    auto fail = [&](const QString& why) {
        if (error) *error = why;
        return false;
    };
    if (QFileInfo::exists(path) && !overwrite)
        return fail(QString("%1: already exists; pass --overwrite to replace it, or choose "
                            "another name")
                        .arg(path));
    QSaveFile file(path);
    if (!file.open(QIODevice::WriteOnly))
        return fail(QString("%1: cannot write: %2").arg(path, file.errorString()));
    if (!image.save(&file, "PNG")) {
        file.cancelWriting();
        return fail(QString("%1: cannot encode the picture as PNG").arg(path));
    }
    if (!file.commit()) return fail(QString("%1: cannot write: %2").arg(path, file.errorString()));
    return true;
}

} // namespace mca::ui
