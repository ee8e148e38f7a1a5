// StudyPanel: a study of the scene in the editor (docs/studies.md, docs/studio.md "Study"). Pick
// the varied field from the scene's numeric fields (its dotted path, as `mca run --set` names it),
// its range (from, to, count) and the seeds; Run writes the scene and a study file to a private
// temporary folder and runs `mca study ... --out DIR --jobs N` (the mca beside mca-studio) as a
// child process, so the window stays responsive and Stop kills the study (its runs die with it; a
// later Run on the same folder keeps the finished runs). Progress (done, running, failed, ETA)
// comes from the study's progress lines, the table and the chart from study.csv as the study
// rewrites it after every run. Double-clicking a row asks the window to open that run
// (openRunRequested: the run's directory).
//
// Object names: "studyField", "studyFrom", "studyTo", "studyCount", "studySeeds", "studyJobs",
// "studyOut", "studyRun", "studyStop", "studyProgress", "studyTable", "studyKey", "studyChart".
#pragma once

#include <QList>
#include <QMap>
#include <QProcess>
#include <QStringList>
#include <QTemporaryDir>
#include <QTimer>
#include <QWidget>

class QChart;
class QChartView;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QProgressBar;
class QPushButton;
class QSpinBox;
class QTableWidget;

namespace mca::ui {

class SceneDocument;

class StudyPanel : public QWidget {
    Q_OBJECT

public:
    StudyPanel(SceneDocument* doc, QWidget* parent = nullptr);
    ~StudyPanel() override;

    // Starts the study as the form describes it; false (and *error) if it cannot start.
    bool start(QString* error = nullptr);
    void stop();
    bool isRunning() const { return process_.state() != QProcess::NotRunning; }
    // study.csv's rows as last read (name -> cell).
    const QList<QMap<QString, QString>>& rows() const { return rows_; }
    QString outDir() const;
    // The mca binary the panel runs: beside mca-studio, else on PATH, unless set.
    QString program() const { return program_; }
    void setProgram(const QString& path) { program_ = path; }
    static QString defaultProgram();

    QSize sizeHint() const override { return {420, 150}; }

signals:
    void openRunRequested(const QString& runDir);
    void finished(int exitCode);

private:
    void refreshFields();
    void readProgress();
    void reloadTable();
    void updateChart();

    SceneDocument* doc_;
    QComboBox* field_;
    QDoubleSpinBox *from_, *to_;
    QSpinBox *count_, *jobs_;
    QLineEdit *seeds_, *out_;
    QPushButton *run_, *stop_;
    QLabel* progress_;
    QProgressBar* bar_;
    QTableWidget* table_;
    QComboBox* key_;
    QChartView* chartView_;
    QChart* chart_;
    QProcess process_;
    QTimer poll_;
    QTemporaryDir files_;
    QString stderrTail_;
    QString variedPath_;
    QString program_;
    QList<QMap<QString, QString>> rows_;
    QByteArray lastCsv_;
};

} // namespace mca::ui
