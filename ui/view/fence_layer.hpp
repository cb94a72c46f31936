#pragma once
// Inclusion fences as the operator must read them: where the vehicle has to stay. Each fence is a
// translucent wall standing on its outline, from the ground (the edit plane without one) up to
// the ceiling (a few metres above the highest content without one), with a solid outline at its
// foot and a dashed one at the edit plane, where the path is drawn. Exclusion zones are prisms,
// drawn as obstacles (obstacle_layer.hpp).
#include <vector>

#include <osg/Geode>
#include <osg/Vec4>
#include <osg/ref_ptr>

#include "core/io/scenario.hpp"

namespace mpcui {

namespace colours {
osg::Vec4 fence();      // the outlines
osg::Vec4 fenceWall();  // the translucent walls
}  // namespace colours

// Paper z of the walls' foot and top (lowZ > highZ: z points down), the edit plane's z.
osg::ref_ptr<osg::Geode> fenceGeode(const std::vector<mpc::Boundary>& fences, double lowZ, double highZ, double planeZ,
                                    float dpr);

}  // namespace mpcui
