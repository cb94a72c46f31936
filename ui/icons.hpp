#pragma once
// Toolbar icons drawn with QPainter: this Qt has no SVG plugin, and drawn icons stay sharp at
// any device pixel ratio.
#include <QIcon>

namespace mpcui::icons {

QIcon selectTool();
QIcon pathTool();
QIcon sphereTool();
QIcon cylinderTool();
QIcon boxTool();
QIcon prismTool();
QIcon fenceTool();
QIcon fitView();
QIcon topView();
QIcon sideView();
QIcon isoView();

}  // namespace mpcui::icons
