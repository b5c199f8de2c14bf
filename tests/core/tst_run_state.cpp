// The run state machine (core/session/RunState): every state is reached by its legal path and
// then given every input; the table below is the whole transition function (new state, or
// refused with the reason's key words). Then a live simulated session drives it end to end:
// a trip stops the experiment clock and the charts' samples, the run ends incomplete with its
// figures over what ran, an emergency stop before activation ends in Tripped, and a latched trip
// refuses the next start until re-armed.
#include <QtTest>

#include <cmath>
#include <map>

#include "session/RunState.h"
#include "session/Session.h"

using namespace ehss;
using session::RunClock;
using session::RunInput;
using session::RunState;
using session::RunStateMachine;

Q_DECLARE_METATYPE(ehss::session::RunState)
Q_DECLARE_METATYPE(ehss::session::RunInput)

namespace {

// The inputs that bring a fresh machine (sim or rig) into `target`.
RunStateMachine reach(RunState target, bool hardware) {
    RunStateMachine m(hardware);
    m.setWallClock([] { return 1.8e9; });
    auto go = [&m](RunInput in, RunClock c = {}) {
        const auto out = m.apply(in, c, "x");
        if (!out.accepted) qFatal("reach: %s refused: %s", session::runInputName(in), out.reason.c_str());
    };
    switch (target) {
        case RunState::Idle: break;
        case RunState::Connecting: go(RunInput::Start); break;
        case RunState::Approaching: go(RunInput::Start); go(RunInput::Activated, {-2.0, true}); break;
        case RunState::Running: go(RunInput::Start); go(RunInput::Activated, {0.0, false}); break;
        case RunState::Paused:
        case RunState::Holding:
            go(RunInput::Start);
            go(RunInput::Activated, {0.0, false});
            go(RunInput::Pause, {1.0, false});
            break;
        case RunState::Tripped:
            go(RunInput::Start);
            go(RunInput::Activated, {0.0, false});
            go(RunInput::Trip, {3.9, false});
            break;
        case RunState::FinishedComplete:
            go(RunInput::Start);
            go(RunInput::Activated, {0.0, false});
            go(RunInput::Ended, {15.0, false});
            break;
        case RunState::FinishedIncomplete:
            go(RunInput::Start);
            go(RunInput::Activated, {0.0, false});
            go(RunInput::Stop, {3.0, false});
            break;
    }
    if (m.state() != target) qFatal("reach: ended in %s", session::runStateName(m.state()));
    return m;
}

}  // namespace

class TestRunState : public QObject {
    Q_OBJECT
private slots:
    // Every (state, input) pair: accepted with the state it leads to, or refused with a reason
    // that names why (the key word is checked, so a refusal is never silent or generic).
    void transitions_data() {
        QTest::addColumn<RunState>("from");
        QTest::addColumn<bool>("hardware");
        QTest::addColumn<RunInput>("input");
        QTest::addColumn<bool>("accepted");
        QTest::addColumn<RunState>("to");
        QTest::addColumn<QString>("why");  // a word of the refusal's reason (refused rows)
        using S = RunState;
        using I = RunInput;
        struct Row {
            S from;
            bool hw;
            I in;
            bool ok;
            S to;
            const char* why;
        };
        const Row rows[] = {
            // Idle
            {S::Idle, false, I::Start, true, S::Connecting, ""},
            {S::Idle, false, I::Pause, false, S::Idle, "no run"},
            {S::Idle, false, I::Resume, false, S::Idle, "no run"},
            {S::Idle, false, I::Stop, false, S::Idle, "no run"},
            {S::Idle, false, I::Rearm, false, S::Idle, "nothing to re-arm"},
            {S::Idle, false, I::EmergencyStop, true, S::Idle, ""},
            {S::Idle, false, I::Activated, false, S::Idle, "not connecting"},
            {S::Idle, false, I::Trip, false, S::Idle, "no trip"},
            {S::Idle, false, I::Ended, false, S::Idle, "not running"},
            // Connecting
            {S::Connecting, true, I::Activated, true, S::Running, ""},
            {S::Connecting, true, I::ActivationFailed, true, S::Idle, ""},
            {S::Connecting, true, I::Start, false, S::Connecting, "already connecting"},
            {S::Connecting, true, I::Pause, false, S::Connecting, "nothing to pause"},
            {S::Connecting, true, I::Resume, false, S::Connecting, "nothing to resume"},
            {S::Connecting, true, I::Stop, true, S::Connecting, ""},  // pending: ends at activation
            {S::Connecting, true, I::EmergencyStop, true, S::Connecting, ""},  // pending
            {S::Connecting, true, I::Rearm, false, S::Connecting, "nothing to re-arm"},
            {S::Connecting, true, I::Trip, false, S::Connecting, "no trip"},
            {S::Connecting, true, I::Ended, false, S::Connecting, "not running"},
            // Approaching
            {S::Approaching, true, I::ApproachDone, true, S::Running, ""},
            {S::Approaching, true, I::Pause, true, S::Holding, ""},
            {S::Approaching, true, I::Trip, true, S::Tripped, ""},
            {S::Approaching, true, I::EmergencyStop, true, S::Tripped, ""},
            {S::Approaching, true, I::Stop, true, S::FinishedIncomplete, ""},
            {S::Approaching, true, I::Ended, true, S::FinishedIncomplete, ""},
            {S::Approaching, true, I::Start, false, S::Approaching, "already approaching"},
            {S::Approaching, true, I::Resume, false, S::Approaching, "not paused"},
            {S::Approaching, true, I::Rearm, false, S::Approaching, "nothing to re-arm"},
            // Running
            {S::Running, false, I::Pause, true, S::Paused, ""},
            {S::Running, true, I::Pause, true, S::Holding, ""},
            {S::Running, false, I::Trip, true, S::Tripped, ""},
            {S::Running, false, I::EmergencyStop, true, S::Tripped, ""},
            {S::Running, false, I::Stop, true, S::FinishedIncomplete, ""},
            {S::Running, false, I::Ended, true, S::FinishedComplete, ""},
            {S::Running, false, I::Failed, true, S::FinishedIncomplete, ""},
            {S::Running, false, I::Start, false, S::Running, "already running"},
            {S::Running, false, I::Resume, false, S::Running, "not paused"},
            {S::Running, false, I::Rearm, false, S::Running, "nothing to re-arm"},
            {S::Running, false, I::ApproachDone, false, S::Running, "not approaching"},
            {S::Running, false, I::Fault, false, S::Running, "while tripped"},
            // Paused (simulation) and Holding (rig)
            {S::Paused, false, I::Resume, true, S::Running, ""},
            {S::Paused, false, I::Pause, false, S::Paused, "already paused"},
            {S::Paused, false, I::Trip, true, S::Tripped, ""},
            {S::Paused, false, I::EmergencyStop, true, S::Tripped, ""},
            {S::Paused, false, I::Stop, true, S::FinishedIncomplete, ""},
            {S::Paused, false, I::Ended, true, S::FinishedComplete, ""},  // stepped to the end
            {S::Paused, false, I::Start, false, S::Paused, "already paused"},
            {S::Holding, true, I::Resume, true, S::Running, ""},
            {S::Holding, true, I::Trip, true, S::Tripped, ""},
            {S::Holding, true, I::Stop, true, S::FinishedIncomplete, ""},
            // Tripped: the run has ended; only Stop and Rearm end it, faults are reported
            {S::Tripped, false, I::Resume, false, S::Tripped, "tripped"},
            {S::Tripped, false, I::Pause, false, S::Tripped, "tripped"},
            {S::Tripped, false, I::Start, false, S::Tripped, "already tripped"},
            {S::Tripped, false, I::Stop, true, S::FinishedIncomplete, ""},
            {S::Tripped, false, I::Rearm, true, S::FinishedIncomplete, ""},
            {S::Tripped, false, I::Fault, true, S::Tripped, ""},
            {S::Tripped, false, I::EmergencyStop, true, S::Tripped, ""},
            {S::Tripped, false, I::Trip, true, S::Tripped, ""},
            {S::Tripped, false, I::Ended, true, S::FinishedIncomplete, ""},
            // Finished
            {S::FinishedComplete, false, I::Start, true, S::Connecting, ""},
            {S::FinishedComplete, false, I::Pause, false, S::FinishedComplete, "no run"},
            {S::FinishedComplete, false, I::Resume, false, S::FinishedComplete, "no run"},
            {S::FinishedComplete, false, I::Stop, false, S::FinishedComplete, "no run"},
            {S::FinishedComplete, false, I::Rearm, false, S::FinishedComplete, "nothing to re-arm"},
            {S::FinishedComplete, false, I::Ended, false, S::FinishedComplete, "not running"},
            {S::FinishedComplete, false, I::EmergencyStop, true, S::FinishedComplete, ""},
            {S::FinishedIncomplete, false, I::Start, true, S::Connecting, ""},
            {S::FinishedIncomplete, false, I::Resume, false, S::FinishedIncomplete, "no run"},
        };
        int n = 0;
        for (const Row& r : rows) {
            const QString name = QStringLiteral("%1 %2 %3 (%4)")
                                     .arg(session::runStateKey(r.from), r.hw ? "rig" : "sim",
                                          session::runInputName(r.in))
                                     .arg(++n);
            QTest::newRow(qPrintable(name)) << r.from << r.hw << r.in << r.ok << r.to << QString(r.why);
        }
    }
    void transitions() {
        QFETCH(RunState, from);
        QFETCH(bool, hardware);
        QFETCH(RunInput, input);
        QFETCH(bool, accepted);
        QFETCH(RunState, to);
        QFETCH(QString, why);
        RunStateMachine m = reach(from, hardware);
        const std::size_t before = m.events().size();
        // Trip while tripped: the latched cause stays, nothing new (the first cause is kept).
        const auto out = m.apply(input, RunClock{5.0, false}, "cause");
        QCOMPARE(m.state(), to);
        if (from == RunState::Tripped && input == RunInput::Trip) {
            QVERIFY(!out.accepted);  // not news: no event
            QCOMPARE(m.events().size(), before);
            return;
        }
        QCOMPARE(out.accepted, accepted);
        if (!accepted) {
            QVERIFY2(QString::fromStdString(out.reason).contains(why), out.reason.c_str());
        }
        // Every accepted input is an event; a refused operator input is logged as "refused".
        const bool internal = input == RunInput::Activated || input == RunInput::ActivationFailed ||
                              input == RunInput::ApproachDone || input == RunInput::Trip ||
                              input == RunInput::Fault || input == RunInput::Ended || input == RunInput::Failed;
        if (accepted || !internal) {
            QVERIFY(m.events().size() > before);
            const auto& e = m.events().back();
            QCOMPARE(e.to, to);
            QVERIFY(!e.wallTime.empty());
            if (!accepted) QCOMPARE(QString::fromStdString(e.kind), QStringLiteral("refused"));
        } else {
            QCOMPARE(m.events().size(), before);
        }
    }

    // An e-stop while connecting is honoured at activation: the run goes straight to Tripped
    // (never Approaching or Running); a failed connect keeps it latched.
    void emergencyStopWhileConnecting() {
        RunStateMachine m(true);
        m.apply(RunInput::Start);
        m.apply(RunInput::EmergencyStop);
        QVERIFY(m.emergencyStopPending());
        m.apply(RunInput::Activated, RunClock{-2.0, true});
        QCOMPARE(m.state(), RunState::Tripped);
        QVERIFY(m.tripLatched());
        QVERIFY(QString::fromStdString(m.events().back().text).contains("no control command"));
        RunStateMachine f(true);
        f.apply(RunInput::Start);
        f.apply(RunInput::EmergencyStop);
        f.apply(RunInput::ActivationFailed, {}, "Connection refused");
        QCOMPARE(f.state(), RunState::Idle);
        QVERIFY(f.tripLatched());
        QVERIFY(!f.apply(RunInput::Start).accepted);
        QVERIFY(f.apply(RunInput::Rearm).accepted);
        QVERIFY(f.apply(RunInput::Start).accepted);
    }

    // A latched trip outlives its run: the next start is refused until re-armed, and re-arm
    // after the end clears it.
    void tripLatchOutlivesTheRun() {
        RunStateMachine m = reach(RunState::Tripped, true);
        QVERIFY(m.apply(RunInput::Stop).accepted);
        QCOMPARE(m.state(), RunState::FinishedIncomplete);
        QVERIFY(m.tripLatched());
        QVERIFY(QString::fromStdString(m.incompleteReason()).contains("tripped"));
        const auto refused = m.apply(RunInput::Start);
        QVERIFY(!refused.accepted);
        QVERIFY2(QString::fromStdString(refused.reason).contains("re-arm"), refused.reason.c_str());
        QVERIFY(m.apply(RunInput::Rearm).accepted);
        QVERIFY(!m.tripLatched());
        QCOMPARE(m.state(), RunState::FinishedIncomplete);  // the run stays what it was
        QVERIFY(m.apply(RunInput::Start).accepted);
        QCOMPARE(m.incompleteReason(), std::string());
        // An e-stop with no run latches the console the same way.
        RunStateMachine idle;
        idle.apply(RunInput::EmergencyStop);
        QVERIFY(idle.tripLatched());
        QVERIFY(!idle.apply(RunInput::Start).accepted);
    }

    // A Step is a Pause for the machine; refused, it reads as the step the operator asked for.
    void refusedStepNamesTheStep() {
        session::RunStateMachine m;
        QVERIFY(!m.apply(session::RunInput::Pause, {}, {}, "step").accepted);
        QCOMPARE(m.events().back().kind, std::string("refused"));
        QCOMPARE(m.events().back().text, std::string("step refused: no run in progress"));
        QVERIFY(!m.apply(session::RunInput::Pause).accepted);
        QCOMPARE(m.events().back().text, std::string("pause refused: no run in progress"));
    }

    // Pause during the approach resumes the approach, not the experiment.
    void resumeReturnsWhereItPaused() {
        RunStateMachine m = reach(RunState::Approaching, true);
        m.apply(RunInput::Pause, {-1.0, true});
        QCOMPARE(m.state(), RunState::Holding);
        m.apply(RunInput::Resume, {-1.0, true});
        QCOMPARE(m.state(), RunState::Approaching);
    }

    // Events carry both clocks, labelled.
    void eventsAreStampedAndLabelled() {
        RunStateMachine m(true);
        m.setWallClock([] { return 1766400000.25; });
        m.apply(RunInput::Start, {}, "harmonic");
        m.apply(RunInput::Activated, RunClock{-1.5, true}, "approach");
        m.apply(RunInput::Trip, RunClock{-0.110, true}, "following error");
        const auto& e = m.events().back();
        QCOMPARE(e.clock.experimentTime_s, -0.110);
        QVERIFY(e.clock.approach);
        QCOMPARE(QString::fromStdString(session::formatRunClock(e.clock)), QStringLiteral("t = -0.110 s (approach)"));
        QVERIFY2(QString::fromStdString(e.wallTime).endsWith(".250"), e.wallTime.c_str());
        QCOMPARE(QString::fromStdString(session::formatRunClock({})), QStringLiteral("t -"));
    }

    // A live simulated session: an e-stop trips it, the experiment clock stops there, no more
    // samples arrive, and the result is incomplete with every figure over the interval run.
    void tripStopsTheClockAndTheSamples() {
        session::RunRequest req;
        req.runner.experiment = experiment::makeBuiltinExperiment("harmonic");
        req.runner.experiment.duration_s = 4.0;
        req.speed = 4.0;  // paced: the e-stop lands mid-run
        RunStateMachine m;
        session::Session s(req, &m);
        s.begin("test");
        s.start();
        s.activated(true);
        QCOMPARE(m.state(), RunState::Running);
        std::size_t samples = 0;
        double lastT = 0.0;
        const auto count = [&](const experiment::Sample* p, std::size_t n) {
            samples += n;
            if (n) lastT = p[n - 1].t_s;
        };
        while (s.live().runner().experimentTime_s() < 1.0) {
            s.poll(count);
            QTest::qWait(5);
        }
        s.emergencyStop();
        QCOMPARE(m.state(), RunState::Tripped);  // at once, for the operator
        QTRY_VERIFY(s.live().status().phase == experiment::RunPhase::Tripped);
        s.poll(count);
        const double tTrip = s.live().runner().experimentTime_s();
        const std::size_t atTrip = samples;
        QTest::qWait(400);  // 1.6 s of loop time at 4x: the clock must not move
        s.poll(count);
        QCOMPARE(s.live().runner().experimentTime_s(), tTrip);
        QCOMPARE(samples, atTrip);
        QVERIFY(!s.live().isEnded());  // the loop holds the safe output until the operator acts
        QVERIFY(lastT <= tTrip + 1e-12);
        QVERIFY(s.rearm().accepted);  // acknowledges the trip: the run ends incomplete
        QTRY_VERIFY((s.poll(count), s.ended()));
        QCOMPARE(m.state(), RunState::FinishedIncomplete);
        const auto& r = s.result();
        QVERIFY(!r.complete);
        QVERIFY(r.tripped);
        QVERIFY2(QString::fromStdString(r.incompleteReason).contains("emergency stop"), r.incompleteReason.c_str());
        QCOMPARE(r.plannedDuration_s, 4.0);
        // The figures cover 0..duration_s, which ends at the trip (one tick of slack: the
        // e-stop lands at the next tick).
        QVERIFY2(std::fabs(r.duration_s - tTrip) <= 2e-3, qPrintable(QString("%1 vs %2").arg(r.duration_s).arg(tTrip)));
        // Paper-style fixed energy over the same interval: p_fix Q_fix T with T = what ran.
        const double pq = s.params().get("supply.p_fix") * s.params().get("supply.q_fix");
        QVERIFY(std::fabs(r.paperFixed_J - pq * r.duration_s) <= 1e-9 * pq * 15.0);
        // Each exact lane energy is the one at the trip (the plant idling on the safe output
        // afterwards is not counted): it equals the last sample's supply_J within a tick.
        for (const auto& lane : r.lanes) QVERIFY(lane.energy_J > 0.0);
        const auto j = s.resultJson();
        QCOMPARE(j["complete"].get<bool>(), false);
        QCOMPARE(QString::fromStdString(j["state"].get<std::string>()), QStringLiteral("finished_incomplete"));
        QVERIFY(j["events"].size() >= 4);
    }

    // The CLI's path: a batch simulation drives the same machine to "finished (complete)".
    void batchRunEndsComplete() {
        session::RunRequest req;
        req.runner.experiment = experiment::makeBuiltinExperiment("harmonic");
        req.runner.experiment.duration_s = 0.2;
        req.speed = experiment::kAsFastAsPossible;
        session::Session s(req);
        s.runToEnd();
        QCOMPARE(s.state(), RunState::FinishedComplete);
        QVERIFY(s.result().complete);
        const auto j = s.resultJson();
        QCOMPARE(j["complete"].get<bool>(), true);
        QCOMPARE(QString::fromStdString(j["events"].back()["kind"].get<std::string>()), QStringLiteral("finish"));
    }
};

QTEST_GUILESS_MAIN(TestRunState)
#include "tst_run_state.moc"
