#pragma once
// Labels that never overlap: every 3D label (label3d) carries a priority and a cull callback that
// records, each frame, where on the screen the label would be drawn (its glyph box around its
// anchor, in device pixels). After the frame LabelPlacer keeps the labels in priority order and
// hides, from the next frame on, every label whose box meets one kept before it. A frame whose
// placement changed asks for one more frame (the view redraws on demand), so a still camera
// settles with no overlap. Cost: one projection per drawn label and a pairwise test among the few
// drawn (tens; above 200 obstacles only the selected one is labelled).
#include <QRectF>
#include <set>
#include <vector>

#include <osg/Referenced>
#include <osgText/Text>

namespace osg {
class Camera;
}

namespace mpcui {

// Higher first: the path's ends and the obstacles' names before the measures of the grid.
enum class LabelPriority : int {
  PlaneNote = 10,  // "edit plane: altitude ..."
  Grid = 20,       // grid and side-scale distances
  Ruler = 30,      // the altitude ruler's ticks
  Axis = 40,       // axis names
  Wind = 50,
  Velocity = 60,
  Obstacle = 70,
  Waypoint = 80,
};

// `text` with its priority (replacing label3d's default, Grid); returns it for chaining.
osg::ref_ptr<osgText::Text> prioritised(osg::ref_ptr<osgText::Text> text, LabelPriority priority);
// What label3d installs.
void setLabelPriority(osgText::Text* text, LabelPriority priority);

class LabelPlacer : public osg::Referenced {
 public:
  struct Label {
    const osgText::Text* text;
    QRectF rect;  // device pixels, y down from the top of the viewport
    int priority;
    bool shown;
  };

  // Attaches the placer to `camera` (its user data), where the labels' callbacks find it.
  static void attach(osg::Camera* camera, LabelPlacer* placer);

  // Called by the labels' cull callbacks: true when `text` is to be hidden this frame.
  bool record(const osgText::Text* text, const QRectF& rect, int priority);
  // After a frame: decides what the next frame hides. True when that differs from this frame's.
  bool resolve();
  // The labels of the last resolved frame, shown and hidden.
  const std::vector<Label>& lastFrame() const { return last_; }

 private:
  std::vector<Label> frame_;
  std::vector<Label> last_;
  std::set<const osgText::Text*> hidden_;
};

}  // namespace mpcui
