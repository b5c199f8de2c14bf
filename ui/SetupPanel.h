#pragma once
// Experiment setup: built-in experiments, a custom ramp, a step list, a CSV reference; the
// controller, the supplies to compare, the plant profile and the run speed. Above them, what is
// in force: a marker naming how many parameters differ from the experiment's defaults (the
// list of them, label / value / default / unit, under the form) and, after a new experiment
// started from its own parameters, the offer to restore the values changed before.
#include <QWidget>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "experiment/Experiment.h"
#include "session/SetupFile.h"

class QComboBox;
class QFrame;
class QPushButton;
class QScrollArea;
class QTreeWidget;
class QCheckBox;
class QDoubleSpinBox;
class QLineEdit;
class QStackedWidget;
class QLabel;

namespace ehss::ui {

// Plant profiles the setup offers: "reference" (MODEL.md), plus any the core provides.
std::vector<std::string> availableProfiles();
// Sets the profile's parameters in params; throws std::invalid_argument for an unknown one.
void applyPlantProfile(model::ParameterSet& params, const std::string& profile);
// The setup's description of e with the parameters in force: its title (the alpha it quotes
// replaced by the one in force), the duration, p_fix and the plant profile in force.
QString experimentDescription(const experiment::Experiment& e, const model::ParameterSet& inForce);

class SetupPanel : public QWidget {
    Q_OBJECT
public:
    explicit SetupPanel(QWidget* parent = nullptr);

    // The experiment object for experimentFromJson(); throws session::SetupError naming the field.
    nlohmann::json experimentSpec() const;
    std::string controller() const;
    // The supplies a run drives now (hardware: load sensing only).
    std::vector<model::SupplyKind> supplies() const;
    // The supplies chosen for the simulation (kept while a hardware backend is selected).
    std::vector<model::SupplyKind> chosenSupplies() const;
    std::string profile() const;
    double speed() const;  // 0 = as fast as possible
    // Fills the widgets (no signal).
    void apply(const session::Setup& s);
    void setCsvFile(const QString& path);
    void setRunning(bool running);
    // A hardware backend drives one supply (load sensing): the others are shown unticked as
    // paper-style estimates (from the driven lane's ps trace), restored when back on "sim".
    void setHardware(bool hardware);
    bool isHardware() const { return hardware_; }
    void setDescription(const QString& text);
    QString description() const;
    // The profile the parameters describe (model::describeProfile): a named one, or "custom"
    // (shown, not choosable). No signal.
    void showProfile(const std::string& inForce);
    // The marker and the list of the parameters of inForce that differ from defaults (the
    // experiment's own parameters, experimentId names them).
    void showDifferences(const QString& experimentId, const model::ParameterSet& inForce,
                         const model::ParameterSet& defaults);
    std::vector<std::string> differingKeys() const { return differing_; }
    // Offers values (SI) changed before a new experiment started from its own parameters:
    // a bar "Restore the N values changed on ORIGIN?" listing them against defaults, with
    // Restore (restoreRequested) and Dismiss. Values equal to their default are left out; an
    // empty offer hides the bar.
    void offerRestore(const QString& origin, const std::vector<std::pair<std::string, double>>& values,
                      const model::ParameterSet& defaults);
    const std::vector<std::pair<std::string, double>>& offeredValues() const { return offered_; }
    QString offerOrigin() const { return offerOrigin_; }
    void clearOffer();
    void setSpeed(double speed);  // shows it (no signal)
    // The shadow twin beside each lane (residual chart, alarms). Switching to a rig
    // (setHardware) checks it, back to the simulation unchecks it; the user may change it.
    bool twin() const;
    void setTwin(bool on);  // shows it (no signal)
    // The note under the twin box: the twin's commissioning on the rig in force (warn: amber,
    // uncommissioned); empty: hidden (the simulation: its twin is the model).
    void setTwinNote(const QString& text, bool warn);
    QString twinNote() const;
    // What a rig run does when its recording fails (every rig run is recorded): stop (the
    // default: a safety trip) or continue unrecorded with a warning. Shown for a rig only.
    session::RecordingFailure recordOnFailure() const;

signals:
    void experimentChanged();
    void controllerChanged();
    void suppliesChanged();
    void speedChanged(double speed);
    void profileChanged();
    void browseReferenceRequested();  // "Browse…" for a CSV reference
    void restoreRequested();          // the offer's Restore button (offeredValues())

private:
    void selectSpec(const nlohmann::json& spec);
    QComboBox* experimentBox_ = nullptr;
    QStackedWidget* custom_ = nullptr;
    QDoubleSpinBox* rampStart_ = nullptr;
    QDoubleSpinBox* rampEnd_ = nullptr;
    QDoubleSpinBox* rampSpeed_ = nullptr;
    QDoubleSpinBox* rampHold_ = nullptr;
    QCheckBox* rampReturn_ = nullptr;
    QDoubleSpinBox* stepsStart_ = nullptr;
    QLineEdit* stepsMoves_ = nullptr;
    QLineEdit* csvPath_ = nullptr;
    QComboBox* controllerBox_ = nullptr;
    QCheckBox* supplyBoxes_[3] = {};
    QComboBox* profileBox_ = nullptr;
    QCheckBox* twinBox_ = nullptr;
    QLabel* twinNote_ = nullptr;
    QComboBox* recordFailureBox_ = nullptr;
    QLabel* recordFailureLabel_ = nullptr;
    QComboBox* speedBox_ = nullptr;
    QLabel* description_ = nullptr;
    QLabel* hardwareNote_ = nullptr;
    QScrollArea* scroll_ = nullptr;
    QFrame* offer_ = nullptr;
    QLabel* offerText_ = nullptr;
    QPushButton* offerRestore_ = nullptr;
    QLabel* marker_ = nullptr;
    QLabel* differencesTitle_ = nullptr;
    QTreeWidget* differences_ = nullptr;
    std::vector<std::string> differing_;
    std::vector<std::pair<std::string, double>> offered_;
    QString offerOrigin_;
    bool filling_ = false;
    bool hardware_ = false;
    bool running_ = false;
    bool simTicks_[3] = {true, true, true};  // the simulation's choice, kept while on hardware
};

}  // namespace ehss::ui
