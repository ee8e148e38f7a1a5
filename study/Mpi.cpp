// Mpi: rank 0 hands out runs, every rank runs them (Mpi.hpp).
#include "Mpi.hpp"

#ifdef MCA_HAVE_MPI

#include <mpi.h>

#include <chrono>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>

namespace mca::study {

namespace {

using Clock = std::chrono::steady_clock;
constexpr int kTagReady = 1;  // worker -> 0: "" (first) or the result of its last run (JSON)
constexpr int kTagAssign = 2; // 0 -> worker: a task (JSON), or "" to stop

void sendText(const std::string& s, int to, int tag) {
    MPI_Send(s.data(), static_cast<int>(s.size()), MPI_CHAR, to, tag, MPI_COMM_WORLD);
}

std::string recvText(int from, int tag, int* source = nullptr) {
    MPI_Status st;
    MPI_Probe(from, tag, MPI_COMM_WORLD, &st);
    int n = 0;
    MPI_Get_count(&st, MPI_CHAR, &n);
    std::string s(static_cast<std::size_t>(n), '\0');
    MPI_Recv(s.data(), n, MPI_CHAR, st.MPI_SOURCE, tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    if (source) *source = st.MPI_SOURCE;
    return s;
}

// Ranks > 0: ask for a run, run it, report it, until told to stop.
void serve() {
    std::string result;
    for (;;) {
        sendText(result, 0, kTagReady);
        const std::string msg = recvText(0, kTagAssign);
        if (msg.empty()) return;
        const auto j = nlohmann::json::parse(msg);
        Task t;
        t.id = j["id"].get<std::size_t>();
        t.argv = j["argv"].get<std::vector<std::string>>();
        t.log = j["log"].get<std::string>();
        const auto start = Clock::now();
        const int rc = reapTask(spawnTask(t), true);
        result =
            nlohmann::json{{"id", t.id},
                           {"rc", rc},
                           {"wall", std::chrono::duration<double>(Clock::now() - start).count()}}
                .dump();
    }
}

class MpiExecutor final : public Executor {
public:
    explicit MpiExecutor(int size) : size_(size) {}
    std::size_t slots() const override { return static_cast<std::size_t>(size_); }
    std::size_t busy() const override { return (localPid_ > 0 ? 1 : 0) + assigned_.size(); }
    void start(const Task& task) override {
        if (localPid_ <= 0) {
            localPid_ = spawnTask(task);
            localId_ = task.id;
            localStart_ = Clock::now();
            return;
        }
        while (idle_.empty()) receiveReady(true);
        const int to = *idle_.begin();
        idle_.erase(idle_.begin());
        assigned_.insert(to);
        sendText(nlohmann::json{{"id", task.id}, {"argv", task.argv}, {"log", task.log}}.dump(), to,
                 kTagAssign);
    }
    std::vector<Finished> poll(int waitMs) override {
        const auto until = Clock::now() + std::chrono::milliseconds(waitMs);
        for (;;) {
            if (localPid_ > 0) {
                const int rc = reapTask(localPid_, false);
                if (rc >= 0) {
                    localPid_ = -1;
                    done_.push_back(
                        {localId_, rc,
                         std::chrono::duration<double>(Clock::now() - localStart_).count()});
                }
            }
            while (receiveReady(false)) {
            }
            if (!done_.empty() || busy() == 0 || Clock::now() >= until) {
                auto d = std::move(done_);
                done_.clear();
                return d;
            }
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
        }
    }
    std::string where() const override {
        return "MPI, " + std::to_string(size_) + " rank" + (size_ == 1 ? "" : "s");
    }
    // Tells every other rank to stop, once each has asked for work (runs still in flight on them
    // end first; their results are dropped).
    void stopWorkers() {
        std::set<int> stopped;
        while (static_cast<int>(stopped.size()) < size_ - 1) {
            for (int r : idle_) {
                sendText("", r, kTagAssign);
                stopped.insert(r);
            }
            idle_.clear();
            if (static_cast<int>(stopped.size()) < size_ - 1) receiveReady(true);
        }
        if (localPid_ > 0) reapTask(localPid_, true);
    }

private:
    // One READY message: its sender becomes idle, its result (if any) finished.
    bool receiveReady(bool block) {
        int flag = 1;
        MPI_Status st;
        if (!block) MPI_Iprobe(MPI_ANY_SOURCE, kTagReady, MPI_COMM_WORLD, &flag, &st);
        if (!flag) return false;
        int from = 0;
        const std::string msg = recvText(MPI_ANY_SOURCE, kTagReady, &from);
        assigned_.erase(from);
        idle_.insert(from);
        if (!msg.empty()) {
            const auto j = nlohmann::json::parse(msg);
            done_.push_back(
                {j["id"].get<std::size_t>(), j["rc"].get<int>(), j["wall"].get<double>()});
        }
        return true;
    }

    int size_;
    int localPid_ = -1;
    std::size_t localId_ = 0;
    Clock::time_point localStart_;
    std::set<int> idle_, assigned_;
    std::vector<Finished> done_;
};

} // namespace

bool mpiBuilt() {
    return true;
}

int runStudyMpi(const StudyOptions& options, const StudyCallbacks& callbacks) {
    MPI_Init(nullptr, nullptr);
    int rank = 0, size = 1;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    if (rank != 0) {
        serve();
        MPI_Finalize();
        return 0;
    }
    MpiExecutor ex(size);
    int rc = 0;
    try {
        rc = runStudy(options, callbacks, &ex);
    } catch (...) {
        ex.stopWorkers();
        MPI_Finalize();
        throw;
    }
    ex.stopWorkers();
    MPI_Finalize();
    return rc;
}

} // namespace mca::study

#else // no MPI in this build

namespace mca::study {

bool mpiBuilt() {
    return false;
}

int runStudyMpi(const StudyOptions&, const StudyCallbacks&) {
    throw StudyError("--mpi: this mca was built without MPI (install libopenmpi-dev and "
                     "reconfigure; CMake's find_package(MPI) enables it)");
}

} // namespace mca::study

#endif
