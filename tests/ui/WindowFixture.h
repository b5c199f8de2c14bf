#pragma once
// The fixture of the main-window tests (KeePassXC's TestGui habit): each test gets a fresh
// window on a temporary settings file (init / cleanup, run by QtTest around every test of a
// derived class), and helpers that wait with bounded loops.
#include <QApplication>
#include <QElapsedTimer>
#include <QMessageBox>
#include <QPushButton>
#include <QSettings>
#include <QTemporaryDir>
#include <QTest>

#include <memory>

#include "LoopBridge.h"
#include "MainWindow.h"

namespace ehss::uitest {

class WindowFixture : public QObject {
    Q_OBJECT
public:
    ui::MainWindow& fresh(QSize size = {1280, 800}) {
        w_.reset();
        w_ = std::make_unique<ui::MainWindow>(settings_.get());
        w_->resize(size);
        w_->show();
        return *w_;
    }
private slots:
    void init() {
        dir_ = std::make_unique<QTemporaryDir>();
        settings_ = std::make_unique<QSettings>(dir_->filePath("settings.ini"), QSettings::IniFormat);
        fresh();
    }
    void cleanup() {
        if (w_) {
            w_->setDiscardOnClose(true);
            w_->close();
        }
        w_.reset();
        settings_.reset();
        dir_.reset();
    }

public:
    QString tmp(const QString& name) const { return dir_->filePath(name); }
    QSettings& settings() { return *settings_; }
    ui::MainWindow& window() { return *w_; }

    // Runs the current setup as fast as possible to its end; false on timeout or failure.
    static bool runToEnd(ui::MainWindow& w, int timeoutMs = 60000) {
        w.setSpeed(0.0);
        if (!w.startRun()) return false;
        QElapsedTimer t;
        t.start();
        while (w.bridge()->result() == nullptr || w.bridge()->isActive()) {
            if (t.elapsed() > timeoutMs) return false;
            QTest::qWait(20);
        }
        QTest::qWait(10);
        return w.bridge()->result()->ok;
    }
    // Loads a sweep point as a run (MainWindow::loadSweepRun, on its worker thread) and waits
    // for it to be shown; false if refused, failed or not done within the timeout.
    static bool loadSweepRun(ui::MainWindow& w, double alpha, bool asOverlay, int timeoutMs = 60000) {
        bool done = false, ok = false;
        const auto c = QObject::connect(&w, &ui::MainWindow::sweepRunLoaded, [&](bool r) { done = true; ok = r; });
        const bool started = w.loadSweepRun(alpha, asOverlay);
        QElapsedTimer t;
        t.start();
        while (started && !done && t.elapsed() < timeoutMs) QTest::qWait(10);
        QObject::disconnect(c);
        return started && ok;
    }
    // Clicks button of the message box named name once it is there; false if it never shows.
    static bool answer(ui::MainWindow& w, const char* name, QMessageBox::StandardButton button, int timeoutMs = 5000) {
        QElapsedTimer t;
        t.start();
        while (!w.findChild<QMessageBox*>(name)) {
            if (t.elapsed() > timeoutMs) return false;
            QTest::qWait(10);
        }
        auto* box = w.findChild<QMessageBox*>(name);
        if (!box->button(button)) return false;
        box->button(button)->click();
        QTest::qWait(10);
        return true;
    }
    static void closeDialogs(ui::MainWindow& w, const char* name) {
        for (auto* b : w.findChildren<QMessageBox*>(name)) b->close();
        QTest::qWait(10);
    }

private:
    std::unique_ptr<QTemporaryDir> dir_;
    std::unique_ptr<QSettings> settings_;
    std::unique_ptr<ui::MainWindow> w_;
};

}  // namespace ehss::uitest
