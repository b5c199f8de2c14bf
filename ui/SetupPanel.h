#pragma once
// Experiment setup: built-in experiments, a custom ramp, a step list, a CSV reference; the
// controller, the supplies to compare, the plant profile and the run speed.
#include <QWidget>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "session/SetupFile.h"

class QComboBox;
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
    void setSpeed(double speed);  // shows it (no signal)
    // The shadow twin beside each lane (residual chart, alarms). Switching to a rig
    // (setHardware) checks it, back to the simulation unchecks it; the user may change it.
    bool twin() const;
    void setTwin(bool on);  // shows it (no signal)

signals:
    void experimentChanged();
    void controllerChanged();
    void suppliesChanged();
    void speedChanged(double speed);
    void profileChanged();
    void browseReferenceRequested();  // "Browse…" for a CSV reference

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
    QComboBox* speedBox_ = nullptr;
    QLabel* description_ = nullptr;
    QLabel* hardwareNote_ = nullptr;
    bool filling_ = false;
    bool hardware_ = false;
    bool running_ = false;
    bool simTicks_[3] = {true, true, true};  // the simulation's choice, kept while on hardware
};

}  // namespace ehss::ui
