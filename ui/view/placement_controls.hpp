#pragma once
// The toolbar fields of the placement tools: the altitude of the edit plane (where clicks add
// waypoints and obstacles) and the radius of an obstacle placed by a click.
#include <QString>
#include <functional>

class QToolBar;

namespace mpcui {

class ScenarioDocument;
class SceneView;

// Adds both fields (objectNames "planeAltitude", "placementRadius") to `bar`, bound to `view`; a
// refused number is reported through `refused`.
void addPlacementControls(QToolBar* bar, SceneView* view, ScenarioDocument* document,
                          const std::function<void(const QString&)>& refused);

}  // namespace mpcui
