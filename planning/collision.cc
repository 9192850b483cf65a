// SPDX-License-Identifier: BSD-3-Clause
#include "planning/collision.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>
#include <fcl/narrowphase/distance.h>
#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/sphere.h>
#include <fmt/format.h>

#include "core/errors.h"

namespace dexplan {
namespace {

using Geometry = std::shared_ptr<fcl::CollisionGeometryd>;

// An FCL shape for the capsule [p_La, p_Lb] of radius r, and its pose in the link frame
// (FCL capsules are centred on their frame's origin, along z).
Geometry MakeCapsule(const Eigen::Vector3d& p_La, const Eigen::Vector3d& p_Lb, double radius,
                     Eigen::Isometry3d* X_LG) {
  const Eigen::Vector3d axis = p_Lb - p_La;
  const double length = axis.norm();
  *X_LG = Eigen::Isometry3d::Identity();
  X_LG->translation() = 0.5 * (p_La + p_Lb);
  if (length < 1e-12) return std::make_shared<fcl::Sphered>(radius);
  X_LG->linear() =
      Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis / length)
          .toRotationMatrix();
  return std::make_shared<fcl::Capsuled>(radius, length);
}

}  // namespace

std::string DescribeBody(const HandModel& hand, const BodyId& body) {
  switch (body.type) {
    case BodyId::Type::kPalm:
      return "palm";
    case BodyId::Type::kObject:
      return "object";
    case BodyId::Type::kLink:
      break;
  }
  const FingerModel& finger = hand.finger(body.finger);
  const Capsule& capsule = finger.capsules.at(body.capsule);
  if (capsule.is_tip) return fmt::format("{} tip", finger.name);
  return fmt::format("{} link {}", finger.name, capsule.link);
}

struct CollisionWorld::Impl {
  struct Body {
    BodyId id;
    Eigen::Isometry3d X_LG = Eigen::Isometry3d::Identity();  // geometry pose in its link
    std::unique_ptr<fcl::CollisionObjectd> object;
    // Distal capsules only: the variant without the fingertip stretch, used against the
    // object while the finger grasps; null with `tip_fully_excluded` if nothing is left.
    bool is_distal = false;
    bool tip_fully_excluded = false;
    Eigen::Isometry3d X_LG_short = Eigen::Isometry3d::Identity();
    std::unique_ptr<fcl::CollisionObjectd> object_short;
    // The object only: its mesh with OBBRSS bounding volumes, for distance queries (FCL's
    // mesh distance needs RSS); `object` holds the mesh with OBBs for collision queries.
    // Built on the first distance query (EnsureObjectDistance): the planner never asks for
    // a distance, and every query would pay for the build.
    std::unique_ptr<fcl::CollisionObjectd> object_distance;
  };
  struct Pair {
    int a;
    int b;
  };

  std::vector<Body> bodies;  // [0] object, [1] palm (if it has a size), then links
  int palm = -1;
  std::vector<Pair> pairs;
  std::vector<std::vector<int>> finger_pairs;   // pair indices involving each finger
  std::vector<std::vector<int>> finger_bodies;  // body indices of each finger
  std::vector<char> grasping;
  // The object's mesh, for the distance BVH built on demand.
  const ObjectModel* object_model = nullptr;
  std::vector<fcl::Triangle> triangles;
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();

  template <typename Bv>
  std::unique_ptr<fcl::CollisionObjectd> MakeObjectMesh() const {
    auto mesh = std::make_shared<fcl::BVHModel<Bv>>();
    mesh->beginModel();
    mesh->addSubModel(object_model->mesh().vertices, triangles);
    mesh->endModel();
    auto object = std::make_unique<fcl::CollisionObjectd>(mesh, X_WO);
    object->computeAABB();
    return object;
  }
  void EnsureObjectDistance() {
    if (!bodies[0].object_distance) bodies[0].object_distance = MakeObjectMesh<fcl::OBBRSSd>();
  }

  fcl::CollisionObjectd* ObjectFor(const Body& body, const Body& other) const {
    // The short variant applies only against the object, and only while grasping.
    if (body.is_distal && other.id.type == BodyId::Type::kObject &&
        grasping[body.id.finger]) {
      return body.object_short.get();
    }
    return body.object.get();
  }
  bool Skipped(const Body& body, const Body& other) const {
    return body.is_distal && body.tip_fully_excluded &&
           other.id.type == BodyId::Type::kObject && grasping[body.id.finger];
  }

  CollisionReport Report(const Pair& pair) const {
    return {true, bodies[pair.a].id, bodies[pair.b].id};
  }

  bool Collide(const Pair& pair, CollisionStats* stats) const {
    const Body& a = bodies[pair.a];
    const Body& b = bodies[pair.b];
    if (Skipped(a, b) || Skipped(b, a)) return false;
    fcl::CollisionObjectd* oa = ObjectFor(a, b);
    fcl::CollisionObjectd* ob = ObjectFor(b, a);
    if (!oa->getAABB().overlap(ob->getAABB())) return false;
    ++stats->pair_tests;
    fcl::CollisionRequestd request(1, false);
    fcl::CollisionResultd result;
    fcl::collide(oa, ob, request, result);
    return result.isCollision();
  }

  void Distance(const Pair& pair, DistanceReport* best, CollisionStats* stats) const {
    const Body& a = bodies[pair.a];
    const Body& b = bodies[pair.b];
    if (Skipped(a, b) || Skipped(b, a)) return;
    ++stats->pair_tests;
    fcl::DistanceRequestd request(true);
    request.enable_signed_distance = true;
    fcl::DistanceResultd result;
    auto for_distance = [this](const Body& body, const Body& other) {
      return body.object_distance ? body.object_distance.get() : ObjectFor(body, other);
    };
    fcl::distance(for_distance(a, b), for_distance(b, a), request, result);
    if (result.min_distance < best->distance) {
      best->distance = result.min_distance;
      best->a = a.id;
      best->b = b.id;
      best->p_Wa = result.nearest_points[0];
      best->p_Wb = result.nearest_points[1];
    }
  }
};

CollisionWorld::CollisionWorld(const HandModel& hand, const ObjectModel& object,
                               double link_margin)
    : hand_(&hand), impl_(std::make_unique<Impl>()) {
  DEXPLAN_DEMAND(link_margin >= 0.0 && std::isfinite(link_margin));
  Impl& w = *impl_;
  // The object mesh as a BVH: with OBBs for collision, with OBBRSS for distance. Collision
  // of a capsule with an OBBRSS mesh makes FCL fit an RSS to the capsule on every query (an
  // eigen-decomposition); with OBBs the capsule's box is closed-form. FCL's mesh distance
  // needs RSS.
  w.object_model = &object;
  w.triangles.reserve(object.num_triangles());
  for (const Eigen::Vector3i& t : object.mesh().triangles) {
    w.triangles.emplace_back(t[0], t[1], t[2]);
  }
  {
    Impl::Body body;
    body.id = {BodyId::Type::kObject, -1, -1};
    body.object = w.MakeObjectMesh<fcl::OBBd>();
    w.bodies.push_back(std::move(body));
  }
  if (hand.palm().size.minCoeff() > 0.0) {
    Impl::Body body;
    body.id = {BodyId::Type::kPalm, -1, -1};
    // The palm carries the margin too (the object against the palm).
    const Eigen::Vector3d size = hand.palm().size + Eigen::Vector3d::Constant(2.0 * link_margin);
    body.object = std::make_unique<fcl::CollisionObjectd>(
        std::make_shared<fcl::Boxd>(size.x(), size.y(), size.z()),
        hand.X_WH() * hand.palm().X_HBox);
    body.object->computeAABB();
    w.palm = static_cast<int>(w.bodies.size());
    w.bodies.push_back(std::move(body));
  }
  w.finger_bodies.resize(hand.num_fingers());
  w.finger_pairs.resize(hand.num_fingers());
  w.grasping.assign(hand.num_fingers(), 0);
  for (int f = 0; f < hand.num_fingers(); ++f) {
    const FingerModel& finger = hand.finger(f);
    for (int c = 0; c < static_cast<int>(finger.capsules.size()); ++c) {
      Capsule capsule = finger.capsules[c];
      capsule.radius += link_margin;
      Impl::Body body;
      body.id = {BodyId::Type::kLink, f, c};
      body.object = std::make_unique<fcl::CollisionObjectd>(
          MakeCapsule(capsule.p_La, capsule.p_Lb, capsule.radius, &body.X_LG));
      if (capsule.is_tip) {
        // While grasping, the fingertip sphere touches the object at its contact (its centre
        // is tip_radius from the contact's face): only a sphere kTipContactAllowance smaller,
        // without the margin, is checked against the object, so that the tip may touch it
        // there but not penetrate it elsewhere.
        body.is_distal = true;
        body.object_short = std::make_unique<fcl::CollisionObjectd>(
            MakeCapsule(capsule.p_La, capsule.p_Lb,
                        std::max(0.0, finger.tip_radius - kTipContactAllowance),
                        &body.X_LG_short));
      } else if (capsule.link == finger.num_links() - 1) {
        body.is_distal = true;
        // Shorten the segment so that the capsule (segment + radius) ends tip_length before
        // the fingertip's projection on the capsule axis.
        const Eigen::Vector3d axis = capsule.p_Lb - capsule.p_La;
        const double length = axis.norm();
        const Eigen::Vector3d dir =
            length > 1e-12 ? Eigen::Vector3d(axis / length) : Eigen::Vector3d::UnitZ();
        const double s_tip = dir.dot(finger.p_LT - capsule.p_La);
        const double s_end = std::min(length, s_tip - finger.tip_length - capsule.radius);
        if (s_end < 0.0) {
          body.tip_fully_excluded = true;
        } else {
          body.object_short = std::make_unique<fcl::CollisionObjectd>(MakeCapsule(
              capsule.p_La, capsule.p_La + s_end * dir, capsule.radius, &body.X_LG_short));
        }
      }
      w.finger_bodies[f].push_back(static_cast<int>(w.bodies.size()));
      w.bodies.push_back(std::move(body));
    }
  }
  auto add_pair = [&w](int a, int b) {
    const int index = static_cast<int>(w.pairs.size());
    w.pairs.push_back({a, b});
    for (int i : {a, b}) {
      if (w.bodies[i].id.type == BodyId::Type::kLink) w.finger_pairs[w.bodies[i].id.finger].push_back(index);
    }
  };
  if (w.palm >= 0) add_pair(0, w.palm);
  for (int f = 0; f < hand.num_fingers(); ++f) {
    for (int i : w.finger_bodies[f]) {
      add_pair(i, 0);
      const int link = hand.finger(f).capsules[w.bodies[i].id.capsule].link;
      if (w.palm >= 0 && link > 0) add_pair(i, w.palm);
      for (int g = f + 1; g < hand.num_fingers(); ++g) {
        for (int j : w.finger_bodies[g]) add_pair(i, j);
      }
    }
  }
}

CollisionWorld::~CollisionWorld() = default;
CollisionWorld::CollisionWorld(CollisionWorld&&) noexcept = default;
CollisionWorld& CollisionWorld::operator=(CollisionWorld&&) noexcept = default;

void CollisionWorld::SetObjectPose(const Eigen::Isometry3d& X_WO) {
  impl_->X_WO = X_WO;
  for (fcl::CollisionObjectd* object :
       {impl_->bodies[0].object.get(), impl_->bodies[0].object_distance.get()}) {
    if (object == nullptr) continue;
    object->setTransform(X_WO);
    object->computeAABB();
  }
}

void CollisionWorld::SetFinger(int finger, const FingerData& data, bool grasping) {
  DEXPLAN_DEMAND(finger >= 0 && finger < hand_->num_fingers());
  Impl& w = *impl_;
  w.grasping[finger] = grasping ? 1 : 0;
  const FingerModel& model = hand_->finger(finger);
  for (int i : w.finger_bodies[finger]) {
    Impl::Body& body = w.bodies[i];
    const Eigen::Isometry3d& X_WL = data.X_WL[model.capsules[body.id.capsule].link];
    body.object->setTransform(X_WL * body.X_LG);
    body.object->computeAABB();
    if (body.object_short) {
      body.object_short->setTransform(X_WL * body.X_LG_short);
      body.object_short->computeAABB();
    }
  }
}

CollisionReport CollisionWorld::CheckCollision() {
  ++stats_.queries;
  for (const Impl::Pair& pair : impl_->pairs) {
    if (impl_->Collide(pair, &stats_)) return impl_->Report(pair);
  }
  return {};
}

CollisionReport CollisionWorld::CheckFinger(int finger) {
  DEXPLAN_DEMAND(finger >= 0 && finger < hand_->num_fingers());
  ++stats_.queries;
  for (int index : impl_->finger_pairs[finger]) {
    if (impl_->Collide(impl_->pairs[index], &stats_)) return impl_->Report(impl_->pairs[index]);
  }
  return {};
}

std::vector<CollisionReport> CollisionWorld::CollidingPairs() {
  ++stats_.queries;
  std::vector<CollisionReport> pairs;
  for (const Impl::Pair& pair : impl_->pairs) {
    if (impl_->Collide(pair, &stats_)) pairs.push_back(impl_->Report(pair));
  }
  return pairs;
}

DistanceReport CollisionWorld::MinimumDistance() {
  ++stats_.queries;
  impl_->EnsureObjectDistance();
  DistanceReport best;
  best.distance = std::numeric_limits<double>::infinity();
  for (const Impl::Pair& pair : impl_->pairs) impl_->Distance(pair, &best, &stats_);
  return best;
}

DistanceReport CollisionWorld::FingerObjectDistance(int finger) {
  DEXPLAN_DEMAND(finger >= 0 && finger < hand_->num_fingers());
  ++stats_.queries;
  impl_->EnsureObjectDistance();
  DistanceReport best;
  best.distance = std::numeric_limits<double>::infinity();
  for (int i : impl_->finger_bodies[finger]) impl_->Distance({i, 0}, &best, &stats_);
  return best;
}

}  // namespace dexplan
