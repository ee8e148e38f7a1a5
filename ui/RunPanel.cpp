// RunPanel: tool buttons for the actions, and the progress read from each snapshot.
#include "RunPanel.hpp"

#include "AutomataLayer.hpp"

#include <QAction>
#include <QHBoxLayout>
#include <QLabel>
#include <QProgressBar>
#include <QToolButton>

#include <cmath>

namespace mca::ui {

namespace {
constexpr int kBarSteps = 1000;
}

QString runEndWarning(const QString& message, const SeriesHistory& h) {
    QStringList out;
    if (message.contains("capped branch"))
        out << QObject::tr("Warning: automata were compressed into the shock adiabat's capped "
                           "branch (past b eps ~ -0.62 its stiffness is capped, "
                           "docs/formulation.md 2.3); the law does not describe them there, so "
                           "results near them are approximate. %1")
                   .arg(message);
    const int c = h.column("deformation");
    if (c >= 0 && h.rowCount() > 0) {
        const double last = h.at(h.rowCount() - 1, static_cast<std::size_t>(c));
        if (last > 1.0)
            out << QObject::tr("Warning: the deformation reached %1 %: the driven end has moved "
                               "farther than the specimen was long, the automata are crushed "
                               "through and the results are not physical.")
                       .arg(last * 100.0, 0, 'f', 0);
    }
    return out.join(" ");
}

QString formatDuration(double s) {
    if (!std::isfinite(s) || s < 0) return "?";
    const auto t = static_cast<long long>(std::llround(s));
    if (t >= 3600)
        return QString("%1 h %2 min").arg(t / 3600).arg((t / 60) % 60, 2, 10, QChar('0'));
    if (t >= 60) return QString("%1 min %2 s").arg(t / 60).arg(t % 60, 2, 10, QChar('0'));
    return QString("%1 s").arg(t);
}

RunPanel::RunPanel(const QList<QAction*>& actions, QWidget* parent) : QWidget(parent) {
    auto* row = new QHBoxLayout(this);
    row->setContentsMargins(4, 2, 4, 2);
    for (QAction* a : actions) {
        auto* b = new QToolButton(this);
        b->setDefaultAction(a);
        b->setObjectName("button:" + a->objectName());
        b->setToolButtonStyle(Qt::ToolButtonTextOnly);
        row->addWidget(b);
    }
    bar_ = new QProgressBar(this);
    bar_->setObjectName("progress");
    bar_->setRange(0, kBarSteps);
    bar_->setMinimumWidth(220);
    row->addWidget(bar_, 1);
    state_ = new QLabel(this);
    state_->setObjectName("runState");
    rate_ = new QLabel(this);
    rate_->setObjectName("rate");
    eta_ = new QLabel(this);
    eta_->setObjectName("eta");
    for (QLabel* l : {state_, rate_, eta_}) row->addWidget(l);
    message_ = new QLabel(this);
    message_->setObjectName("runMessage");
    message_->setTextInteractionFlags(Qt::TextSelectableByMouse);
    message_->setMaximumWidth(520);
    row->addWidget(message_);
    clearProgress();
}

void RunPanel::setMessage(const QString& text, bool problem) {
    // Long messages are elided in the bar; the whole text is the tooltip.
    const QString shown = message_->fontMetrics().elidedText(text, Qt::ElideRight, 510);
    message_->setText(shown);
    message_->setToolTip(text);
    message_->setProperty("fullText", text);
    message_->setStyleSheet(problem ? "color: #d33; font-weight: bold;" : "");
    message_->setVisible(!text.isEmpty());
}

QString RunPanel::message() const {
    return message_->property("fullText").toString();
}

void RunPanel::clearProgress() {
    bar_->setValue(0);
    bar_->setFormat(tr("no run"));
    state_->setText(tr("idle"));
    rate_->clear();
    eta_->clear();
    if (message_) setMessage(QString(), false);
}

QString RunPanel::stateText() const {
    return state_->text();
}

void RunPanel::showProgress(const Snapshot& s) {
    const double frac = s.endTime > 0 ? std::clamp(s.time / s.endTime, 0.0, 1.0) : 0.0;
    bar_->setValue(static_cast<int>(std::lround(frac * kBarSteps)));
    bar_->setFormat(QString("t = %1 of %2").arg(formatTime(s.time), formatTime(s.endTime)));
    state_->setText(toString(s.state));
    const double stepsPerSecond = s.wallSeconds > 0 ? s.step / s.wallSeconds : 0.0;
    rate_->setText(tr("%1 steps/s, %2 automaton-steps/s")
                       .arg(stepsPerSecond, 0, 'g', 3)
                       .arg(s.automatonStepsPerSecond, 0, 'g', 3));
    if (s.state == RunState::Running && s.time > 0 && s.wallSeconds > 0) {
        const double eta = (s.endTime - s.time) * s.wallSeconds / s.time;
        eta_->setText(tr("ETA %1").arg(formatDuration(eta)));
    } else if (isFinal(s.state)) {
        eta_->setText(tr("took %1").arg(formatDuration(s.wallSeconds)));
    } else {
        eta_->clear();
    }
}

} // namespace mca::ui
