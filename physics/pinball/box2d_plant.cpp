// physics/pinball/box2d_plant.cpp: the Box2D world of a maze and the action
// step on it (see box2d_plant.h); and a clock-free b2Timer (at the end).
#include "physics/pinball/box2d_plant.h"

#include <box2d/box2d.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "physics/pinball/pinball_constants.h"

namespace pinball {

std::string box2d_version() {
  return "Box2D " + std::to_string(b2_version.major) + "." + std::to_string(b2_version.minor) + "." +
         std::to_string(b2_version.revision);
}


namespace {

// --- Box2D's broad-phase tree, saved and restored ---------------------------
//
// reset() must give every episode the broad-phase of a freshly built world
// (see reset()). Box2D 2.4 has no API to copy a tree, so the plant reads and
// writes the tree's private fields: b2DynamicTree's node array and counters
// and b2BroadPhase's proxy and move counts. The access uses the standard
// rule that access is not checked in the template arguments of an explicit
// instantiation ([temp.spec.general]); a Box2D whose fields are renamed
// fails to compile here, and the tests (fresh world against reused plant,
// bit for bit) catch a changed meaning.
template <class Tag, typename Tag::type Member>
struct Expose {
  friend typename Tag::type field(Tag) { return Member; }
};
#define SBB_BOX2D_FIELD(TAG, CLASS, TYPE, NAME)     \
  struct TAG {                                     \
    using type = TYPE CLASS::*;                    \
    friend type field(TAG);                        \
  };                                               \
  template struct Expose<TAG, &CLASS::NAME>
SBB_BOX2D_FIELD(TreeOf, b2BroadPhase, b2DynamicTree, m_tree);
SBB_BOX2D_FIELD(ProxyCountOf, b2BroadPhase, int32, m_proxyCount);
SBB_BOX2D_FIELD(MoveCountOf, b2BroadPhase, int32, m_moveCount);
SBB_BOX2D_FIELD(RootOf, b2DynamicTree, int32, m_root);
SBB_BOX2D_FIELD(NodesOf, b2DynamicTree, b2TreeNode*, m_nodes);
SBB_BOX2D_FIELD(NodeCountOf, b2DynamicTree, int32, m_nodeCount);
SBB_BOX2D_FIELD(NodeCapacityOf, b2DynamicTree, int32, m_nodeCapacity);
SBB_BOX2D_FIELD(FreeListOf, b2DynamicTree, int32, m_freeList);
SBB_BOX2D_FIELD(InsertionCountOf, b2DynamicTree, int32, m_insertionCount);
#undef SBB_BOX2D_FIELD

// The broad-phase of a world: its tree (every node, free ones included, so
// that proxy ids and the free list come back too) and its counters.
struct BroadPhaseSnapshot {
  std::vector<b2TreeNode> nodes;
  int32 root = b2_nullNode, node_count = 0, free_list = b2_nullNode, insertion_count = 0;
  int32 proxy_count = 0;

  static b2BroadPhase& of(b2World& world) {
    // GetContactManager() is const only to keep users from editing it; the
    // world itself is not const.
    return const_cast<b2ContactManager&>(world.GetContactManager()).m_broadPhase;
  }

  // Saves `world`'s broad-phase; its move buffer must be empty (just after a
  // step).
  void take(b2World& world) {
    b2BroadPhase& bp = of(world);
    b2DynamicTree& tree = bp.*field(TreeOf{});
    const b2TreeNode* n = tree.*field(NodesOf{});
    nodes.assign(n, n + tree.*field(NodeCapacityOf{}));
    root = tree.*field(RootOf{});
    node_count = tree.*field(NodeCountOf{});
    free_list = tree.*field(FreeListOf{});
    insertion_count = tree.*field(InsertionCountOf{});
    proxy_count = bp.*field(ProxyCountOf{});
  }

  // Puts the saved broad-phase back, with an empty move buffer. False (and
  // nothing changed) if the tree's node array has been reallocated since.
  bool restore(b2World& world) const {
    b2BroadPhase& bp = of(world);
    b2DynamicTree& tree = bp.*field(TreeOf{});
    if (nodes.empty() || tree.*field(NodeCapacityOf{}) != static_cast<int32>(nodes.size()))
      return false;
    std::copy(nodes.begin(), nodes.end(), tree.*field(NodesOf{}));
    tree.*field(RootOf{}) = root;
    tree.*field(NodeCountOf{}) = node_count;
    tree.*field(FreeListOf{}) = free_list;
    tree.*field(InsertionCountOf{}) = insertion_count;
    bp.*field(ProxyCountOf{}) = proxy_count;
    bp.*field(MoveCountOf{}) = 0;
    return true;
  }
};

}  // namespace

struct Box2dPlant::Impl {
  const worlds::Maze* maze = nullptr;
  double scale = 1.0;           // metres per maze unit
  double velocity_scale = 1.0;  // (m/s) per velocity unit
  int world_steps = 1;
  float dt = 0.0f;              // seconds per world step
  b2World world{b2Vec2(0.0f, 0.0f)};
  b2Body* walls = nullptr;  // the obstacles, one chain loop fixture each
  b2Body* ball = nullptr;
  // The obstacles' broad-phase as a freshly built world has it, taken by
  // rebuild_broad_phase() and restored by reset().
  BroadPhaseSnapshot built;

  // With the ball out of the world: re-inserts the obstacles' proxies in
  // file order into the then empty tree, lets a zero-length step flush them
  // from the move buffer, and saves the result in `built`. The fixtures and
  // the world are not rebuilt. About 25 us on the thesis maze.
  void rebuild_broad_phase() {
    walls->SetEnabled(false);
    walls->SetEnabled(true);
    world.Step(0.0f, kBox2dVelocityIterations, kBox2dPositionIterations);
    built.take(world);
  }

  b2Vec2 to_box2d(double x, double y) const {
    return b2Vec2(static_cast<float>((x - 0.5) * scale), static_cast<float>((y - 0.5) * scale));
  }
  double to_maze_x(float x) const { return static_cast<double>(x) / scale + 0.5; }
  double to_maze_y(float y) const { return static_cast<double>(y) / scale + 0.5; }

  // One world step. Box2D's continuous collision gives up after
  // b2_maxSubSteps (8) impacts of one contact in a step, which a fast ball
  // squeezed into a wedge narrower than itself can exceed (about once in
  // 200,000 random steps on the thesis maze); the ball then ends the step
  // deep inside an edge. Such a step is redone from the same state as
  // kBox2dRefineSteps shorter steps. The check is the maze's own geometry.
  void world_step() {
    const b2Vec2 p = ball->GetPosition();
    const b2Vec2 v = ball->GetLinearVelocity();
    world.Step(dt, kBox2dVelocityIterations, kBox2dPositionIterations);
    if (overlap(ball->GetPosition()) <= kBox2dMaxOverlap * maze->ball_radius) return;
    ball->SetTransform(p, 0.0f);
    ball->SetLinearVelocity(v);
    for (int i = 0; i < kBox2dRefineSteps; ++i)
      world.Step(dt / kBox2dRefineSteps, kBox2dVelocityIterations, kBox2dPositionIterations);
  }

  // How deep (maze units) the ball centred at `p` (Box2D coordinates)
  // reaches into the nearest obstacle: r - distance to its boundary, or
  // r + distance if the centre is inside; <= 0 when clear.
  double overlap(b2Vec2 p) const {
    const double x = to_maze_x(p.x), y = to_maze_y(p.y), r = maze->ball_radius;
    double worst = -r;
    for (const worlds::Polygon& poly : maze->polygons) {
      if (x - r > poly.hi.x || x + r < poly.lo.x || y - r > poly.hi.y || y + r < poly.lo.y)
        continue;
      double d = worlds::distance_to_boundary(poly, {x, y});
      worst = std::max(worst, worlds::inside_polygon(poly, {x, y}) ? r + d : r - d);
    }
    return worst;
  }

  // The obstacles: one static body, one chain loop fixture per polygon, in
  // file order (`loops`: scaled, counter-clockwise).
  void build_walls(const std::vector<std::vector<b2Vec2>>& loops) {
    b2BodyDef def;
    def.type = b2_staticBody;
    walls = world.CreateBody(&def);
    for (const auto& loop : loops) {
      b2ChainShape chain;
      chain.CreateLoop(loop.data(), static_cast<int32>(loop.size()));
      b2FixtureDef f;
      f.shape = &chain;
      f.friction = 0.0f;
      f.restitution = 1.0f;
      f.restitutionThreshold = 0.0f;
      walls->CreateFixture(&f);
    }
  }
};

Box2dPlant::Box2dPlant(const worlds::Maze& maze, const Box2dOptions& options)
    : impl_(std::make_unique<Impl>()) {
  const int w = options.world_steps;
  if (!valid_world_steps(w))
    throw std::invalid_argument("box2d world_steps must divide " + std::to_string(kSubSteps) +
                                ", got " + std::to_string(w));
  Impl& m = *impl_;
  m.maze = &maze;
  m.scale = kBox2dBallMeters / maze.ball_radius;
  m.velocity_scale = kBox2dBallMeters / kBox2dStepSeconds;
  m.world_steps = w;
  m.dt = static_cast<float>(kBox2dStepSeconds / w);
  scale_ = m.scale;
  m.world.SetAllowSleeping(false);
  m.world.SetContinuousPhysics(true);

  // Chain loops: counter-clockwise (Box2D's chain edges are one-sided and
  // collide on their right, the outside of a counter-clockwise loop), and
  // without vertices closer than Box2D's linear slop (its loop rule).
  const float min_gap = 2.0f * b2_linearSlop;
  std::vector<std::vector<b2Vec2>> loops;
  for (const worlds::Polygon& poly : maze.polygons) {
    std::vector<b2Vec2> loop;
    for (const worlds::Vec2& v : poly.vertices) {
      b2Vec2 p = m.to_box2d(v.x, v.y);
      if (!loop.empty() && b2Distance(loop.back(), p) < min_gap) continue;
      loop.push_back(p);
    }
    while (loop.size() > 1 && b2Distance(loop.back(), loop.front()) < min_gap) loop.pop_back();
    if (loop.size() < 3) continue;  // a polygon smaller than Box2D's slop
    if (worlds::twice_signed_area(poly) < 0.0) std::reverse(loop.begin(), loop.end());
    loops.push_back(std::move(loop));
  }
  m.build_walls(loops);

  // The ball. The chain edges carry Box2D's polygon skin (b2_polygonRadius),
  // so the circle is made smaller by it: contact starts when the centre is
  // one ball radius from an edge, as in the reference plant.
  b2BodyDef def;
  def.type = b2_dynamicBody;
  def.bullet = true;
  def.fixedRotation = true;
  def.allowSleep = false;
  def.linearDamping = 0.0f;
  def.position = m.to_box2d(0.5, 0.5);
  m.ball = m.world.CreateBody(&def);
  b2CircleShape circle;
  circle.m_radius = static_cast<float>(kBox2dBallMeters) - b2_polygonRadius;
  b2FixtureDef f;
  f.shape = &circle;
  f.density = 1.0f;
  f.friction = 0.0f;
  f.restitution = 1.0f;
  f.restitutionThreshold = 0.0f;
  m.ball->CreateFixture(&f);
  m.ball->SetEnabled(false);
  m.rebuild_broad_phase();
}

Box2dPlant::~Box2dPlant() = default;

void Box2dPlant::reset(const BallState& s) {
  Impl& m = *impl_;
  // Box2D's results depend, in the last bits, on the order in which its
  // broad-phase reports the ball's pairs (that order becomes the contact
  // solver's), and the broad-phase tree is rebalanced by every move of the
  // ball. So an episode would depend on the episodes the plant ran before.
  // To start every episode from the state of a freshly built world, reset
  // takes the ball out of the tree (destroying its contacts) and puts back
  // the obstacles' tree as the constructor left it (rebuild_broad_phase():
  // obstacles inserted in file order into an empty tree and flushed), then
  // puts the ball back. Restoring the saved tree costs about 1 us where
  // re-inserting the obstacles cost 25 us, and leaves the same tree, so the
  // same results bit for bit (docs/pinball.md). If Box2D ever reallocates
  // the tree's nodes, the proxies are re-inserted and the tree saved again.
  m.ball->SetEnabled(false);
  if (!m.built.restore(m.world)) m.rebuild_broad_phase();
  m.ball->SetTransform(m.to_box2d(s.x, s.y), 0.0f);
  m.ball->SetLinearVelocity(b2Vec2(static_cast<float>(s.xdot * m.velocity_scale),
                                   static_cast<float>(s.ydot * m.velocity_scale)));
  m.ball->SetAngularVelocity(0.0f);
  m.ball->SetEnabled(true);
  ball_ = s;
}

std::vector<int> Box2dPlant::broad_phase_order() const {
  const Impl& m = *impl_;
  struct Collect {
    const b2BroadPhase* bp;
    const Impl* m;
    std::vector<int> out;
    bool QueryCallback(int32 proxy_id) {
      const auto* proxy = static_cast<const b2FixtureProxy*>(bp->GetUserData(proxy_id));
      int polygon = 0;
      for (const b2Fixture* f = m->walls->GetFixtureList(); f && f != proxy->fixture; f = f->GetNext())
        ++polygon;
      out.push_back(proxy->fixture->GetBody() == m->ball ? -1 : polygon * 1000 + proxy->childIndex);
      return true;
    }
  };
  const b2BroadPhase& bp = m.world.GetContactManager().m_broadPhase;
  Collect c{&bp, &m, {}};
  b2AABB all;
  all.lowerBound = b2Vec2(-1e6f, -1e6f);
  all.upperBound = b2Vec2(1e6f, 1e6f);
  bp.Query(&c, all);
  c.out.push_back(bp.GetTreeHeight());
  return c.out;
}

void Box2dPlant::read_state() {
  const Impl& m = *impl_;
  b2Vec2 p = m.ball->GetPosition();
  b2Vec2 v = m.ball->GetLinearVelocity();
  ball_ = {m.to_maze_x(p.x), m.to_maze_y(p.y), static_cast<double>(v.x) / m.velocity_scale,
           static_cast<double>(v.y) / m.velocity_scale};
}

StepResult Box2dPlant::step(int action, const worlds::Circle& exit) {
  Impl& m = *impl_;
  b2Body* body = m.ball;

  // 1. Impulse and clip, in velocity units.
  b2Vec2 v = body->GetLinearVelocity();
  double vx = static_cast<double>(v.x) / m.velocity_scale;
  double vy = static_cast<double>(v.y) / m.velocity_scale;
  switch (action) {
    case kAccX: vx += kImpulse; break;
    case kAccY: vy += kImpulse; break;
    case kDecX: vx -= kImpulse; break;
    case kDecY: vy -= kImpulse; break;
    default: break;
  }
  vx = std::clamp(vx, -kVelocityClip, kVelocityClip);
  vy = std::clamp(vy, -kVelocityClip, kVelocityClip);
  body->SetLinearVelocity(
      b2Vec2(static_cast<float>(vx * m.velocity_scale), static_cast<float>(vy * m.velocity_scale)));

  // 2. World steps. After each, the target is tested at the sub-step times
  // it covers, along the straight line from the previous position (exact
  // in free flight, as in the reference; approximate within a step that
  // also bounced).
  const int per_world_step = kSubSteps / m.world_steps;
  b2Vec2 p0 = body->GetPosition();
  for (int k = 0; k < m.world_steps; ++k) {
    m.world_step();
    b2Vec2 p1 = body->GetPosition();
    double x0 = m.to_maze_x(p0.x), y0 = m.to_maze_y(p0.y);
    double x1 = m.to_maze_x(p1.x), y1 = m.to_maze_y(p1.y);
    // Quick reject: the segment never comes within the exit's radius.
    double sx = x1 - x0, sy = y1 - y0, len2 = sx * sx + sy * sy;
    double u = len2 > 0.0 ? ((exit.centre.x - x0) * sx + (exit.centre.y - y0) * sy) / len2 : 0.0;
    u = std::clamp(u, 0.0, 1.0);
    double cx = x0 + u * sx - exit.centre.x, cy = y0 + u * sy - exit.centre.y;
    bool near = cx * cx + cy * cy < exit.radius * exit.radius;
    for (int j = 1; near && j <= per_world_step; ++j) {
      double f = static_cast<double>(j) / per_world_step;
      double x = x0 + (x1 - x0) * f, y = y0 + (y1 - y0) * f;
      double tx = x - exit.centre.x, ty = y - exit.centre.y;
      if (std::sqrt(tx * tx + ty * ty) < exit.radius) {
        b2Vec2 vt = body->GetLinearVelocity();
        ball_ = {x, y, static_cast<double>(vt.x) / m.velocity_scale,
                 static_cast<double>(vt.y) / m.velocity_scale};
        return {kRewardGoal, true};
      }
    }
    p0 = p1;
  }

  // 3. Drag, in double, then back to Box2D.
  b2Vec2 ve = body->GetLinearVelocity();
  vx = static_cast<double>(ve.x) / m.velocity_scale * kDrag;
  vy = static_cast<double>(ve.y) / m.velocity_scale * kDrag;
  double x = m.to_maze_x(p0.x), y = m.to_maze_y(p0.y);

  // 4. Bounds net (as the reference; the walls make it fire only for
  // starts outside the square).
  bool placed = false;
  if (x > 1.0) { x = kBoundsHigh; placed = true; }
  if (x < 0.0) { x = kBoundsLow; placed = true; }
  if (y > 1.0) { y = kBoundsHigh; placed = true; }
  if (y < 0.0) { y = kBoundsLow; placed = true; }
  if (placed) {
    vx = vy = 0.0;
    body->SetTransform(m.to_box2d(x, y), 0.0f);
  }
  body->SetLinearVelocity(
      b2Vec2(static_cast<float>(vx * m.velocity_scale), static_cast<float>(vy * m.velocity_scale)));
  read_state();
  return {action == kNone ? kRewardNone : kRewardThrust, false};
}

}  // namespace pinball

// --- Box2D's profiling timer ----------------------------------------------
//
// This file also replaces Box2D 2.4's profiling timer (b2Timer) with one
// that reads no clock (here, so that it is linked whenever the plant is).
// b2World::Step times each of its phases with b2Timer to fill b2Profile,
// which nothing in this project reads. Debian's libbox2d calls the timer
// through its PLT (b2Timer is an exported, interposable symbol), about a
// dozen times per world step, and on the virtual machines this project runs
// on every call is a gettimeofday of ~50 ns: measured with perf, 28% of a
// box2d plant step (docs/performance.md, "Pinball"). Defining the three
// functions here makes the dynamic linker bind Box2D's calls to these
// instead. Nothing else changes: b2World::GetProfile() reports zeros.
// If a Box2D build ever stops exporting the symbols, this has no effect
// (only speed is affected); linked statically, Box2D's own b2_timer.o
// would clash loudly at link time: then delete these three definitions.
b2Timer::b2Timer() {
#if defined(__linux__) || defined(__APPLE__)
  m_start_sec = 0;
  m_start_usec = 0;
#endif
}

void b2Timer::Reset() {}

float b2Timer::GetMilliseconds() const { return 0.0f; }
