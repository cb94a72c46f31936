#include "obstacle_chunk.hpp"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <map>
#include <utility>

#include <osg/CullStack>
#include <osg/Geometry>
#include <osg/LOD>
#include <osg/LineWidth>
#include <osg/Point>

#include "ui/display_frame.hpp"
#include "ui/view/scene_content.hpp"
#include "ui/view/scene_style.hpp"

namespace mpcui {

namespace {

// A chunk's levels: marks (a point per sphere, a line per cylinder, as wide as the obstacle)
// while its largest obstacle is under kChunkFromPx[1] pixels across, then meshes of
// kChunkSegments segments around. 10,000 obstacles seen whole are 15,000 vertices as marks,
// against 150,000 for 4-segment meshes: llvmpipe's vertex and triangle set-up was most of the
// frame (29.7 fps orbiting; see docs/measurements.md).
constexpr int kChunkLevels = 4;
constexpr int kChunkSegments[kChunkLevels] = {0, 6, 12, 24};
constexpr float kChunkFromPx[kChunkLevels] = {0.0f, 6.0f, 30.0f, 150.0f};
// A mark is never thinner than this, so that the smallest obstacle of a fitted view stays in
// sight (a point or line under a pixel wide may not be drawn at all; a point of one pixel is
// lost among the grid's lines).
constexpr float kPointMinPx = 2.0f;
constexpr float kLineMinPx = 1.0f;
// A chunk whose bounding sphere is under this many pixels across is drawn as one point.
constexpr float kDotBelowPx = 3.0f;

osg::Vec4 drawnColour(const ObstacleLayer::Key& k) {
  osg::Vec4 colour = colours::obstacle(k.index);
  colour.a() = k.alphaState == 0 ? 0.15f : k.alphaState == 2 ? 0.6f : 0.45f;
  return colour;
}

osg::Vec4ub bytes(const osg::Vec4& c) {
  auto b = [](float v) { return static_cast<unsigned char>(std::clamp(v, 0.0f, 1.0f) * 255.0f); };
  return {b(c.r()), b(c.g()), b(c.b()), b(c.a())};
}

// Marks of one size class: the chunk's obstacles of one shape whose radii are within a factor
// of sqrt(2), drawn as wide as the largest of them (the width is set per frame by ChunkLod).
struct MarkClass {
  float radius = 0.0f;  // the largest
  osg::ref_ptr<osg::Point> point;
  osg::ref_ptr<osg::LineWidth> line;
};

// Unlit, a mark would look brighter than the shaded mesh it replaces, and a mesh shows its two
// translucent faces: darkened and made as opaque as the two faces together.
osg::Vec4 markColour(const ObstacleLayer::Key& k) {
  const osg::Vec4 c = drawnColour(k);
  return {c.r() * 0.8f, c.g() * 0.8f, c.b() * 0.8f, 1.0f - (1.0f - c.a()) * (1.0f - c.a())};
}

const osg::StateSet* marksState() {
  static const osg::ref_ptr<osg::StateSet> state = [] {
    osg::ref_ptr<osg::StateSet> ss = new osg::StateSet;
    translucent(ss.get());
    unlit(ss.get());
    // Not smoothed: llvmpipe's round points and anti-aliased lines cost a third of the frame
    // rate in the 10,000-obstacle scene, and at a few pixels a square reads as a dot.
    return ss;
  }();
  return state.get();
}

// Unlit points or lines through `v`, coloured per vertex.
osg::ref_ptr<osg::Geometry> markGeometry(osg::Vec3Array* v, osg::Vec4ubArray* colours, GLenum mode) {
  colours->setNormalize(true);
  osg::ref_ptr<osg::Geometry> g = new osg::Geometry;
  g->setUseDisplayList(false);
  g->setUseVertexBufferObjects(true);
  g->setVertexArray(v);
  g->setColorArray(colours, osg::Array::BIND_PER_VERTEX);
  g->addPrimitiveSet(new osg::DrawArrays(mode, 0, static_cast<GLsizei>(v->size())));
  return g;
}

osg::ref_ptr<osg::Geode> marksGeode(const std::vector<ObstacleLayer::Key>& keys, std::vector<MarkClass>* classes) {
  std::map<std::pair<bool, int>, std::vector<const ObstacleLayer::Key*>> byClass;
  for (const ObstacleLayer::Key& k : keys) {
    if (k.own) continue;
    const bool sphere = k.shape == mpc::ObstacleShape::Sphere;
    byClass[{sphere, static_cast<int>(std::ceil(2.0 * std::log2(k.radius)))}].push_back(&k);
  }
  osg::ref_ptr<osg::Geode> geode = new osg::Geode;
  geode->setStateSet(const_cast<osg::StateSet*>(marksState()));
  for (const auto& [cls, members] : byClass) {
    const bool sphere = cls.first;
    auto* v = new osg::Vec3Array;
    auto* col = new osg::Vec4ubArray;
    MarkClass mc;
    for (const ObstacleLayer::Key* k : members) {
      const osg::Vec4 c = markColour(*k);
      mc.radius = std::max(mc.radius, static_cast<float>(k->radius));
      if (sphere) {
        v->push_back(osg::Vec3(toDisplay(mpc::Vec3(k->x, k->y, k->z))));
        col->push_back(bytes(c));
      } else {
        for (double z : {-k->zBottom, -k->zTop}) {
          v->push_back(osg::Vec3(osg::Vec3d(k->x, -k->y, z)));
          col->push_back(bytes(c));
        }
      }
    }
    osg::ref_ptr<osg::Geometry> g = markGeometry(v, col, sphere ? GL_POINTS : GL_LINES);
    osg::StateSet* ss = g->getOrCreateStateSet();
    if (sphere) {
      mc.point = new osg::Point(kPointMinPx);
      ss->setAttribute(mc.point.get());
    } else {
      mc.line = new osg::LineWidth(kLineMinPx);
      ss->setAttribute(mc.line.get());
    }
    geode->addDrawable(g);
    classes->push_back(mc);
  }
  return geode;
}

// A chunk whose obstacles all fall on the same few pixels (in a view fitted to a 100 km sphere,
// 10,000 obstacles lie within two pixels, and their 5,000 cylinders, spanning the drawn
// altitudes, on one vertical line): one point for its spheres and one line for its cylinders,
// each in the colour of the first, instead of thousands of marks blended onto those pixels.
osg::ref_ptr<osg::Geode> dotGeode(const std::vector<ObstacleLayer::Key>& keys, const osg::BoundingSphere& spheres,
                                  const osg::BoundingSphere& axes) {
  osg::ref_ptr<osg::Geode> geode = new osg::Geode;
  geode->setStateSet(const_cast<osg::StateSet*>(marksState()));
  for (const bool sphere : {true, false}) {
    const auto first = std::find_if(keys.begin(), keys.end(), [&](const ObstacleLayer::Key& k) {
      return !k.own && (k.shape == mpc::ObstacleShape::Sphere) == sphere;
    });
    if (first == keys.end()) continue;
    auto* v = new osg::Vec3Array;
    if (sphere) {
      v->push_back(spheres.center());
    } else {
      for (double z : {-first->zBottom, -first->zTop}) v->push_back(osg::Vec3(axes.center().x(), axes.center().y(), z));
    }
    auto* col = new osg::Vec4ubArray(static_cast<unsigned>(v->size()));
    for (osg::Vec4ub& c : *col) c = bytes(markColour(*first));
    osg::ref_ptr<osg::Geometry> g = markGeometry(v, col, sphere ? GL_POINTS : GL_LINES);
    if (sphere)
      g->getOrCreateStateSet()->setAttribute(new osg::Point(kPointMinPx));
    else
      g->getOrCreateStateSet()->setAttribute(new osg::LineWidth(kLineMinPx));
    geode->addDrawable(g);
  }
  return geode;
}

// One mesh for many obstacles, in the display frame, coloured per vertex.
osg::ref_ptr<osg::Geode> mergedGeode(const std::vector<ObstacleLayer::Key>& keys, int segments) {
  auto* v = new osg::Vec3Array;
  auto* nrm = new osg::Vec3Array;
  auto* col = new osg::Vec4ubArray;
  col->setNormalize(true);
  auto* idx = new osg::DrawElementsUInt(GL_TRIANGLES);
  auto quad = [idx](unsigned a, unsigned b, unsigned c, unsigned d) {
    for (unsigned i : {a, b, c, a, c, d}) idx->push_back(i);
  };
  for (const ObstacleLayer::Key& k : keys) {
    if (k.own) continue;  // drawn by its own node
    const osg::Vec4ub c = bytes(drawnColour(k));
    const unsigned base = static_cast<unsigned>(v->size());
    const auto seg = static_cast<unsigned>(segments);
    if (k.shape == mpc::ObstacleShape::Sphere) {
      const osg::Vec3d centre = toDisplay(mpc::Vec3(k.x, k.y, k.z));
      const unsigned rings = seg / 2;
      for (unsigned i = 0; i <= rings; ++i) {
        const double phi = M_PI * i / rings;
        for (unsigned j = 0; j <= seg; ++j) {
          const double th = 2.0 * M_PI * j / seg;
          const osg::Vec3d n(std::sin(phi) * std::cos(th), std::sin(phi) * std::sin(th), std::cos(phi));
          v->push_back(osg::Vec3(centre + n * k.radius));
          nrm->push_back(osg::Vec3(n));
          col->push_back(c);
        }
      }
      for (unsigned i = 0; i < rings; ++i)
        for (unsigned j = 0; j < seg; ++j) {
          const unsigned a = base + i * (seg + 1) + j;
          quad(a, a + seg + 1, a + seg + 2, a + 1);
        }
    } else {
      const double top = -k.zTop, bottom = -k.zBottom;  // display z
      for (unsigned j = 0; j <= seg; ++j) {
        const double th = 2.0 * M_PI * j / seg;
        const osg::Vec3d n(std::cos(th), std::sin(th), 0.0);
        for (double z : {bottom, top}) {
          v->push_back(osg::Vec3(osg::Vec3d(k.x + k.radius * n.x(), -k.y + k.radius * n.y(), z)));
          nrm->push_back(osg::Vec3(n));
          col->push_back(c);
        }
      }
      for (unsigned j = 0; j < seg; ++j) quad(base + 2 * j, base + 2 * j + 2, base + 2 * j + 3, base + 2 * j + 1);
      for (double z : {bottom, top}) {  // caps (a fan around the axis), not on the coarsest
        if (seg <= 4) break;
        const unsigned centre = static_cast<unsigned>(v->size());
        const osg::Vec3 up(0.0f, 0.0f, z == top ? 1.0f : -1.0f);
        v->push_back(osg::Vec3(osg::Vec3d(k.x, -k.y, z)));
        for (unsigned j = 0; j < seg; ++j) {
          const double th = 2.0 * M_PI * j / seg;
          v->push_back(osg::Vec3(osg::Vec3d(k.x + k.radius * std::cos(th), -k.y + k.radius * std::sin(th), z)));
        }
        for (unsigned j = 0; j <= seg; ++j) {
          nrm->push_back(up);
          col->push_back(c);
        }
        for (unsigned j = 0; j < seg; ++j) {
          for (unsigned i : {centre, centre + 1 + j, centre + 1 + (j + 1) % seg}) idx->push_back(i);
        }
      }
    }
  }
  osg::ref_ptr<osg::Geometry> g = new osg::Geometry;
  g->setUseDisplayList(false);
  g->setUseVertexBufferObjects(true);
  g->setVertexArray(v);
  g->setNormalArray(nrm, osg::Array::BIND_PER_VERTEX);
  g->setColorArray(col, osg::Array::BIND_PER_VERTEX);
  g->addPrimitiveSet(idx);
  static const osg::ref_ptr<osg::StateSet> state = [] {
    osg::ref_ptr<osg::StateSet> ss = new osg::StateSet;
    translucent(ss.get());
    return ss;
  }();
  osg::ref_ptr<osg::Geode> geode = new osg::Geode;
  geode->setStateSet(state.get());
  geode->addDrawable(g);
  return geode;
}

// Fills its geode with the chunk's finer mesh the first time the chunk is drawn that close.
class LazyMerged : public osg::NodeCallback {
 public:
  LazyMerged(std::vector<ObstacleLayer::Key> keys, int segments) : keys_(std::move(keys)), segments_(segments) {}
  void operator()(osg::Node* node, osg::NodeVisitor* nv) override {
    osg::Geode* geode = node->asGeode();
    if (geode && geode->getNumDrawables() == 0) {
      osg::ref_ptr<osg::Geode> built = mergedGeode(keys_, segments_);
      geode->setStateSet(built->getStateSet());
      geode->addDrawable(built->getDrawable(0));
    }
    traverse(node, nv);
  }

 private:
  std::vector<ObstacleLayer::Key> keys_;
  int segments_;
};

// A chunk's level of detail, chosen by how big its largest obstacle is on screen at the nearest
// any of its obstacles can be (the chunk's bounding sphere's near side), not by the chunk's own
// size: a chunk of sparse obstacles is wide on screen while each of them is a dot, and a chunk
// of dense ones small while each is large. Sets its marks' widths for the frame on the way.
class ChunkLod : public osg::LOD {
 public:
  // `footprint`: where the obstacles are seen from above (the spheres' bound and the
  // cylinders' circles at mid-height); under kDotBelowPx on screen, the chunk is its dot.
  ChunkLod(float largestRadius, std::vector<MarkClass> marks, const osg::BoundingSphere& footprint)
      : largestRadius_(largestRadius), marks_(std::move(marks)), footprint_(footprint) {}
  void traverse(osg::NodeVisitor& nv) override {
    osg::CullStack* cull = nv.asCullStack();
    if (!cull || nv.getTraversalMode() != osg::NodeVisitor::TRAVERSE_ACTIVE_CHILDREN || _children.empty()) {
      osg::LOD::traverse(nv);
      return;
    }
    // pixelSize(p, r) = r / (p . v) is the on-screen diameter of a sphere of radius r at p
    // (osg::CullingSet); p . v is linear in p, so its least over the bounding sphere is this.
    const osg::Vec4& v = cull->getCurrentCullingSet().getPixelSizeVector();
    const osg::BoundingSphere& b = getBound();
    if (!b.valid()) return;  // every obstacle of the chunk has a node of its own
    const float atCentre = b.center() * v;
    const float nearest = atCentre - b.radius() * osg::Vec3(v.x(), v.y(), v.z()).length();
    if (nearest > 0.0f && footprint_.radius() / nearest < kDotBelowPx) {
      _children[kChunkLevels]->accept(nv);
      return;
    }
    const float largestPx = nearest > 0.0f ? largestRadius_ / nearest : FLT_MAX;
    unsigned level = 0;
    while (level + 1 < kChunkLevels && largestPx >= getMinRange(level + 1)) ++level;
    if (level == 0) {
      for (MarkClass& m : marks_) {
        const float px = atCentre > 0.0f ? m.radius / atCentre : kChunkFromPx[1];
        if (m.point) m.point->setSize(std::max(kPointMinPx, px));
        if (m.line) m.line->setWidth(std::max(kLineMinPx, px));
      }
    }
    _children[level]->accept(nv);
  }

 private:
  float largestRadius_;
  std::vector<MarkClass> marks_;
  osg::BoundingSphere footprint_;
};

}  // namespace

osg::ref_ptr<osg::Node> chunkNode(const std::vector<ObstacleLayer::Key>& chunk) {
  osg::BoundingSphere bound, spheres, axes;
  float largest = 0.0f;
  for (const ObstacleLayer::Key& k : chunk) {
    if (k.own) continue;
    const auto r = static_cast<float>(k.radius);
    largest = std::max(largest, r);
    if (k.shape == mpc::ObstacleShape::Sphere) {
      spheres.expandBy(osg::BoundingSphere(osg::Vec3(toDisplay(mpc::Vec3(k.x, k.y, k.z))), r));
    } else {
      for (double z : {-k.zBottom, -k.zTop}) bound.expandBy(osg::BoundingSphere(osg::Vec3(osg::Vec3d(k.x, -k.y, z)), r));
      axes.expandBy(osg::BoundingSphere(osg::Vec3(osg::Vec3d(k.x, -k.y, -0.5 * (k.zTop + k.zBottom))), r));
    }
  }
  bound.expandBy(spheres);
  osg::BoundingSphere footprint = spheres;
  footprint.expandBy(axes);
  std::vector<MarkClass> marks;
  osg::ref_ptr<osg::Geode> coarsest = marksGeode(chunk, &marks);
  osg::ref_ptr<ChunkLod> lod = new ChunkLod(largest, std::move(marks), footprint);
  // The finer levels are empty until first drawn: the chunk's bound is its obstacles', not
  // its marks' (centres and axes), or the view's edge would cull obstacles reaching into it.
  lod->setInitialBound(bound);
  lod->addChild(coarsest, kChunkFromPx[0], kChunkFromPx[1]);
  for (int level = 1; level < kChunkLevels; ++level) {
    auto* finer = new osg::Geode;  // filled the first time it is drawn
    finer->setCullCallback(new LazyMerged(chunk, kChunkSegments[level]));
    lod->addChild(finer, kChunkFromPx[level], level + 1 < kChunkLevels ? kChunkFromPx[level + 1] : FLT_MAX);
  }
  lod->addChild(dotGeode(chunk, spheres, axes), 0.0f, 0.0f);  // ChunkLod draws it, osg::LOD never
  return lod;
}

}  // namespace mpcui
