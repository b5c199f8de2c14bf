#include "WindowMessages.h"

#include <QFileDialog>
#include <QFileInfo>
#include <QMainWindow>
#include <QMessageBox>
#include <QSettings>
#include <QStatusBar>

namespace ehss::ui {

namespace {
const char* kDialogFolder = "dialogs/folder_";  // + kind
}  // namespace

WindowMessages::WindowMessages(QMainWindow* window, QSettings* settings)
    : QObject(window), window_(window), settings_(settings) {}

void WindowMessages::showError(const QString& title, const QString& text, const char* objectName) {
    lastError_ = text;
    auto* box = new QMessageBox(QMessageBox::Warning, title, text, QMessageBox::Ok, window_);
    box->setObjectName(objectName);
    box->setAttribute(Qt::WA_DeleteOnClose);
    box->open();  // window-modal, never blocks the loop or a test
    showStatus(text, 10000);
    emit errorShown(text);
}

void WindowMessages::showStatus(const QString& text, int timeout_ms) {
    if (text.isEmpty()) window_->statusBar()->clearMessage();
    else window_->statusBar()->showMessage(text, timeout_ms);
}

QString WindowMessages::dialogFolder(const QString& kind) const {
    return settings_->value(kDialogFolder + kind).toString();
}

QFileDialog* WindowMessages::askForFile(const QString& kind, const QString& title, const QString& name,
                                        const QString& filter, bool save, std::function<void(const QString&)> done) {
    auto* d = new QFileDialog(window_, title, dialogFolder(kind), filter);
    d->setObjectName("fileDialog-" + kind);
    d->setAttribute(Qt::WA_DeleteOnClose);
    d->setAcceptMode(save ? QFileDialog::AcceptSave : QFileDialog::AcceptOpen);
    d->setFileMode(save ? QFileDialog::AnyFile : QFileDialog::ExistingFile);
    if (!name.isEmpty()) d->selectFile(name);
    connect(d, &QFileDialog::fileSelected, this, [this, kind, done](const QString& f) {
        if (f.isEmpty()) return;
        settings_->setValue(kDialogFolder + kind, QFileInfo(f).absolutePath());
        done(f);
    });
    d->open();  // window-modal, returns at once
    return d;
}

void WindowMessages::askDiscard(const QString& objectName, const QString& title, const QString& text,
                                std::function<void()> discard, std::function<void()> save) {
    auto* box = new QMessageBox(QMessageBox::Question, title, text,
                                (save ? QMessageBox::Save : QMessageBox::NoButton) | QMessageBox::Discard |
                                    QMessageBox::Cancel,
                                window_);
    box->setObjectName(objectName);
    box->setAttribute(Qt::WA_DeleteOnClose);
    box->setDefaultButton(QMessageBox::Cancel);
    connect(box, &QMessageBox::finished, this, [box, discard, save](int) {
        const auto b = box->standardButton(box->clickedButton());
        if (b == QMessageBox::Discard) discard();
        else if (b == QMessageBox::Save && save) save();
    });
    box->open();  // window-modal, never blocks the loop or a test
}

}  // namespace ehss::ui
