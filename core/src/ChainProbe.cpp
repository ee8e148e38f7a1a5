// ChainProbe: recording and measurement of the chain's staircase and wave speed.
#include "mca/ChainProbe.hpp"

#include "mca/StateArchive.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mca {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Mean of s over t in [a, b]; NaN when no sample lies there.
double windowMean(const std::vector<double>& t, const std::vector<double>& s, double a, double b) {
    auto lo = std::lower_bound(t.begin(), t.end(), a);
    auto hi = std::upper_bound(t.begin(), t.end(), b);
    if (lo >= hi) return kNaN;
    double sum = 0.0;
    for (auto it = lo; it != hi; ++it) sum += s[static_cast<std::size_t>(it - t.begin())];
    return sum / static_cast<double>(hi - lo);
}

// The time of the ideal step from `before` to `after` with the same area as s over [a, b]:
// a + integral (after - s) dt / (after - before). Ringing around the new level integrates to about
// zero, so this is steadier than a threshold crossing.
double stepTime(const std::vector<double>& t, const std::vector<double>& s, double a, double b,
                double before, double after) {
    auto lo = std::lower_bound(t.begin(), t.end(), a);
    auto hi = std::upper_bound(t.begin(), t.end(), b);
    if (hi - lo < 2) return kNaN;
    double area = 0.0;
    for (auto it = lo + 1; it != hi; ++it) {
        const auto k = static_cast<std::size_t>(it - t.begin());
        area += 0.5 * ((after - s[k]) + (after - s[k - 1])) * (t[k] - t[k - 1]);
    }
    return *lo + area / (after - before);
}

// First time at or after `from` when s reaches `level`, interpolated; NaN if never.
double crossing(const std::vector<double>& t, const std::vector<double>& s, double from,
                double level) {
    auto start = std::lower_bound(t.begin(), t.end(), from);
    for (auto k = static_cast<std::size_t>(start - t.begin()); k < t.size(); ++k) {
        if (s[k] >= level) {
            if (k == 0 || s[k - 1] >= level) return t[k];
            const double f = (level - s[k - 1]) / (s[k] - s[k - 1]);
            return t[k - 1] + f * (t[k] - t[k - 1]);
        }
    }
    return kNaN;
}
} // namespace

ChainProbe::ChainProbe(const Simulation& sim, double drivenVelocity, double referenceSize,
                       std::int64_t expectedSteps)
    : u_(drivenVelocity), d_(referenceSize) {
    constexpr std::int64_t kMaxSamples = 4'000'000;
    stride_ = std::max<std::int64_t>(1, expectedSteps / kMaxSamples);
    const auto reserve = static_cast<std::size_t>(std::min(expectedSteps / stride_ + 2, kMaxSamples + 2));
    t_.reserve(reserve);
    s_.reserve(reserve);
    arrival_.assign(sim.automata.size(), kNaN);
    arrival_[0] = 0.0;
    t_.push_back(sim.time());
    s_.push_back(drivenEndStress(sim));
}

void ChainProbe::record(const Simulation& sim) {
    if (sim.steps() % stride_ == 0) {
        t_.push_back(sim.time());
        s_.push_back(drivenEndStress(sim));
    }
    if (u_ == 0.0) return;
    const auto& vx = sim.automata.vx;
    const double half = 0.5 * std::abs(u_);
    const double sign = u_ > 0.0 ? 1.0 : -1.0;
    while (next_ < arrival_.size()) {
        const double v = sign * vx[next_];
        if (v < half) {
            prevV_ = v;
            break;
        }
        const double f = (v > prevV_) ? (half - prevV_) / (v - prevV_) : 1.0;
        arrival_[next_] = prevT_ + std::clamp(f, 0.0, 1.0) * (sim.time() - prevT_);
        ++next_;
        prevV_ = next_ < arrival_.size() ? sign * vx[next_] : 0.0;
    }
    prevT_ = sim.time();
}

ChainMeasures ChainProbe::analyse() const {
    ChainMeasures m;
    m.waveSpeed = m.firstPlateauStress = m.stairPeriod = kNaN;
    const std::size_t n = arrival_.size();
    m.arrivals = static_cast<int>(next_) - 1;

    // Wave speed over the middle three fifths of the chain, away from the piston's transient and
    // the reflection at the far end.
    const std::size_t k0 = std::max<std::size_t>(1, n / 5);
    const std::size_t k1 = std::min(next_, (4 * n) / 5 + 1);
    if (k1 > k0 + 2) {
        double st = 0, sx = 0, stt = 0, stx = 0;
        const double cnt = static_cast<double>(k1 - k0);
        for (std::size_t k = k0; k < k1; ++k) {
            const double t = arrival_[k], x = static_cast<double>(k) * d_;
            st += t; sx += x; stt += t * t; stx += t * x;
        }
        const double den = cnt * stt - st * st;
        if (den > 0.0) m.waveSpeed = (cnt * stx - st * sx) / den;
    }
    if (!(m.waveSpeed > 0.0) || t_.size() < 4) return m;

    const double tEnd = t_.back();
    const double t1 = static_cast<double>(n - 1) * d_ / m.waveSpeed;
    if (tEnd < t1) return m;
    m.firstPlateauStress = windowMean(t_, s_, 0.3 * t1, t1);
    if (!(m.firstPlateauStress > 0.0)) return m;

    // rises[0] is the piston's start-up (not a stair jump: its shape is the start transient);
    // rises[k >= 1] is the return of the k-th reflection. After each jump the next stair's duration
    // is predicted from the last two (a nonlinear chain's stairs shorten; the first return takes
    // T1 + T1', so the next stair lasts about (T1 + T1') T1'/T1), and a provisional level over the
    // middle half of the prediction sets the threshold for the next jump.
    std::vector<double> rises{crossing(t_, s_, 0.0, 0.5 * m.firstPlateauStress)};
    std::vector<double> provisional{m.firstPlateauStress};
    double prevLevel = -m.firstPlateauStress; // makes the first threshold 2 P0
    double searchFrom = t1, lastDuration = NAN;
    for (int guard = 0; guard < 100000; ++guard) {
        const double level = provisional.back();
        const double threshold = level + 0.5 * (level - prevLevel);
        const double tj = crossing(t_, s_, searchFrom, threshold);
        if (!std::isfinite(tj)) break;
        const double duration = tj - rises.back();
        const double predicted = rises.size() == 1
                                     ? duration * (duration - t1) / t1
                                     : duration * std::min(1.0, duration / lastDuration);
        if (!(predicted > 0.0) || tj + 0.75 * predicted > tEnd) break;
        const double next = windowMean(t_, s_, tj + 0.25 * predicted, tj + 0.75 * predicted);
        if (!std::isfinite(next)) break;
        rises.push_back(tj);
        prevLevel = level;
        provisional.push_back(next);
        searchFrom = tj + 0.5 * predicted;
        lastDuration = duration;
    }
    m.stairLevels.push_back(m.firstPlateauStress);
    // Each later plateau is the mean over the middle half between its jump and the next; the last
    // stair counts when the run holds the middle half of a stair as long as the one before it.
    for (std::size_t k = 1; k < rises.size(); ++k) {
        double level = NAN;
        if (k + 1 < rises.size()) {
            const double span = rises[k + 1] - rises[k];
            level = windowMean(t_, s_, rises[k] + 0.25 * span, rises[k] + 0.75 * span);
        } else {
            const double span = rises[k] - rises[k - 1];
            if (rises[k] + 0.75 * span <= tEnd)
                level = windowMean(t_, s_, rises[k] + 0.25 * span, rises[k] + 0.75 * span);
        }
        if (!std::isfinite(level)) {
            rises.resize(k);
            break;
        }
        m.stairLevels.push_back(level);
    }
    // Refine every reflection jump to its equal-area step time.
    for (std::size_t k = 1; k < rises.size(); ++k) {
        const double window = 0.25 * (k + 1 < rises.size() ? rises[k + 1] - rises[k]
                                                           : rises[k] - rises[k - 1]);
        const double refined = stepTime(t_, s_, rises[k] - window, rises[k] + window,
                                        m.stairLevels[k - 1], m.stairLevels[k]);
        m.jumpTimes.push_back(std::isfinite(refined) ? refined : rises[k]);
    }
    for (std::size_t k = 1; k < m.jumpTimes.size(); ++k)
        m.stairDurations.push_back(m.jumpTimes[k] - m.jumpTimes[k - 1]);
    if (!m.stairDurations.empty()) m.stairPeriod = m.stairDurations.front();
    return m;
}

} // namespace mca

namespace mca {

void ChainProbe::visitState(StateArchive& ar) {
    ar("times", t_);
    ar("stresses", s_);
    ar("arrivals", arrival_);
    ar("next", next_);
    ar("previous_velocity", prevV_);
    ar("previous_time", prevT_);
}

} // namespace mca
