// ResultsReplay: results.h5 frames as snapshots.
#include "ResultsReplay.hpp"

#include "Results.hpp"

#include <nlohmann/json.hpp>

#include <QDir>
#include <QFileInfo>

#include <algorithm>
#include <cmath>

namespace mca::ui {

ResultsReplay::ResultsReplay() = default;
ResultsReplay::~ResultsReplay() = default;

bool ResultsReplay::open(const QString& path, QString* error) {
    QString file = path;
    if (QFileInfo(path).isDir()) file = path + "/" + results::kResultsFile;
    try {
        auto reader = std::make_unique<results::ResultsReader>(file.toStdString());
        times_ = reader->frameTimes();
        steps_ = reader->frameSteps();
        if (times_.empty()) throw results::ResultsError(file.toStdString() + ": holds no frame");
        const std::vector<double> r = reader->radius();
        radius_.assign(r.begin(), r.end());
        body_ = reader->body();
        bodyNames_ = reader->bodyNames();
        material_ = reader->material();
        materialNames_ = reader->materialNames();
        history_.clear();
        history_.columns = reader->historyColumns();
        std::vector<std::vector<double>> cols;
        std::size_t rows = 0;
        for (const auto& c : history_.columns) {
            cols.push_back(reader->history(c));
            rows = cols.size() == 1 ? cols.back().size() : std::min(rows, cols.back().size());
        }
        history_.values.resize(rows * history_.columns.size());
        for (std::size_t row = 0; row < rows; ++row)
            for (std::size_t c = 0; c < cols.size(); ++c)
                history_.values[row * cols.size() + c] = cols[c][row];
        history_.nextRow = static_cast<std::int64_t>(rows);
        const auto scene = nlohmann::json::parse(reader->sceneJson(), nullptr, false);
        sceneName_ = scene.is_object() && scene.contains("name") && scene["name"].is_string()
                         ? QString::fromStdString(scene["name"].get<std::string>())
                         : QFileInfo(file).dir().dirName();
        reader_ = std::move(reader);
        path_ = file;
        return true;
    } catch (const std::exception& e) {
        if (error) *error = QString::fromStdString(e.what());
        return false;
    }
}

std::size_t ResultsReplay::frameAt(double t) const {
    if (times_.empty()) return 0;
    const auto it = std::lower_bound(times_.begin(), times_.end(), t);
    if (it == times_.begin()) return 0;
    if (it == times_.end()) return times_.size() - 1;
    const auto k = static_cast<std::size_t>(it - times_.begin());
    return *it - t < t - times_[k - 1] ? k : k - 1;
}

bool ResultsReplay::frame(std::size_t k, Snapshot& out, QString* error) const {
    if (!reader_ || k >= times_.size()) {
        if (error) *error = QStringLiteral("no frame %1").arg(k);
        return false;
    }
    try {
        const std::size_t n = reader_->automata();
        const std::vector<float> pos = reader_->read("position", k);
        const std::vector<float> vel = reader_->read("velocity", k);
        out.serial = static_cast<std::int64_t>(k) + 1;
        out.time = times_[k];
        out.step = steps_[k];
        out.endTime = times_.back();
        out.state = RunState::Finished;
        out.x.resize(n);
        out.y.resize(n);
        for (std::size_t a = 0; a < n; ++a) {
            out.x[a] = pos[2 * a];
            out.y[a] = pos[2 * a + 1];
        }
        out.radius = radius_;
        auto set = [&](Field f, std::vector<float> v) {
            out.fields[static_cast<std::size_t>(f)] = std::move(v);
            out.available[static_cast<std::size_t>(f)] = true;
        };
        std::vector<float> vx(n), vy(n), speed(n), body(n), material(n);
        for (std::size_t a = 0; a < n; ++a) {
            vx[a] = vel[2 * a];
            vy[a] = vel[2 * a + 1];
            speed[a] = std::hypot(vx[a], vy[a]);
            body[a] = static_cast<float>(body_[a]);
            material[a] = static_cast<float>(material_[a]);
        }
        set(Field::Body, std::move(body));
        set(Field::Material, std::move(material));
        set(Field::VelocityMagnitude, std::move(speed));
        set(Field::VelocityX, std::move(vx));
        set(Field::VelocityY, std::move(vy));
        set(Field::Pressure, reader_->read("pressure", k));
        set(Field::VonMises, reader_->read("von_mises", k));
        set(Field::PlasticStrain, reader_->read("plastic_strain", k));
        set(Field::Damage, reader_->read("damage", k));
        out.bodyNames = bodyNames_;
        out.materialNames = materialNames_;
        out.cracks.clear();
        return true;
    } catch (const std::exception& e) {
        if (error) *error = QString::fromStdString(e.what());
        return false;
    }
}

} // namespace mca::ui
