#pragma once
// The runs of the session (the last 10, session::RunHistory) and which of them the window shows:
// the shown run (charts, energy panel, caption, status) and the one overlaid, the live run
// receiving samples and events, and the runs table. Every run is shown with its own
// parameters, setup and events, whatever the setup has become since; before any run the charts
// show an empty store with the setup's lanes. The charts redraw once per drained batch.
// Parts read: bridge, charts, energy, runsPanel, centralTabs, setupCtl, messages, status.
#include <QObject>
#include <QString>
#include <memory>
#include <vector>

#include "WindowParts.h"
#include "session/RunHistory.h"
#include "session/SampleStore.h"

namespace ehss::ui {

class RunLibrary : public QObject {
    Q_OBJECT
public:
    RunLibrary(const WindowParts& parts, QObject* parent);

    const session::RunHistory& runs() const { return runs_; }
    session::RunRecord* find(int id) { return runs_.find(id); }
    const session::RunRecord* shownRun() const { return runs_.find(shownId_); }
    int shownId() const { return shownId_; }
    int lastLiveId() const { return lastLiveId_; }  // the last live run started (others shown are "review")
    // The live run receiving samples and events (nullptr: none).
    session::RunRecord* recordingRun() { return runs_.find(recordingId_); }
    // The run being started (inside LoopBridge::begin(), or while a rig connects): the run
    // state machine's events are its own before it joins the history.
    session::RunRecord* startingRun() const { return startingRun_; }
    void setStartingRun(session::RunRecord* run) { startingRun_ = run; }
    // The shown run's samples (an empty store with the setup's lanes before any run).
    const session::SampleStore& store() const;
    // The lanes the empty store shows before any run.
    void setIdleLanes(const std::vector<model::SupplyKind>& supplies);

    // The started run joins the history as the live run, shown, without overlay.
    session::RunRecord& addLiveRun(std::unique_ptr<session::RunRecord> run);
    // The live run ended: it receives no more samples or events.
    void liveRunEnded() { recordingId_ = 0; }
    // A sweep point's run joins the history: shown, or overlaid on the shown run.
    session::RunRecord& addSweepRun(std::unique_ptr<session::RunRecord> run, bool asOverlay);
    // The shown run leaves the history (nothing shown after); the logged line names it.
    void discardShown();

    void displayRun(session::RunRecord* run);  // charts, energy panel, caption (nullptr: no run)
    void refreshRunsTable();
    bool showRun(int runId);     // refused while a live run is active
    bool overlayRun(int runId);  // 0: no overlay
    // The shown run's charts on their whole run, in front.
    void showWholeRun();
    // Redraw charts and energy now (normally once per drained batch).
    void redrawNow();
    QString runCaption(const session::RunRecord& run) const;

private:
    // Adds to the history; the run dropped to keep the last 10 is let go of safely first.
    session::RunRecord& addRun(std::unique_ptr<session::RunRecord> run);
    void redrawFrame();  // one streaming frame (the energy summary may lag by <= 250 ms)

    const WindowParts& parts_;
    session::RunHistory runs_;
    session::SampleStore idleStore_;  // shown before any run: the setup's lanes, no samples
    int shownId_ = 0;
    int overlayId_ = 0;
    int recordingId_ = 0;
    int lastLiveId_ = 0;
    session::RunRecord* startingRun_ = nullptr;
};

}  // namespace ehss::ui
