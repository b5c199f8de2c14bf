#include "SetupController.h"

#include "TwinCommissioning.h"

#include "CoreText.h"

#include <QDateTime>
#include <QFileInfo>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "AlphaExplorer.h"
#include "BackendSettings.h"
#include "EventLog.h"
#include "LoopBridge.h"
#include "ParameterText.h"
#include "RunLibrary.h"
#include "SetupPanel.h"
#include "StatusView.h"
#include "TuningPanel.h"
#include "WindowMessages.h"
#include "model/PlantProfile.h"

namespace ehss::ui {

SetupController::SetupController(const WindowParts& parts, QObject* parent) : QObject(parent), parts_(parts) {
    connect(parts_.bridge, &LoopBridge::parametersApplied, this, &SetupController::onApplied);
    connect(parts_.tuning, &TuningPanel::parameterEdited, this, &SetupController::onParameterEdited);
    connect(parts_.tuning, &TuningPanel::parameterEdited, this, &SetupController::showSetupState);  // after the edit
    connect(parts_.setup, &SetupPanel::restoreRequested, this, &SetupController::restoreOfferedValues);
    connect(parts_.setup, &SetupPanel::experimentChanged, this, &SetupController::onExperimentChanged);
    connect(parts_.setup, &SetupPanel::controllerChanged, this, &SetupController::onControllerChanged);
    connect(parts_.setup, &SetupPanel::speedChanged, this, [this](double s) { setSpeed(s); });
    connect(parts_.setup, &SetupPanel::profileChanged, this, &SetupController::onProfileChanged);
    parts_.explorer->setConfigProvider([this] { return runnerConfig(); });
    connect(parts_.explorer, &AlphaExplorer::experimentRequested, this, [this](const QString& id) {
        if (selectExperiment(id)) parts_.explorer->startSweep();
    });
}

experiment::RunnerConfig SetupController::runnerConfig() const {
    experiment::RunnerConfig c;
    c.experiment = experiment_;
    c.experiment.overrides.clear();  // already in params_ (and the user's changes win)
    c.params = params_;
    c.controller = controller_;
    c.supplies = parts_.setup->supplies();
    return c;
}

void SetupController::setSpeed(double speed) {
    experiment::LiveRun::validateSpeed(speed);
    speed_ = speed;
    parts_.bridge->setSpeed(speed);
    parts_.setup->setSpeed(speed);
}

bool SetupController::selectExperiment(const QString& nameOrPath) {
    nlohmann::json spec;
    const std::string s = nameOrPath.toStdString();
    if (experiment::isBuiltinExperiment(s)) {
        spec = {{"reference", {{"type", "builtin"}, {"id", s}}}};
    } else if (nameOrPath.endsWith(".csv", Qt::CaseInsensitive)) {
        spec = {{"reference", {{"type", "csv"}, {"file", QFileInfo(nameOrPath).absoluteFilePath().toStdString()}}}};
    } else {
        try {
            const auto e = experiment::loadExperimentFile(s);
            (void)e;
        } catch (const std::exception& e) {
            parts_.messages->showError(tr("Experiment"), QString::fromStdString(e.what()));
            return false;
        }
        std::ifstream in(s);
        spec = nlohmann::json::parse(in);
        if (spec.contains("reference") && spec["reference"].value("type", "") == "csv") {
            auto& f = spec["reference"]["file"];
            std::filesystem::path p(f.get<std::string>());
            if (p.is_relative()) f = (std::filesystem::path(s).parent_path() / p).string();
        }
    }
    session::Setup next = currentSetup();
    next.experiment = spec;
    // Named (command line, File > Open experiment): its own parameters, even if it is the one
    // the last session left; what that session changed is offered.
    return applySetup(next, nameOrPath, true);
}

bool SetupController::selectController(const QString& name) {
    session::Setup next = currentSetup();
    next.controller = name.toStdString();
    return applySetup(next, tr("controller"));
}

session::Setup SetupController::currentSetup() const {
    session::Setup s;
    s.experiment = experimentSpec_;
    s.controller = control::controllerName(controller_);
    s.supplies = parts_.setup->chosenSupplies();  // a rig's single lane is not the setup's choice
    s.profile = parts_.setup->profile();
    s.backend = parts_.backend->url().toStdString();
    s.rig = parts_.backend->rig();
    s.speed = speed_;
    s.twin = parts_.setup->twin();
    s.twinBaseline = parts_.twin ? parts_.twin->baselineFor(parts_.backend->url()) : nullptr;  // kept with the rig's setup
    s.recordOnFailure = parts_.setup->recordOnFailure();
    s.params = params_;
    s.events = events_;
    return s;
}

bool SetupController::applySetup(const session::Setup& s, const QString& source) {
    // A newly chosen experiment brings its own parameters; a loaded setup's are the setup's.
    return applySetup(s, source, experimentSpec_ != s.experiment && source != "setup-file");
}

bool SetupController::applySetup(const session::Setup& s, const QString& source, bool ownParameters) {
    experiment::Experiment e;
    control::ControllerKind kind;
    try {
        e = experiment::experimentFromJson(s.experiment, source.toStdString() + ": experiment", ".");
        kind = control::parseControllerKind(s.controller);
        session::BackendUrl::parse(s.backend);
        if (const std::string bad = session::checkRigConnection(s.rig); !bad.empty()) throw std::invalid_argument("rig: " + bad);
        experiment::LiveRun::validateSpeed(s.speed);
    } catch (const std::exception& ex) {
        parts_.messages->showError(tr("Setup not applied"), QString::fromStdString(ex.what()));
        return false;
    }
    SetupPanel& panel = *parts_.setup;
    TuningPanel& tuning = *parts_.tuning;
    const bool firstSetup = experimentSpec_.is_null();
    // What the setup being left changed from its experiment's defaults: offered, never carried.
    std::vector<std::pair<std::string, double>> changedBefore;
    if (!firstSetup) {
        for (const auto& key : differingKeys(params_, experimentDefaults())) changedBefore.emplace_back(key, params_.get(key));
    }
    const QString origin = setupOrigin_.isEmpty() ? QString::fromStdString(experiment_.id)
                                                  : tr("%1 (%2)").arg(QString::fromStdString(experiment_.id), setupOrigin_);
    // Sweep points belong to the experiment they ran on.
    if (experimentSpec_ != s.experiment) parts_.explorer->clearSweep();
    experimentSpec_ = s.experiment;
    experiment_ = e;
    params_ = ownParameters ? e.applyTo(model::ParameterSet{}) : s.params;
    controller_ = kind;
    speed_ = s.speed;
    parts_.backend->assign(QString::fromStdString(s.backend), s.rig);
    // A setup commissioned on its rig brings the baseline (validated when it was read).
    if (!s.twinBaseline.is_null() && parts_.twin) parts_.twin->keep(QString::fromStdString(s.backend), s.twinBaseline);
    events_ = s.events;
    panel.apply(s);
    parts_.backend->applied();
    panel.setTwin(s.twin);  // the setup's own choice, not the backend's default
    tuning.setParameters(params_);
    tuning.setDefaults(experimentDefaults());
    tuning.setController(kind);
    if (source == "setup-file") panel.clearOffer();  // the file's values are the setup now
    if (ownParameters && !firstSetup) {
        setupOrigin_.clear();
        // An offer still open stays open (against the new defaults) unless this one replaces it.
        if (!changedBefore.empty()) panel.offerRestore(origin, changedBefore, params_);
        else panel.offerRestore(panel.offerOrigin(), panel.offeredValues(), params_);
    }
    showSetupState();
    if (!parts_.library->shownRun()) {
        // Nothing shown: the energy panel shows the chosen experiment's paper figures. A shown
        // run keeps its own experiment's (RunLibrary::displayRun), never mixed with the new one's.
        parts_.library->setIdleLanes(s.supplies);
        parts_.library->displayRun(nullptr);
    }
    if (ownParameters && !firstSetup) {
        QStringList offered;
        for (const auto& [key, value] : panel.offeredValues()) {
            offered << QString::fromStdString(key) + ' ' +
                           displayValueWithUnit(model::ParameterRegistry::instance().spec(key), value);
        }
        const QString id = QString::fromStdString(e.id);
        const QString text =
            offered.isEmpty()
                ? tr("experiment %1: its own parameters").arg(id)
                : tr("experiment %1: its own parameters; not applied, offered in the setup: %2 from %3")
                      .arg(id, offered.join(", "), panel.offerOrigin());
        parts_.log->logEvent(QStringLiteral("setup"), text);
        parts_.messages->showStatus(text, 10000);
    }
    parts_.library->redrawNow();
    parts_.status->update();
    return true;
}

void SetupController::showSetupState() {
    const model::ParameterSet d = experimentDefaults();
    parts_.setup->showProfile(model::describeProfile(params_));
    parts_.setup->showDifferences(QString::fromStdString(experiment_.id), params_, d);
    parts_.setup->setDescription(experimentDescription(experiment_, params_));
}

void SetupController::onProfileChanged() {
    try {
        applyPlantProfile(params_, parts_.setup->profile());
    } catch (const std::exception& e) {
        parts_.messages->showError(tr("Profile"), QString::fromStdString(e.what()));
        return;
    }
    parts_.tuning->setParameters(params_);
    parts_.tuning->setDefaults(experimentDefaults());
    showSetupState();
    parts_.messages->showStatus(tr("plant profile: %1").arg(QString::fromStdString(parts_.setup->profile())), 5000);
}

void SetupController::restoreOfferedValues() {
    const auto values = parts_.setup->offeredValues();
    if (values.empty()) return;
    if (applyParameterValues(values, tr("values of %1").arg(parts_.setup->offerOrigin()), QStringLiteral("setup"))) {
        parts_.setup->clearOffer();
    }
}

model::ParameterSet SetupController::experimentDefaults() const {
    // The experiment's own parameters: its overrides (alpha, p_fix, a plant profile's factors)
    // on the registry's defaults. A profile chosen in the setup is a difference from them.
    return experiment_.applyTo(model::ParameterSet{});
}

QStringList SetupController::differingFromDefaults() const {
    const model::ParameterSet d = experimentDefaults();
    QStringList out;
    for (const auto& s : model::ParameterRegistry::instance().specs()) {
        const double v = params_.get(s.key);
        if (v == d.get(s.key)) continue;
        out << QStringLiteral("%1 = %2 %3")
                   .arg(QString::fromStdString(s.key))
                   .arg(num(v * s.displayScale, 'g', 6))
                   .arg(QString::fromStdString(s.displayUnit == "1" ? "" : s.displayUnit))
                   .trimmed();
    }
    return out;
}

void SetupController::onExperimentChanged() {
    nlohmann::json spec;
    try {
        spec = parts_.setup->experimentSpec();
    } catch (const std::exception& e) {
        parts_.messages->showError(tr("Experiment"), QString::fromStdString(e.what()));
        parts_.setup->apply(currentSetup());
        return;
    }
    session::Setup next = currentSetup();
    next.experiment = spec;
    if (!applySetup(next, tr("setup"))) parts_.setup->apply(currentSetup());
}

void SetupController::onControllerChanged() {
    session::Setup next = currentSetup();
    next.controller = parts_.setup->controller();
    applySetup(next, tr("setup"));
}

bool SetupController::loadParameterFile(const QString& path) {
    model::ParameterSet next = params_;
    try {
        next.loadFile(path.toStdString());  // names the file, the key, the value and the range
    } catch (const std::exception& e) {
        parts_.messages->showError(tr("Parameters not loaded"), QString::fromStdString(e.what()));
        return false;
    }
    std::vector<std::pair<std::string, double>> values;
    for (const auto& spec : model::ParameterRegistry::instance().specs()) {
        if (next.get(spec.key) != params_.get(spec.key)) values.emplace_back(spec.key, next.get(spec.key));
    }
    return applyFittedParameters(values, QFileInfo(path).fileName());
}

bool SetupController::applyFittedParameters(const std::vector<std::pair<std::string, double>>& values,
                                            const QString& source) {
    return applyParameterValues(values, source, QStringLiteral("calibrate"));
}

bool SetupController::applyParameterValues(const std::vector<std::pair<std::string, double>>& values,
                                           const QString& source, const QString& kind) {
    const auto& registry = model::ParameterRegistry::instance();
    model::ParameterSet next = params_;
    try {
        for (const auto& [key, value] : values) {
            const auto& spec = registry.spec(key);
            if (parts_.bridge->isActive() && !spec.liveTunable && value != params_.get(key)) {
                // The tuning panel's refusal, word for word (and its translation).
                throw std::invalid_argument(QObject::tr("%1 is structural: it is read when a run starts and cannot "
                                                        "change during the run; stop the run to change it")
                                                .arg(QString::fromStdString(key))
                                                .toStdString());
            }
            next.set(key, value);
        }
        next.validate();
    } catch (const std::exception& e) {
        parts_.messages->showError(tr("Parameters not applied"), QString::fromStdString(e.what()));
        return false;
    }
    const model::ParameterSet old = params_;
    parts_.tuning->setParameters(next);
    QStringList changes;
    for (const auto& [key, value] : values) {
        const double before = old.get(key);
        if (before == value) continue;
        // An edit like a typed one: in the setup's events, submitted to a live run.
        onParameterEdited(QString::fromStdString(key), before, value);
        const auto& spec = registry.spec(key);
        changes << QStringLiteral("%1 %2 -> %3 %4")
                       .arg(QString::fromStdString(key))
                       .arg(num(before * spec.displayScale, 'g', 6))
                       .arg(num(value * spec.displayScale, 'g', 6))
                       .arg(QString::fromStdString(spec.displayUnit == "1" ? "" : spec.displayUnit))
                       .trimmed();
    }
    const QString text = changes.isEmpty() ? tr("%1: every value already as fitted").arg(source)
                                           : tr("%1 applied: %2").arg(source, changes.join(QStringLiteral("; ")));
    parts_.log->logEvent(kind, text);
    parts_.messages->showStatus(text, 10000);
    showSetupState();
    return true;
}

void SetupController::newRun() {
    events_.erase(std::remove_if(events_.begin(), events_.end(), [](const session::ParameterEvent& e) { return e.version != 0; }),
                  events_.end());
    submitted_ = 0;
}

void SetupController::onParameterEdited(const QString& key, double oldValue, double newValue) {
    params_ = parts_.tuning->parameters();
    session::ParameterEvent e;
    e.wallTime = QDateTime::currentDateTime().toString(Qt::ISODateWithMs).toStdString();
    e.key = key.toStdString();
    e.oldValue = oldValue;
    e.newValue = newValue;
    e.t_s = std::nan("");
    session::RunRecord* rec = parts_.library->recordingRun();
    if (rec && parts_.bridge->submitParameters(params_)) {
        e.version = ++submitted_;
        const auto st = parts_.bridge->status();
        e.t_s = st.experimentTime_s;
        e.appliedTick = st.ticksDone;  // the tick count at submission, replaced when applied
        rec->edits.push_back(e);
    }
    events_.push_back(e);
    const auto& spec = model::ParameterRegistry::instance().spec(e.key);
    const double sc = spec.displayScale;
    EventLog::Line l{EventLog::wallTimeNow(), e.t_s, false, QStringLiteral("edit"),
                     QStringLiteral("%1: %2 → %3 %4")
                         .arg(key)
                         .arg(num(oldValue * sc, 'g', 6))
                         .arg(num(newValue * sc, 'g', 6))
                         .arg(QString::fromStdString(spec.displayUnit == "1" ? "" : spec.displayUnit))
                         .trimmed()};
    if (e.version) {
        l.runId = rec->id;
        l.version = e.version;
    }
    parts_.log->add(l);
}

void SetupController::onApplied(quint64 version, quint64 tick, double t_s) {
    auto mark = [&](std::vector<session::ParameterEvent>& list) {
        for (auto& e : list) {
            if (e.version == version) {
                e.appliedAt_s = t_s;
                e.appliedTick = tick;
            }
        }
    };
    mark(events_);
    session::RunRecord* rec = parts_.library->recordingRun();
    if (rec) mark(rec->edits);
    parts_.log->markApplied(rec ? rec->id : 0, version, t_s);
    emit parameterApplied(version, tick, t_s);
}

}  // namespace ehss::ui
