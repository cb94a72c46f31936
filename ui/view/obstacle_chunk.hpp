#pragma once
// One chunk of a batched obstacle layer (ObstacleLayer in batched mode: many obstacles, cut into
// chunks of neighbours): its node draws the chunk's obstacles (those not drawn on their own
// nodes) as marks, merged meshes or one dot, by the size on screen of its largest obstacle.
#include <vector>

#include <osg/Node>
#include <osg/ref_ptr>

#include "ui/view/obstacle_layer.hpp"

namespace mpcui {

osg::ref_ptr<osg::Node> chunkNode(const std::vector<ObstacleLayer::Key>& chunk);

}  // namespace mpcui
