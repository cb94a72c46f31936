#pragma once
// Shared helpers of the GUI tests: a main() that sets up GL and isolated settings, the window
// fixture, synthetic mouse input in logical pixels, and colour checks on grabbed images.
#include <functional>
#include <memory>
#include <optional>

#include <QImage>
#include <QPointF>
#include <QString>
#include <QtTest/QtTest>
#include <osg/Vec4>

#include "core/io/scenario.hpp"
#include "ui/compare/compare_controller.hpp"
#include "ui/export/exports.hpp"
#include "ui/main_window.hpp"
#include "ui/model/document_files.hpp"
#include "ui/sim/record_feed.hpp"

namespace mpcui::test {

// The paper's scenario as shipped (resources/scenarios/paper-constraints.json), or the built-in.
mpc::Scenario paperScenario();

// A shown, exposed main window on `scenario` with one frame rendered.
std::unique_ptr<MainWindow> openWindow(const mpc::Scenario& scenario);
// Renders now and processes events, so picking sees the current camera.
void settle(MainWindow& window, int ms = 50);

// Synthetic mouse input on the 3D view, positions in logical pixels.
void press(QWidget* w, const QPointF& pos, Qt::KeyboardModifiers mods = Qt::NoModifier);
void moveTo(QWidget* w, const QPointF& pos, Qt::KeyboardModifiers mods = Qt::NoModifier);
void release(QWidget* w, const QPointF& pos, Qt::KeyboardModifiers mods = Qt::NoModifier);
void click(QWidget* w, const QPointF& pos, Qt::KeyboardModifiers mods = Qt::NoModifier);
// Press at `from`, move in `steps` increments, release at `to`.
void drag(QWidget* w, const QPointF& from, const QPointF& to, int steps = 8,
          Qt::KeyboardModifiers mods = Qt::NoModifier);

// Fraction of the pixels within `radius` device pixels of `center` whose hue is within
// `hueTolerance` degrees of `colour`'s and that are saturated enough to be that colour and not the
// grey grid or the near-grey background.
double hueFraction(const QImage& image, const QPointF& centerPx, double radiusPx, const osg::Vec4& colour,
                   double hueTolerance = 22.0, double minSaturation = 0.4);

// Runs `action` (which opens a modal dialog) and returns the text of the first message box that
// appears, closing it.
QString captureMessageBox(const std::function<void()>& action);

// Runs `action` and answers every message box that appears while it runs by clicking its button
// labelled `button` (mnemonics ignored; a box without one is closed). Returns the first box's text
// and informative text; `shot` non-empty saves an image of that box under that name (saveShot).
QString answerMessageBox(const std::function<void()>& action, const QString& button, const QString& shot = QString());

// Saves a screenshot for a human to look at: $MPC_UI_SHOTS or /tmp/mpc-planner-ui/<name>.png.
QString saveShot(const QImage& image, const QString& name);

}  // namespace mpcui::test

// main() for the GUI tests: GL surface format, settings isolated from the user's, then QtTest.
#include <QSettings>
#include <QTemporaryDir>
// The settings live in a temporary folder removed at exit: a test run neither reads what an
// earlier one left (window geometry, speed, recent files) nor leaves anything behind.
#define MPC_UI_TEST_MAIN(TestClass)                              \
  int main(int argc, char** argv) {                              \
    mpcui::MainWindow::configureSurfaceFormat();                 \
    QStandardPaths::setTestModeEnabled(true);                    \
    QTemporaryDir settingsDir;                                   \
    QSettings::setPath(QSettings::NativeFormat, QSettings::UserScope, settingsDir.path()); \
    QApplication app(argc, argv);                                \
    QApplication::setOrganizationName(QStringLiteral("mpc-planner-test")); \
    QApplication::setApplicationName(QStringLiteral("mpc-planner-test"));  \
    TestClass tc;                                                \
    return QTest::qExec(&tc, argc, argv);                        \
  }
