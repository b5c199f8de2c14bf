#pragma once
// The setup in force: the experiment, the controller, the parameters (the setup dock's offers,
// the differences from the experiment's defaults, the plant profile), the speed, and the
// parameter edits (each an event of the setup; submitted to a live run as a snapshot and marked
// when the loop applied it), parameters from a file (SetupFiles has the setup files). Errors
// open an error dialog and leave the setup as it was. Parts read: bridge, setup, tuning,
// explorer, backend, library, log, messages, status.
#include <QObject>
#include <QString>
#include <QStringList>
#include <string>
#include <utility>
#include <vector>

#include "WindowParts.h"
#include "experiment/ExperimentRunner.h"
#include "session/SetupFile.h"

namespace ehss::ui {

class SetupController : public QObject {
    Q_OBJECT
public:
    SetupController(const WindowParts& parts, QObject* parent);

    bool selectExperiment(const QString& nameOrPath);
    bool selectController(const QString& name);
    session::Setup currentSetup() const;
    bool applySetup(const session::Setup& s, const QString& source);
    bool applyFittedParameters(const std::vector<std::pair<std::string, double>>& values, const QString& source);
    bool loadParameterFile(const QString& path);
    void setSpeed(double speed);  // throws std::invalid_argument

    const experiment::Experiment& experiment() const { return experiment_; }
    const model::ParameterSet& parameters() const { return params_; }
    control::ControllerKind controller() const { return controller_; }
    double speed() const { return speed_; }
    const std::vector<session::ParameterEvent>& events() const { return events_; }
    experiment::RunnerConfig runnerConfig() const;

    // Where the setup's parameters came from ("the last session", a file name; empty: its
    // experiment), named when a new experiment offers them back.
    void setOrigin(const QString& origin) { setupOrigin_ = origin; }
    // The parameters that differ from the experiment's defaults, "key = value unit" each.
    QStringList differingFromDefaults() const;
    // A live run started: its edits are numbered from 1; the setup keeps only the unsubmitted.
    void newRun();

signals:
    void parameterApplied(quint64 version, quint64 tick, double t_s);

private:
    model::ParameterSet experimentDefaults() const;
    // ownParameters: the experiment's own parameters replace the setup's (what the setup left
    // had changed is offered in the setup dock, never applied).
    bool applySetup(const session::Setup& s, const QString& source, bool ownParameters);
    // The setup dock after the parameters changed: the profile and description in force, the
    // differences from the experiment's defaults.
    void showSetupState();
    void restoreOfferedValues();  // the setup dock's offer, accepted: each value an edit
    bool applyParameterValues(const std::vector<std::pair<std::string, double>>& values, const QString& source,
                              const QString& kind);
    void onParameterEdited(const QString& key, double oldValue, double newValue);
    void onApplied(quint64 version, quint64 tick, double t_s);
    void onExperimentChanged();
    void onControllerChanged();
    void onProfileChanged();

    const WindowParts& parts_;
    nlohmann::json experimentSpec_;
    experiment::Experiment experiment_;
    model::ParameterSet params_;
    control::ControllerKind controller_ = control::ControllerKind::Absmc;
    double speed_ = 1.0;
    std::vector<session::ParameterEvent> events_;
    std::uint64_t submitted_ = 0;  // snapshot versions submitted to the current run
    QString setupOrigin_;  // where the setup's parameters came from: "the last session", a file name, or empty
};

}  // namespace ehss::ui
