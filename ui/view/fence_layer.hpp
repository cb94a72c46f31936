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

// Paper z of the walls' foot and top (lowZ > highZ: z points down), the edit plane's z; fence
// `selected` (-1: none) outlined in the selection's colour, wider.
osg::ref_ptr<osg::Geode> fenceGeode(const std::vector<mpc::Boundary>& fences, double lowZ, double highZ, double planeZ,
                                    float dpr, int selected = -1);
// The fence whose wall (between paper z highZ and lowZ) the ray from `from` through `to` (paper
// frame) meets first, or -1.
int fenceAlongRay(const std::vector<mpc::Boundary>& fences, double lowZ, double highZ, const mpc::Vec3& from,
                  const mpc::Vec3& to);

}  // namespace mpcui
