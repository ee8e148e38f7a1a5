// RunImage: the checks before the run, and mca-studio started with posix_spawn (no shell).
#include "RunImage.hpp"

#include "mca/SceneIO.hpp"
#include "mca/Snapshot.hpp"

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

extern char** environ;

namespace mca::cli {

namespace fs = std::filesystem;

namespace {

constexpr int kExitOk = 0, kExitFailed = 1, kExitInvalid = 2;

// mca-studio beside the running mca (the build tree and an installed bin/ both keep them
// together). MCA_STUDIO names another one (tests use it to simulate a build without the GUI).
std::string siblingStudio() {
    if (const char* env = std::getenv("MCA_STUDIO")) return env;
    std::error_code ec;
    const fs::path self = fs::read_symlink("/proc/self/exe", ec);
    if (ec) return "mca-studio";
    return (self.parent_path() / "mca-studio").string();
}

} // namespace

ImageCheck checkImageRequest(const std::string& image, const std::string& field, bool overwrite) {
    ImageCheck c;
    auto fail = [&](int code, std::string why) {
        c.exitCode = code;
        c.message = std::move(why);
        return c;
    };
    std::error_code ec;
    if (image.empty()) return fail(kExitInvalid, "--image: expected a PNG file name");
    const fs::path out(image);
    const fs::path dir = out.has_parent_path() ? out.parent_path() : fs::path(".");
    if (!fs::is_directory(dir, ec))
        return fail(kExitInvalid, "--image " + image + ": the folder " + dir.string() + " does not exist");
    if (fs::exists(out, ec) && !overwrite)
        return fail(kExitInvalid, "--image " + image +
                                      ": already exists; pass --overwrite to replace it, or choose "
                                      "another name");
    if (!fieldFromName(field))
        return fail(kExitInvalid, "--image-field " + field + ": unknown field; allowed: " + fieldNameList());
    c.studio = siblingStudio();
    if (access(c.studio.c_str(), X_OK) != 0)
        return fail(kExitInvalid,
                    "--image " + image + ": needs mca-studio, the GUI's offscreen renderer, beside mca (" +
                        c.studio + ": " + std::strerror(errno) +
                        "); this build has no GUI (configure with -DMCA_BUILD_GUI=ON), or run "
                        "without --image");
    const char* display = std::getenv("DISPLAY");
    if (!display || !*display)
        return fail(kExitFailed, "--image " + image +
                                     ": needs an X display to render (VTK here has no EGL or OSMesa "
                                     "window); run under xvfb-run -a");
    return c;
}

int renderRunImage(const ImageCheck& check, const SceneDesc& scene, const std::string& sceneFile,
                   const std::string& image, const std::string& field, bool overwrite) {
    std::string file = sceneFile;
    std::string temp;
    if (file.empty()) { // no --out: a temporary copy of the resolved scene
        char name[] = "/tmp/mca-image-scene-XXXXXX";
        const int fd = mkstemp(name);
        if (fd < 0) {
            std::fprintf(stderr, "mca: --image: cannot write a temporary scene: %s\n", std::strerror(errno));
            return kExitFailed;
        }
        close(fd);
        temp = file = name;
        std::ofstream(file) << sceneToJson(scene) << "\n";
    }
    char at[40];
    std::snprintf(at, sizeof at, "%.17g", scene.solver.endTime);
    std::vector<std::string> args = {check.studio, "--offscreen", file, "--export-image", image,
                                     "--at-time", at, "--field", field};
    if (overwrite) args.push_back("--overwrite");
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    std::fprintf(stderr, "mca: rendering %s with %s (it runs the scene again to t = %s s)\n",
                 image.c_str(), check.studio.c_str(), at);
    std::fflush(stderr);
    pid_t pid = 0;
    const int rc = posix_spawn(&pid, check.studio.c_str(), nullptr, nullptr, argv.data(), environ);
    int code = kExitFailed;
    if (rc != 0) {
        std::fprintf(stderr, "mca: --image: cannot start %s: %s\n", check.studio.c_str(), std::strerror(rc));
    } else {
        int status = 0;
        while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
        }
        if (WIFEXITED(status)) code = WEXITSTATUS(status);
        if (code != 0 && code != 3)
            std::fprintf(stderr, "mca: --image: %s failed (exit %d); no picture\n", check.studio.c_str(),
                         WIFEXITED(status) ? code : -1);
        if (!WIFEXITED(status)) code = kExitFailed;
    }
    if (!temp.empty()) {
        std::error_code ec;
        fs::remove(temp, ec);
    }
    return code;
}

} // namespace mca::cli
