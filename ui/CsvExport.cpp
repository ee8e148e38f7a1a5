// CsvExport: %.9g numbers (enough to read back a float exactly, and a double to 1e-9), '\n' rows.
#include "CsvExport.hpp"

#include <QSaveFile>

#include <cstdio>
#include <string>

namespace mca::ui {

namespace {

void appendNumber(std::string& out, double v) {
    char buf[32];
    const int n = std::snprintf(buf, sizeof buf, "%.9g", v);
    out.append(buf, static_cast<std::size_t>(n));
}

bool writeText(const std::string& text, const QString& path, QString* error) {
    QSaveFile f(path);
    if (!f.open(QIODevice::WriteOnly) ||
        f.write(text.data(), static_cast<qint64>(text.size())) != static_cast<qint64>(text.size()) ||
        !f.commit()) {
        if (error) *error = QString("%1: cannot write: %2").arg(path, f.errorString());
        return false;
    }
    return true;
}

} // namespace

QString fieldColumnName(Field f) {
    const FieldInfo& info = fieldInfo(f);
    QString unit = QString(info.unit).replace('/', '_');
    return unit.isEmpty() ? QString(info.name) : QString("%1_%2").arg(info.name, unit);
}

bool writeSeriesCsv(const SeriesHistory& h, const QString& path, QString* error) {
    std::string out;
    for (std::size_t c = 0; c < h.columns.size(); ++c) {
        if (c) out += ',';
        out += h.columns[c];
    }
    out += '\n';
    const std::size_t width = h.columns.size();
    out.reserve(out.size() + h.values.size() * 16);
    for (std::size_t r = 0; r < h.rowCount(); ++r) {
        for (std::size_t c = 0; c < width; ++c) {
            if (c) out += ',';
            appendNumber(out, h.at(r, c));
        }
        out += '\n';
    }
    return writeText(out, path, error);
}

bool writeFieldCsv(const Snapshot& s, const QString& path, QString* error) {
    std::string out = "# time_s=";
    appendNumber(out, s.time);
    out += " step=" + std::to_string(s.step) + " state=" + toString(s.state) + "\n";
    out += "automaton,x_m,y_m,radius_m";
    std::vector<Field> fields;
    for (std::size_t k = 0; k < kFieldCount; ++k) {
        const auto f = static_cast<Field>(k);
        if (!s.hasField(f)) continue;
        fields.push_back(f);
        out += ',';
        out += fieldColumnName(f).toStdString();
    }
    out += '\n';
    for (std::size_t k = 0; k < s.automata(); ++k) {
        out += std::to_string(k);
        for (const float v : {s.x[k], s.y[k], s.radius[k]}) {
            out += ',';
            appendNumber(out, v);
        }
        for (const Field f : fields) {
            out += ',';
            appendNumber(out, s.field(f)[k]);
        }
        out += '\n';
    }
    return writeText(out, path, error);
}

} // namespace mca::ui
