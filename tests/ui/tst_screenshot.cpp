// ehss-lab as a process: --screenshot runs the harmonic experiment offscreen, saves the main
// window and exits 0; the image is not blank (the chart areas hold pixels of the series
// colours). Bad command-line values exit 2 with a message.
#include <QImage>
#include <QProcess>
#include <QTemporaryDir>
#include <QtTest>

namespace {
// Pixels within a small distance of colour c (antialiasing blends line edges; the line cores
// keep the exact colour, so a tight tolerance still finds them).
int countColour(const QImage& img, const QRect& area, QColor c, int tol = 12) {
    int n = 0;
    for (int y = area.top(); y <= area.bottom(); ++y) {
        for (int x = area.left(); x <= area.right(); ++x) {
            const QColor p = img.pixelColor(x, y);
            if (std::abs(p.red() - c.red()) <= tol && std::abs(p.green() - c.green()) <= tol &&
                std::abs(p.blue() - c.blue()) <= tol) {
                ++n;
            }
        }
    }
    return n;
}
}  // namespace

class TestScreenshot : public QObject {
    Q_OBJECT
private slots:
    void screenshotIsNotBlank() {
        QTemporaryDir dir;
        const QString png = dir.filePath("shot.png");
        QProcess p;
        p.start(EHSS_LAB_EXE, {"--settings", dir.filePath("s.ini"), "--screenshot", png, "--after", "6"});
        QVERIFY(p.waitForFinished(90000));
        QCOMPARE(p.exitStatus(), QProcess::NormalExit);
        QVERIFY2(p.exitCode() == 0, p.readAllStandardError().constData());
        QImage img(png);
        QVERIFY(!img.isNull());
        QCOMPARE(img.size(), QSize(1600, 1000));
        // The charts fill the centre of the window (between the side docks). Antialiased
        // 1.6 px lines leave a core of near-exact colour; 40 levels of tolerance per channel
        // keep the supply colours apart (they differ by > 80 in some channel).
        const QRect centre(img.width() / 5, img.height() / 10, img.width() / 2, img.height() * 65 / 100);
        const int blue = countColour(img, centre, QColor(0x1f, 0x77, 0xb4), 40);
        const int red = countColour(img, centre, QColor(0xd6, 0x27, 0x28), 40);
        const int green = countColour(img, centre, QColor(0x27, 0xae, 0x60), 40);
        qInfo("series pixels: blue %d, red %d, green %d", blue, red, green);
        QVERIFY2(blue > 200, "no position/p1/u_d (blue) pixels");
        QVERIFY2(red > 200, "no error/ps (red) pixels");
        QVERIFY2(green > 100, "no load-sensing flow (green) pixels");
        // Not one flat colour anywhere: at least a few hundred distinct colours.
        QSet<QRgb> colours;
        for (int y = 0; y < img.height(); y += 4) {
            for (int x = 0; x < img.width(); x += 4) colours.insert(img.pixel(x, y));
        }
        QVERIFY(colours.size() > 200);
    }

    void badCommandLineExits2_data() {
        QTest::addColumn<QStringList>("args");
        QTest::addColumn<QString>("mustMention");
        QTest::newRow("speed-too-high") << QStringList{"--speed", "50"} << "--speed";
        QTest::newRow("speed-not-number") << QStringList{"--speed", "fast"} << "--speed";
        QTest::newRow("controller") << QStringList{"--controller", "lqr"} << "absmc";
        QTest::newRow("backend") << QStringList{"--backend", "tcp://x:1"} << "modbus://HOST:PORT";
        QTest::newRow("backend-port") << QStringList{"--backend", "modbus://h:99999"} << "port";
        QTest::newRow("after-alone") << QStringList{"--after", "3"} << "--screenshot";
        QTest::newRow("unknown-option") << QStringList{"--bogus"} << "--bogus";
        QTest::newRow("experiment") << QStringList{"--experiment", "nonexistent.json"} << "nonexistent.json";
        QTest::newRow("screenshot-not-png") << QStringList{"--screenshot", "x.jpg"} << ".png";
    }
    void badCommandLineExits2() {
        QFETCH(QStringList, args);
        QFETCH(QString, mustMention);
        QTemporaryDir dir;
        QProcess p;
        p.start(EHSS_LAB_EXE, QStringList{"--settings", dir.filePath("s.ini")} + args);
        QVERIFY(p.waitForFinished(30000));
        QCOMPARE(p.exitCode(), 2);
        const QString err = QString::fromUtf8(p.readAllStandardError());
        QVERIFY2(err.contains(mustMention), qPrintable(err));
    }

    // --help and --version need no display: no platform plugin is loaded (an empty
    // QT_QPA_PLATFORM and no DISPLAY make any QApplication fail).
    void helpAndVersionWithoutADisplay_data() {
        QTest::addColumn<QString>("arg");
        QTest::addColumn<QString>("mustPrint");
        QTest::newRow("help") << "--help" << "usage: ehss-lab";
        QTest::newRow("version") << "--version" << "ehss-lab ";
    }
    void helpAndVersionWithoutADisplay() {
        QFETCH(QString, arg);
        QFETCH(QString, mustPrint);
        QProcess p;
        QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
        env.remove("DISPLAY");
        env.remove("WAYLAND_DISPLAY");
        env.insert("QT_QPA_PLATFORM", "xcb");
        p.setProcessEnvironment(env);
        p.start(EHSS_LAB_EXE, {arg});
        QVERIFY(p.waitForFinished(30000));
        QCOMPARE(p.exitCode(), 0);
        const QString out = QString::fromUtf8(p.readAllStandardOutput());
        QVERIFY2(out.contains(mustPrint), qPrintable(out + QString::fromUtf8(p.readAllStandardError())));
    }
};

QTEST_GUILESS_MAIN(TestScreenshot)
#include "tst_screenshot.moc"
