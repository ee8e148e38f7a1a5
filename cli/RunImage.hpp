// RunImage: `mca run --image FILE.png` (docs/architecture.md "Command-line contract").
//
// `mca` links only mca_core, so it has no renderer: the picture is drawn by the offscreen mode of
// the sibling executable `mca-studio` (the same render pipeline as the window), started after the
// run as
//     mca-studio --offscreen SCENE --export-image FILE.png --at-time END --field NAME [--overwrite]
// on the run's resolved scene (DIR/scene.json with --out, else a temporary copy). mca-studio
// re-runs the scene to its end time to have the final state (the run's cost twice), so the picture
// is of the same scene at the same time. Everything that can be checked is checked before the run,
// so that a long run is not wasted: that mca-studio is next to mca (a build without the GUI has
// none), that there is an X display, that FILE's folder exists and that FILE does not (unless
// --overwrite).
#pragma once

#include "mca/SceneDesc.hpp"

#include <string>

namespace mca::cli {

// Exit codes, as mca's: 0 written; 1 no X display or mca-studio could not be started or failed;
// 2 invalid input (no mca-studio beside mca, a bad FILE or field); 3 the run became unstable (the
// picture of the last state is still written).
struct ImageCheck {
    int exitCode = 0;     // 0: fine to run
    std::string message;  // why not
    std::string studio;   // the mca-studio to start
};

// Checks, before the run, that `image` can be produced.
ImageCheck checkImageRequest(const std::string& image, const std::string& field, bool overwrite);

// Renders the run's final state: starts mca-studio on `scene` (the resolved scene file
// `sceneFile`, or a temporary copy of `scene` when it is empty) and waits for it. Returns the exit
// code (above); mca-studio's own messages go to stderr.
int renderRunImage(const ImageCheck& check, const SceneDesc& scene, const std::string& sceneFile,
                   const std::string& image, const std::string& field, bool overwrite);

} // namespace mca::cli
