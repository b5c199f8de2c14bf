// Position references (MODEL.md section 5): closed-form values, the paper's multistep targets,
// derivative consistency by central differences, ramp continuity, CSV round trip, smoothing and
// rejection of bad input with messages that name the field or the file line.
#include <QtTest/QtTest>

#include <QTemporaryDir>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <memory>
#include <new>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "experiment/Reference.h"

using namespace ehss::experiment;

Q_DECLARE_METATYPE(std::function<void()>)

// Counts every global allocation so the test can prove evaluate() never allocates.
namespace {
std::atomic<long> gAllocations{0};
}  // namespace
void* operator new(std::size_t size) {
    gAllocations.fetch_add(1, std::memory_order_relaxed);
    if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
    throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace {

constexpr double kPi = std::numbers::pi;

#define VERIFY_NEAR(actual, expected, tol)                                                        \
    do {                                                                                          \
        const double a_ = (actual), e_ = (expected), t_ = (tol);                                  \
        QVERIFY2(std::abs(a_ - e_) <= t_, qPrintable(QStringLiteral("%1 = %2, expected %3 +- %4") \
                                                         .arg(QString::fromLatin1(#actual))       \
                                                         .arg(a_, 0, 'g', 15)                     \
                                                         .arg(e_, 0, 'g', 15)                     \
                                                         .arg(t_, 0, 'g', 3)));                   \
    } while (false)

StepListSpec multistepSpec() {
    StepListSpec spec;
    spec.start_m = 0.05;
    spec.moves = {{1.0, 1.0, 0.15},  {4.0, 1.0, 0.25},  {7.0, 1.0, 0.35}, {10.0, 1.0, 0.25},
                  {13.0, 1.0, 0.15}, {16.0, 1.0, 0.05}, {19.0, 1.5, 0.20}};
    spec.duration_s = 70.0 / 3.0;
    return spec;
}

double harmonicX(double t) { return 0.20 - 0.15 * std::cos(2.0 * kPi * 0.2 * t); }
double harmonicV(double t) { return 0.15 * 2.0 * kPi * 0.2 * std::sin(2.0 * kPi * 0.2 * t); }

// Samples of the paper's harmonic, optional Gaussian noise (fixed seed), as CSV text.
std::string harmonicCsv(double rate_Hz, double duration_s, double noise_m, const char* sep,
                        bool decimalComma = false) {
    std::mt19937 rng(20240601u);
    std::normal_distribution<double> noise(0.0, noise_m > 0.0 ? noise_m : 1.0);
    std::string text = std::string("time_s") + sep + "position_m\n# paper harmonic\n\n";
    const int n = static_cast<int>(std::lround(rate_Hz * duration_s));
    char line[96];
    for (int i = 0; i <= n; ++i) {
        const double t = i / rate_Hz;
        const double x = harmonicX(t) + (noise_m > 0.0 ? noise_m * noise(rng) : 0.0);
        std::snprintf(line, sizeof line, "%.12g%s%.12g\n", t, sep, x);
        std::string row(line);
        if (decimalComma) {
            for (char& c : row) c = (c == '.') ? ',' : c;
        }
        text += row;
    }
    return text;
}

std::unique_ptr<Reference> referenceByName(const QString& name) {
    if (name == QLatin1String("harmonic")) return makeHarmonic(HarmonicSpec{});
    if (name == QLatin1String("multistep")) return makeStepList(multistepSpec());
    if (name == QLatin1String("ramp")) return makeRamp(RampSpec{});
    if (name == QLatin1String("ramp-short")) {
        RampSpec spec;  // 10 mm at 0.1 m/s with 0.5 s blends: the speed is never reached
        spec.start_m = 0.10;
        spec.end_m = 0.11;
        spec.blend_s = 0.5;
        return makeRamp(spec);
    }
    if (name == QLatin1String("csv-interp")) {
        return parseCsvReference(harmonicCsv(20.0, 15.0, 0.0, ","), "h.csv", CsvReferenceSpec{});
    }
    if (name == QLatin1String("csv-smooth")) {
        return parseCsvReference(harmonicCsv(100.0, 15.0, 1e-4, ","), "n.csv",
                                 CsvReferenceSpec{csvSmoothingForCutoff_s6(2.0)});
    }
    return nullptr;
}

}  // namespace

class TestReference : public QObject {
    Q_OBJECT

private slots:
    void harmonicClosedForm_data();
    void harmonicClosedForm();
    void harmonicDescribe();
    void multistepTargets_data();
    void multistepTargets();
    void multistepStartAndEnd();
    void derivativesMatchFiniteDifferences_data();
    void derivativesMatchFiniteDifferences();
    void rampProfile_data();
    void rampProfile();
    void csvRoundTrip_data();
    void csvRoundTrip();
    void csvHoldsOutsideSamples();
    void csvBadInput_data();
    void csvBadInput();
    void csvMissingFile();
    void csvQuadraticReproduced_data();
    void csvQuadraticReproduced();
    void csvSmoothingMethodsAgreeAtSwitch();
    void csvSmoothingReducesNoise();
    void invalidSpecs_data();
    void invalidSpecs();
    void evaluateIsAllocationFree();
};

// ---------------------------------------------------------------------------------------------
void TestReference::harmonicClosedForm_data() {
    QTest::addColumn<double>("offset");
    QTest::addColumn<double>("amplitude");
    QTest::addColumn<double>("frequency");
    QTest::addColumn<double>("t");
    for (double t : {0.0, 0.4, 1.25, 2.5, 3.75, 7.1, 14.9}) {
        QTest::addRow("paper t=%g", t) << 0.20 << 0.15 << 0.2 << t;
    }
    QTest::addRow("1Hz t=0.3") << 0.10 << 0.05 << 1.0 << 0.3;
    QTest::addRow("3Hz t=2.71") << 0.25 << 0.02 << 3.0 << 2.71;
}

void TestReference::harmonicClosedForm() {
    QFETCH(double, offset);
    QFETCH(double, amplitude);
    QFETCH(double, frequency);
    QFETCH(double, t);
    const auto ref = makeHarmonic({offset, amplitude, frequency, 15.0});
    const ReferenceSample s = ref->evaluate(t);
    const double w = 2.0 * kPi * frequency;
    // Same formula evaluated in a different order: agreement to a few ulps of |x^(k)|.
    VERIFY_NEAR(s.position_m, offset - amplitude * std::cos(w * t), 1e-14);
    VERIFY_NEAR(s.velocity_m_s, amplitude * w * std::sin(w * t), 1e-13);
    VERIFY_NEAR(s.accel_m_s2, amplitude * w * w * std::cos(w * t), 1e-12);
    VERIFY_NEAR(s.jerk_m_s3, -amplitude * w * w * w * std::sin(w * t), 1e-11);
    QCOMPARE(ref->duration_s(), 15.0);
}

void TestReference::harmonicDescribe() {
    QCOMPARE(makeHarmonic(HarmonicSpec{})->describe(), std::string("0.2 - 0.15 cos(2 pi 0.2 t) m"));
    // Before the start the reference rests at its t = 0 value.
    const ReferenceSample s = makeHarmonic(HarmonicSpec{})->evaluate(-1.0);
    VERIFY_NEAR(s.position_m, 0.05, 1e-15);
    QCOMPARE(s.velocity_m_s, 0.0);
}

// ---------------------------------------------------------------------------------------------
void TestReference::multistepTargets_data() {
    QTest::addColumn<int>("move");
    for (int i = 0; i < 7; ++i) QTest::addRow("move %d", i) << i;
}

void TestReference::multistepTargets() {
    QFETCH(int, move);
    const StepListSpec spec = multistepSpec();
    const auto ref = makeStepList(spec);
    const QuinticMove& m = spec.moves[static_cast<std::size_t>(move)];
    const double from =
        move == 0 ? spec.start_m : spec.moves[static_cast<std::size_t>(move) - 1].target_m;
    const double end = m.start_s + m.duration_s;
    const double nextStart =
        move + 1 < 7 ? spec.moves[static_cast<std::size_t>(move) + 1].start_s : ref->duration_s();

    // Start of the move: previous target, at rest.
    const ReferenceSample s0 = ref->evaluate(m.start_s);
    VERIFY_NEAR(s0.position_m, from, 1e-15);
    VERIFY_NEAR(s0.velocity_m_s, 0.0, 1e-15);
    VERIFY_NEAR(s0.accel_m_s2, 0.0, 1e-15);
    // Just before the end the quintic is within O(eps^3) of the target, velocity O(eps^2),
    // acceleration O(eps): with eps = 1e-6 s these are < 1e-16 m, 1e-10 m/s, 1e-4 m/s^2 * 0.3.
    const ReferenceSample sBefore = ref->evaluate(end - 1e-6);
    VERIFY_NEAR(sBefore.position_m, m.target_m, 1e-15);
    VERIFY_NEAR(sBefore.velocity_m_s, 0.0, 1e-10);
    VERIFY_NEAR(sBefore.accel_m_s2, 0.0, 1e-4);
    // End of the move: target with zero velocity and acceleration.
    const ReferenceSample s1 = ref->evaluate(end);
    QCOMPARE(s1.position_m, m.target_m);
    QCOMPARE(s1.velocity_m_s, 0.0);
    QCOMPARE(s1.accel_m_s2, 0.0);
    // Midway: half way to the target (b(1/2) = 1/2), peak speed 15/8 D/d.
    const ReferenceSample sMid = ref->evaluate(m.start_s + 0.5 * m.duration_s);
    VERIFY_NEAR(sMid.position_m, 0.5 * (from + m.target_m), 1e-15);
    VERIFY_NEAR(sMid.velocity_m_s, 1.875 * (m.target_m - from) / m.duration_s, 1e-14);
    // Hold until the next move.
    for (double f : {0.01, 0.5, 0.99}) {
        const ReferenceSample h = ref->evaluate(end + f * (nextStart - end));
        QCOMPARE(h.position_m, m.target_m);
        QCOMPARE(h.velocity_m_s, 0.0);
        QCOMPARE(h.accel_m_s2, 0.0);
        QCOMPARE(h.jerk_m_s3, 0.0);
    }
}

void TestReference::multistepStartAndEnd() {
    const auto ref = makeStepList(multistepSpec());
    QCOMPARE(ref->evaluate(0.0).position_m, 0.05);
    QCOMPARE(ref->evaluate(0.999).position_m, 0.05);
    QCOMPARE(ref->evaluate(0.999).velocity_m_s, 0.0);
    QCOMPARE(ref->duration_s(), 70.0 / 3.0);
    QCOMPARE(ref->evaluate(70.0 / 3.0).position_m, 0.20);
    QCOMPARE(ref->evaluate(70.0 / 3.0).velocity_m_s, 0.0);
    QVERIFY(!ref->describe().empty());
    // duration_s = 0: end of the last move + 1 s.
    StepListSpec spec = multistepSpec();
    spec.duration_s = 0.0;
    QCOMPARE(makeStepList(spec)->duration_s(), 21.5);
}

// ---------------------------------------------------------------------------------------------
void TestReference::derivativesMatchFiniteDifferences_data() {
    QTest::addColumn<QString>("kind");
    QTest::addColumn<double>("t");
    // Times stay > 1e-5 s away from every breakpoint (move and blend ends, CSV knots need not).
    const struct {
        const char* kind;
        std::vector<double> times;
    } rows[] = {
        {"harmonic", {0.3, 1.7, 2.5, 6.123, 13.9}},
        {"multistep", {0.5, 1.2345, 1.5, 1.87, 4.01, 7.5, 10.33, 16.9, 19.2, 20.3, 22.0}},
        {"ramp", {0.5, 1.05, 1.1999, 1.5, 3.1, 3.95, 4.1, 5.3, 6.7, 7.15}},
        {"ramp-short", {1.1, 1.3, 1.55, 1.83, 3.2, 3.7}},
        {"csv-interp", {0.01, 0.333, 1.0, 2.52, 7.777, 14.9, 14.99}},
        {"csv-smooth", {0.2, 2.345, 7.5, 11.1, 14.5}},
    };
    for (const auto& row : rows) {
        for (double t : row.times)
            QTest::addRow("%s t=%g", row.kind, t) << QString::fromLatin1(row.kind) << t;
    }
}

void TestReference::derivativesMatchFiniteDifferences() {
    QFETCH(QString, kind);
    QFETCH(double, t);
    const auto ref = referenceByName(kind);
    QVERIFY(ref);
    // Central difference with h = 1e-5 s: truncation error h^2/6 * |x^(k+2)|. The largest
    // x^(5) here is the ramp's V*360/b^4 = 2.25e4 m/s^5 (0.2 s blend), giving 3.8e-7 m/s^3;
    // rounding adds ~eps*|x^(k)|/h < 1e-10. The smoothed CSV's jerk also steps by ~3e-6 m/s^3
    // at its 10 ms knots: rounding in the fitted knot states is amplified by ~60/h_knot^3.
    // The tolerance 2e-5 (in m/s, m/s^2, m/s^3) covers both with margin and still checks the
    // jerk to ~1e-6 of the ramp's 14 m/s^3 peak.
    constexpr double kH = 1e-5;
    constexpr double kTol = 2e-5;
    const ReferenceSample s = ref->evaluate(t);
    const ReferenceSample lo = ref->evaluate(t - kH);
    const ReferenceSample hi = ref->evaluate(t + kH);
    VERIFY_NEAR(s.velocity_m_s, (hi.position_m - lo.position_m) / (2.0 * kH), kTol);
    VERIFY_NEAR(s.accel_m_s2, (hi.velocity_m_s - lo.velocity_m_s) / (2.0 * kH), kTol);
    VERIFY_NEAR(s.jerk_m_s3, (hi.accel_m_s2 - lo.accel_m_s2) / (2.0 * kH), kTol);
}

// ---------------------------------------------------------------------------------------------
void TestReference::rampProfile_data() {
    QTest::addColumn<double>("start_m");
    QTest::addColumn<double>("end_m");
    QTest::addColumn<double>("start_s");
    QTest::addColumn<double>("speed");
    QTest::addColumn<double>("blend");
    QTest::addColumn<bool>("returning");
    QTest::addColumn<double>("hold");
    QTest::newRow("default") << 0.05 << 0.35 << 1.0 << 0.1 << 0.2 << true << 1.0;
    QTest::newRow("no return") << 0.05 << 0.35 << 1.0 << 0.1 << 0.2 << false << 1.0;
    QTest::newRow("downward") << 0.30 << 0.10 << 0.5 << 0.05 << 0.4 << true << 0.5;
    QTest::newRow("too short for speed") << 0.10 << 0.11 << 1.0 << 0.1 << 0.5 << true << 1.0;
    QTest::newRow("no hold") << 0.05 << 0.25 << 0.0 << 0.2 << 0.1 << true << 0.0;
    QTest::newRow("zero blend") << 0.05 << 0.15 << 1.0 << 0.1 << 0.0 << true << 1.0;
}

void TestReference::rampProfile() {
    QFETCH(double, start_m);
    QFETCH(double, end_m);
    QFETCH(double, start_s);
    QFETCH(double, speed);
    QFETCH(double, blend);
    QFETCH(bool, returning);
    QFETCH(double, hold);
    RampSpec spec{start_m, end_m, start_s, speed, blend, returning, hold, 0.0};
    const auto ref = makeRamp(spec);
    const double distance = std::abs(end_m - start_m);
    const bool reachesSpeed = distance >= speed * blend;
    const double peak = reachesSpeed ? speed : distance / blend;
    const double leg = reachesSpeed ? distance / speed + blend : 2.0 * blend;
    const double sgn = end_m > start_m ? 1.0 : -1.0;
    const double end = start_s + leg;
    const double back = end + hold;
    const double natural = returning ? back + leg : end;

    VERIFY_NEAR(ref->duration_s(), natural + 1.0, 1e-12);
    QCOMPARE(ref->evaluate(start_s).position_m, start_m);
    QCOMPARE(ref->evaluate(0.5 * start_s).velocity_m_s, 0.0);
    VERIFY_NEAR(ref->evaluate(start_s + 0.5 * leg).velocity_m_s, sgn * peak, 1e-12);
    VERIFY_NEAR(ref->evaluate(start_s + 0.5 * leg).position_m, 0.5 * (start_m + end_m), 1e-12);
    // Reaches end_m at rest and holds it.
    for (double t : {end, end + 0.5 * hold}) {
        const ReferenceSample s = ref->evaluate(t);
        VERIFY_NEAR(s.position_m, end_m, 1e-12);
        QCOMPARE(s.velocity_m_s, 0.0);
        QCOMPARE(s.accel_m_s2, 0.0);
    }
    const ReferenceSample last = ref->evaluate(ref->duration_s());
    VERIFY_NEAR(last.position_m, returning ? start_m : end_m, 1e-12);
    QCOMPARE(last.velocity_m_s, 0.0);
    if (returning) VERIFY_NEAR(ref->evaluate(back + 0.5 * leg).velocity_m_s, -sgn * peak, 1e-12);
    if (blend == 0.0) return;  // a constant-speed ramp: velocity steps by design

    // C2 numerically: on a 1 ms grid, x, x' and x'' change by no more than their analytic
    // derivative bounds times the step (|b'| <= 1.875, |b''| <= 5.7735 for the quintic blend),
    // and the jerk stays finite and within its bound. Bounds get a 1e-9 relative margin.
    const double vMax = peak, aMax = 1.875 * peak / blend,
                 jMax = 5.7735027 * peak / (blend * blend);
    constexpr double kDt = 1e-3;
    ReferenceSample prev = ref->evaluate(0.0);
    for (double t = kDt; t <= ref->duration_s(); t += kDt) {
        const ReferenceSample s = ref->evaluate(t);
        QVERIFY(std::isfinite(s.jerk_m_s3));
        QVERIFY2(std::abs(s.jerk_m_s3) <= jMax * (1 + 1e-9), qPrintable(QString::number(t)));
        QVERIFY2(std::abs(s.position_m - prev.position_m) <= vMax * kDt * (1 + 1e-9) + 1e-15,
                 qPrintable(QString::number(t)));
        QVERIFY2(std::abs(s.velocity_m_s - prev.velocity_m_s) <= aMax * kDt * (1 + 1e-9) + 1e-15,
                 qPrintable(QString::number(t)));
        QVERIFY2(std::abs(s.accel_m_s2 - prev.accel_m_s2) <= jMax * kDt * (1 + 1e-9) + 1e-15,
                 qPrintable(QString::number(t)));
        prev = s;
    }
    // Across every breakpoint (blend ends) x, x', x'' and x''' agree from both sides: with
    // 1e-9 s either side the change is at most bound * 2e-9.
    std::vector<double> breaks = {start_s, start_s + blend, end - blend, end};
    if (returning)
        breaks.insert(breaks.end(), {back, back + blend, back + leg - blend, back + leg});
    constexpr double kEps = 1e-9;
    for (double tb : breaks) {
        const ReferenceSample a = ref->evaluate(tb - kEps);
        const ReferenceSample b = ref->evaluate(tb + kEps);
        VERIFY_NEAR(a.position_m, b.position_m, 2 * kEps * vMax + 1e-15);
        VERIFY_NEAR(a.velocity_m_s, b.velocity_m_s, 2 * kEps * aMax + 1e-14);
        VERIFY_NEAR(a.accel_m_s2, b.accel_m_s2, 2 * kEps * jMax + 1e-13);
        VERIFY_NEAR(a.jerk_m_s3, b.jerk_m_s3,
                    2 * kEps * 60.0 * peak / (blend * blend * blend) + 1e-9);
    }
}

// ---------------------------------------------------------------------------------------------
void TestReference::csvRoundTrip_data() {
    QTest::addColumn<QString>("separator");
    QTest::addColumn<bool>("decimalComma");
    QTest::addColumn<bool>("viaFile");
    QTest::newRow("comma file") << "," << false << true;
    QTest::newRow("comma space") << ", " << false << false;
    QTest::newRow("semicolon decimal comma") << ";" << true << false;
    QTest::newRow("semicolon") << ";" << false << false;
    QTest::newRow("whitespace") << "   " << false << false;
    QTest::newRow("tab") << "\t" << false << false;
}

void TestReference::csvRoundTrip() {
    QFETCH(QString, separator);
    QFETCH(bool, decimalComma);
    QFETCH(bool, viaFile);
    const std::string text =
        harmonicCsv(100.0, 15.0, 0.0, separator.toStdString().c_str(), decimalComma);
    std::unique_ptr<Reference> ref;
    if (viaFile) {
        QTemporaryDir dir;
        QVERIFY(dir.isValid());
        const std::string path = dir.filePath(QStringLiteral("harmonic.csv")).toStdString();
        std::ofstream(path) << text;
        ref = loadCsvReference(path, CsvReferenceSpec{});
        QVERIFY(ref->describe().find("harmonic.csv") != std::string::npos);
    } else {
        ref = parseCsvReference(text, "harmonic", CsvReferenceSpec{});
    }
    QCOMPARE(ref->duration_s(), 15.0);
    // Samples carry 12 significant digits (<= 5e-13 m). Between 10 ms knots the quintic
    // interpolation error is ~h^6 |x^(6)| ~ 1e-12 m; near the ends the natural conditions
    // (x''' = x'''' = 0 where the true x'''' = 0.37 m/s^4) add at most ~|x''''| h^4 ~ 4e-9 m
    // and ~|x''''| h^3 ~ 4e-7 m/s (measured: 4e-11 m, 2e-8 m/s). Tolerances: 1e-6 m (as
    // required) and 2e-6 m/s.
    double maxPositionError = 0.0, maxVelocityError = 0.0;
    for (double t = 0.0; t <= 15.0; t += 0.0037) {
        const ReferenceSample s = ref->evaluate(t);
        maxPositionError = std::max(maxPositionError, std::abs(s.position_m - harmonicX(t)));
        maxVelocityError = std::max(maxVelocityError, std::abs(s.velocity_m_s - harmonicV(t)));
    }
    QVERIFY2(maxPositionError < 1e-6, qPrintable(QString::number(maxPositionError)));
    QVERIFY2(maxVelocityError < 2e-6, qPrintable(QString::number(maxVelocityError)));
}

void TestReference::csvHoldsOutsideSamples() {
    const std::string text = "# t x\n1.0,0.10\n2.0,0.20\n3.0,0.15\n4.0,0.30\n";
    const auto ref = parseCsvReference(text, "hold.csv", CsvReferenceSpec{});
    QCOMPARE(ref->duration_s(), 4.0);
    for (double t : {-5.0, 0.0, 1.0}) {
        const ReferenceSample s = ref->evaluate(t);
        VERIFY_NEAR(s.position_m, 0.10, 1e-15);
        QCOMPARE(s.velocity_m_s, 0.0);
        QCOMPARE(s.jerk_m_s3, 0.0);
    }
    for (double t : {4.0, 4.5, 100.0}) {
        const ReferenceSample s = ref->evaluate(t);
        VERIFY_NEAR(s.position_m, 0.30, 1e-14);
        QCOMPARE(s.accel_m_s2, 0.0);
    }
    // Interpolates the samples exactly (to rounding).
    VERIFY_NEAR(ref->evaluate(2.0).position_m, 0.20, 1e-14);
    VERIFY_NEAR(ref->evaluate(3.0).position_m, 0.15, 1e-14);
}

void TestReference::csvBadInput_data() {
    QTest::addColumn<QString>("text");
    QTest::addColumn<QString>("where");
    QTest::addColumn<QString>("what");
    QTest::newRow("non-numeric position") << "t,x\n0,0\n1,abc\n2,0\n3,0\n"
                                          << "bad.csv:3:"
                                          << "not a number";
    QTest::newRow("time beyond a day") << "0,0\n0.5,0.2\n0.75,0.22\n8e105,0.2\n"
                                       << "bad.csv:4:"
                                       << "time '8e105' s is outside [-1e+09, 1e+09] s";
    QTest::newRow("position beyond 100 m") << "0,0\n1,0\n2,1e5\n3,0\n"
                                           << "bad.csv:3:"
                                           << "position '1e5' m is outside [-100, 100] m";
    QTest::newRow("non-numeric time") << "0,0\n1,0\n\n2s,0\n3,0\n"
                                      << "bad.csv:4:"
                                      << "not a number";
    QTest::newRow("header not first") << "0,0\ntime,x\n1,0\n2,0\n3,0\n"
                                      << "bad.csv:2:"
                                      << "not a number";
    QTest::newRow("three columns") << "0,0\n1,1,1\n2,0\n3,0\n"
                                   << "bad.csv:2:"
                                   << "found 3";
    QTest::newRow("one column") << "# c\n0,0\n1\n2,0\n3,0\n"
                                << "bad.csv:3:"
                                << "found 1";
    QTest::newRow("empty field") << "0,0\n1,0\n2,\n3,0\n"
                                 << "bad.csv:3:"
                                 << "not a number";
    QTest::newRow("nan position") << "0,0\n1,0\n2,nan\n3,0\n"
                                  << "bad.csv:3:"
                                  << "not finite";
    QTest::newRow("inf time") << "0,0\n1,0\n2,0\ninf,0\n"
                              << "bad.csv:4:"
                              << "not finite";
    QTest::newRow("overflow") << "0,0\n1,1e999\n2,0\n3,0\n"
                              << "bad.csv:2:"
                              << "not finite";
    QTest::newRow("repeated time") << "0,0\n1,0\n1,0.1\n3,0\n"
                                   << "bad.csv:3:"
                                   << "strictly increasing";
    QTest::newRow("decreasing time") << "0,0\n2,0\n# c\n1.5,0\n3,0\n"
                                     << "bad.csv:4:"
                                     << "line 2";
    QTest::newRow("three rows") << "time,x\n0,0\n1,0\n2,0\n"
                                << "bad.csv:4:"
                                << "at least 4";
    QTest::newRow("empty") << ""
                           << "bad.csv:1:"
                           << "at least 4";
    QTest::newRow("only comments") << "# a\n# b\n\n"
                                   << "bad.csv:3:"
                                   << "at least 4";
}

void TestReference::csvBadInput() {
    QFETCH(QString, text);
    QFETCH(QString, where);
    QFETCH(QString, what);
    try {
        parseCsvReference(text.toStdString(), "bad.csv", CsvReferenceSpec{});
        QFAIL("accepted bad CSV");
    } catch (const std::invalid_argument& e) {
        const QString message = QString::fromStdString(e.what());
        QVERIFY2(message.startsWith(where), qPrintable(message));
        QVERIFY2(message.contains(what), qPrintable(message));
    }
}

void TestReference::csvMissingFile() {
    QTemporaryDir dir;
    const std::string path = dir.filePath(QStringLiteral("missing.csv")).toStdString();
    QVERIFY_THROWS_EXCEPTION(std::invalid_argument, loadCsvReference(path, CsvReferenceSpec{}));
    QVERIFY_THROWS_EXCEPTION(std::invalid_argument, parseCsvReference("0,0\n1,0\n2,0\n3,0\n", "x",
                                                                      CsvReferenceSpec{-1.0}));
    QVERIFY_THROWS_EXCEPTION(std::invalid_argument, csvSmoothingForCutoff_s6(0.0));
}

// A quadratic has f''' = 0, so every smoothing level must reproduce it exactly: this checks
// both fitting methods (banded solve below lambda/h^6 = 1, smoother above) on uneven spacing.
void TestReference::csvQuadraticReproduced_data() {
    QTest::addColumn<double>("smoothing");
    QTest::newRow("interpolate") << 0.0;
    QTest::newRow("tiny") << 1e-12;              // lambda/h^6 = 1e-6 (h = 0.1 s): banded
    QTest::newRow("just below switch") << 5e-7;  // 0.5: banded
    QTest::newRow("just above switch") << 2e-6;  // 2: smoother
    QTest::newRow("1 s time constant") << 1.0;
    QTest::newRow("longer than record") << 1e6;  // 10 s > 4.9 s record
}

void TestReference::csvQuadraticReproduced() {
    QFETCH(double, smoothing);
    const auto x = [](double t) { return 0.1 + 0.02 * t - 0.003 * t * t; };
    std::string text;
    char line[64];
    for (int i = 0; i < 50; ++i) {
        const double t = 0.1 * i + 0.03 * std::sin(1.7 * i);
        std::snprintf(line, sizeof line, "%.17g,%.17g\n", t, x(t));
        text += line;
    }
    const auto ref = parseCsvReference(text, "quadratic.csv", CsvReferenceSpec{smoothing});
    // The smoother's approximate diffuse prior biases results by ~1e-10 relative; the banded
    // solve is exact to rounding. 1e-9 in m, m/s, m/s^2 and 1e-7 m/s^3 cover both.
    for (double t = 0.05; t < 4.8; t += 0.0731) {
        const ReferenceSample s = ref->evaluate(t);
        VERIFY_NEAR(s.position_m, x(t), 1e-9);
        VERIFY_NEAR(s.velocity_m_s, 0.02 - 0.006 * t, 1e-9);
        VERIFY_NEAR(s.accel_m_s2, -0.006, 1e-9);
        VERIFY_NEAR(s.jerk_m_s3, 0.0, 1e-7);
    }
}

// The two fitting methods meet at lambda/h^6 = 1; a 2e-9 relative change of lambda there must
// not change the fit by more than the methods' accuracy (1e-10 m, 1e-8 m/s, 1e-6 m/s^2 on noisy
// 10 ms data whose derivatives are large).
void TestReference::csvSmoothingMethodsAgreeAtSwitch() {
    const std::string text = harmonicCsv(100.0, 5.0, 1e-4, ",");
    const double h6 = std::pow(0.01, 6.0);
    const auto below = parseCsvReference(text, "n.csv", CsvReferenceSpec{h6 * (1.0 - 1e-9)});
    const auto above = parseCsvReference(text, "n.csv", CsvReferenceSpec{h6 * (1.0 + 1e-9)});
    for (double t = 0.0; t <= 5.0; t += 0.0123) {
        const ReferenceSample a = below->evaluate(t);
        const ReferenceSample b = above->evaluate(t);
        VERIFY_NEAR(a.position_m, b.position_m, 1e-10);
        VERIFY_NEAR(a.velocity_m_s, b.velocity_m_s, 1e-8);
        VERIFY_NEAR(a.accel_m_s2, b.accel_m_s2, 1e-6);
    }
}

// Noisy samples (sigma = 0.2 mm at 100 Hz, fixed seed): with a 2 Hz cut-off the velocity error
// drops far below that of the interpolating spline and the position error below sigma.
void TestReference::csvSmoothingReducesNoise() {
    const std::string text = harmonicCsv(100.0, 15.0, 2e-4, ",");
    const auto raw = parseCsvReference(text, "n.csv", CsvReferenceSpec{});
    const auto smooth =
        parseCsvReference(text, "n.csv", CsvReferenceSpec{csvSmoothingForCutoff_s6(2.0)});
    QVERIFY(smooth->describe().find("smoothing") != std::string::npos);
    double rawV = 0.0, smoothV = 0.0, smoothX = 0.0;
    int count = 0;
    for (double t = 1.0; t <= 14.0; t += 0.0071, ++count) {
        rawV += std::pow(raw->evaluate(t).velocity_m_s - harmonicV(t), 2);
        smoothV += std::pow(smooth->evaluate(t).velocity_m_s - harmonicV(t), 2);
        smoothX += std::pow(smooth->evaluate(t).position_m - harmonicX(t), 2);
    }
    rawV = std::sqrt(rawV / count);
    smoothV = std::sqrt(smoothV / count);
    smoothX = std::sqrt(smoothX / count);
    QVERIFY2(smoothV < 0.05 * rawV, qPrintable(QStringLiteral("%1 vs %2").arg(smoothV).arg(rawV)));
    QVERIFY2(smoothX < 0.5 * 2e-4, qPrintable(QString::number(smoothX)));
}

// ---------------------------------------------------------------------------------------------
// Each row builds one invalid spec; the message must name the field, value and unit.
using SpecFactory = std::function<void()>;
#define STEP_ROW(name, mutation, field)     \
    QTest::newRow(name) << SpecFactory([] { \
        StepListSpec s = multistepSpec();   \
        mutation;                           \
        makeStepList(s);                    \
    }) << QStringLiteral(field)
#define RAMP_ROW(name, mutation, field)     \
    QTest::newRow(name) << SpecFactory([] { \
        RampSpec s;                         \
        mutation;                           \
        makeRamp(s);                        \
    }) << QStringLiteral(field)
#define HARMONIC_ROW(name, mutation, field) \
    QTest::newRow(name) << SpecFactory([] { \
        HarmonicSpec s;                     \
        mutation;                           \
        makeHarmonic(s);                    \
    }) << QStringLiteral(field)

void TestReference::invalidSpecs_data() {
    QTest::addColumn<SpecFactory>("build");
    QTest::addColumn<QString>("field");
    STEP_ROW("step negative duration", s.moves[2].duration_s = -1.0, "moves[2].duration_s = -1 s");
    STEP_ROW("step zero duration", s.moves[0].duration_s = 0.0, "moves[0].duration_s = 0 s");
    STEP_ROW("step overlap", s.moves[1].start_s = 1.5, "moves[1].start_s = 1.5 s");
    STEP_ROW("step unsorted", s.moves[3].start_s = 2.0, "moves[3].start_s = 2 s");
    STEP_ROW("step nan target", s.moves[4].target_m = std::nan(""), "moves[4].target_m = nan m");
    STEP_ROW("step negative start", s.moves[0].start_s = -1.0, "moves[0].start_s = -1 s");
    STEP_ROW("step empty", s.moves.clear(), "moves = [] (empty)");
    STEP_ROW("step inf start_m", s.start_m = HUGE_VAL, "start_m = inf m");
    STEP_ROW("step negative duration_s", s.duration_s = -2.0, "duration_s = -2 s");
    RAMP_ROW("ramp zero speed", s.speed_m_s = 0.0, "speed_m_s = 0 m/s: must be > 0");
    RAMP_ROW("ramp negative blend", s.blend_s = -0.1, "blend_s = -0.1 s");
    RAMP_ROW("ramp nan end", s.end_m = std::nan(""), "end_m = nan m");
    RAMP_ROW("ramp negative hold", s.hold_s = -1.0, "hold_s = -1 s");
    HARMONIC_ROW("harmonic zero frequency", s.frequency_Hz = 0.0, "frequency_Hz = 0 Hz");
    HARMONIC_ROW("harmonic negative amplitude", s.amplitude_m = -0.1, "amplitude_m = -0.1 m");
    HARMONIC_ROW("harmonic zero duration", s.duration_s = 0.0, "duration_s = 0 s");
}

void TestReference::invalidSpecs() {
    QFETCH(SpecFactory, build);
    QFETCH(QString, field);
    try {
        build();
        QFAIL("accepted an invalid spec");
    } catch (const std::invalid_argument& e) {
        const QString message = QString::fromStdString(e.what());
        QVERIFY2(message.contains(field), qPrintable(message));
        QVERIFY2(message.contains(QLatin1String("must be")), qPrintable(message));
    }
}

// ---------------------------------------------------------------------------------------------
void TestReference::evaluateIsAllocationFree() {
    std::vector<std::unique_ptr<Reference>> refs;
    for (const char* name :
         {"harmonic", "multistep", "ramp", "ramp-short", "csv-interp", "csv-smooth"}) {
        refs.push_back(referenceByName(QString::fromLatin1(name)));
    }
    static_assert(noexcept(std::declval<const Reference&>().evaluate(0.0)));
    double sink = 0.0;
    const long before = gAllocations.load();
    for (const auto& ref : refs) {
        for (int i = -100; i < 30000; ++i) sink += ref->evaluate(i * 1e-3).jerk_m_s3;
    }
    const long after = gAllocations.load();
    QVERIFY(std::isfinite(sink));
    QCOMPARE(after - before, 0L);
}

QTEST_APPLESS_MAIN(TestReference)
#include "tst_reference.moc"
