#include "ui_test_support.hpp"

#include <cmath>

#include <QApplication>
#include <QDir>
#include <QAbstractButton>
#include <QMessageBox>
#include <QMouseEvent>
#include <QTimer>

#include "core/io/scenario_io.hpp"
#include "ui/view/scene_view.hpp"

namespace mpcui::test {

mpc::Scenario paperScenario() {
  const mpc::ScenarioLoadResult r = mpc::loadScenarioFile(MPC_SOURCE_DIR "/resources/scenarios/paper-constraints.json");
  return r.ok ? r.scenario : mpc::paperScenario();
}

std::unique_ptr<MainWindow> openWindow(const mpc::Scenario& scenario) {
  auto w = std::make_unique<MainWindow>(scenario);
  w->resize(1400, 880);
  w->show();
  if (!QTest::qWaitForWindowExposed(w.get())) qWarning("window not exposed");
  // Window shortcuts (Space, S, R...) fire only in the active window; Xvfb has no window
  // manager to activate it.
  w->activateWindow();
  if (!QTest::qWaitForWindowActive(w.get())) qWarning("window not active: shortcuts will not fire");
  settle(*w, 100);
  return w;
}

void settle(MainWindow& window, int ms) {
  window.pollSimulation();
  window.sceneView()->update();
  QTest::qWait(ms);
  // grabFramebuffer() renders synchronously: afterwards the camera matrices are current.
  (void)window.sceneView()->grabFramebuffer();
}

namespace {
void send(QWidget* w, QEvent::Type type, const QPointF& pos, Qt::MouseButton button, Qt::MouseButtons buttons,
          Qt::KeyboardModifiers mods) {
  const QPointF global = w->mapToGlobal(pos);
  QMouseEvent e(type, pos, pos, global, button, buttons, mods);
  QApplication::sendEvent(w, &e);
}
}  // namespace

void press(QWidget* w, const QPointF& pos, Qt::KeyboardModifiers mods) {
  send(w, QEvent::MouseButtonPress, pos, Qt::LeftButton, Qt::LeftButton, mods);
}
void moveTo(QWidget* w, const QPointF& pos, Qt::KeyboardModifiers mods) {
  send(w, QEvent::MouseMove, pos, Qt::NoButton, Qt::LeftButton, mods);
}
void release(QWidget* w, const QPointF& pos, Qt::KeyboardModifiers mods) {
  send(w, QEvent::MouseButtonRelease, pos, Qt::LeftButton, Qt::NoButton, mods);
}
void click(QWidget* w, const QPointF& pos, Qt::KeyboardModifiers mods) {
  press(w, pos, mods);
  release(w, pos, mods);
}
void drag(QWidget* w, const QPointF& from, const QPointF& to, int steps, Qt::KeyboardModifiers mods) {
  press(w, from, mods);
  for (int i = 1; i <= steps; ++i) moveTo(w, from + (to - from) * (static_cast<double>(i) / steps), mods);
  release(w, to, mods);
}

double hueFraction(const QImage& image, const QPointF& c, double radius, const osg::Vec4& colour, double hueTolerance,
                   double minSaturation) {
  const QColor want = QColor::fromRgbF(colour.r(), colour.g(), colour.b());
  const double wantHue = want.hsvHueF() * 360.0;
  int total = 0, match = 0;
  for (int y = static_cast<int>(c.y() - radius); y <= static_cast<int>(c.y() + radius); ++y) {
    for (int x = static_cast<int>(c.x() - radius); x <= static_cast<int>(c.x() + radius); ++x) {
      if (std::hypot(x - c.x(), y - c.y()) > radius || !image.rect().contains(x, y)) continue;
      ++total;
      const QColor px = image.pixelColor(x, y);
      if (px.hsvSaturationF() < minSaturation || px.valueF() < 0.15) continue;
      double d = std::abs(px.hsvHueF() * 360.0 - wantHue);
      d = std::min(d, 360.0 - d);
      if (d <= hueTolerance) ++match;
    }
  }
  return total ? static_cast<double>(match) / total : 0.0;
}

QString captureMessageBox(const std::function<void()>& action) {
  QString text;
  QTimer poll;
  poll.setInterval(20);
  QObject::connect(&poll, &QTimer::timeout, [&] {
    if (auto* box = qobject_cast<QMessageBox*>(QApplication::activeModalWidget())) {
      if (text.isEmpty()) text = box->text() + QStringLiteral("\n") + box->informativeText();
      box->done(QMessageBox::Ok);
    }
  });
  poll.start();
  action();
  poll.stop();
  return text;
}

QString answerMessageBox(const std::function<void()>& action, const QString& button, const QString& shot) {
  QString text;
  bool first = true;
  QTimer poll;
  poll.setInterval(20);
  QObject::connect(&poll, &QTimer::timeout, [&] {
    auto* box = qobject_cast<QMessageBox*>(QApplication::activeModalWidget());
    if (!box || !box->isVisible()) return;
    if (first) {
      first = false;
      text = box->text() + QStringLiteral("\n") + box->informativeText();
      if (!shot.isEmpty()) saveShot(box->grab().toImage(), shot);
    }
    for (QAbstractButton* b : box->buttons()) {
      if (b->text().remove(QLatin1Char('&')) == button) {
        b->click();
        return;
      }
    }
    qWarning("message box without a \"%s\" button: closed (%s)", qPrintable(button), qPrintable(box->text()));
    box->done(QMessageBox::Cancel);
  });
  poll.start();
  action();
  poll.stop();
  return text;
}

QString saveShot(const QImage& image, const QString& name) {
  QString dir = qEnvironmentVariable("MPC_UI_SHOTS");
  if (dir.isEmpty()) dir = QDir::tempPath() + QStringLiteral("/mpc-planner-ui");
  QDir().mkpath(dir);
  QString suffix;
  const QString scale = qEnvironmentVariable("QT_SCALE_FACTOR");
  if (!scale.isEmpty() && scale != QLatin1String("1")) suffix = QStringLiteral("@%1x").arg(scale);
  const QString path = dir + QStringLiteral("/") + name + suffix + QStringLiteral(".png");
  image.save(path);
  return path;
}

}  // namespace mpcui::test
