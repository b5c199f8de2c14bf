#pragma once
// What the window says to the operator outside its panels: an error dialog (window-modal,
// never blocking the loop or a test), a status-bar message, a file dialog that starts in the
// folder last used for its kind, and the question before something unexported is discarded.
#include <QObject>
#include <QString>
#include <functional>

class QFileDialog;
class QMainWindow;
class QSettings;

namespace ehss::ui {

class WindowMessages : public QObject {
    Q_OBJECT
public:
    // window: the dialogs' parent (tests find them as its children); settings: the folders.
    WindowMessages(QMainWindow* window, QSettings* settings);

    // An error dialog named objectName, the text in the status bar too; errorShown(text).
    void showError(const QString& title, const QString& text, const char* objectName = "errorDialog");
    QString lastError() const { return lastError_; }
    // A status-bar message (timeout 0: until replaced); an empty text clears it.
    void showStatus(const QString& text, int timeout_ms = 0);

    // File dialogs start in the folder last used for their kind ("setup", "reference",
    // "export", "chart"), kept in the settings. Non-blocking: done(path) runs on accept.
    QFileDialog* askForFile(const QString& kind, const QString& title, const QString& name, const QString& filter,
                            bool save, std::function<void(const QString&)> done);
    QString dialogFolder(const QString& kind) const;
    // Discard / Cancel (and Save, if save is set) in a question dialog named objectName.
    void askDiscard(const QString& objectName, const QString& title, const QString& text,
                    std::function<void()> discard, std::function<void()> save = {});

signals:
    void errorShown(const QString& text);

private:
    QMainWindow* window_;
    QSettings* settings_;
    QString lastError_;
};

}  // namespace ehss::ui
