// StudyPanel: a study of the edited scene, run by `mca study` in the background (StudyPanel.hpp).
#include "StudyPanel.hpp"

#include "SceneDocument.hpp"

#include "mca/SceneIO.hpp"

#include <nlohmann/json.hpp>

#include <QChart>
#include <QChartView>
#include <QComboBox>
#include <QCoreApplication>
#include <QDir>
#include <QDoubleSpinBox>
#include <QFile>
#include <QFileInfo>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QLineSeries>
#include <QProgressBar>
#include <QPushButton>
#include <QRegularExpression>
#include <QScatterSeries>
#include <QSpinBox>
#include <QStandardPaths>
#include <QTableWidget>
#include <QThread>
#include <QVBoxLayout>
#include <QValueAxis>

#include <cmath>
#include <map>

namespace mca::ui {

namespace {

// The key results shown in the table, where the runs have them.
const char* const kKeys[] = {"velocity_drop_ratio", "length_loss_ratio",   "residual_velocity",
                             "perforated",          "wave_speed",          "first_plateau_stress",
                             "driven_end_stress",   "energy_balance_error"};

void numericPaths(const nlohmann::json& j, const QString& prefix, QStringList& out) {
    for (auto it = j.begin(); it != j.end(); ++it) {
        const QString key =
            j.is_array() ? QString::number(it - j.begin()) : QString::fromStdString(it.key());
        const QString path = prefix.isEmpty() ? key : prefix + "." + key;
        if (it->is_object() || it->is_array())
            numericPaths(*it, path, out);
        else if (it->is_number() && !it->is_boolean())
            out << path;
    }
}

QList<QMap<QString, QString>> parseCsv(const QByteArray& bytes) {
    const QString text = QString::fromUtf8(bytes);
    QList<QStringList> rows;
    QStringList row;
    QString cell;
    bool quoted = false;
    for (int i = 0; i < text.size(); ++i) {
        const QChar c = text[i];
        if (quoted) {
            if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
                cell += '"';
                ++i;
            } else if (c == '"') {
                quoted = false;
            } else {
                cell += c;
            }
        } else if (c == '"') {
            quoted = true;
        } else if (c == ',') {
            row << cell;
            cell.clear();
        } else if (c == '\n') {
            row << cell;
            rows << row;
            row.clear();
            cell.clear();
        } else {
            cell += c;
        }
    }
    QList<QMap<QString, QString>> out;
    for (int r = 1; r < rows.size(); ++r) {
        QMap<QString, QString> m;
        for (int k = 0; k < rows[0].size() && k < rows[r].size(); ++k) m[rows[0][k]] = rows[r][k];
        out << m;
    }
    return out;
}

} // namespace

QString StudyPanel::defaultProgram() {
    const QString beside = QDir(QCoreApplication::applicationDirPath()).filePath("mca");
    if (QFileInfo(beside).isExecutable()) return beside;
    const QString onPath = QStandardPaths::findExecutable("mca");
    return onPath.isEmpty() ? beside : onPath;
}

StudyPanel::StudyPanel(SceneDocument* doc, QWidget* parent)
    : QWidget(parent), doc_(doc), program_(defaultProgram()) {
    auto* form = new QFormLayout;
    field_ = new QComboBox(this);
    field_->setObjectName("studyField");
    field_->setEditable(true);
    field_->setToolTip(tr("The scene field that varies, by its dotted path (as mca run --set)"));
    form->addRow(tr("Varied field"), field_);
    auto* range = new QHBoxLayout;
    from_ = new QDoubleSpinBox(this);
    to_ = new QDoubleSpinBox(this);
    for (auto* s : {from_, to_}) {
        s->setDecimals(6);
        s->setRange(-1e12, 1e12);
    }
    from_->setObjectName("studyFrom");
    to_->setObjectName("studyTo");
    count_ = new QSpinBox(this);
    count_->setObjectName("studyCount");
    count_->setRange(1, 1000);
    count_->setValue(3);
    range->addWidget(from_);
    range->addWidget(new QLabel(tr("to"), this));
    range->addWidget(to_);
    range->addWidget(new QLabel(tr("values"), this));
    range->addWidget(count_);
    form->addRow(tr("From"), range);
    seeds_ = new QLineEdit("1, 2", this);
    seeds_->setObjectName("studySeeds");
    seeds_->setToolTip(tr("Strength-scatter seeds, each value run once with each"));
    form->addRow(tr("Seeds"), seeds_);
    jobs_ = new QSpinBox(this);
    jobs_->setObjectName("studyJobs");
    jobs_->setRange(1, 1024);
    jobs_->setValue(std::max(1, QThread::idealThreadCount()));
    form->addRow(tr("Runs at once"), jobs_);
    out_ = new QLineEdit(this);
    out_->setObjectName("studyOut");
    out_->setText(QDir(QStandardPaths::writableLocation(QStandardPaths::DocumentsLocation))
                      .filePath("mca-study"));
    form->addRow(tr("Folder"), out_);

    auto* buttons = new QHBoxLayout;
    run_ = new QPushButton(tr("Run study"), this);
    run_->setObjectName("studyRun");
    stop_ = new QPushButton(tr("Stop"), this);
    stop_->setObjectName("studyStop");
    stop_->setEnabled(false);
    bar_ = new QProgressBar(this);
    bar_->setRange(0, 1);
    bar_->setValue(0);
    buttons->addWidget(run_);
    buttons->addWidget(stop_);
    buttons->addWidget(bar_, 1);
    progress_ = new QLabel(this);
    progress_->setObjectName("studyProgress");
    progress_->setWordWrap(true);

    table_ = new QTableWidget(0, 0, this);
    table_->setObjectName("studyTable");
    table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
    table_->setSelectionBehavior(QAbstractItemView::SelectRows);
    table_->verticalHeader()->hide();
    table_->setToolTip(tr("Double-click a run to open it"));
    key_ = new QComboBox(this);
    key_->setObjectName("studyKey");
    chart_ = new QChart;
    chart_->legend()->setAlignment(Qt::AlignBottom);
    chartView_ = new QChartView(chart_, this);
    chartView_->setObjectName("studyChart");
    chartView_->setMinimumSize(200, 120);
    table_->setMinimumSize(160, 80);

    // Side by side (the dock is wide and short, beside Results): the form, the table, the chart.
    auto* left = new QVBoxLayout;
    left->addLayout(form);
    left->addLayout(buttons);
    left->addWidget(progress_);
    left->addStretch(1);
    auto* right = new QVBoxLayout;
    auto* keyRow = new QHBoxLayout;
    keyRow->addWidget(new QLabel(tr("Chart"), this));
    keyRow->addWidget(key_, 1);
    right->addLayout(keyRow);
    right->addWidget(chartView_, 1);
    auto* layout = new QHBoxLayout(this);
    layout->addLayout(left, 0);
    layout->addWidget(table_, 1);
    layout->addLayout(right, 1);

    connect(doc_, &SceneDocument::changed, this, &StudyPanel::refreshFields);
    connect(field_, &QComboBox::currentTextChanged, this, [this](const QString& path) {
        const auto v = doc_->effectiveValue(path);
        if (!v.is_number()) return;
        const double x = v.get<double>();
        from_->setValue(0.8 * x);
        to_->setValue(1.2 * x);
    });
    connect(run_, &QPushButton::clicked, this, [this] {
        QString error;
        if (!start(&error)) progress_->setText(error);
    });
    connect(stop_, &QPushButton::clicked, this, &StudyPanel::stop);
    connect(key_, &QComboBox::currentTextChanged, this, &StudyPanel::updateChart);
    connect(table_, &QTableWidget::cellDoubleClicked, this, [this](int row, int) {
        if (row < 0 || row >= rows_.size()) return;
        emit openRunRequested(QDir(outDir()).filePath(rows_[row].value("dir")));
    });
    process_.setProcessChannelMode(QProcess::SeparateChannels);
    connect(&process_, &QProcess::readyReadStandardError, this, &StudyPanel::readProgress);
    connect(&process_, &QProcess::readyReadStandardOutput, this,
            [this] { stderrTail_ += QString::fromUtf8(process_.readAllStandardOutput()); });
    connect(&process_, &QProcess::finished, this, [this](int code, QProcess::ExitStatus status) {
        poll_.stop();
        readProgress();
        reloadTable();
        run_->setEnabled(true);
        stop_->setEnabled(false);
        const bool crashed = status != QProcess::NormalExit;
        if (crashed)
            progress_->setText(tr("Study stopped"));
        else if (code == 0)
            progress_->setText(progress_->text() + tr(" - finished"));
        else if (code == 3)
            progress_->setText(progress_->text() + tr(" - finished; some runs failed"));
        else
            progress_->setText(stderrTail_.trimmed().split('\n').last());
        emit finished(crashed ? -1 : code);
    });
    poll_.setInterval(500);
    connect(&poll_, &QTimer::timeout, this, &StudyPanel::reloadTable);
    refreshFields();
}

StudyPanel::~StudyPanel() {
    if (isRunning()) {
        process_.kill();
        process_.waitForFinished(3000);
    }
}

QString StudyPanel::outDir() const {
    return out_->text().trimmed();
}

void StudyPanel::refreshFields() {
    const SceneDesc* scene = doc_->scene();
    if (!scene) return;
    QStringList paths;
    numericPaths(nlohmann::json::parse(sceneToJson(*scene)), "", paths);
    paths.removeAll("schema_version");
    paths.removeAll("solver.seed");
    QStringList current;
    for (int k = 0; k < field_->count(); ++k) current << field_->itemText(k);
    if (current == paths) return;
    const QString keep = field_->currentText();
    field_->blockSignals(true);
    field_->clear();
    field_->addItems(paths);
    field_->blockSignals(false);
    QString pick = paths.contains(keep) ? keep : QString();
    if (pick.isEmpty())
        for (const char* preferred :
             {"penetration.plates.0.thickness", "compression.velocity", "chain.driven_velocity"})
            if (paths.contains(preferred)) {
                pick = preferred;
                break;
            }
    if (pick.isEmpty() && !paths.isEmpty()) pick = paths.front();
    field_->setCurrentText(pick);
    if (pick != keep) emit field_->currentTextChanged(pick);
}

bool StudyPanel::start(QString* error) {
    auto fail = [&](const QString& m) {
        if (error) *error = m;
        return false;
    };
    if (isRunning()) return fail(tr("A study is running"));
    if (!doc_->isValid()) return fail(tr("The scene is not valid: %1").arg(doc_->errorMessage()));
    if (!files_.isValid()) return fail(tr("Cannot create a temporary folder"));
    if (outDir().isEmpty()) return fail(tr("Choose a folder for the study"));
    nlohmann::json seeds = nlohmann::json::array();
    for (const QString& s :
         seeds_->text().split(QRegularExpression("[,\\s]+"), Qt::SkipEmptyParts)) {
        bool ok = false;
        const qulonglong v = s.toULongLong(&ok);
        if (!ok) return fail(tr("Seeds: \"%1\" is not a non-negative integer").arg(s));
        seeds.push_back(v);
    }
    variedPath_ = field_->currentText().trimmed();
    const QString scenePath = files_.filePath("scene.json");
    const QString studyPath = files_.filePath("study.json");
    QFile scene(scenePath);
    if (!scene.open(QIODevice::WriteOnly | QIODevice::Truncate)) return fail(scene.errorString());
    scene.write(QByteArray::fromStdString(doc_->text()));
    scene.close();
    nlohmann::json study;
    study["name"] = doc_->displayName().toStdString();
    study["scene"] = "scene.json";
    study["vary"][variedPath_.toStdString()] = {
        {"from", from_->value()}, {"to", to_->value()}, {"count", count_->value()}};
    if (!seeds.empty()) study["seeds"] = seeds;
    QFile file(studyPath);
    if (!file.open(QIODevice::WriteOnly | QIODevice::Truncate)) return fail(file.errorString());
    file.write(QByteArray::fromStdString(study.dump(2) + "\n"));
    file.close();

    rows_.clear();
    lastCsv_.clear();
    stderrTail_.clear();
    table_->setRowCount(0);
    chart_->removeAllSeries();
    bar_->setRange(0, count_->value() * std::max<int>(1, static_cast<int>(seeds.size())));
    bar_->setValue(0);
    progress_->setText(tr("Starting..."));
    process_.start(program_, {"study", studyPath, "--out", outDir(), "--jobs",
                              QString::number(jobs_->value())});
    if (!process_.waitForStarted(10000))
        return fail(tr("Cannot start %1: %2").arg(program_, process_.errorString()));
    run_->setEnabled(false);
    stop_->setEnabled(true);
    poll_.start();
    return true;
}

void StudyPanel::stop() {
    if (isRunning()) process_.kill(); // the runs die with it (docs/studies.md)
}

void StudyPanel::readProgress() {
    stderrTail_ += QString::fromUtf8(process_.readAllStandardError());
    static const QRegularExpression line(
        "study: (\\d+)/(\\d+) done, (\\d+) running, (\\d+) failed, ETA ([^\\n]*)");
    QRegularExpressionMatch last;
    for (auto it = line.globalMatch(stderrTail_); it.hasNext();) last = it.next();
    if (last.hasMatch()) {
        bar_->setRange(0, last.captured(2).toInt());
        bar_->setValue(last.captured(1).toInt());
        progress_->setText(tr("%1 of %2 runs done, %3 running, %4 failed, ETA %5")
                               .arg(last.captured(1), last.captured(2), last.captured(3),
                                    last.captured(4), last.captured(5).trimmed()));
    }
    if (stderrTail_.size() > 20000) stderrTail_ = stderrTail_.right(10000);
}

void StudyPanel::reloadTable() {
    QFile f(QDir(outDir()).filePath("study.csv"));
    if (!f.open(QIODevice::ReadOnly)) return;
    const QByteArray bytes = f.readAll();
    if (bytes == lastCsv_) return;
    lastCsv_ = bytes;
    rows_.clear();
    for (const auto& row : parseCsv(bytes))
        if (row.value("status") != "pending") rows_ << row;
    QStringList columns{variedPath_, "seed", "status"};
    QStringList keys;
    for (const char* k : kKeys)
        for (const auto& row : rows_)
            if (!row.value(k).isEmpty()) {
                keys << k;
                break;
            }
    columns << keys;
    table_->setColumnCount(static_cast<int>(columns.size()));
    table_->setHorizontalHeaderLabels(columns);
    table_->setRowCount(static_cast<int>(rows_.size()));
    for (int r = 0; r < rows_.size(); ++r)
        for (int c = 0; c < columns.size(); ++c) {
            QString text = rows_[r].value(columns[c]);
            bool ok = false;
            const double v = text.toDouble(&ok);
            if (ok && c != 1) text = QString::number(v, 'g', 5);
            table_->setItem(r, c, new QTableWidgetItem(text));
        }
    table_->resizeColumnsToContents();
    const QString keep = key_->currentText();
    key_->blockSignals(true);
    key_->clear();
    key_->addItems(keys);
    key_->setCurrentText(keys.contains(keep) ? keep : (keys.isEmpty() ? QString() : keys.front()));
    key_->blockSignals(false);
    updateChart();
}

void StudyPanel::updateChart() {
    chart_->removeAllSeries();
    for (QAbstractAxis* a : chart_->axes()) chart_->removeAxis(a);
    const QString key = key_->currentText();
    if (key.isEmpty()) return;
    auto* runs = new QScatterSeries;
    runs->setName(tr("runs"));
    runs->setMarkerSize(8);
    std::map<double, std::pair<double, int>> means;
    for (const auto& row : rows_) {
        if (row.value("status") != "completed") continue;
        bool okX = false, okY = false;
        const double x = row.value(variedPath_).toDouble(&okX);
        const double y = row.value(key).toDouble(&okY);
        if (!okX || !okY) continue;
        runs->append(x, y);
        means[x].first += y;
        means[x].second += 1;
    }
    auto* mean = new QLineSeries;
    mean->setName(tr("mean"));
    for (const auto& [x, s] : means) mean->append(x, s.first / s.second);
    chart_->addSeries(mean);
    chart_->addSeries(runs);
    auto* ax = new QValueAxis;
    ax->setTitleText(variedPath_);
    auto* ay = new QValueAxis;
    ay->setTitleText(key);
    chart_->addAxis(ax, Qt::AlignBottom);
    chart_->addAxis(ay, Qt::AlignLeft);
    double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
    for (const QPointF& p : runs->points()) {
        x0 = std::min(x0, p.x()), x1 = std::max(x1, p.x());
        y0 = std::min(y0, p.y()), y1 = std::max(y1, p.y());
    }
    if (std::isfinite(x0)) {
        const double mx = x1 > x0 ? 0.05 * (x1 - x0) : std::max(1e-12, 0.05 * std::abs(x0));
        const double my = y1 > y0 ? 0.1 * (y1 - y0) : std::max(1e-12, 0.1 * std::abs(y0));
        ax->setRange(x0 - mx, x1 + mx);
        ay->setRange(y0 - my, y1 + my);
    }
    for (QAbstractSeries* s :
         {static_cast<QAbstractSeries*>(mean), static_cast<QAbstractSeries*>(runs)}) {
        s->attachAxis(ax);
        s->attachAxis(ay);
    }
}

} // namespace mca::ui
