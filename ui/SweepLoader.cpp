#include "SweepLoader.h"

#include "AlphaExplorer.h"
#include "EventLog.h"
#include "LoopBridge.h"
#include "RunActions.h"
#include "RunLibrary.h"
#include "SetupController.h"
#include "SetupPanel.h"
#include "StatusView.h"
#include "WindowMessages.h"

namespace ehss::ui {

namespace {
// Records a batch run into a store (alpha explorer point re-runs).
class StoreSink final : public experiment::SampleSink {
public:
    explicit StoreSink(session::SampleStore& s) : store_(s) {}
    void onSample(const experiment::Sample& s) noexcept override { store_.append(s); }

private:
    session::SampleStore& store_;
};
}  // namespace

SweepLoader::SweepLoader(const WindowParts& parts, QObject* parent) : QObject(parent), parts_(parts) {
    connect(parts_.explorer, &AlphaExplorer::loadRequested, this, [this](double a, bool ov) { load(a, ov); });
}

SweepLoader::~SweepLoader() { stop(); }

void SweepLoader::stop() {
    // A sweep point still loading: its worker owns its run; stop it at its next tick and wait.
    stop_ = true;
    if (worker_.joinable()) worker_.join();
}

bool SweepLoader::load(double alpha, bool asOverlay) {
    if (parts_.bridge->isActive() || parts_.bridge->isStarting()) {
        parts_.messages->showError(tr("Run in progress"), tr("Stop the live run before loading a sweep point."));
        return false;
    }
    if (isLoading()) {
        parts_.messages->showStatus(tr("a sweep point is loading; try again when it is shown"), 5000);
        return false;
    }
    const SetupController& setup = *parts_.setupCtl;
    auto cfg = AlphaExplorer::withAlpha(setup.runnerConfig(), alpha);
    auto run = std::make_shared<session::RunRecord>();
    run->label = QStringLiteral("alpha = %1").arg(alpha, 0, 'g', 3).toStdString();
    run->experiment = setup.experiment();
    run->controller = control::controllerName(setup.controller());
    run->backend = "sim";
    run->profile = parts_.setup->profile();
    run->params = cfg.experiment.applyTo(cfg.params);
    std::vector<int> lanes;
    for (auto s : cfg.supplies) lanes.push_back(static_cast<int>(s));
    run->store.setLanes(lanes);
    parts_.status->showBusy(tr("Loading sweep point %1 ...").arg(QString::fromStdString(run->label)));
    // The worker owns the run until its result is posted back; nothing else touches it.
    worker_ = std::thread([this, cfg = std::move(cfg), run, alpha, asOverlay]() mutable {
        QString error;
        try {
            StoreSink sink(run->store);
            run->result = experiment::runSimulation(cfg, sim::defaultIntegratorConfig(sim::IntegratorKind::Rk4), {&sink},
                                                    &stop_);
        } catch (const std::exception& e) {
            error = QString::fromStdString(e.what());
        }
        QMetaObject::invokeMethod(this, [this, run, alpha, asOverlay, error] { finish(run, alpha, asOverlay, error); },
                                  Qt::QueuedConnection);
    });
    parts_.actions->update();
    return true;
}

void SweepLoader::finish(std::shared_ptr<session::RunRecord> point, double alpha, bool asOverlay, QString error) {
    if (worker_.joinable()) worker_.join();  // it has posted its last words
    parts_.status->showBusy({});
    parts_.actions->update();
    if (!error.isEmpty()) {
        parts_.messages->showError(tr("Sweep point"), error);
        emit this->loaded(false);
        return;
    }
    auto run = std::make_unique<session::RunRecord>(std::move(*point));
    // A sweep point is re-run on demand: only one shown as the run asks before it is discarded.
    run->exported = asOverlay;
    const QString label = QString::fromStdString(run->label);
    RunLibrary& library = *parts_.library;
    library.addSweepRun(std::move(run), asOverlay);
    const QString text = tr("loaded sweep run %1%2").arg(label, asOverlay ? tr(" as overlay") : QString());
    parts_.log->logEvent(QStringLiteral("sweep"), text);
    library.showWholeRun();
    parts_.explorer->markLoaded(alpha, asOverlay);
    library.refreshRunsTable();
    parts_.messages->showStatus(text, 5000);
    emit this->loaded(true);
}

}  // namespace ehss::ui
