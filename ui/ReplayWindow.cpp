// ReplayWindow: the replay of results.h5 with a timeline, and the comparison of two runs.
#include "ReplayWindow.hpp"

#include "ViewPanel.hpp"

#include <QBoxLayout>
#include <QChart>
#include <QChartView>
#include <QComboBox>
#include <QDir>
#include <QFileDialog>
#include <QFileInfo>
#include <QLabel>
#include <QLineSeries>
#include <QMessageBox>
#include <QPushButton>
#include <QSlider>
#include <QToolButton>
#include <QValueAxis>

#include <algorithm>
#include <cmath>
#include <limits>

namespace mca::ui {

namespace {

constexpr int kTickMs = 33;                 // about 30 pictures per second at most
constexpr double kFramesPerSecondAt1x = 10; // playback at 1x: 10 frames per second
constexpr double kSpeeds[] = {0.25, 0.5, 1.0, 2.0, 4.0, 8.0};

// The history column plotted first: the rod's velocity where there is one.
int defaultColumn(const SeriesHistory& h) {
    for (const char* name :
         {"rod_velocity_m_s", "driven_end_stress_Pa", "driven_end_compressive_stress_Pa"}) {
        const int c = h.column(name);
        if (c >= 0) return c;
    }
    return std::min<int>(3, static_cast<int>(h.columns.size()) - 1);
}

} // namespace

ReplayWindow::ReplayWindow(QWidget* parent) : QWidget(parent, Qt::Window) {
    setAttribute(Qt::WA_DeleteOnClose, false);
    auto* top = new QVBoxLayout(this);
    auto* views = new QHBoxLayout;
    view_ = new ViewPanel(this);
    view_->setObjectName("replayView");
    compareView_ = new ViewPanel(this);
    compareView_->setObjectName("replayCompareView");
    compareView_->hide();
    views->addWidget(view_, 1);
    views->addWidget(compareView_, 1);
    top->addLayout(views, 3);

    auto* controls = new QHBoxLayout;
    back_ = new QToolButton(this);
    back_->setObjectName("replayStepBack");
    back_->setText(tr("<"));
    back_->setToolTip(tr("One frame back"));
    play_ = new QPushButton(tr("Play"), this);
    play_->setObjectName("replayPlay");
    play_->setCheckable(true);
    forward_ = new QToolButton(this);
    forward_->setObjectName("replayStepForward");
    forward_->setText(tr(">"));
    forward_->setToolTip(tr("One frame forward"));
    timeline_ = new QSlider(Qt::Horizontal, this);
    timeline_->setObjectName("replayTimeline");
    timeline_->setRange(0, 0);
    time_ = new QLabel(this);
    time_->setObjectName("replayTime");
    time_->setMinimumWidth(160);
    speed_ = new QComboBox(this);
    speed_->setObjectName("replaySpeed");
    for (double s : kSpeeds) speed_->addItem(QStringLiteral("%1x").arg(s), s);
    speed_->setCurrentIndex(2);
    speed_->setToolTip(tr("Playback speed (1x: %1 frames per second)").arg(kFramesPerSecondAt1x));
    compare_ = new QPushButton(tr("Compare with..."), this);
    compare_->setObjectName("replayCompare");
    for (QWidget* w : std::initializer_list<QWidget*>{back_, play_, forward_})
        controls->addWidget(w);
    controls->addWidget(timeline_, 1);
    controls->addWidget(time_);
    controls->addWidget(speed_);
    controls->addWidget(compare_);
    top->addLayout(controls);

    auto* plotRow = new QHBoxLayout;
    column_ = new QComboBox(this);
    column_->setObjectName("replayColumn");
    column_->setSizeAdjustPolicy(QComboBox::AdjustToContents);
    chart_ = new QChart;
    chart_->legend()->setAlignment(Qt::AlignBottom);
    xAxis_ = new QValueAxis(chart_);
    yAxis_ = new QValueAxis(chart_);
    xAxis_->setTitleText(tr("time (s)"));
    xAxis_->setLabelFormat("%.3g");
    chart_->addAxis(xAxis_, Qt::AlignBottom);
    chart_->addAxis(yAxis_, Qt::AlignLeft);
    plot_ = new QChartView(chart_, this);
    plot_->setObjectName("replayPlot");
    plot_->setMinimumHeight(180);
    plotRow->addWidget(plot_, 1);
    plotRow->addWidget(column_, 0, Qt::AlignTop);
    top->addLayout(plotRow, 2);
    resize(1100, 800);

    timer_.setInterval(kTickMs);
    connect(&timer_, &QTimer::timeout, this, &ReplayWindow::tick);
    connect(timeline_, &QSlider::valueChanged, this,
            [this](int v) { showFrame(static_cast<std::size_t>(std::max(v, 0))); });
    connect(play_, &QPushButton::toggled, this, &ReplayWindow::setPlaying);
    connect(back_, &QToolButton::clicked, this, [this] {
        setPlaying(false);
        if (frame_ > 0) showFrame(frame_ - 1);
    });
    connect(forward_, &QToolButton::clicked, this, [this] {
        setPlaying(false);
        if (frame_ + 1 < primary_.frames()) showFrame(frame_ + 1);
    });
    connect(column_, &QComboBox::currentIndexChanged, this, [this] { replot(); });
    connect(compare_, &QPushButton::clicked, this, [this] {
        const QString dir = QFileDialog::getExistingDirectory(this, tr("Run to compare with"));
        if (!dir.isEmpty()) openComparison(dir);
    });
    // The second view follows the first's field.
    connect(view_, &ViewPanel::fieldChanged, compareView_, &ViewPanel::setField);
}

ReplayWindow::~ReplayWindow() {
    view_->clear();
    compareView_->clear();
}

bool ReplayWindow::open(const QString& path, QString* error, bool quiet) {
    QString why;
    setPlaying(false);
    view_->clear();
    if (!primary_.open(path, &why)) {
        if (error) *error = why;
        if (!quiet) QMessageBox::warning(this, tr("Open results"), why);
        return false;
    }
    setWindowTitle(tr("Replay: %1").arg(primary_.sceneName()));
    column_->blockSignals(true);
    column_->clear();
    const SeriesHistory& h = primary_.history();
    for (std::size_t c = 0; c < h.columns.size(); ++c) {
        const QString name = QString::fromStdString(h.columns[c]);
        if (name != "time_s" && name != "step") column_->addItem(name, static_cast<int>(c));
    }
    column_->setCurrentIndex(std::max(0, column_->findData(defaultColumn(h))));
    column_->blockSignals(false);
    timeline_->blockSignals(true);
    timeline_->setRange(0, static_cast<int>(primary_.frames()) - 1);
    timeline_->setValue(0);
    timeline_->blockSignals(false);
    frame_ = std::numeric_limits<std::size_t>::max();
    replot();
    view_->fitToAutomata();
    showFrame(0);
    return true;
}

bool ReplayWindow::openComparison(const QString& path, QString* error, bool quiet) {
    QString why;
    compareView_->clear();
    if (!other_.open(path, &why)) {
        if (error) *error = why;
        if (!quiet) QMessageBox::warning(this, tr("Compare with"), why);
        return false;
    }
    compareView_->setField(view_->field());
    compareView_->show();
    compareView_->fitToAutomata();
    replot();
    const std::size_t k = frame_;
    frame_ = std::numeric_limits<std::size_t>::max();
    showFrame(k < primary_.frames() ? k : 0);
    return true;
}

void ReplayWindow::showFrame(std::size_t k) {
    if (!primary_.isOpen() || k >= primary_.frames() || k == frame_) return;
    QString why;
    if (!primary_.frame(k, snapshot_, &why)) {
        setPlaying(false);
        QMessageBox::warning(this, tr("Replay"), why);
        return;
    }
    frame_ = k;
    view_->showSnapshot(&snapshot_);
    if (other_.isOpen()) { // the other run at the same simulated time
        const std::size_t j = other_.frameAt(snapshot_.time);
        if (other_.frame(j, otherSnapshot_, &why)) compareView_->showSnapshot(&otherSnapshot_);
    }
    time_->setText(tr("t = %1 us  (frame %2 of %3)")
                       .arg(snapshot_.time * 1e6, 0, 'f', 3)
                       .arg(k + 1)
                       .arg(primary_.frames()));
    if (timeline_->value() != static_cast<int>(k)) {
        timeline_->blockSignals(true);
        timeline_->setValue(static_cast<int>(k));
        timeline_->blockSignals(false);
    }
    moveCursor();
}

double ReplayWindow::speed() const {
    return speed_->currentData().toDouble();
}

void ReplayWindow::setPlaying(bool on) {
    if (on && primary_.frames() > 1) {
        if (frame_ + 1 >= primary_.frames()) showFrame(0); // from the start again
        pending_ = 0.0;
        timer_.start();
    } else {
        timer_.stop();
    }
    play_->blockSignals(true);
    play_->setChecked(timer_.isActive());
    play_->setText(timer_.isActive() ? tr("Pause") : tr("Play"));
    play_->blockSignals(false);
}

void ReplayWindow::tick() {
    pending_ += speed() * kFramesPerSecondAt1x * kTickMs / 1000.0;
    const auto steps = static_cast<std::size_t>(pending_);
    if (steps == 0) return;
    pending_ -= static_cast<double>(steps);
    const std::size_t next = std::min(frame_ + steps, primary_.frames() - 1);
    showFrame(next);
    if (next + 1 >= primary_.frames()) setPlaying(false);
}

int ReplayWindow::plottedRuns() const {
    int n = 0;
    for (QAbstractSeries* s : chart_->series())
        if (s != cursor_) ++n;
    return n;
}

void ReplayWindow::replot() {
    chart_->removeAllSeries(); // deletes them, the cursor too
    cursor_ = nullptr;
    if (!primary_.isOpen() || column_->count() == 0) return;
    const std::string name = column_->currentText().toStdString();
    yMin_ = std::numeric_limits<double>::infinity();
    yMax_ = -yMin_;
    double tMax = 0.0;
    auto add = [&](const ResultsReplay& run, const QString& label) {
        const SeriesHistory& h = run.history();
        const int tc = h.column("time_s"), yc = h.column(name);
        if (tc < 0 || yc < 0) return;
        auto* s = new QLineSeries;
        s->setName(label);
        QList<QPointF> points;
        for (std::size_t r = 0; r < h.rowCount(); ++r) {
            const double t = h.at(r, static_cast<std::size_t>(tc));
            const double y = h.at(r, static_cast<std::size_t>(yc));
            if (!std::isfinite(y)) continue;
            points.append({t, y});
            yMin_ = std::min(yMin_, y);
            yMax_ = std::max(yMax_, y);
            tMax = std::max(tMax, t);
        }
        s->replace(points);
        chart_->addSeries(s);
        s->attachAxis(xAxis_);
        s->attachAxis(yAxis_);
    };
    add(primary_, primary_.sceneName() + " (" + QFileInfo(primary_.path()).dir().dirName() + ")");
    if (other_.isOpen())
        add(other_, other_.sceneName() + " (" + QFileInfo(other_.path()).dir().dirName() + ")");
    if (!(yMax_ >= yMin_)) yMin_ = 0.0, yMax_ = 1.0;
    if (yMax_ == yMin_) yMax_ = yMin_ + 1.0;
    xAxis_->setRange(0.0, std::max(tMax, 1e-12));
    yAxis_->setRange(yMin_, yMax_);
    yAxis_->setTitleText(column_->currentText());
    cursor_ = new QLineSeries;
    cursor_->setName(tr("frame"));
    chart_->addSeries(cursor_);
    cursor_->attachAxis(xAxis_);
    cursor_->attachAxis(yAxis_);
    moveCursor();
}

void ReplayWindow::moveCursor() {
    if (!primary_.isOpen() || frame_ >= primary_.frames()) return;
    cursorTime_ = primary_.times()[frame_];
    if (cursor_) cursor_->replace(QList<QPointF>{{cursorTime_, yMin_}, {cursorTime_, yMax_}});
}

ReplayWindow* openReplay(QWidget* parent) {
    const QString dir = QFileDialog::getExistingDirectory(
        parent, QObject::tr("Open results: a run directory (holding results.h5)"));
    if (dir.isEmpty()) return nullptr;
    auto* w = new ReplayWindow(parent);
    w->setAttribute(Qt::WA_DeleteOnClose, true);
    if (!w->open(dir)) {
        delete w;
        return nullptr;
    }
    w->show();
    return w;
}

} // namespace mca::ui
