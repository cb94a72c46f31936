#include "scene_view.hpp"

// The text overlay of the 3D view: Qt labels over the GL widget (scene_view.hpp says why), and
// what the status bar says of the selection.
#include <QLabel>
#include <QPainter>
#include <QVBoxLayout>

#include "ui/display_frame.hpp"
#include "ui/model/scenario_document.hpp"
#include "ui/table/world_text.hpp"
#include "ui/view/edit_mode.hpp"

namespace mpcui {

void SceneView::buildHud() {
  auto makeLabel = [this](const char* css) {
    auto* l = new QLabel(this);
    l->setAttribute(Qt::WA_TransparentForMouseEvents);
    l->setTextFormat(Qt::RichText);
    l->setStyleSheet(QLatin1String(css));
    return l;
  };
  hudStatus_ = makeLabel("QLabel { color: #f2f2f2; background: transparent; font-weight: bold; }");
  hudStatus_->setObjectName(QStringLiteral("hudStatus"));
  hudStatus_->setTextFormat(Qt::PlainText);
  hudStatus_->setWordWrap(true);  // a narrow view wraps the line: the collision note (first) stays in sight
  hudTool_ = makeLabel("QLabel { color: #c0c8d0; background: transparent; }");
  hudLegend_ = makeLabel("QLabel { color: #c0c8d0; background: transparent; }");
  auto css = [](const osg::Vec4& c) { return QColor::fromRgbF(c.r(), c.g(), c.b()).name(); };
  hudLegend_->setText(QStringLiteral("<span style='color:%1'>\u2014 reference path (drag the handles)</span><br>"
                                     "<span style='color:%2'>\u2014 flown trail</span> "
                                     "<span style='color:%3'>(red: inside an obstacle)</span><br>"
                                     "<span style='color:%4'>\u2014 position MPC prediction</span><br>"
                                     "<span style='color:#59d9ff'>\u25cc estimate (ghost), its 95 % ellipsoid</span><br>"
                                     "axes: x, y, z down; altitude = \u2212z")
                          .arg(css(colours::path()), css(colours::trail()), css(colours::trailInside()),
                               css(colours::prediction())));
  auto* overlay = new QVBoxLayout(this);
  overlay->setContentsMargins(10, 8, 10, 8);
  overlay->setSpacing(2);
  overlay->addWidget(hudStatus_);
  overlay->addWidget(hudTool_);
  overlay->addStretch(1);
  overlay->addWidget(hudLegend_);
  setHudText(QStringLiteral("t = 0.00 s   paused"));

}

void SceneView::setHudText(const QString& status) {
  hudText_ = status;
  if (hudStatus_->text() != status) hudStatus_->setText(status);
  const QString tool = QStringLiteral("Tool: ") + activeMode()->name();
  if (hudTool_->text() != tool) hudTool_->setText(tool);
}

QImage SceneView::renderImage() {
  QImage image = grabFramebuffer();
  if (image.isNull()) return image;
  QPainter painter(&image);  // the image carries the device pixel ratio: logical coordinates
  for (QLabel* label : {hudStatus_, hudTool_, hudLegend_})
    if (label->isVisible()) label->render(&painter, label->pos(), QRegion(), QWidget::DrawChildren);
  return image;
}

void SceneView::showSelectionPosition() {
  const mpc::Scenario& s = document_->scenario();
  const auto coordinates = [](const mpc::Vec3& p) {
    // The altitude is the height an operator reads; z (pointing down) is the file's.
    return QStringLiteral("x %1, y %2 m, altitude %3 m (z %4 m, down)")
        .arg(p.x(), 0, 'f', 2)
        .arg(p.y(), 0, 'f', 2)
        .arg(altitudeFromZ(p.z()) + 0.0, 0, 'f', 2)
        .arg(p.z(), 0, 'f', 2);
  };
  const int w = document_->selectedWaypoint(), o = document_->selectedObstacle();
  if (w >= 0 && static_cast<size_t>(w) < s.reference.waypoints.size())
    emit statusMessage(QStringLiteral("Waypoint %1: %2").arg(w + 1).arg(coordinates(s.reference.waypoints[static_cast<size_t>(w)])));
  else if (o >= 0 && static_cast<size_t>(o) < s.obstacles.size() && s.obstacles[static_cast<size_t>(o)].shape == mpc::ObstacleShape::Prism)
    emit statusMessage(QStringLiteral("Prism #%1: %2").arg(o + 1).arg(obstacleExtent(s.obstacles[static_cast<size_t>(o)])));  // its centre is an offset
  else if (o >= 0 && static_cast<size_t>(o) < s.obstacles.size())
    emit statusMessage(QStringLiteral("Obstacle #%1 centre: %2").arg(o + 1).arg(coordinates(s.obstacles[static_cast<size_t>(o)].center)));
  else if (const int f = document_->selectedBoundary(); f >= 0 && static_cast<size_t>(f) < s.boundaries.size())
    emit statusMessage(QStringLiteral("Fence #%1: %2; drag a white corner to reshape it, Delete removes it.")
                           .arg(f + 1)
                           .arg(footprintText(s.boundaries[static_cast<size_t>(f)].vertices, Eigen::Vector2d::Zero())));
}

}  // namespace mpcui
