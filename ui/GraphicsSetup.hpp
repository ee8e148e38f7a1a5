// GraphicsSetup: what must happen before QApplication exists for the VTK view to work
// (docs/architecture.md "Qt6 and VTK" and "Notes on the Qt6 bridge", step 6).
//
// - the default QSurfaceFormat: OpenGL 3.2 core, depth 24, stencil 8, no multisampling;
// - Qt's xcb platform uses GLX (QT_XCB_GL_INTEGRATION=xcb_glx) unless the user chose otherwise:
//   Debian's GLEW is GLX-only and VTK's glewInit fails under EGL;
// - glibc keeps 64 MiB at the top of the heap (M_TOP_PAD) and serves blocks up to 64 MiB from the
//   heap rather than from mmap (M_MMAP_THRESHOLD): llvmpipe allocates and frees megabytes every
//   frame, and returning them to the system each time otherwise doubles the frame time.
#pragma once

#include <QString>

namespace mca::ui {

// Call at the start of main, before QApplication.
void prepareGraphics();

// True when an X display is named (VTK's Debian build needs one even for offscreen rendering: it
// has no EGL or OSMesa window). `why` says what to do otherwise.
bool haveXDisplay(QString* why = nullptr);

} // namespace mca::ui
