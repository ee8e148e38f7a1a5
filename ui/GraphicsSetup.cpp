// GraphicsSetup: the default surface format, the GLX choice and the heap padding (see the header).
#include "GraphicsSetup.hpp"

#include <QSurfaceFormat>

#include <cstdlib>
#include <malloc.h>

namespace mca::ui {

void prepareGraphics() {
    // Setting M_TOP_PAD switches off glibc's dynamic mmap threshold (mallopt(3)), which would leave
    // every allocation over 128 KiB to a fresh mmap: llvmpipe's per-frame buffers would then be
    // page-faulted in on every frame (measured: a quarter of the GUI thread's time). So the
    // threshold is raised with it, and those buffers are reused from the heap.
    mallopt(M_TOP_PAD, 64 << 20);
    mallopt(M_MMAP_THRESHOLD, 64 << 20);
    // Respect an explicit choice (a developer may want to try EGL); overwrite = 0.
    setenv("QT_XCB_GL_INTEGRATION", "xcb_glx", 0);
    // Software rendering (llvmpipe) on one thread: the solver runs on every core but one
    // (MainWindow::solverThreads()), and llvmpipe's default of one rasteriser per core took the
    // solver's core at every frame. Measured with mca-studio --bench-live on 2 idle cores, 50k
    // chain: the live view cost the solver 21.5 % of its throughput with the default, 3.5 % with
    // one thread (frames 49 -> 59 ms). An explicit LP_NUM_THREADS wins.
    setenv("LP_NUM_THREADS", "1", 0);

    QSurfaceFormat format;
    format.setRenderableType(QSurfaceFormat::OpenGL);
    format.setVersion(3, 2);
    format.setProfile(QSurfaceFormat::CoreProfile);
    format.setDepthBufferSize(24);
    format.setStencilBufferSize(8);
    format.setAlphaBufferSize(8);
    format.setSamples(0);
    format.setSwapBehavior(QSurfaceFormat::DoubleBuffer);
    QSurfaceFormat::setDefaultFormat(format);
}

bool haveXDisplay(QString* why) {
    const char* display = std::getenv("DISPLAY");
    if (display && *display) return true;
    if (why)
        *why = QStringLiteral(
            "no X display (DISPLAY is not set): rendering needs one, even offscreen, because "
            "Debian's VTK has no EGL or OSMesa window; run under a virtual display, e.g. "
            "\"xvfb-run -a mca-studio ...\"");
    return false;
}

} // namespace mca::ui
