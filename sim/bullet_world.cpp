// The Bullet world: object rigid body (compound of polyhedral hulls, exact inertia), the
// gripper as a floating-base multibody driven by velocity commands, force-limited finger
// motors and gear constraints for mimic joints. Every Bullet parameter is set explicitly.
#include "sim/bullet_world.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <BulletCollision/CollisionDispatch/btConvexConvexAlgorithm.h>
#include <BulletCollision/NarrowPhaseCollision/btGjkPairDetector.h>
#include <BulletCollision/NarrowPhaseCollision/btVoronoiSimplexSolver.h>
#include <BulletCollision/CollisionShapes/btConvexPolyhedron.h>
#include <BulletCollision/NarrowPhaseCollision/btPolyhedralContactClipping.h>

#include "sim/hull_sat.h"

namespace graspcheck {
namespace {

btVector3 ToBt(const Eigen::Vector3d& v) { return btVector3(v.x(), v.y(), v.z()); }
Eigen::Vector3d FromBt(const btVector3& v) { return Eigen::Vector3d(v.x(), v.y(), v.z()); }

btTransform ToBt(const Eigen::Isometry3d& X) {
  const Eigen::Matrix3d& R = X.linear();
  btMatrix3x3 m(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2));
  return btTransform(m, ToBt(Eigen::Vector3d(X.translation())));
}

Eigen::Isometry3d FromBt(const btTransform& T) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  const btMatrix3x3& m = T.getBasis();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) X.linear()(r, c) = m[r][c];
  X.translation() = FromBt(T.getOrigin());
  return X;
}

// Collision groups: the object collides with the gripper only (the hand has no self-collision).
constexpr int kObjectGroup = 1;
constexpr int kHandGroup = 2;

// Pool sizes of one world: a few dozen hull pairs between the object and the hand's links.
constexpr int kManifoldPool = 256;
constexpr int kAlgorithmPool = 256;

// Rotation vector of R (axis * angle), robust near 0 and pi via Eigen's AngleAxis.
Eigen::Vector3d RotationVector(const Eigen::Matrix3d& R) {
  Eigen::AngleAxisd aa(R);
  return aa.axis() * aa.angle();
}


// Hull-hull narrowphase with an exact separation pre-test. With SAT on, Bullet runs the full
// separating-axis search (every face normal and edge pair) for every hull pair whose AABBs
// overlap, touching or not; most of the mug's 16 hulls only overlap a pad's AABB. This skips a
// pair only when a candidate axis (the last one that worked, else GJK's) is verified on the
// hulls' vertices to separate them by more than kSeparationGap: SAT would then find a separating
// axis too and add no point, so the skip does exactly what Bullet does (refresh the manifold).
constexpr double kSeparationGap = 1e-6;  // m, far above rounding of the projections (~1e-16 m)

class PretestedHullAlgorithm : public btConvexConvexAlgorithm {
 public:
  using btConvexConvexAlgorithm::btConvexConvexAlgorithm;
  ~PretestedHullAlgorithm() override {
    if (manifold_) m_dispatcher->releaseManifold(manifold_);
  }

  void getAllContactManifolds(btManifoldArray& manifolds) override {
    btConvexConvexAlgorithm::getAllContactManifolds(manifolds);
    if (manifold_) manifolds.push_back(manifold_);
  }

  void processCollision(const btCollisionObjectWrapper* a, const btCollisionObjectWrapper* b,
                        const btDispatcherInfo& info, btManifoldResult* out) override {
    btManifoldArray own;
    getAllContactManifolds(own);
    // A pair exempt since the start (its shapes overlap, the exact meshes do not) makes no point
    // until its shapes are apart.
    if (Exempt(a, b)) {
      if (own.size() == 1) own[0]->clearManifold();
      return;
    }
    // The pair's first call: the manifold is created here, as the base would create it at this
    // point (same dispatcher call, same bodies, so the same order of manifolds), so that even
    // the first call runs the pruned search and not Bullet's test of every edge pair.
    if (own.size() == 0 && prune_edge_pairs && info.m_enableSatConvex && Graphed(a) && Graphed(b)) {
      manifold_ = m_dispatcher->getNewManifold(a->getCollisionObject(), b->getCollisionObject());
      own.push_back(manifold_);
    }
    // Only for a pair whose own manifold exists. A pair the pruned search found overlapping at
    // its last call goes straight to it: the pre-test would fail again (it only ever skips
    // what the search would find separated, so skipping it changes nothing but the time).
    if (own.size() == 1 && !(overlapping_ && prune_edge_pairs && info.m_enableSatConvex) && Separated(a, b)) {
      overlapping_ = false;
      out->setPersistentManifold(own[0]);
      out->refreshContactPoints();
      return;
    }
    if (own.size() == 1 && prune_edge_pairs && info.m_enableSatConvex && PrunedSat(a, b, own[0], out)) return;
    btConvexConvexAlgorithm::processCollision(a, b, info, out);
  }

  bool prune_edge_pairs = true;  // WorldParams::prune_edge_pairs

 private:
  btVertexArray face_b_W_, clipped_W_;  // clipping scratch
  btPersistentManifold* manifold_ = nullptr;  // created by processCollision (pruned path), released here
  SatHints hints_;                            // the pair's separating-axis hints, from call to call
  bool overlapping_ = false;                  // the last pruned search found no separating axis

  static bool Graphed(const btCollisionObjectWrapper* w) {
    const auto* g = static_cast<const HullEdgeGraph*>(w->getCollisionShape()->getUserPointer());
    return g && g->valid &&
           static_cast<const btPolyhedralConvexShape*>(w->getCollisionShape())->getConvexPolyhedron() != nullptr;
  }

  // Bullet's polyhedral path (findSeparatingAxis, then clipHullAgainstHull into the pair's own
  // manifold) with the separating-axis search of sim/hull_sat.h, which returns Bullet's axis
  // without testing the edge pairs that span no Minkowski face. False: a shape without an edge
  // graph, left to Bullet.
  bool PrunedSat(const btCollisionObjectWrapper* a, const btCollisionObjectWrapper* b, btPersistentManifold* manifold,
                 btManifoldResult* out) {
    const auto* ga = static_cast<const HullEdgeGraph*>(a->getCollisionShape()->getUserPointer());
    const auto* gb = static_cast<const HullEdgeGraph*>(b->getCollisionShape()->getUserPointer());
    if (!ga || !gb || !ga->valid || !gb->valid) return false;
    const btConvexPolyhedron* pa = static_cast<const btPolyhedralConvexShape*>(a->getCollisionShape())->getConvexPolyhedron();
    const btConvexPolyhedron* pb = static_cast<const btPolyhedralConvexShape*>(b->getCollisionShape())->getConvexPolyhedron();
    if (!pa || !pb) return false;
    out->setPersistentManifold(manifold);
    btVector3 n_W;
    overlapping_ = FindLeastOverlapAxis(*pa, *ga, a->getWorldTransform(), *pb, *gb, b->getWorldTransform(), &n_W, *out, &hints_);
    if (overlapping_) {
      const btScalar threshold = manifold->getContactBreakingThreshold() + out->m_closestPointDistanceThreshold;
      face_b_W_.resize(0);
      btPolyhedralContactClipping::clipHullAgainstHull(n_W, *pa, *pb, a->getWorldTransform(), b->getWorldTransform(),
                                                       btScalar(-1e30f) - threshold, threshold, face_b_W_, clipped_W_,
                                                       *out);
    }
    out->refreshContactPoints();
    return true;
  }
  btVector3 axis_W_{0, 0, 0};  // last verified separating axis (world), zero if none

  // Whether this (object piece, hand link) pair is exempt; releases it once its shapes are apart.
  bool Exempt(const btCollisionObjectWrapper* a, const btCollisionObjectWrapper* b) {
    const btCollisionObjectWrapper* object = a;
    const btCollisionObjectWrapper* link = b;
    auto* ex = static_cast<StartExemptions*>(a->getCollisionObject()->getUserPointer());
    if (!ex) {
      ex = static_cast<StartExemptions*>(b->getCollisionObject()->getUserPointer());
      std::swap(object, link);
    }
    if (!ex || ex->pairs.empty()) return false;
    const btMultiBodyLinkCollider* col = btMultiBodyLinkCollider::upcast(link->getCollisionObject());
    if (!col || !ex->Has(object->m_index, col->m_link)) return false;
    if (!ex->releasable || !Separated(a, b)) return true;
    ex->pairs.erase(std::find(ex->pairs.begin(), ex->pairs.end(), std::make_pair(object->m_index, col->m_link)));
    return false;
  }

  static void Interval(const btConvexPolyhedron& p, const btTransform& X_WS, const btVector3& n_W, double* lo,
                       double* hi) {
    const btVector3 n_S = X_WS.getBasis().transpose() * n_W;
    const double offset = n_W.dot(X_WS.getOrigin());
    double mn = 1e300, mx = -1e300;
    for (int i = 0; i < p.m_vertices.size(); ++i) {
      const double d = p.m_vertices[i].dot(n_S);
      mn = std::min(mn, d);
      mx = std::max(mx, d);
    }
    *lo = mn + offset;
    *hi = mx + offset;
  }

  static bool Separates(const btConvexPolyhedron& pa, const btTransform& Xa, const btConvexPolyhedron& pb,
                        const btTransform& Xb, const btVector3& n_W) {
    const double len = n_W.length();
    if (!(len > 1e-12)) return false;
    const btVector3 n = n_W / len;
    double a0, a1, b0, b1;
    Interval(pa, Xa, n, &a0, &a1);
    Interval(pb, Xb, n, &b0, &b1);
    return a1 + kSeparationGap < b0 || b1 + kSeparationGap < a0;
  }

  bool Separated(const btCollisionObjectWrapper* a, const btCollisionObjectWrapper* b) {
    const auto* sa = static_cast<const btPolyhedralConvexShape*>(a->getCollisionShape());
    const auto* sb = static_cast<const btPolyhedralConvexShape*>(b->getCollisionShape());
    const btConvexPolyhedron* pa = sa->getConvexPolyhedron();
    const btConvexPolyhedron* pb = sb->getConvexPolyhedron();
    if (!pa || !pb) return false;
    const btTransform& Xa = a->getWorldTransform();
    const btTransform& Xb = b->getWorldTransform();
    if (Separates(*pa, Xa, *pb, Xb, axis_W_)) return true;
    struct NoResult : btDiscreteCollisionDetectorInterface::Result {
      void setShapeIdentifiersA(int, int) override {}
      void setShapeIdentifiersB(int, int) override {}
      void addContactPoint(const btVector3&, const btVector3&, btScalar) override {}
    } none;
    btVoronoiSimplexSolver simplex;
    btGjkPairDetector gjk(sa, sb, sa->getShapeType(), sb->getShapeType(), 0, 0, &simplex, nullptr);
    btGjkPairDetector::ClosestPointInput in;
    in.m_transformA = Xa;
    in.m_transformB = Xb;
    in.m_maximumDistanceSquared = BT_LARGE_FLOAT;
    gjk.getClosestPoints(in, none, nullptr);
    const btVector3 v = gjk.getCachedSeparatingAxis();
    if (Separates(*pa, Xa, *pb, Xb, v)) {
      axis_W_ = v;
      return true;
    }
    axis_W_.setZero();
    return false;
  }
};

struct PretestedHullCreateFunc : btCollisionAlgorithmCreateFunc {
  const btConvexConvexAlgorithm::CreateFunc* base = nullptr;  // Bullet's, for its settings
  bool prune_edge_pairs = true;
  btCollisionAlgorithm* CreateCollisionAlgorithm(btCollisionAlgorithmConstructionInfo& ci,
                                                 const btCollisionObjectWrapper* a,
                                                 const btCollisionObjectWrapper* b) override {
    void* mem = ci.m_dispatcher1->allocateCollisionAlgorithm(sizeof(PretestedHullAlgorithm));
    auto* algorithm = new (mem) PretestedHullAlgorithm(ci.m_manifold, ci, a, b, base->m_pdSolver,
                                                       base->m_numPerturbationIterations,
                                                       base->m_minimumPointsPerturbationThreshold);
    algorithm->prune_edge_pairs = prune_edge_pairs;
    return algorithm;
  }
};

// Every contact point between `object` and a link of the hand, with its collider and which side
// of the manifold the object is: fn(const btMultiBodyLinkCollider&, btManifoldPoint&, bool).
template <typename Fn>
void ForEachHandPoint(btCollisionDispatcher& dispatcher, const btCollisionObject* object, Fn&& fn) {
  const int manifolds = dispatcher.getNumManifolds();
  for (int m = 0; m < manifolds; ++m) {
    btPersistentManifold* pm = dispatcher.getManifoldByIndexInternal(m);
    const bool object_first = pm->getBody0() == object;
    if (!object_first && pm->getBody1() != object) continue;
    const btMultiBodyLinkCollider* col = btMultiBodyLinkCollider::upcast(object_first ? pm->getBody1() : pm->getBody0());
    if (!col) continue;
    for (int k = 0; k < pm->getNumContacts(); ++k) fn(*col, pm->getContactPoint(k), object_first);
  }
}

}  // namespace

struct HullAlgorithmRegistration {
  PretestedHullCreateFunc func;
};

BulletWorld::BulletWorld(const SimContext& ctx) : ctx_(ctx) {
  const WorldParams& wp = ctx.params.world;
  // Small pools: Bullet's default (4096 manifolds and algorithms, ~5 MB zeroed per world) cost
  // more than the steps of a short branch; a pool that runs out falls back to the heap.
  btDefaultCollisionConstructionInfo pools;
  pools.m_defaultMaxPersistentManifoldPoolSize = kManifoldPool;
  pools.m_defaultMaxCollisionAlgorithmPoolSize = kAlgorithmPool;
  pools.m_customCollisionAlgorithmMaxElementSize = sizeof(PretestedHullAlgorithm);  // pool slots fit it
  config_ = std::make_unique<btDefaultCollisionConfiguration>(pools);
  dispatcher_ = std::make_unique<btCollisionDispatcher>(config_.get());
  hull_algorithm_ = std::make_unique<HullAlgorithmRegistration>();
  hull_algorithm_->func.prune_edge_pairs = wp.prune_edge_pairs;
  hull_algorithm_->func.base = static_cast<btConvexConvexAlgorithm::CreateFunc*>(
      config_->getCollisionAlgorithmCreateFunc(CONVEX_HULL_SHAPE_PROXYTYPE, CONVEX_HULL_SHAPE_PROXYTYPE));
  dispatcher_->registerCollisionCreateFunc(CONVEX_HULL_SHAPE_PROXYTYPE, CONVEX_HULL_SHAPE_PROXYTYPE,
                                           &hull_algorithm_->func);
  broadphase_ = std::make_unique<btDbvtBroadphase>();
  solver_ = std::make_unique<btMultiBodyConstraintSolver>();
  world_ = std::make_unique<btMultiBodyDynamicsWorld>(dispatcher_.get(), broadphase_.get(), solver_.get(),
                                                      config_.get());
  world_->setGravity(btVector3(0, 0, 0));  // gravity acts on the object only (the arm carries the hand)
  btContactSolverInfo& si = world_->getSolverInfo();
  si.m_numIterations = wp.solver_iterations;
  si.m_erp = wp.erp;
  si.m_erp2 = wp.erp2;
  si.m_splitImpulse = wp.split_impulse ? 1 : 0;
  si.m_splitImpulsePenetrationThreshold = wp.split_impulse_penetration_threshold;
  si.m_linearSlop = wp.linear_slop;
  si.m_warmstartingFactor = wp.warmstarting_factor;
  si.m_articulatedWarmstartingFactor = wp.warmstarting_factor;
  si.m_restitution = 0;
  si.m_globalCfm = 0;
  si.m_frictionERP = wp.erp;
  si.m_frictionCFM = 0;
  si.m_damping = 1.0;
  si.m_sor = 1.0;
  si.m_tau = 0.6;
  si.m_maxErrorReduction = 20;
  si.m_leastSquaresResidualThreshold = wp.residual_threshold;
  si.m_restitutionVelocityThreshold = 0;
  si.m_solverMode = SOLVER_USE_WARMSTARTING | SOLVER_USE_2_FRICTION_DIRECTIONS | SOLVER_SIMD |
                    (wp.articulated_warmstarting ? SOLVER_USE_ARTICULATED_WARMSTARTING : 0) |
                    (wp.cone_friction ? 0 : SOLVER_DISABLE_IMPLICIT_CONE_FRICTION);
  si.m_timeStep = wp.time_step;
  btDispatcherInfo& di = world_->getDispatchInfo();
  di.m_enableSatConvex = true;   // polyhedral contact clipping: GJK alone lets pinched hulls slip
  di.m_useContinuous = false;
  di.m_timeStep = wp.time_step;

  // Object: body frame = principal frame P at the COM.
  {
    btRigidBody::btRigidBodyConstructionInfo info(ctx.object_mass, nullptr, ctx.object_shape.get(),
                                                  ToBt(ctx.object_inertia_P));
    info.m_friction = ctx.friction;        // the hand's links carry friction 1: combined = mu * 1
    info.m_restitution = wp.restitution;
    info.m_rollingFriction = 0;
    info.m_spinningFriction = 0;
    info.m_linearDamping = 0;
    info.m_angularDamping = 0;
    info.m_linearSleepingThreshold = 0;
    info.m_angularSleepingThreshold = 0;
    info.m_additionalDamping = false;
    info.m_startWorldTransform = ToBt(ctx.object.mass.X_OP());
    object_ = std::make_unique<btRigidBody>(info);
    object_->setActivationState(DISABLE_DEACTIVATION);
    object_->setFlags(BT_DISABLE_WORLD_GRAVITY | BT_ENABLE_GYROSCOPIC_FORCE_IMPLICIT_BODY);
    object_->setCcdMotionThreshold(0);
    object_->setUserPointer(&exemptions_);  // the hand's links have none
    if (wp.contact_stiffness > 0) object_->setContactStiffnessAndDamping(wp.contact_stiffness, wp.contact_damping);
    world_->addRigidBody(object_.get(), kObjectGroup, kHandGroup);
    object_->setGravity(btVector3(0, 0, 0));
  }

  // Hand: floating base at the root link's COM.
  const GripperModel& g = *ctx.gripper;
  const int n = static_cast<int>(ctx.mb_links.size());
  const int root = ctx.root_link;
  hand_ = std::make_unique<btMultiBody>(n, ctx.link_mass[root], ToBt(ctx.link_inertia[root]), false, false);
  for (int i = 0; i < n; ++i) {
    const MbLink& l = ctx.mb_links[i];
    const GripperJoint& j = g.joints[l.joint];
    const int c = l.model_link, p = j.parent_link;
    const Eigen::Matrix3d R_PJ = j.X_PJ.linear();
    const Eigen::Quaterniond q_JP(R_PJ.transpose());
    const btQuaternion rot(q_JP.x(), q_JP.y(), q_JP.z(), q_JP.w());
    const btVector3 parent_com_to_pivot = ToBt(Eigen::Vector3d(j.X_PJ.translation() - ctx.p_LLcm[p]));
    const btVector3 pivot_to_com = ToBt(ctx.p_LLcm[c]);
    const btVector3 axis = ToBt(j.axis_J.normalized());
    switch (j.type) {
      case GripperJoint::Type::kPrismatic:
        hand_->setupPrismatic(i, ctx.link_mass[c], ToBt(ctx.link_inertia[c]), l.parent, rot, axis,
                              parent_com_to_pivot, pivot_to_com, true);
        break;
      case GripperJoint::Type::kRevolute:
      case GripperJoint::Type::kContinuous:
        hand_->setupRevolute(i, ctx.link_mass[c], ToBt(ctx.link_inertia[c]), l.parent, rot, axis,
                             parent_com_to_pivot, pivot_to_com, true);
        break;
      case GripperJoint::Type::kFixed:
        hand_->setupFixed(i, ctx.link_mass[c], ToBt(ctx.link_inertia[c]), l.parent, rot,
                          parent_com_to_pivot, pivot_to_com, true);
        break;
    }
  }
  hand_->finalizeMultiDof();
  hand_->setCanSleep(false);
  hand_->setHasSelfCollision(false);
  hand_->setLinearDamping(0);
  hand_->setAngularDamping(0);
  hand_->setUseGyroTerm(true);
  hand_->setMaxAppliedImpulse(1e6);
  hand_->setMaxCoordinateVelocity(wp.max_link_speed);
  for (int i = 0; i < n; ++i) {
    hand_->getLink(i).m_jointDamping = 0;
    hand_->getLink(i).m_jointFriction = 0;
  }
  world_->addMultiBody(hand_.get(), kHandGroup, kObjectGroup);

  auto add_collider = [&](int mb_index, int model_link) {
    btCollisionShape* shape = ctx.link_shapes[model_link].get();
    if (!shape) return;
    auto col = std::make_unique<btMultiBodyLinkCollider>(hand_.get(), mb_index);
    col->setCollisionShape(shape);
    col->setFriction(1.0);
    col->setRestitution(wp.restitution);
    col->setRollingFriction(0);
    col->setSpinningFriction(0);
    col->setActivationState(DISABLE_DEACTIVATION);
    world_->addCollisionObject(col.get(), kHandGroup, kObjectGroup);
    if (mb_index < 0)
      hand_->setBaseCollider(col.get());
    else
      hand_->getLink(mb_index).m_collider = col.get();
    colliders_.push_back(std::move(col));
  };
  add_collider(-1, root);
  for (int i = 0; i < n; ++i) add_collider(i, ctx.mb_links[i].model_link);

  // Joint limits for every movable joint; gear constraints for mimic joints.
  const double dt = wp.time_step;
  const double big_impulse = 1e4 * dt;  // 10 kN: never the limiting factor
  for (int i = 0; i < n; ++i) {
    const GripperJoint& j = g.joints[ctx.mb_links[i].joint];
    // A follower whose limits contradict its mimic keeps the kinematics (as the planner does).
    if ((j.type == GripperJoint::Type::kPrismatic || j.type == GripperJoint::Type::kRevolute) && !j.limits_ignored) {
      auto lim = std::make_unique<btMultiBodyJointLimitConstraint>(hand_.get(), i, j.lower, j.upper);
      lim->setMaxAppliedImpulse(big_impulse);
      world_->addMultiBodyConstraint(lim.get());
      constraints_.push_back(std::move(lim));
    }
    if (j.mimic_of >= 0) {
      const int leader = ctx.mb_of_model_link[g.joints[j.mimic_of].child_link];
      if (leader >= 0) {
        // Rows: qd_follower - m qd_leader = 0, position target q_f - m q_l = offset.
        auto gear = std::make_unique<btMultiBodyGearConstraint>(hand_.get(), i, hand_.get(), leader,
                                                                btVector3(0, 0, 0), btVector3(0, 0, 0),
                                                                btMatrix3x3::getIdentity(),
                                                                btMatrix3x3::getIdentity());
        gear->setGearRatio(-j.mimic_multiplier);
        gear->setRelativePositionTarget(j.mimic_offset);
        gear->setErp(wp.gear_erp);
        gear->setMaxAppliedImpulse(big_impulse);
        world_->addMultiBodyConstraint(gear.get());
        constraints_.push_back(std::move(gear));
      }
    }
  }
  // Closed linkages: each loop pinned by a point-to-point constraint between its two links.
  for (const MbLoop& loop : ctx.loops) {
    auto p2p = std::make_unique<btMultiBodyPoint2Point>(hand_.get(), loop.mb_a, hand_.get(), loop.mb_b,
                                                        ToBt(loop.p_a_Lb), ToBt(loop.p_b_Lb));
    p2p->setMaxAppliedImpulse(big_impulse);
    world_->addMultiBodyConstraint(p2p.get());
    constraints_.push_back(std::move(p2p));
  }
  // Finger motors: velocity targets, impulse capped at grip force * dt (force-limited).
  const int fingers = static_cast<int>(g.profile.fingers.size());
  finger_motors_.assign(fingers, nullptr);
  finger_mb_.assign(fingers, -1);
  squeeze_.assign(fingers, 0.0);
  FingerDrive default_drive;
  default_drive.effort = ctx.grip_force;
  drives_.assign(fingers, default_drive);
  for (int i = 0; i < n; ++i) {
    const int f = ctx.mb_links[i].finger;
    if (f < 0) continue;
    auto motor = std::make_unique<btMultiBodyJointMotor>(hand_.get(), i, 0, 0.0, ctx.grip_force * dt);
    motor->setVelocityTarget(0.0, 1.0);
    motor->setPositionTarget(0.0, 0.0);
    motor->setErp(0);
    world_->addMultiBodyConstraint(motor.get());
    finger_motors_[f] = motor.get();
    finger_mb_[f] = i;
    constraints_.push_back(std::move(motor));
  }
  PlaceGripper(Eigen::Isometry3d::Identity(), Eigen::VectorXd::Zero(g.num_joints()));
}

BulletWorld::~BulletWorld() {
  for (auto& c : constraints_) world_->removeMultiBodyConstraint(c.get());
  for (auto& c : colliders_) world_->removeCollisionObject(c.get());
  world_->removeMultiBody(hand_.get());
  world_->removeRigidBody(object_.get());
}

void BulletWorld::UpdateHandKinematics() {
  btAlignedObjectArray<btQuaternion> scratch_q;
  btAlignedObjectArray<btVector3> scratch_m;
  hand_->forwardKinematics(scratch_q, scratch_m);
  hand_->updateCollisionObjectWorldTransforms(scratch_q, scratch_m);
}

void BulletWorld::PlaceGripper(const Eigen::Isometry3d& X_WG, const Eigen::VectorXd& q_model) {
  const Eigen::Isometry3d X_WRoot = X_WG * ctx_.X_GRoot;
  Eigen::Isometry3d X_WBase = X_WRoot;
  X_WBase.translation() += X_WRoot.linear() * ctx_.p_LLcm[ctx_.root_link];
  hand_->setBaseWorldTransform(ToBt(X_WBase));
  hand_->setBaseVel(btVector3(0, 0, 0));
  hand_->setBaseOmega(btVector3(0, 0, 0));
  for (size_t i = 0; i < ctx_.mb_links.size(); ++i) {
    const GripperJoint& j = ctx_.gripper->joints[ctx_.mb_links[i].joint];
    if (j.type == GripperJoint::Type::kFixed) continue;
    const int ji = ctx_.mb_links[i].joint;
    hand_->setJointPos(static_cast<int>(i), ji < q_model.size() ? q_model[ji] : 0.0);
    hand_->setJointVel(static_cast<int>(i), 0.0);
  }
  UpdateHandKinematics();
}

void BulletWorld::PlaceObject(const Eigen::Isometry3d& X_WO) {
  object_->setWorldTransform(ToBt(X_WO * ctx_.object.mass.X_OP()));
  object_->setLinearVelocity(btVector3(0, 0, 0));
  object_->setAngularVelocity(btVector3(0, 0, 0));
  object_->clearForces();
  object_->updateInertiaTensor();
}

WorldState BulletWorld::Save() const {
  WorldState s;
  s.object_pose = object_->getWorldTransform();
  s.object_v = object_->getLinearVelocity();
  s.object_w = object_->getAngularVelocity();
  s.base_pose = hand_->getBaseWorldTransform();
  s.base_v = hand_->getBaseVel();
  s.base_w = hand_->getBaseOmega();
  const int n = hand_->getNumLinks();
  s.q.assign(n, 0.0);
  s.qd.assign(n, 0.0);
  for (int i = 0; i < n; ++i) {
    if (hand_->getLink(i).m_dofCount == 0) continue;
    s.q[i] = hand_->getJointPos(i);
    s.qd[i] = hand_->getJointVel(i);
  }
  s.squeeze = squeeze_;
  s.exemptions = exemptions_;
  s.drives = drives_;
  s.time = time_;
  ForEachHandPoint(*dispatcher_, object_.get(),
                   [&](const btMultiBodyLinkCollider& col, const btManifoldPoint& cp, bool object_first) {
                     SavedContact c;
                     c.link = col.m_link;
                     c.p_on_object = object_first ? cp.m_localPointA : cp.m_localPointB;
                     c.p_on_link = object_first ? cp.m_localPointB : cp.m_localPointA;
                     c.solver = cp;
                     s.contacts.push_back(c);
                   });
  return s;
}

void BulletWorld::Restore(const WorldState& s) {
  object_->setWorldTransform(s.object_pose);
  object_->setLinearVelocity(s.object_v);
  object_->setAngularVelocity(s.object_w);
  object_->clearForces();
  object_->updateInertiaTensor();
  hand_->setBaseWorldTransform(s.base_pose);
  hand_->setBaseVel(s.base_v);
  hand_->setBaseOmega(s.base_w);
  for (int i = 0; i < hand_->getNumLinks(); ++i) {
    if (hand_->getLink(i).m_dofCount == 0) continue;
    hand_->setJointPos(i, s.q[i]);
    hand_->setJointVel(i, s.qd[i]);
  }
  UpdateHandKinematics();
  for (size_t f = 0; f < s.drives.size() && f < drives_.size(); ++f) SetFingerDrive(static_cast<int>(f), s.drives[f]);
  for (size_t f = 0; f < s.squeeze.size() && f < squeeze_.size(); ++f)
    if (s.squeeze[f] > 0) SetFingerSqueeze(static_cast<int>(f), s.squeeze[f]);
  time_ = s.time;
  exemptions_ = s.exemptions;
  // Bodies jumped: let the broadphase find their pairs and build manifolds before the first
  // step (one pass may miss pairs of proxies that moved since insertion).
  for (int pass = 0; pass < 2; ++pass) DetectCollisions();
  // The saved points were found at the start of the last step, before it moved the bodies by
  // v dt: each new point takes the impulses of the nearest saved point of the same link (as
  // Bullet's own manifold refresh matches points within its breaking threshold).
  constexpr double kMatchDistance = 1e-3;  // m, on the object and on the link
  std::vector<char> used(s.contacts.size(), 0);
  ForEachHandPoint(*dispatcher_, object_.get(),
                   [&](const btMultiBodyLinkCollider& col, btManifoldPoint& cp, bool object_first) {
                     const btVector3& on_object = object_first ? cp.m_localPointA : cp.m_localPointB;
                     const btVector3& on_link = object_first ? cp.m_localPointB : cp.m_localPointA;
                     int best = -1;
                     double best_d = kMatchDistance;
                     for (size_t i = 0; i < s.contacts.size(); ++i) {
                       const SavedContact& c = s.contacts[i];
                       if (used[i] || c.link != col.m_link) continue;
                       const double d = std::max((c.p_on_object - on_object).length(), (c.p_on_link - on_link).length());
                       if (d < best_d) {
                         best_d = d;
                         best = static_cast<int>(i);
                       }
                     }
                     if (best < 0) return;
                     used[best] = 1;
                     const btManifoldPoint& saved = s.contacts[best].solver;
                     cp.m_appliedImpulse = saved.m_appliedImpulse;
                     cp.m_appliedImpulseLateral1 = saved.m_appliedImpulseLateral1;
                     cp.m_appliedImpulseLateral2 = saved.m_appliedImpulseLateral2;
                     cp.m_lateralFrictionDir1 = saved.m_lateralFrictionDir1;
                     cp.m_lateralFrictionDir2 = saved.m_lateralFrictionDir2;
                     cp.m_contactPointFlags = saved.m_contactPointFlags;
                     cp.m_prevRHS = saved.m_prevRHS;
                   });
}

void BulletWorld::CommandPalm(const Eigen::Isometry3d& X_WG_target) {
  const double dt = ctx_.params.world.time_step;
  const Eigen::Isometry3d X_WRoot = X_WG_target * ctx_.X_GRoot;
  const Eigen::Vector3d p_target = X_WRoot * ctx_.p_LLcm[ctx_.root_link];
  const Eigen::Isometry3d X_WBase = FromBt(hand_->getBaseWorldTransform());
  const Eigen::Vector3d v = (p_target - X_WBase.translation()) / dt;
  const Eigen::Vector3d w = RotationVector(X_WRoot.linear() * X_WBase.linear().transpose()) / dt;
  hand_->setBaseVel(ToBt(v));
  hand_->setBaseOmega(ToBt(w));
}

void BulletWorld::SetFingerDrive(int finger, const FingerDrive& drive) {
  if (finger < 0 || finger >= static_cast<int>(drives_.size())) return;
  drives_[finger] = drive;
  if (finger_motors_[finger] && squeeze_[finger] <= 0)
    finger_motors_[finger]->setMaxAppliedImpulse(drive.effort * ctx_.params.world.time_step);
}

void BulletWorld::SetFingerSpeed(int finger, double speed) {
  if (finger < 0 || finger >= static_cast<int>(finger_motors_.size()) || !finger_motors_[finger]) return;
  if (squeeze_[finger] > 0) return;
  const double sign = ctx_.gripper->profile.fingers[finger].close_sign >= 0 ? 1.0 : -1.0;
  finger_motors_[finger]->setVelocityTarget(sign * speed * drives_[finger].speed_scale, 1.0);
}

void BulletWorld::SetFingerSqueeze(int finger, double level) {
  if (finger < 0 || finger >= static_cast<int>(finger_motors_.size()) || !finger_motors_[finger]) return;
  squeeze_[finger] = std::clamp(level, 1e-9, 1.0);
  finger_motors_[finger]->setMaxAppliedImpulse(0);
}

void BulletWorld::SetObjectGravity(const Eigen::Vector3d& g_W) { gravity_ = g_W; }

void BulletWorld::SetObjectWrench(const Eigen::Vector3d& f_W, const Eigen::Vector3d& tau_W) {
  wrench_f_ = f_W;
  wrench_tau_ = tau_W;
}

Status BulletWorld::Step() {
  const double dt = ctx_.params.world.time_step;
  object_->setGravity(ToBt(gravity_));
  object_->applyCentralForce(ToBt(wrench_f_));
  object_->applyTorque(ToBt(wrench_tau_));
  bool squeezing = false;
  for (size_t f = 0; f < squeeze_.size(); ++f) {
    if (squeeze_[f] <= 0) continue;
    const double sign = ctx_.gripper->profile.fingers[f].close_sign >= 0 ? 1.0 : -1.0;
    hand_->addJointTorque(finger_mb_[f], sign * squeeze_[f] * drives_[f].effort);
    squeezing = true;
  }
  hand_->setMaxCoordinateVelocity(ctx_.params.world.max_link_speed + (squeezing ? SqueezeVelocityIncrement() : 0.0));
  std::chrono::steady_clock::time_point t0;
  if (ctx_.time_stepping) t0 = std::chrono::steady_clock::now();
  const int steps = world_->stepSimulation(dt, 1, dt);
  if (ctx_.time_stepping) {
    ctx_.stepping_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ++ctx_.stepping_steps;
  }
  if (steps != 1)
    return MakeError(ErrorCode::kSimulationFailed,
                     "Bullet advanced " + std::to_string(steps) + " steps instead of exactly one");
  time_ += dt;
  return Ok{};
}

// Bullet clamps every coordinate velocity of the hand at its max coordinate velocity, and it does
// so also to the unconstrained prediction v + dt M^-1 tau, before the contacts act. A squeezing
// finger's prediction is effort * dt / (its effective inertia): on a light revolute finger that
// is 10^3 rad/s (the revolute calibration jaw: 0.45 N m on ~5e-6 kg m^2), so a cap of 100 rad/s
// cut it, the contacts stopped only what was left, and the pad pressed with 26 % of F. The cap
// guards against runaway motion, not against the squeeze, so each step it is raised by the
// squeeze torques' own velocity increment (the articulated-body response to them alone).
double BulletWorld::SqueezeVelocityIncrement() {
  const int dofs = 6 + hand_->getNumDofs();
  // Articulated-body inertias at this configuration (dt = 0: no velocity changes).
  hand_->computeAccelerationsArticulatedBodyAlgorithmMultiDof(0, scratch_r_, scratch_v_, scratch_m_, false, false, false);
  squeeze_tau_.assign(dofs, 0);
  squeeze_acc_.assign(dofs, 0);
  for (size_t f = 0; f < squeeze_.size(); ++f) {
    if (squeeze_[f] <= 0) continue;
    const double sign = ctx_.gripper->profile.fingers[f].close_sign >= 0 ? 1.0 : -1.0;
    squeeze_tau_[6 + hand_->getLink(finger_mb_[f]).m_dofOffset] += sign * squeeze_[f] * drives_[f].effort;
  }
  hand_->calcAccelerationDeltasMultiDof(squeeze_tau_.data(), squeeze_acc_.data(), scratch_r_, scratch_v_);
  double largest = 0;
  for (double a : squeeze_acc_) largest = std::max(largest, std::abs(a));
  return largest * ctx_.params.world.time_step;
}

void BulletWorld::DetectCollisions() {
  world_->updateAabbs();
  world_->performDiscreteCollisionDetection();
}

int BulletWorld::ExemptPairsDeeperThan(double depth) {
  int added = 0;
  ForEachHandPoint(*dispatcher_, object_.get(), [&](const btMultiBodyLinkCollider& col, const btManifoldPoint& cp, bool object_first) {
    if (!(cp.getDistance() < -depth)) return;
    const int piece = object_first ? cp.m_index0 : cp.m_index1;
    if (exemptions_.Has(piece, col.m_link)) return;
    exemptions_.pairs.emplace_back(piece, col.m_link);
    ++added;
  });
  // Their points go now (the exempt pairs make none from here on).
  const int manifolds = dispatcher_->getNumManifolds();
  for (int m = 0; m < manifolds && added > 0; ++m) {
    btPersistentManifold* pm = dispatcher_->getManifoldByIndexInternal(m);
    const bool object_first = pm->getBody0() == object_.get();
    if (!object_first && pm->getBody1() != object_.get()) continue;
    const btMultiBodyLinkCollider* col = btMultiBodyLinkCollider::upcast(object_first ? pm->getBody1() : pm->getBody0());
    if (!col || pm->getNumContacts() == 0) continue;
    const btManifoldPoint& cp = pm->getContactPoint(0);
    if (exemptions_.Has(object_first ? cp.m_index0 : cp.m_index1, col->m_link)) pm->clearManifold();
  }
  return added;
}

Eigen::Isometry3d BulletWorld::X_WO() const {
  return FromBt(object_->getWorldTransform()) * ctx_.object.mass.X_OP().inverse();
}

Eigen::Isometry3d BulletWorld::X_WG() const {
  Eigen::Isometry3d X_WBase = FromBt(hand_->getBaseWorldTransform());
  Eigen::Isometry3d X_WRoot = X_WBase;
  X_WRoot.translation() -= X_WBase.linear() * ctx_.p_LLcm[ctx_.root_link];
  return X_WRoot * ctx_.X_GRoot.inverse();
}

Eigen::Vector3d BulletWorld::object_velocity() const { return FromBt(object_->getLinearVelocity()); }
Eigen::Vector3d BulletWorld::object_angular_velocity() const { return FromBt(object_->getAngularVelocity()); }
Eigen::Vector3d BulletWorld::palm_velocity() const { return FromBt(hand_->getBaseVel()); }
Eigen::Vector3d BulletWorld::palm_angular_velocity() const { return FromBt(hand_->getBaseOmega()); }

std::vector<Eigen::Isometry3d> BulletWorld::LinkPoses() const {
  const GripperModel& g = *ctx_.gripper;
  std::vector<Eigen::Isometry3d> X(g.links.size(), Eigen::Isometry3d::Identity());
  for (size_t l = 0; l < g.links.size(); ++l) {
    const int mb = ctx_.mb_of_model_link[l];
    if (mb == -2) continue;
    const btTransform T = mb == -1 ? hand_->getBaseWorldTransform() : hand_->getLink(mb).m_cachedWorldTransform;
    Eigen::Isometry3d X_WLb = FromBt(T);
    X[l] = X_WLb;
    X[l].translation() -= X_WLb.linear() * ctx_.p_LLcm[l];
  }
  return X;
}

Eigen::VectorXd BulletWorld::JointValues() const {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(ctx_.gripper->num_joints());
  for (size_t i = 0; i < ctx_.mb_links.size(); ++i)
    if (hand_->getLink(static_cast<int>(i)).m_dofCount > 0)
      q[ctx_.mb_links[i].joint] = hand_->getJointPos(static_cast<int>(i));
  return q;
}

double BulletWorld::FingerJointValue(int finger) const {
  return finger_mb_[finger] >= 0 ? hand_->getJointPos(finger_mb_[finger]) : 0.0;
}

double BulletWorld::FingerJointSpeed(int finger) const {
  return finger_mb_[finger] >= 0 ? hand_->getJointVel(finger_mb_[finger]) : 0.0;
}

ContactSummary BulletWorld::Contacts() const {
  ContactSummary s;
  s.finger_points.assign(ctx_.gripper->profile.fingers.size(), 0);
  s.finger_normal_force.assign(ctx_.gripper->profile.fingers.size(), 0.0);
  const double dt = ctx_.params.world.time_step;
  const double d_contact = ctx_.params.outcome.contact_distance;
  ForEachHandPoint(*dispatcher_, object_.get(), [&](const btMultiBodyLinkCollider& col, const btManifoldPoint& cp, bool) {
    const double d = cp.getDistance();
    if (d > d_contact) return;
    const int mb = col.m_link;
    const int finger = ctx_.finger_of_model_link[mb < 0 ? ctx_.root_link : ctx_.mb_links[mb].model_link];
    ++s.points;
    if (finger >= 0) {
      ++s.finger_points[finger];
      s.finger_normal_force[finger] += cp.getAppliedImpulse() / dt;
    } else
      ++s.palm_points;
    if (d < s.min_distance) s.min_distance = d;
  });
  return s;
}

bool BulletWorld::Finite() const {
  const btTransform& T = object_->getWorldTransform();
  const btVector3& v = object_->getLinearVelocity();
  const btVector3& w = object_->getAngularVelocity();
  double sum = T.getOrigin().x() + T.getOrigin().y() + T.getOrigin().z() + v.x() + v.y() + v.z() + w.x() +
               w.y() + w.z();
  for (int r = 0; r < 3; ++r) sum += T.getBasis()[r].x() + T.getBasis()[r].y() + T.getBasis()[r].z();
  const btTransform& B = hand_->getBaseWorldTransform();
  sum += B.getOrigin().x() + B.getOrigin().y() + B.getOrigin().z();
  for (int i = 0; i < hand_->getNumLinks(); ++i)
    if (hand_->getLink(i).m_dofCount > 0) sum += hand_->getJointPos(i) + hand_->getJointVel(i);
  return std::isfinite(sum);
}

}  // namespace graspcheck
