#pragma once
// An alpha-explorer point re-run as a run of the history: a batch simulation of the setup at
// that alpha on a worker thread, with the status bar's busy bar; the GUI thread never waits
// for it. When it is done the run is shown (or overlaid on the shown one): loaded(ok). Parts
// read: bridge, setupCtl, setup, library, explorer, status, log, messages, actions.
#include <QObject>
#include <atomic>
#include <memory>
#include <thread>

#include "WindowParts.h"

namespace ehss::session {
struct RunRecord;
}

namespace ehss::ui {

class SweepLoader : public QObject {
    Q_OBJECT
public:
    SweepLoader(const WindowParts& parts, QObject* parent);
    ~SweepLoader() override;  // stop()

    // False if refused (a live run is active or starting, or another point is loading).
    bool load(double alpha, bool asOverlay);
    bool isLoading() const { return worker_.joinable(); }
    // The window closes: the loading point's run ends at its next tick; waits for the worker.
    void stop();

signals:
    void loaded(bool ok);

private:
    void finish(std::shared_ptr<session::RunRecord> run, double alpha, bool asOverlay, QString error);

    const WindowParts& parts_;
    // Joined when its result is taken on the GUI thread (finish) or by stop().
    std::thread worker_;
    std::atomic<bool> stop_{false};
};

}  // namespace ehss::ui
