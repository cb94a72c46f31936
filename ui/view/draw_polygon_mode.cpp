#include "draw_polygon_mode.hpp"

#include <cmath>
#include <limits>

#include <QKeyEvent>

#include "core/plant/shapes.hpp"
#include "ui/display_frame.hpp"
#include "ui/model/scenario_document.hpp"
#include "ui/view/scene_view.hpp"
#include "ui/view/sketch_layer.hpp"

namespace mpcui {

namespace {
constexpr double kCloseRadiusPx = 9.0;  // a click this close to the first corner closes the footprint
}  // namespace

QString DrawPolygonMode::name() const {
  return target_ == Target::Prism ? QStringLiteral("Draw prism") : QStringLiteral("Draw fence");
}

QString DrawPolygonMode::hint() const {
  const QString what = target_ == Target::Prism ? QStringLiteral("a prism's footprint (bottom and top in the panel)")
                                                : QStringLiteral("an inclusion fence the vehicle must stay inside");
  return QStringLiteral("%1: click the grid at each corner of %2; Enter or a click on the first corner closes it, "
                        "Backspace takes a corner back, Esc drops it; drag a selected prism's or fence's white "
                        "corner to reshape it; drag empty space to orbit.")
      .arg(name(), what);
}

void DrawPolygonMode::deactivate() {
  cancel();
  EditMode::deactivate();
}

bool DrawPolygonMode::mousePress(const QPointF& pos, Qt::KeyboardModifiers /*modifiers*/) {
  if (!corners_.empty()) return false;  // drawing: a click adds a corner, a drag orbits
  const PickTarget target = view_.pickObject(pos, /*waypointsOnly=*/false);
  if (!target.isCorner()) return false;
  beginDrag(target, pos);
  return true;
}

bool DrawPolygonMode::onFirstCorner(const QPointF& pos) const {
  if (corners_.size() < 3) return false;
  const std::optional<QPointF> first =
      view_.project(mpc::Vec3(corners_.front().x(), corners_.front().y(), view_.editPlaneZ()));
  return first && std::hypot(first->x() - pos.x(), first->y() - pos.y()) <= kCloseRadiusPx;
}

void DrawPolygonMode::click(const QPointF& pos, Qt::KeyboardModifiers /*modifiers*/) {
  if (onFirstCorner(pos)) {
    close();
    return;
  }
  const std::optional<mpc::Vec3> hit = view_.pickOnHorizontalPlane(pos, view_.editPlaneZ());
  if (!hit) {
    view_.showMessage(QStringLiteral("That click does not meet the edit plane: aim at the grid."));
    return;
  }
  const Eigen::Vector2d corner = hit->head<2>();
  if (!corners_.empty() && (corner - corners_.back()).norm() < 1e-3) return;  // a double click: one corner
  corners_.push_back(corner);
  redraw(hit, false);
  view_.showMessage(QStringLiteral("%1: corner %2 at x = %3, y = %4.%5")
                        .arg(name())
                        .arg(corners_.size())
                        .arg(corner.x(), 0, 'f', 2)
                        .arg(corner.y(), 0, 'f', 2)
                        .arg(corners_.size() >= 3 ? QStringLiteral(" Enter or a click on the first corner closes it.")
                                                  : QString()));
}

void DrawPolygonMode::hover(const QPointF& pos) {
  if (corners_.empty()) return;
  redraw(view_.pickOnHorizontalPlane(pos, view_.editPlaneZ()), onFirstCorner(pos));
}

bool DrawPolygonMode::keyPress(QKeyEvent* event) {
  const int key = event->key();
  if (key == Qt::Key_Return || key == Qt::Key_Enter) {
    if (corners_.empty()) return false;
    close();
    return true;
  }
  if (key == Qt::Key_Escape && !corners_.empty()) {
    cancel();
    view_.showMessage(QStringLiteral("%1: dropped.").arg(name()));
    return true;
  }
  if (key == Qt::Key_Backspace && !corners_.empty()) {
    corners_.pop_back();
    redraw(std::nullopt, false);
    view_.showMessage(QStringLiteral("%1: %2 corners.").arg(name()).arg(corners_.size()));
    return true;
  }
  return EditMode::keyPress(event);
}

bool DrawPolygonMode::close() {
  if (const std::string problem = mpc::polygonProblem(corners_); !problem.empty()) {
    view_.showMessage(QStringLiteral("%1 refused: the footprint %2. Move on, Backspace takes a corner back, Esc drops it.")
                          .arg(name(), corners_.size() < 3 ? QStringLiteral("needs at least 3 corners (has %1)").arg(corners_.size())
                                                           : QString::fromStdString(problem)));
    return false;
  }
  const mpc::Scenario& s = document_.scenario();
  bool done = false;
  if (target_ == Target::Prism) {
    // From the ground up (or down forever without one) to a little above the path's plane: an
    // obstacle at the altitude the operator draws at, its ends then set in the panel.
    const double ground = s.environment.ground;
    const double bottom = std::isfinite(ground) ? ground : -std::numeric_limits<double>::infinity();
    const double top = std::max(altitudeFromZ(view_.editPlaneZ()) + kTopAbovePlane, std::isfinite(bottom) ? bottom + 1.0 : 0.0);
    const int index = document_.addObstacle(mpc::Obstacle::prism(corners_, bottom, top));
    done = index >= 0;
    if (done) {
      document_.selectObstacle(index);
      view_.showMessage(QStringLiteral("Prism #%1: %2 corners, bottom %3, top %4 m; set them in the panel.")
                            .arg(index + 1)
                            .arg(corners_.size())
                            .arg(std::isfinite(bottom) ? QStringLiteral("%1 m").arg(bottom, 0, 'f', 1) : QStringLiteral("none"))
                            .arg(top, 0, 'f', 1));
    }
  } else {
    const int index = document_.addBoundary(mpc::Boundary{corners_});
    done = index >= 0;
    if (done) {
      document_.selectBoundary(index);  // its corners at once, to be dragged
      view_.showMessage(QStringLiteral("Fence #%1: %2 corners; in constraint mode the vehicle stays inside it. "
                                       "Drag a white corner to reshape it.")
                            .arg(index + 1)
                            .arg(corners_.size()));
    }
  }
  if (done) cancel();  // the drawing is the document's now
  return done;
}

void DrawPolygonMode::cancel() {
  corners_.clear();
  redraw(std::nullopt, false);
}

void DrawPolygonMode::redraw(const std::optional<mpc::Vec3>& pointer, bool closing) {
  std::vector<mpc::Vec3> corners;
  for (const Eigen::Vector2d& c : corners_) corners.emplace_back(c.x(), c.y(), view_.editPlaneZ());
  view_.content().sketch().setSketch(corners, pointer, closing, view_.content().devicePixelRatio());
  view_.update();
}

}  // namespace mpcui
