#include "placement_controls.hpp"

#include <QLabel>
#include <QSignalBlocker>
#include <QToolBar>

#include "ui/display_frame.hpp"
#include "ui/model/obstacle_limits.hpp"
#include "ui/model/scenario_document.hpp"
#include "ui/panels/range_spin_box.hpp"
#include "ui/view/scene_view.hpp"

namespace mpcui {

void addPlacementControls(QToolBar* bar, SceneView* view, ScenarioDocument* document,
                          const std::function<void(const QString&)>& refused) {
  auto* planeLabel = new QLabel(QObject::tr(" Plane "), bar);
  bar->addWidget(planeLabel);
  auto* planeAltitude = new RangeSpinBox(QObject::tr("Edit plane altitude"), bar);
  planeAltitude->setObjectName(QStringLiteral("planeAltitude"));
  planeAltitude->setRange(-limits::kCoordinateMax, limits::kCoordinateMax);
  planeAltitude->setDecimals(2);
  planeAltitude->setSingleStep(0.25);
  planeAltitude->setSuffix(QStringLiteral(" m"));
  planeAltitude->setKeyboardTracking(false);
  planeAltitude->setToolTip(
      QObject::tr("Altitude (= \xE2\x88\x92z) of the grid where clicks add waypoints and obstacles. 0 is the paper's "
                  "origin plane; its scenario flies at \xE2\x88\x92"
                  "2 m (z = 2)."));
  planeAltitude->setValue(altitudeFromZ(view->editPlaneZ()));
  QObject::connect(planeAltitude, &QDoubleSpinBox::valueChanged, view,
                   [view](double a) { view->setEditPlaneZ(zFromAltitude(a)); });
  QObject::connect(document, &ScenarioDocument::scenarioReplaced, planeAltitude, [view, planeAltitude] {
    const QSignalBlocker block(planeAltitude);
    planeAltitude->setValue(altitudeFromZ(view->editPlaneZ()));
  });
  planeLabel->setToolTip(planeAltitude->toolTip());
  bar->addWidget(planeAltitude);
  bar->addWidget(new QLabel(QObject::tr(" Radius "), bar));
  auto* placementRadius = new RangeSpinBox(QObject::tr("Placement radius"), bar);
  placementRadius->setObjectName(QStringLiteral("placementRadius"));
  placementRadius->setRange(limits::kObstacleRadiusMin, limits::kObstacleRadiusMax);
  placementRadius->setDecimals(2);
  placementRadius->setSingleStep(0.1);
  placementRadius->setSuffix(QStringLiteral(" m"));
  placementRadius->setValue(view->placementRadius());
  placementRadius->setToolTip(QObject::tr("Radius of a new obstacle placed by a click (a drag sets it instead)."));
  QObject::connect(placementRadius, &QDoubleSpinBox::valueChanged, view,
                   [view](double r) { view->setPlacementRadius(r); });
  bar->addWidget(placementRadius);
  for (RangeSpinBox* box : {planeAltitude, placementRadius}) {
    QObject::connect(box, &RangeSpinBox::refused, box, refused);
    // The range (a million metres) would size the field; the values an operator types are short.
    box->setMaximumWidth(box->fontMetrics().horizontalAdvance(QStringLiteral("-10000.00 m")) + 36);
  }
}

}  // namespace mpcui
