// Executor: runs as child processes (Executor.hpp).
#include "Executor.hpp"

#include <chrono>
#include <csignal>
#include <fcntl.h>
#include <stdexcept>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

namespace mca::study {

std::string selfExecutable() {
    char buf[4096];
    const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
    if (n <= 0) throw std::runtime_error("cannot find the mca binary (/proc/self/exe)");
    return std::string(buf, static_cast<std::size_t>(n));
}

int spawnTask(const Task& task) {
    // Everything the child needs is prepared before fork: between fork and exec only
    // async-signal-safe calls.
    std::vector<char*> argv;
    for (const auto& a : task.argv) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    const char* log = task.log.c_str();
    const pid_t parent = getpid();
    const pid_t pid = fork();
    if (pid < 0) throw std::runtime_error("cannot start a run: fork failed");
    if (pid == 0) {
        prctl(PR_SET_PDEATHSIG, SIGKILL);
        if (getppid() != parent) _exit(127); // the study died before prctl
        const int fd = open(log, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
        if (fd >= 0) {
            dup2(fd, 1);
            dup2(fd, 2);
        }
        const int null = open("/dev/null", O_RDONLY);
        if (null >= 0) dup2(null, 0);
        execv(argv[0], argv.data());
        _exit(127);
    }
    return pid;
}

int reapTask(int pid, bool block) {
    int status = 0;
    const pid_t r = waitpid(pid, &status, block ? 0 : WNOHANG);
    if (r == 0) return -1;
    if (r < 0) return 127;
    if (WIFEXITED(status)) return WEXITSTATUS(status);
    if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
    return 127;
}

namespace {

using Clock = std::chrono::steady_clock;

class LocalExecutor final : public Executor {
public:
    explicit LocalExecutor(int jobs) : jobs_(static_cast<std::size_t>(jobs)) {}
    ~LocalExecutor() override {
        for (const auto& r : running_) {
            kill(r.pid, SIGTERM);
            reapTask(r.pid, true);
        }
    }
    std::size_t slots() const override { return jobs_; }
    std::size_t busy() const override { return running_.size(); }
    void start(const Task& task) override {
        running_.push_back({task.id, spawnTask(task), Clock::now()});
    }
    std::vector<Finished> poll(int waitMs) override {
        std::vector<Finished> done;
        const auto until = Clock::now() + std::chrono::milliseconds(waitMs);
        for (;;) {
            for (std::size_t k = 0; k < running_.size();) {
                const int rc = reapTask(running_[k].pid, false);
                if (rc < 0) {
                    ++k;
                    continue;
                }
                done.push_back(
                    {running_[k].id, rc,
                     std::chrono::duration<double>(Clock::now() - running_[k].start).count()});
                running_.erase(running_.begin() + static_cast<std::ptrdiff_t>(k));
            }
            if (!done.empty() || running_.empty() || Clock::now() >= until) return done;
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
        }
    }
    std::string where() const override {
        return std::to_string(jobs_) + " local job" + (jobs_ == 1 ? "" : "s");
    }

private:
    struct Running {
        std::size_t id;
        int pid;
        Clock::time_point start;
    };
    std::size_t jobs_;
    std::vector<Running> running_;
};

} // namespace

std::unique_ptr<Executor> localExecutor(int jobs) {
    return std::make_unique<LocalExecutor>(jobs < 1 ? 1 : jobs);
}

} // namespace mca::study
