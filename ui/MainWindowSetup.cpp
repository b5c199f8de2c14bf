// MainWindow, second half: the setup (experiment, controller, setup files, the parameters
// carried over), the backend and its recent connections, chart export, recent files, file
// dialogs that remember their folder, and the settings (layout and last setup).
#include <QComboBox>
#include <QDateTime>
#include <QFileDialog>
#include <QFileInfo>
#include <QMenu>
#include <QScreen>
#include <QSettings>
#include <QStatusBar>
#include <filesystem>
#include <fstream>

#include "AlphaExplorer.h"
#include "ChartsPanel.h"
#include "EnergyPanel.h"
#include "LoopBridge.h"
#include "MainWindow.h"
#include "ParameterText.h"
#include "SetupPanel.h"
#include "TuningPanel.h"
#include "model/PlantProfile.h"

namespace ehss::ui {

namespace {
namespace keys {
const char* kGeometry = "window/geometry";
const char* kState = "window/state";
const char* kLastSetup = "setup/last";
const char* kRecent = "files/recent";
const char* kChartWindow = "charts/window_s";
const char* kChartsShown = "charts/shown";  // chart names, default ChartsPanel::defaultShownCharts()
const char* kRecentBackends = "backend/recent";
const char* kDialogFolder = "dialogs/folder_";  // + kind
}  // namespace keys
constexpr int kMaxRecent = 8;
constexpr int kMaxRecentBackends = 5;

// Puts value first in the list under key (once), keeping at most max entries.
void pushRecent(QSettings& settings, const char* key, const QString& value, int max) {
    QStringList r = settings.value(key).toStringList();
    r.removeAll(value);
    r.prepend(value);
    while (r.size() > max) r.removeLast();
    settings.setValue(key, r);
}

// The title line of an exported chart: the run shown (or the setup, before any run).
ChartCaption chartCaption(const session::RunRecord* run, const experiment::Experiment& setup,
                          const model::ParameterSet& params) {
    ChartCaption c;
    c.experiment = QString::fromStdString(run ? run->experiment.id : setup.id);
    c.run = run ? QString::fromStdString(run->label) : MainWindow::tr("no run yet");
    c.alpha = (run ? run->params : params).get("vspc.alpha");
    if (run && !run->events.empty()) {  // its first event is its start
        const QDateTime t = QDateTime::fromString(QString::fromStdString(run->events.front().wallTime), Qt::ISODateWithMs);
        if (t.isValid()) c.date = t.toString("yyyy-MM-dd HH:mm");
    }
    return c;
}
}  // namespace

bool MainWindow::selectExperiment(const QString& nameOrPath) {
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
            showError(tr("Experiment"), QString::fromStdString(e.what()));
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

bool MainWindow::selectController(const QString& name) {
    session::Setup next = currentSetup();
    next.controller = name.toStdString();
    return applySetup(next, tr("controller"));
}

session::Setup MainWindow::currentSetup() const {
    session::Setup s;
    s.experiment = experimentSpec_;
    s.controller = control::controllerName(controller_);
    s.supplies = setup_->chosenSupplies();  // a rig's single lane is not the setup's choice
    s.profile = setup_->profile();
    s.backend = backendUrl_.toStdString();
    s.rig = rig_;
    s.speed = speed_;
    s.twin = setup_->twin();
    s.params = params_;
    s.events = events_;
    return s;
}

bool MainWindow::applySetup(const session::Setup& s, const QString& source) {
    // A newly chosen experiment brings its own parameters; a loaded setup's are the setup's.
    return applySetup(s, source, experimentSpec_ != s.experiment && source != "setup-file");
}

bool MainWindow::applySetup(const session::Setup& s, const QString& source, bool ownParameters) {
    experiment::Experiment e;
    control::ControllerKind kind;
    try {
        e = experiment::experimentFromJson(s.experiment, source.toStdString() + ": experiment", ".");
        kind = control::parseControllerKind(s.controller);
        session::BackendUrl::parse(s.backend);
        if (const std::string bad = session::checkRigConnection(s.rig); !bad.empty()) throw std::invalid_argument("rig: " + bad);
        experiment::LiveRun::validateSpeed(s.speed);
    } catch (const std::exception& ex) {
        showError(tr("Setup not applied"), QString::fromStdString(ex.what()));
        return false;
    }
    const bool firstSetup = experimentSpec_.is_null();
    // What the setup being left changed from its experiment's defaults: offered, never carried.
    std::vector<std::pair<std::string, double>> changedBefore;
    if (!firstSetup) {
        for (const auto& key : differingKeys(params_, experimentDefaults())) changedBefore.emplace_back(key, params_.get(key));
    }
    const QString origin = setupOrigin_.isEmpty() ? QString::fromStdString(experiment_.id)
                                                  : tr("%1 (%2)").arg(QString::fromStdString(experiment_.id), setupOrigin_);
    // Sweep points belong to the experiment they ran on.
    if (experimentSpec_ != s.experiment) explorer_->clearSweep();
    experimentSpec_ = s.experiment;
    experiment_ = e;
    params_ = ownParameters ? e.applyTo(model::ParameterSet{}) : s.params;
    controller_ = kind;
    speed_ = s.speed;
    backendUrl_ = QString::fromStdString(s.backend);
    rig_ = s.rig;
    events_ = s.events;
    setup_->apply(s);
    onBackendChanged();
    setup_->setTwin(s.twin);  // the setup's own choice, not the backend's default
    tuning_->setParameters(params_);
    tuning_->setDefaults(experimentDefaults());
    tuning_->setController(kind);
    if (source == "setup-file") setup_->clearOffer();  // the file's values are the setup now
    if (ownParameters && !firstSetup) {
        setupOrigin_.clear();
        // An offer still open stays open (against the new defaults) unless this one replaces it.
        if (!changedBefore.empty()) setup_->offerRestore(origin, changedBefore, params_);
        else setup_->offerRestore(setup_->offerOrigin(), setup_->offeredValues(), params_);
    }
    showSetupState();
    if (!shownRun()) {
        // Nothing shown: the energy panel shows the chosen experiment's paper figures. A shown
        // run keeps its own experiment's (displayRun), never mixed with the new one's.
        std::vector<int> lanes;
        for (auto k : s.supplies) lanes.push_back(static_cast<int>(k));
        idleStore_.setLanes(lanes);
        displayRun(nullptr);
    }
    if (ownParameters && !firstSetup) {
        QStringList offered;
        for (const auto& [key, value] : setup_->offeredValues()) {
            offered << QString::fromStdString(key) + ' ' +
                           displayValueWithUnit(model::ParameterRegistry::instance().spec(key), value);
        }
        const QString id = QString::fromStdString(e.id);
        const QString text =
            offered.isEmpty()
                ? tr("experiment %1: its own parameters").arg(id)
                : tr("experiment %1: its own parameters; not applied, offered in the setup: %2 from %3")
                      .arg(id, offered.join(", "), setup_->offerOrigin());
        logEvent(QStringLiteral("setup"), text);
        statusBar()->showMessage(text, 10000);
    }
    redrawNow();
    updateStatus();
    return true;
}

void MainWindow::showSetupState() {
    const model::ParameterSet d = experimentDefaults();
    setup_->showProfile(model::describeProfile(params_));
    setup_->showDifferences(QString::fromStdString(experiment_.id), params_, d);
    setup_->setDescription(experimentDescription(experiment_, params_));
}

void MainWindow::restoreOfferedValues() {
    const auto values = setup_->offeredValues();
    if (values.empty()) return;
    if (applyParameterValues(values, tr("values of %1").arg(setup_->offerOrigin()), QStringLiteral("setup"))) {
        setup_->clearOffer();
    }
}

model::ParameterSet MainWindow::experimentDefaults() const {
    // The experiment's own parameters: its overrides (alpha, p_fix, a plant profile's factors)
    // on the registry's defaults. A profile chosen in the setup is a difference from them.
    return experiment_.applyTo(model::ParameterSet{});
}

QStringList MainWindow::differingFromDefaults() const {
    const model::ParameterSet d = experimentDefaults();
    QStringList out;
    for (const auto& s : model::ParameterRegistry::instance().specs()) {
        const double v = params_.get(s.key);
        if (v == d.get(s.key)) continue;
        out << QStringLiteral("%1 = %2 %3")
                   .arg(QString::fromStdString(s.key))
                   .arg(v * s.displayScale, 0, 'g', 6)
                   .arg(QString::fromStdString(s.displayUnit == "1" ? "" : s.displayUnit))
                   .trimmed();
    }
    return out;
}

void MainWindow::onBackendChanged() {
    bool hardware = false;
    try {
        hardware = session::BackendUrl::parse(backendUrl_.toStdString()).scheme != "sim";
    } catch (const std::exception&) {
        // validated where it was set
    }
    if (hardware) rememberBackend(backendUrl_);
    if (backendBox_ && backendBox_->currentText() != backendUrl_) backendBox_->setCurrentText(backendUrl_);
    setup_->setHardware(hardware);
    if (!shownRun() && !bridge_->isActive()) {
        std::vector<int> lanes;
        for (auto k : setup_->supplies()) lanes.push_back(static_cast<int>(k));
        idleStore_.setLanes(lanes);
    }
    updateStatus();
}

QStringList MainWindow::recentBackends() const { return settings_->value(keys::kRecentBackends).toStringList(); }

void MainWindow::rememberBackend(const QString& url) {
    const QStringList r = recentBackends();
    if (!r.isEmpty() && r.front() == url) return;
    pushRecent(*settings_, keys::kRecentBackends, url, kMaxRecentBackends);
    rebuildBackendBox();
}

void MainWindow::rebuildBackendBox() {
    if (!backendBox_) return;
    const QSignalBlocker block(backendBox_);
    backendBox_->clear();
    backendBox_->addItem(QStringLiteral("sim"));
    const QStringList recent = recentBackends();
    for (const QString& u : recent) {
        backendBox_->addItem(u);
        backendBox_->setItemData(backendBox_->count() - 1, tr("recent rig connection"), Qt::ToolTipRole);
    }
    if (recent.isEmpty()) backendBox_->addItem(QStringLiteral("modbus://127.0.0.1:1502"));
    backendBox_->setCurrentText(backendUrl_);
}

QString MainWindow::dialogFolder(const QString& kind) const {
    return settings_->value(keys::kDialogFolder + kind).toString();
}

QFileDialog* MainWindow::askForFile(const QString& kind, const QString& title, const QString& name,
                                    const QString& filter, bool save, std::function<void(const QString&)> done) {
    auto* d = new QFileDialog(this, title, dialogFolder(kind), filter);
    d->setObjectName("fileDialog-" + kind);
    d->setAttribute(Qt::WA_DeleteOnClose);
    d->setAcceptMode(save ? QFileDialog::AcceptSave : QFileDialog::AcceptOpen);
    d->setFileMode(save ? QFileDialog::AnyFile : QFileDialog::ExistingFile);
    if (!name.isEmpty()) d->selectFile(name);
    connect(d, &QFileDialog::fileSelected, this, [this, kind, done](const QString& f) {
        if (f.isEmpty()) return;
        settings_->setValue(keys::kDialogFolder + kind, QFileInfo(f).absolutePath());
        done(f);
    });
    d->open();  // window-modal, returns at once
    return d;
}

void MainWindow::onExperimentChanged() {
    nlohmann::json spec;
    try {
        spec = setup_->experimentSpec();
    } catch (const std::exception& e) {
        showError(tr("Experiment"), QString::fromStdString(e.what()));
        setup_->apply(currentSetup());
        return;
    }
    session::Setup next = currentSetup();
    next.experiment = spec;
    if (!applySetup(next, tr("setup"))) setup_->apply(currentSetup());
}

void MainWindow::onControllerChanged() {
    session::Setup next = currentSetup();
    next.controller = setup_->controller();
    applySetup(next, tr("setup"));
}

bool MainWindow::loadParameterFile(const QString& path) {
    model::ParameterSet next = params_;
    try {
        next.loadFile(path.toStdString());  // names the file, the key, the value and the range
    } catch (const std::exception& e) {
        showError(tr("Parameters not loaded"), QString::fromStdString(e.what()));
        return false;
    }
    std::vector<std::pair<std::string, double>> values;
    for (const auto& spec : model::ParameterRegistry::instance().specs()) {
        if (next.get(spec.key) != params_.get(spec.key)) values.emplace_back(spec.key, next.get(spec.key));
    }
    return applyFittedParameters(values, QFileInfo(path).fileName());
}

bool MainWindow::applyFittedParameters(const std::vector<std::pair<std::string, double>>& values,
                                       const QString& source) {
    return applyParameterValues(values, source, QStringLiteral("calibrate"));
}

bool MainWindow::applyParameterValues(const std::vector<std::pair<std::string, double>>& values, const QString& source,
                                      const QString& kind) {
    const auto& registry = model::ParameterRegistry::instance();
    model::ParameterSet next = params_;
    try {
        for (const auto& [key, value] : values) {
            const auto& spec = registry.spec(key);
            if (bridge_->isActive() && !spec.liveTunable && value != params_.get(key)) {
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
        showError(tr("Parameters not applied"), QString::fromStdString(e.what()));
        return false;
    }
    const model::ParameterSet old = params_;
    tuning_->setParameters(next);
    QStringList changes;
    for (const auto& [key, value] : values) {
        const double before = old.get(key);
        if (before == value) continue;
        // An edit like a typed one: in the setup's events, submitted to a live run.
        onParameterEdited(QString::fromStdString(key), before, value);
        const auto& spec = registry.spec(key);
        changes << QStringLiteral("%1 %2 -> %3 %4")
                       .arg(QString::fromStdString(key))
                       .arg(before * spec.displayScale, 0, 'g', 6)
                       .arg(value * spec.displayScale, 0, 'g', 6)
                       .arg(QString::fromStdString(spec.displayUnit == "1" ? "" : spec.displayUnit))
                       .trimmed();
    }
    const QString text = changes.isEmpty() ? tr("%1: every value already as fitted").arg(source)
                                           : tr("%1 applied: %2").arg(source, changes.join(QStringLiteral("; ")));
    logEvent(kind, text);
    statusBar()->showMessage(text, 10000);
    showSetupState();
    return true;
}

bool MainWindow::loadSetupFile(const QString& path) {
    session::Setup s;
    try {
        s = session::loadSetup(path.toStdString());
    } catch (const std::exception& e) {
        showError(tr("Cannot load setup"), QString::fromStdString(e.what()));
        return false;  // the current setup stays untouched
    }
    if (!applySetup(s, "setup-file")) return false;
    setupOrigin_ = QFileInfo(path).fileName();
    currentSetupPath_ = path;
    addRecent(path);
    statusBar()->showMessage(tr("loaded %1").arg(path), 5000);
    return true;
}

bool MainWindow::saveSetupFile(const QString& path) {
    try {
        session::saveSetup(currentSetup(), path.toStdString());
    } catch (const std::exception& e) {
        showError(tr("Cannot save setup"), QString::fromStdString(e.what()));
        return false;
    }
    currentSetupPath_ = path;
    addRecent(path);
    statusBar()->showMessage(tr("saved %1").arg(path), 5000);
    return true;
}

std::vector<double> MainWindow::chartExportScales() { return {1.0, 2.0, 4.0}; }

bool MainWindow::exportChart(int chart, const QString& path, double scale) {
    if (!charts_->exportChart(chart, path, scale, chartCaption(shownRun(), experiment_, params_))) {
        showError(tr("Export failed"), tr("%1: cannot write the chart image at %2x").arg(path).arg(scale));
        return false;
    }
    statusBar()->showMessage(tr("chart exported to %1 (%2x)").arg(path).arg(scale), 5000);
    return true;
}

void MainWindow::addRecent(const QString& path) {
    pushRecent(*settings_, keys::kRecent, QFileInfo(path).absoluteFilePath(), kMaxRecent);
    rebuildRecentMenu();
}

void MainWindow::rebuildRecentMenu() {
    recentMenu_->clear();
    const QStringList r = settings_->value(keys::kRecent).toStringList();
    for (const QString& f : r) recentMenu_->addAction(f, this, [this, f] { loadSetupFile(f); });
    recentMenu_->setEnabled(!r.isEmpty());
}

void MainWindow::saveSettings() {
    settings_->setValue(keys::kGeometry, saveGeometry());
    settings_->setValue(keys::kState, saveState());
    session::Setup s = currentSetup();
    s.events.clear();
    settings_->setValue(keys::kLastSetup, QString::fromStdString(session::setupToJson(s).dump()));
    settings_->setValue(keys::kChartWindow, charts_->window());
    settings_->sync();
}

void MainWindow::restoreSettings() {
    if (!restoreGeometry(settings_->value(keys::kGeometry).toByteArray()) && screen()) {
        // First launch: the natural size, but never larger than the screen (status bar visible).
        const QRect avail = screen()->availableGeometry();
        const QSize hint = sizeHint();
        resize(std::min(hint.width(), avail.width()), std::min(hint.height(), avail.height()));
    }
    restoreState(settings_->value(keys::kState).toByteArray());
    charts_->setWindow(settings_->value(keys::kChartWindow, 20.0).toDouble());
    charts_->setShownCharts(settings_->value(keys::kChartsShown, ChartsPanel::defaultShownCharts()).toStringList());
    connect(charts_, &ChartsPanel::shownChartsChanged, this,
            [this] { settings_->setValue(keys::kChartsShown, charts_->shownCharts()); });
    const QString last = settings_->value(keys::kLastSetup).toString();
    if (last.isEmpty()) return;
    session::Setup s;
    try {
        s = session::parseSetup(last.toStdString(), "last setup", ".");
    } catch (const std::exception&) {
        return;  // a stale or damaged stored setup is ignored: the defaults stay
    }
    // Never silently back on a rig: the first F5 after a launch must not drive hardware. The
    // last connection is offered in the backend box instead.
    const QString lastBackend = QString::fromStdString(s.backend);
    s.backend = "sim";
    if (lastBackend != "sim") s.twin = false;  // the simulation's default, like the backend
    if (!applySetup(s, "setup-file")) return;
    setupOrigin_ = tr("the last session");
    QStringList notes;
    if (lastBackend != "sim") {
        rememberBackend(lastBackend);
        notes << tr("opened on the simulation; the last rig connection %1 is in the backend list (not connected)")
                     .arg(lastBackend);
    }
    const QStringList carried = differingFromDefaults();
    if (!carried.isEmpty()) notes << tr("restored from the last session (differ from the defaults): %1").arg(carried.join(", "));
    for (const QString& n : notes) logEvent(QStringLiteral("setup"), n);
    if (!notes.isEmpty()) statusBar()->showMessage(notes.join("; "), 15000);
}

}  // namespace ehss::ui
