#include "obstacle_layer.hpp"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <limits>
#include <cstdio>
#include <string>
#include <utility>

#include <osg/Geometry>
#include <osg/LOD>
#include <osg/PolygonMode>
#include <osg/ValueObject>

#include "ui/display_frame.hpp"
#include "ui/view/obstacle_chunk.hpp"
#include "ui/view/scene_content.hpp"
#include "ui/view/label_placer.hpp"
#include "ui/view/scene_style.hpp"

namespace mpcui {

namespace {

// Tessellation of the unit meshes per level (osg::TessellationHints detail ratio: a sphere has
// 40 x 20 segments at 1.0) and the on-screen size, in the pixels osg::LOD measures, from which a
// level is drawn. The finest level is what a view-filling obstacle needs, however large it is.
constexpr float kDetail[ObstacleLayer::kLevels] = {0.3f, 0.9f, 1.6f};
constexpr float kFromPx[ObstacleLayer::kLevels] = {0.0f, 40.0f, 400.0f};
// A label is drawn once its obstacle is about this big on screen: smaller ones would be
// covered by their own text, and a fitted view of thousands of them would be all text.
constexpr float kLabelFromPx = 24.0f;

osg::ref_ptr<osg::Shape> unitShape(mpc::ObstacleShape shape, float radius) {
  if (shape == mpc::ObstacleShape::Sphere) return new osg::Sphere(osg::Vec3(), radius);
  return new osg::Cylinder(osg::Vec3(), radius, 1.0f);  // height scaled to the drawn span
}

// Creates its geode's label the first time the geode is drawn: a text costs memory and GL
// buffers, and most labels of a large scene are never big enough on screen to be shown.
class LazyLabel : public osg::NodeCallback {
 public:
  LazyLabel(std::string text, const osg::Vec3d& at, const osg::Vec4& colour, float sizePx)
      : text_(std::move(text)), at_(at), colour_(colour), sizePx_(sizePx) {}
  void operator()(osg::Node* node, osg::NodeVisitor* nv) override {
    osg::Geode* geode = node->asGeode();
    if (geode && geode->getNumDrawables() == 0) {
      osg::ref_ptr<osgText::Text> t =
          prioritised(label3d(text_, at_, colour_, sizePx_, osgText::Text::CENTER_BOTTOM), LabelPriority::Obstacle);
      // A shadow in the background's colour: the path passes through the obstacles, and so
      // across their labels. (A filled bounding box is not drawn under the fixed-function
      // pipeline: it samples the glyph texture outside its glyphs; a full outline draws the
      // glyphs eight more times and cost 9 % of the frame rate while orbiting.)
      t->setBackdropType(osgText::Text::DROP_SHADOW_BOTTOM_RIGHT);
      t->setBackdropColor(osg::Vec4(0.08f, 0.09f, 0.11f, 1.0f));
      geode->addDrawable(t);
    }
    traverse(node, nv);
  }

 private:
  std::string text_;
  osg::Vec3d at_;
  osg::Vec4 colour_;
  float sizePx_;
};

// A finite cylinder or a prism is drawn between its own ends, within the drawn altitudes; a box
// and a prism get their own node (their meshes are not a scaled unit shape).
void shapeKey(const mpc::Obstacle& o, ObstacleLayer::Key* k) {
  if (o.shape == mpc::ObstacleShape::Sphere) return;
  if (o.shape == mpc::ObstacleShape::Box) {
    k->own = true;
    k->z = o.center.z();
    k->sizeX = o.size.x();
    k->sizeY = o.size.y();
    k->sizeZ = o.size.z();
    k->yaw = o.yaw;
    k->zTop = o.center.z() - 0.5 * o.size.z();
    k->zBottom = o.center.z() + 0.5 * o.size.z();
    return;
  }
  // Altitudes are -z: the top's z is -top. An end beyond the drawn span is drawn at the span.
  if (std::isfinite(o.top)) k->zTop = std::clamp(-o.top, k->zTop, k->zBottom);
  if (std::isfinite(o.bottom)) k->zBottom = std::clamp(-o.bottom, k->zTop, k->zBottom);
  k->zBottom = std::max(k->zBottom, k->zTop + 1e-3);  // an end beyond the span: a sliver, still picked
  if (o.shape == mpc::ObstacleShape::Prism && !o.vertices.empty()) {
    // Drawn about the footprint's mean corner, where its label and the camera's focus belong.
    k->own = true;
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (const Eigen::Vector2d& p : o.vertices) mean += p;
    mean /= static_cast<double>(o.vertices.size());
    k->x += mean.x();
    k->y += mean.y();
    for (const Eigen::Vector2d& p : o.vertices) k->footprint.push_back(p - mean);
  }
}

// Where the segment from -> to (t in [0, 1]) first meets a box or prism, or +inf: sphere tracing
// on the shape's exact signed distance (each step the distance itself, which cannot overshoot
// the surface), cut short where the step can no longer be seen.
double shapedHit(const mpc::Obstacle& o, const mpc::Vec3& from, const mpc::Vec3& to) {
  const double length = (to - from).norm();
  if (!(length > 0.0)) return std::numeric_limits<double>::infinity();
  double t = 0.0;
  for (int step = 0; step < 256 && t <= 1.0; ++step) {
    const double d = o.signedDistance(from + t * (to - from));
    if (!std::isfinite(d)) break;
    if (d < 1e-4 + 1e-6 * t * length) return t;
    t += d / length;
  }
  return std::numeric_limits<double>::infinity();
}

// How far a box's or prism's footprint reaches from its (x, y): its size on screen for the label.
double shapedReach(const ObstacleLayer::Key& k) {
  if (k.shape == mpc::ObstacleShape::Box) return 0.5 * std::hypot(k.sizeX, k.sizeY);
  double reach = 0;
  for (const Eigen::Vector2d& p : k.footprint) reach = std::max(reach, p.norm());
  return reach;
}

// A box's or prism's body around the node's origin (the box's centre; the prism's (x, y) at the
// middle of its drawn span), in the display frame, and its wire cage when selected.
osg::ref_ptr<osg::Geode> shapedGeode(const ObstacleLayer::Key& k, const osg::Vec4& colour, bool cageOnly) {
  std::vector<osg::Vec2d> outline;  // display x, y
  double half = 0.5 * (k.zBottom - k.zTop);
  if (k.shape == mpc::ObstacleShape::Box) {
    const double c = std::cos(k.yaw), s = std::sin(k.yaw);
    for (const auto& [u, w] : {std::pair{1, 1}, std::pair{-1, 1}, std::pair{-1, -1}, std::pair{1, -1}}) {
      const double px = 0.5 * u * k.sizeX, py = 0.5 * w * k.sizeY;
      outline.emplace_back(c * px - s * py, -(s * px + c * py));
    }
  } else {
    for (const Eigen::Vector2d& p : k.footprint) outline.emplace_back(p.x(), -p.y());
  }
  osg::ref_ptr<osg::Geode> geode = new osg::Geode;
  geode->addDrawable(extrusion(outline, -half, half, colour));
  osg::StateSet* ss = geode->getOrCreateStateSet();
  if (cageOnly) {
    ss->setAttributeAndModes(new osg::PolygonMode(osg::PolygonMode::FRONT_AND_BACK, osg::PolygonMode::LINE));
    unlit(ss);
    geode->setNodeMask(kMaskDraw);  // picking hits the body, not the cage
  } else {
    translucent(ss);
  }
  return geode;
}

}  // namespace

bool ObstacleLayer::Key::operator==(const Key& o) const {
  return shape == o.shape && x == o.x && y == o.y && z == o.z && radius == o.radius && zTop == o.zTop &&
         zBottom == o.zBottom && index == o.index && alphaState == o.alphaState && labelPx == o.labelPx &&
         moving == o.moving && own == o.own && sizeX == o.sizeX && sizeY == o.sizeY && sizeZ == o.sizeZ &&
         yaw == o.yaw && footprint == o.footprint;
}

ObstacleLayer::ObstacleLayer() {
  root_ = new osg::Group;
  root_->setNodeMask(kMaskDraw);  // picked by ray tests (pick()), not by the scene graph
  singles_ = new osg::Group;
  chunks_ = new osg::Group;
  root_->addChild(chunks_);
  root_->addChild(singles_);
  // The meshes are unit-sized and scaled (cylinders non-uniformly) by their transforms.
  root_->getOrCreateStateSet()->setMode(GL_NORMALIZE, osg::StateAttribute::ON);
}

osg::Geode* ObstacleLayer::mesh(mpc::ObstacleShape shape, int level, int colourIndex, int alphaState) const {
  const auto key = std::make_tuple(static_cast<int>(shape), level, colourIndex, alphaState);
  osg::ref_ptr<osg::Geode>& slot = meshes_[key];
  if (!slot) {
    osg::Vec4 colour = colours::obstacle(colourIndex);
    colour.a() = alphaState == 0 ? 0.15f : alphaState == 2 ? 0.6f : 0.45f;
    slot = shapeGeode(unitShape(shape, 1.0f).get(), colour, kDetail[level]);
    translucent(slot->getOrCreateStateSet());
  }
  return slot.get();
}

osg::Geode* ObstacleLayer::cage(mpc::ObstacleShape shape) const {
  osg::ref_ptr<osg::Geode>& slot = cages_[static_cast<int>(shape)];
  if (!slot) {
    slot = shapeGeode(unitShape(shape, 1.01f).get(), colours::selection(), 0.25f);
    osg::StateSet* ws = slot->getOrCreateStateSet();
    ws->setAttributeAndModes(new osg::PolygonMode(osg::PolygonMode::FRONT_AND_BACK, osg::PolygonMode::LINE));
    unlit(ws);
    slot->setNodeMask(kMaskDraw);  // picking hits the body, not the cage
  }
  return slot.get();
}

osg::ref_ptr<osg::MatrixTransform> ObstacleLayer::build(const Key& k, bool body) const {
  const bool sphere = k.shape == mpc::ObstacleShape::Sphere;
  const double r = k.radius;
  // Paper z of the drawn centre and display height: a cylinder spans the content's altitudes.
  const double zMid = sphere ? k.z : 0.5 * (k.zTop + k.zBottom);
  const double height = sphere ? 2.0 * r : k.zBottom - k.zTop;
  osg::ref_ptr<osg::MatrixTransform> node = new osg::MatrixTransform;
  node->setMatrix(osg::Matrix::translate(toDisplay(mpc::Vec3(k.x, k.y, zMid))));
  node->setUserValue("obstacle", k.index);

  const int colourIndex = ((k.index % 6) + 6) % 6;
  if (k.shape == mpc::ObstacleShape::Box || k.shape == mpc::ObstacleShape::Prism) {
    osg::Vec4 colour = colours::obstacle(colourIndex);
    colour.a() = k.alphaState == 0 ? 0.15f : k.alphaState == 2 ? 0.6f : 0.45f;
    if (body) node->addChild(shapedGeode(k, colour, false));
    if (k.alphaState == 2) node->addChild(shapedGeode(k, colours::selection(), true));
  } else {
    auto* scale = new osg::MatrixTransform;
    scale->setMatrix(osg::Matrix::scale(r, r, sphere ? r : height));
    auto* lod = new osg::LOD;
    lod->setRangeMode(osg::LOD::PIXEL_SIZE_ON_SCREEN);
    for (int level = 0; level < kLevels && body; ++level)
      lod->addChild(mesh(k.shape, level, colourIndex, k.alphaState), kFromPx[level],
                    level + 1 < kLevels ? kFromPx[level + 1] : FLT_MAX);
    if (body) scale->addChild(lod);
    if (k.alphaState == 2) scale->addChild(cage(k.shape));
    node->addChild(scale);
  }

  char text[96];
  const bool round = k.shape == mpc::ObstacleShape::Sphere || k.shape == mpc::ObstacleShape::Cylinder;
  if (round)
    std::snprintf(text, sizeof text, "#%d %s r=%.2f m%s", k.index + 1, mpc::toString(k.shape), r,
                  k.alphaState == 0 ? " (not detected yet)" : "");
  else
    std::snprintf(text, sizeof text, "#%d %s%s", k.index + 1, mpc::toString(k.shape),
                  k.alphaState == 0 ? " (not detected yet)" : "");
  const osg::Vec4 lc = k.alphaState == 2 ? colours::selection() : colours::obstacle(k.index);
  auto* labelGeode = new osg::Geode;
  labelGeode->setCullCallback(new LazyLabel(text, osg::Vec3d(0, 0, 0.5 * height + 0.08), lc, k.labelPx));
  auto* labelLod = new osg::LOD;
  labelLod->setRangeMode(osg::LOD::PIXEL_SIZE_ON_SCREEN);
  labelLod->setCenterMode(osg::LOD::USER_DEFINED_CENTER);  // measured on the obstacle, not the text
  labelLod->setCenter(osg::Vec3());
  labelLod->setRadius(round ? r : static_cast<float>(std::max(0.5 * height, shapedReach(k))));
  labelLod->addChild(labelGeode, k.alphaState == 2 ? 0.0f : kLabelFromPx, FLT_MAX);
  node->addChild(labelLod);
  return node;
}

void ObstacleLayer::set(const std::vector<mpc::Obstacle>& obstacles, int selected, const std::vector<bool>& detected,
                        double zTop, double zBottom, float labelPx) {
  std::vector<Key> keys;
  keys.reserve(obstacles.size());
  for (size_t i = 0; i < obstacles.size(); ++i) {
    const mpc::Obstacle& o = obstacles[i];
    const bool sphere = o.shape == mpc::ObstacleShape::Sphere;
    const bool known = i >= detected.size() || detected[i];
    // A sphere does not depend on the drawn altitudes: moving the grid rebuilds cylinders only.
    keys.push_back(Key{o.shape, o.center.x(), o.center.y(), sphere ? o.center.z() : 0.0, o.radius, sphere ? 0 : zTop,
                       sphere ? 0 : zBottom, static_cast<int>(i), !known ? 0 : static_cast<int>(i) == selected ? 2 : 1,
                       labelPx, o.moves(), o.moves(), 0, 0, 0, 0, {}});
    shapeKey(o, &keys.back());
  }
  const bool batch = keys.size() > kBatchAbove;
  if (batch) {
    // The few obstacles far larger than the typical one (a geofence among trees, a sphere
    // dragged out at the largest radius) are drawn one by one: in a chunk they would set its
    // level of detail for all its small neighbours, and they get their own labels.
    std::vector<double> radii;
    for (const Key& k : keys) radii.push_back(k.radius);
    std::nth_element(radii.begin(), radii.begin() + static_cast<std::ptrdiff_t>(radii.size() / 2), radii.end());
    const double typical = radii[radii.size() / 2];
    std::vector<size_t> large;
    for (size_t i = 0; i < keys.size(); ++i)
      if (keys[i].radius > kOwnAboveTypical * typical) large.push_back(i);
    std::sort(large.begin(), large.end(), [&](size_t a, size_t b) { return keys[a].radius > keys[b].radius; });
    if (large.size() > kOwnLargest) large.resize(kOwnLargest);
    for (size_t i : large) keys[i].own = true;
  }
  if (batch != batched_) {  // switching modes: start afresh
    singles_->removeChildren(0, singles_->getNumChildren());
    chunks_->removeChildren(0, chunks_->getNumChildren());
    nodes_.clear();
    keys_.clear();
    chunkMembers_.clear();
    chunkOf_.clear();
    batched_ = batch;
  }
  if (batch)
    setBatched(keys, selected);
  else
    setSingles(keys);
  moving_.clear();
  for (size_t i = 0; i < obstacles.size(); ++i) {
    if (!keys[i].own) continue;
    osg::ref_ptr<osg::MatrixTransform> node;
    if (batch) {
      // Batched mode: the chunks leave moving and large obstacles out; each is drawn here.
      node = build(keys[i], true);
      singles_->addChild(node.get());
    } else {
      node = nodes_[i];
    }
    if (obstacles[i].moves()) moving_.push_back({obstacles[i], i, node});
  }
  shift_.assign(obstacles.size(), mpc::Vec3::Zero());
  shaped_.assign(obstacles.size(), mpc::Obstacle{});
  for (size_t i = 0; i < obstacles.size(); ++i)
    if (!keys[i].footprint.empty() || obstacles[i].shape == mpc::ObstacleShape::Box) shaped_[i] = obstacles[i];
  placeMoving();
}

void ObstacleLayer::setTime(double t) {
  if (t == time_) return;
  time_ = t;
  placeMoving();
}

void ObstacleLayer::placeMoving() {
  for (Moving& m : moving_) {
    const Key& k = keys_[m.index];
    const mpc::Vec3 at = m.obstacle.at(time_).center;
    // A cylinder is infinite: only its axis moves; it keeps the drawn span's altitudes.
    mpc::Vec3 drawn = at;
    if (k.shape == mpc::ObstacleShape::Cylinder) drawn.z() = 0.5 * (k.zTop + k.zBottom);
    if (k.shape == mpc::ObstacleShape::Prism)
      drawn += mpc::Vec3(k.x - m.obstacle.center.x(), k.y - m.obstacle.center.y(),
                         0.5 * (k.zTop + k.zBottom) - m.obstacle.center.z());
    m.node->setMatrix(osg::Matrix::translate(toDisplay(drawn)));
    shift_[m.index] = at - m.obstacle.center;
  }
}

void ObstacleLayer::setSingles(const std::vector<Key>& keys) {
  const size_t n = keys.size();
  if (nodes_.size() > n) {
    singles_->removeChildren(static_cast<unsigned>(n), static_cast<unsigned>(nodes_.size() - n));
    nodes_.resize(n);
    keys_.resize(n);
  }
  for (size_t i = 0; i < n; ++i) {
    if (i < keys_.size()) {
      if (keys_[i] == keys[i]) continue;
      keys_[i] = keys[i];
      nodes_[i] = build(keys[i], true);
      singles_->setChild(static_cast<unsigned>(i), nodes_[i].get());
    } else {
      keys_.push_back(keys[i]);
      nodes_.push_back(build(keys[i], true));
      singles_->addChild(nodes_.back().get());
    }
  }
}

void ObstacleLayer::setBatched(const std::vector<Key>& keys, int selected) {
  if (keys.size() != keys_.size()) {
    // New chunks: obstacles in Morton (Z-curve) order of their centres, so that each chunk is
    // a compact patch of the map and its size on screen says how closely it is looked at.
    double x0 = keys[0].x, x1 = x0, y0 = keys[0].y, y1 = y0;
    for (const Key& k : keys) {
      x0 = std::min(x0, k.x), x1 = std::max(x1, k.x), y0 = std::min(y0, k.y), y1 = std::max(y1, k.y);
    }
    auto spread = [](std::uint32_t v) {  // 16 bits to the even bits of 32
      v &= 0xFFFF;
      v = (v | (v << 8)) & 0x00FF00FF;
      v = (v | (v << 4)) & 0x0F0F0F0F;
      v = (v | (v << 2)) & 0x33333333;
      return (v | (v << 1)) & 0x55555555;
    };
    std::vector<std::pair<std::uint32_t, int>> order;
    for (const Key& k : keys) {
      const auto qx = static_cast<std::uint32_t>(65535.0 * (k.x - x0) / std::max(1e-9, x1 - x0));
      const auto qy = static_cast<std::uint32_t>(65535.0 * (k.y - y0) / std::max(1e-9, y1 - y0));
      order.emplace_back(spread(qx) | (spread(qy) << 1), k.index);
    }
    std::sort(order.begin(), order.end());
    chunkMembers_.assign((keys.size() + kChunk - 1) / kChunk, {});
    chunkOf_.assign(keys.size(), 0);
    for (size_t i = 0; i < order.size(); ++i) {
      chunkMembers_[i / kChunk].push_back(order[i].second);
      chunkOf_[static_cast<size_t>(order[i].second)] = static_cast<int>(i / kChunk);
    }
    keys_ = keys;
    chunks_->removeChildren(0, chunks_->getNumChildren());
    for (const std::vector<int>& members : chunkMembers_) chunks_->addChild(buildChunk(members));
  } else {
    // An edit moves an obstacle within its chunk: only the chunks holding a change are rebuilt.
    std::vector<bool> dirty(chunkMembers_.size(), false);
    for (size_t i = 0; i < keys.size(); ++i)
      if (!(keys[i] == keys_[i])) dirty[static_cast<size_t>(chunkOf_[i])] = true;
    keys_ = keys;
    for (size_t c = 0; c < dirty.size(); ++c)
      if (dirty[c]) chunks_->setChild(static_cast<unsigned>(c), buildChunk(chunkMembers_[c]).get());
  }
  // The selected obstacle's cage and label, over its chunk's body (a moving or large one has
  // its own node with its cage, added by set()).
  singles_->removeChildren(0, singles_->getNumChildren());
  if (selected >= 0 && selected < static_cast<int>(keys_.size()) && !keys_[static_cast<size_t>(selected)].own)
    singles_->addChild(build(keys_[static_cast<size_t>(selected)], false));
}

osg::ref_ptr<osg::Node> ObstacleLayer::buildChunk(const std::vector<int>& members) const {
  std::vector<Key> chunk;
  chunk.reserve(members.size());
  for (int i : members) chunk.push_back(keys_[static_cast<size_t>(i)]);
  return chunkNode(chunk);
}

osg::Node* ObstacleLayer::node(int i) const {
  return i >= 0 && i < static_cast<int>(nodes_.size()) ? nodes_[static_cast<size_t>(i)].get() : nullptr;
}

int ObstacleLayer::pick(const mpc::Vec3& from, const mpc::Vec3& to) const {
  const mpc::Vec3 d = to - from;
  int best = -1;
  double bestT = std::numeric_limits<double>::infinity();
  for (const Key& k : keys_) {
    if (!k.footprint.empty() || k.shape == mpc::ObstacleShape::Box) {
      const double t = shapedHit(shaped_[static_cast<size_t>(k.index)].at(time_), from, to);
      if (t < bestT) {
        bestT = t;
        best = k.index;
      }
      continue;
    }
    // The ray's parameter interval inside the shape: a quadratic in t (3D for a sphere, in x-y
    // for a cylinder), cut by the drawn altitudes for a cylinder.
    const bool sphere = k.shape == mpc::ObstacleShape::Sphere;
    const mpc::Vec3 f = from - mpc::Vec3(k.x, k.y, k.z) - shift_[static_cast<size_t>(k.index)];
    const double a = sphere ? d.squaredNorm() : d.head<2>().squaredNorm();
    const double b = 2.0 * (sphere ? f.dot(d) : f.head<2>().dot(d.head<2>()));
    const double c = (sphere ? f.squaredNorm() : f.head<2>().squaredNorm()) - k.radius * k.radius;
    double lo = -std::numeric_limits<double>::infinity(), hi = -lo;
    if (a > 1e-18) {
      const double disc = b * b - 4.0 * a * c;
      if (disc < 0.0) continue;
      lo = (-b - std::sqrt(disc)) / (2.0 * a);
      hi = (-b + std::sqrt(disc)) / (2.0 * a);
    } else if (c > 0.0) {
      continue;  // parallel to a cylinder's axis, outside it
    }
    if (!sphere) {
      if (std::abs(d.z()) > 1e-18) {
        const double t0 = (k.zTop - from.z()) / d.z(), t1 = (k.zBottom - from.z()) / d.z();
        lo = std::max(lo, std::min(t0, t1));
        hi = std::min(hi, std::max(t0, t1));
      } else if (from.z() < k.zTop || from.z() > k.zBottom) {
        continue;
      }
    }
    if (lo > hi) continue;
    const double t = lo >= 0.0 ? lo : hi;  // from inside: where the ray leaves
    if (t >= 0.0 && t <= 1.0 && t < bestT) {
      bestT = t;
      best = k.index;
    }
  }
  return best;
}

}  // namespace mpcui
