// SPDX-License-Identifier: BSD-3-Clause
#include "core/hand_loader.h"

#include <cmath>
#include <exception>
#include <fstream>
#include <numbers>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <console_bridge/console.h>
#include <fmt/format.h>
#include <urdf_parser/urdf_parser.h>

#include "core/config_node.h"
#include "core/errors.h"
#include "core/se3.h"

namespace dexplan {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;

// ---------------------------------------------------------------------------------------
// Native YAML format.

// `box: {center, size, rpy | rpy_deg}` in the palm frame H.
PalmModel ReadPalmBox(const ConfigNode& box) {
  box.ExpectKeys({"center", "size", "rpy", "rpy_deg"});
  PalmModel palm;
  palm.X_HBox.translation() = box.GetVector3("center", Eigen::Vector3d::Zero());
  if (box.Has("rpy") && box.Has("rpy_deg")) box.Fail("at most one of rpy, rpy_deg");
  if (const auto rpy = box.Find("rpy")) palm.X_HBox.linear() = RotationFromRpy(rpy->AsVector3());
  if (const auto rpy_deg = box.Find("rpy_deg")) {
    palm.X_HBox.linear() = RotationFromRpy(rpy_deg->AsVector3() * kDegree);
  }
  const ConfigNode size = box.Child("size");
  palm.size = size.AsVector3();
  if ((palm.size.array() < 0.0).any()) size.Fail("three edge lengths >= 0 (m)");
  return palm;
}

Eigen::Vector2d ReadLimits(const ConfigNode& joint) {
  const std::string key = joint.ExpectOneOf({"limits", "limits_deg"});
  const ConfigNode node = joint.Child(key);
  Eigen::Vector2d limits = node.AsVector(2);
  if (limits[0] > limits[1]) node.Fail("[lower, upper] with lower <= upper");
  if (key == "limits_deg") limits *= kDegree;
  return limits;
}

double ReadNonNegative(const ConfigNode& parent, std::string_view key, double fallback) {
  const auto node = parent.Find(key);
  if (!node) return fallback;
  const double value = node->AsDouble();
  if (value < 0.0) node->Fail("a finite number >= 0");
  return value;
}

// `{from, to, radius}` on link `link_index`.
Capsule ReadCapsule(const ConfigNode& node, int link_index) {
  if (!node.IsMap()) node.Fail("a capsule {from, to, radius} or a list of them");
  node.ExpectKeys({"from", "to", "radius"});
  Capsule capsule;
  capsule.link = link_index;
  capsule.p_La = node.GetVector3("from");
  capsule.p_Lb = node.GetVector3("to");
  const ConfigNode radius = node.Child("radius");
  capsule.radius = radius.AsDouble();
  if (capsule.radius < 0.0) radius.Fail("a finite radius >= 0 (m)");
  return capsule;
}

JointModel ReadJoint(const ConfigNode& node, int link_index, std::vector<Capsule>* capsules) {
  node.ExpectKeys({"name", "origin", "axis", "limits", "limits_deg", "capsule", "mimic"});
  JointModel joint;
  joint.name = node.GetString("name");
  if (const auto origin = node.Find("origin")) joint.X_PJ = ReadPose(*origin);
  const ConfigNode axis = node.Child("axis");
  joint.axis_J = axis.AsVector3();
  if (joint.axis_J.norm() < 1e-12) axis.Fail("a nonzero axis vector");
  joint.axis_J.normalize();
  const Eigen::Vector2d limits = ReadLimits(node);
  joint.lower = limits[0];
  joint.upper = limits[1];
  if (const auto capsule_node = node.Find("capsule")) {
    if (capsule_node->IsSequence()) {
      for (const ConfigNode& element : capsule_node->Elements()) {
        capsules->push_back(ReadCapsule(element, link_index));
      }
    } else {
      capsules->push_back(ReadCapsule(*capsule_node, link_index));
    }
  }
  return joint;
}

FingerModel ReadFinger(const ConfigNode& node) {
  node.ExpectKeys({"name", "base", "joints", "tip"});
  FingerModel finger;
  const ConfigNode name = node.Child("name");
  finger.name = name.AsString();
  if (finger.name.empty()) name.Fail("a non-empty finger name");
  finger.X_HB = ReadPose(node.Child("base"));
  const ConfigNode joints = node.Child("joints");
  const std::vector<ConfigNode> joint_nodes = joints.Elements();
  if (joint_nodes.empty() || static_cast<int>(joint_nodes.size()) > kMaxFingerJoints) {
    joints.Fail(fmt::format("a list of 1 to {} joints", kMaxFingerJoints));
  }
  for (std::size_t k = 0; k < joint_nodes.size(); ++k) {
    finger.joints.push_back(ReadJoint(joint_nodes[k], static_cast<int>(k), &finger.capsules));
  }
  // `mimic: {joint, multiplier, offset}`: a coupled joint, following another joint of this
  // finger (JointModel::mimic).
  for (std::size_t k = 0; k < joint_nodes.size(); ++k) {
    const auto mimic = joint_nodes[k].Find("mimic");
    if (!mimic) continue;
    mimic->ExpectKeys({"joint", "multiplier", "offset", "offset_deg"});
    const ConfigNode source = mimic->Child("joint");
    const std::string source_name = source.AsString();
    JointModel& joint = finger.joints[k];
    for (std::size_t s = 0; s < finger.joints.size(); ++s) {
      if (finger.joints[s].name == source_name && s != k) joint.mimic = static_cast<int>(s);
    }
    if (joint.mimic < 0 || joint_nodes[joint.mimic].Has("mimic")) {
      source.Fail("the name of another joint of this finger that is not coupled itself");
    }
    joint.mimic_multiplier = mimic->GetDouble("multiplier", 1.0);
    if (joint.mimic_multiplier == 0.0) mimic->Child("multiplier").Fail("a nonzero number");
    if (mimic->Has("offset") && mimic->Has("offset_deg")) {
      mimic->Child("offset_deg").Fail("one of offset (rad) and offset_deg, not both");
    }
    joint.mimic_offset = mimic->Has("offset_deg")
                             ? mimic->GetDouble("offset_deg", 0.0) * std::numbers::pi / 180.0
                             : mimic->GetDouble("offset", 0.0);
  }
  const ConfigNode tip = node.Child("tip");
  tip.ExpectKeys({"point", "length", "radius"});
  finger.p_LT = tip.GetVector3("point");
  finger.tip_length = ReadNonNegative(tip, "length", 0.0);
  finger.tip_radius = ReadNonNegative(tip, "radius", 0.0);
  return finger;
}

// Reads `fingers:` and calls `read` on each element, rejecting duplicate names.
template <typename Finger, typename ReadFn>
std::vector<Finger> ReadFingerList(const ConfigNode& node, ReadFn read) {
  const ConfigNode list = node.Child("fingers");
  const std::vector<ConfigNode> elements = list.Elements();
  if (elements.empty()) list.Fail("a non-empty list of fingers");
  std::vector<Finger> fingers;
  std::set<std::string> names;
  for (const ConfigNode& element : elements) {
    fingers.push_back(read(element));
    if (!names.insert(fingers.back().name).second) {
      element.Child("name").Fail("a finger name not used by another finger");
    }
  }
  return fingers;
}

std::string DefaultName(const ConfigNode& node) {
  return std::filesystem::path(node.file()).stem().string();
}

HandModel LoadNativeHand(const ConfigNode& node) {
  node.ExpectKeys({"name", "palm", "fingers"});
  const std::string name = node.GetString("name", DefaultName(node));
  Eigen::Isometry3d X_WH = Eigen::Isometry3d::Identity();
  PalmModel palm;
  if (const auto palm_node = node.Find("palm")) {
    palm_node->ExpectKeys({"pose", "box"});
    if (const auto pose = palm_node->Find("pose")) X_WH = ReadPose(*pose);
    if (const auto box = palm_node->Find("box")) palm = ReadPalmBox(*box);
  }
  std::vector<FingerModel> fingers = ReadFingerList<FingerModel>(node, ReadFinger);
  return HandModel(name, X_WH, palm, std::move(fingers), node.file());
}

// ---------------------------------------------------------------------------------------
// URDF.

struct UrdfHandRequest {
  std::filesystem::path urdf_file;
  std::string root_link;
  std::vector<UrdfFingerSpec> fingers;
  Eigen::Isometry3d X_WH = Eigen::Isometry3d::Identity();
  std::optional<PalmModel> palm_override;
  std::optional<std::string> name_override;
  // Prepended to messages that concern the whole URDF (e.g. "hand.yaml:3: urdf: ").
  std::string prefix;
  // Per finger, the start of messages that concern that finger's chain.
  std::vector<std::string> finger_prefix;
};

Eigen::Isometry3d ToIsometry(const urdf::Pose& pose) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  Eigen::Quaterniond rotation(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z);
  X.linear() = rotation.normalized().toRotationMatrix();
  return X;
}

const char* JointTypeName(int type) {
  switch (type) {
    case urdf::Joint::REVOLUTE: return "revolute";
    case urdf::Joint::CONTINUOUS: return "continuous";
    case urdf::Joint::PRISMATIC: return "prismatic";
    case urdf::Joint::FLOATING: return "floating";
    case urdf::Joint::PLANAR: return "planar";
    case urdf::Joint::FIXED: return "fixed";
    default: return "unknown";
  }
}

const char* GeometryTypeName(int type) {
  switch (type) {
    case urdf::Geometry::SPHERE: return "sphere";
    case urdf::Geometry::BOX: return "box";
    case urdf::Geometry::CYLINDER: return "cylinder";
    case urdf::Geometry::MESH: return "mesh";
    default: return "unknown";
  }
}

std::vector<urdf::CollisionSharedPtr> Collisions(const urdf::Link& link) {
  if (!link.collision_array.empty()) return link.collision_array;
  if (link.collision) return {link.collision};
  return {};
}

// While alive, takes console_bridge's messages (urdfdom's parse errors) instead of printing
// them, and keeps the first error. Not thread-safe: console_bridge's handler is global.
class UrdfErrorCapture : public console_bridge::OutputHandler {
 public:
  UrdfErrorCapture() { console_bridge::useOutputHandler(this); }
  ~UrdfErrorCapture() override { console_bridge::restorePreviousOutputHandler(); }
  UrdfErrorCapture(const UrdfErrorCapture&) = delete;
  UrdfErrorCapture& operator=(const UrdfErrorCapture&) = delete;

  void log(const std::string& text, console_bridge::LogLevel level, const char* /*filename*/,
           int /*line*/) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR && first_error_.empty()) {
      first_error_ = text;
    }
  }
  const std::string& first_error() const { return first_error_; }

 private:
  std::string first_error_;
};

class UrdfHandBuilder {
 public:
  explicit UrdfHandBuilder(const UrdfHandRequest& request)
      : request_(request), file_(request.urdf_file.string()) {}

  HandModel Build() {
    Parse();
    urdf::LinkConstSharedPtr root = model_->getRoot();
    if (!request_.root_link.empty()) {
      root = model_->getLink(request_.root_link);
      if (!root) Fail(fmt::format("root link '{}' does not exist", request_.root_link));
    }
    if (!root) Fail("the URDF has no root link");
    std::vector<FingerModel> fingers;
    for (std::size_t i = 0; i < request_.fingers.size(); ++i) {
      fingers.push_back(BuildFinger(static_cast<int>(i), *root));
    }
    const PalmModel palm = request_.palm_override ? *request_.palm_override : ReadPalm(*root);
    const std::string name = request_.name_override ? *request_.name_override : model_->getName();
    return HandModel(name, request_.X_WH, palm, std::move(fingers), request_.prefix + file_);
  }

 private:
  [[noreturn]] void Fail(const std::string& what) const {
    throw InputError(fmt::format("{}{}: {}", request_.prefix, file_, what));
  }
  [[noreturn]] void FingerFail(int i, const std::string& what) const {
    throw InputError(fmt::format("{}: {}", request_.finger_prefix[i], what));
  }

  void Parse() {
    {
      std::ifstream in(request_.urdf_file);
      if (!in || std::filesystem::is_directory(request_.urdf_file)) Fail("cannot open file");
    }
    // urdfdom reports why a file does not parse through console_bridge (to stderr by
    // default); keep its first error for our message instead.
    UrdfErrorCapture capture;
    try {
      model_ = urdf::parseURDFFile(file_);
    } catch (const std::exception& e) {
      Fail(fmt::format("invalid URDF: {}", e.what()));
    }
    if (!model_) {
      Fail(capture.first_error().empty()
               ? std::string("invalid URDF (urdfdom could not parse it)")
               : fmt::format("invalid URDF: {}", capture.first_error()));
    }
  }

  PalmModel ReadPalm(const urdf::Link& root) const {
    PalmModel palm;
    const std::vector<urdf::CollisionSharedPtr> collisions = Collisions(root);
    if (collisions.empty()) return palm;
    if (collisions.size() > 1) {
      Fail(
          fmt::format("root link '{}': expected at most one collision (a box, the palm), "
                      "got {}",
                      root.name, collisions.size()));
    }
    const urdf::Collision& collision = *collisions[0];
    if (!collision.geometry || collision.geometry->type != urdf::Geometry::BOX) {
      Fail(fmt::format(
          "root link '{}': expected a box collision (the palm), got a {}", root.name,
          collision.geometry ? GeometryTypeName(collision.geometry->type) : "missing geometry"));
    }
    const auto& box = static_cast<const urdf::Box&>(*collision.geometry);
    palm.X_HBox = ToIsometry(collision.origin);
    palm.size = Eigen::Vector3d(box.dim.x, box.dim.y, box.dim.z);
    return palm;
  }

  FingerModel BuildFinger(int i, const urdf::Link& root) {
    const UrdfFingerSpec& spec = request_.fingers[i];
    urdf::LinkConstSharedPtr tip = model_->getLink(spec.tip_link);
    if (!tip) FingerFail(i, fmt::format("tip link '{}' does not exist", spec.tip_link));
    // Links from the root's child down to the tip.
    std::vector<urdf::LinkConstSharedPtr> chain;
    for (urdf::LinkConstSharedPtr link = tip; link->name != root.name;) {
      chain.insert(chain.begin(), link);
      link = link->getParent();
      if (!link) {
        FingerFail(i, fmt::format("root link '{}' is not an ancestor of tip link '{}'", root.name,
                                  spec.tip_link));
      }
    }

    FingerModel finger;
    finger.name = spec.name;
    finger.tip_length = spec.tip_length;
    // X_PC: the current link's frame C in the frame P of the last movable link (the palm
    // frame H while no joint has been met), accumulating fixed joints.
    Eigen::Isometry3d X_PC = Eigen::Isometry3d::Identity();
    for (const urdf::LinkConstSharedPtr& link : chain) {
      if (!link->parent_joint) Fail(fmt::format("link '{}' has no parent joint", link->name));
      const urdf::Joint& joint = *link->parent_joint;
      const Eigen::Isometry3d X_origin = ToIsometry(joint.parent_to_joint_origin_transform);
      switch (joint.type) {
        case urdf::Joint::FIXED: X_PC = X_PC * X_origin; break;
        case urdf::Joint::REVOLUTE:
        case urdf::Joint::CONTINUOUS:
          finger.joints.push_back(
              MakeJoint(i, joint, finger.joints.empty(), X_PC * X_origin, &finger.X_HB));
          X_PC.setIdentity();
          break;
        default:
          FingerFail(i, fmt::format("joint '{}' has type {}: unsupported joint type (only "
                                    "revolute, continuous and fixed are supported)",
                                    joint.name, JointTypeName(joint.type)));
      }
      if (static_cast<int>(finger.joints.size()) > kMaxFingerJoints) {
        FingerFail(i, fmt::format("more than {} joints from root to tip", kMaxFingerJoints));
      }
      AddCapsules(i, *link, static_cast<int>(finger.joints.size()) - 1, X_PC, &finger.capsules);
    }
    if (finger.joints.empty()) {
      FingerFail(i, fmt::format("no revolute or continuous joint between root link '{}' and "
                                "tip link '{}'",
                                root.name, spec.tip_link));
    }
    ResolveMimics(i, &finger);
    finger.p_LT = X_PC * spec.tip_offset;
    finger.tip_radius = spec.tip_radius;
    if (spec.tip_from_sphere) TipFromSphere(i, *chain.back(), X_PC, &finger);
    return finger;
  }

  // The chain's <mimic> joints (collected by MakeJoint) become coupled joints; each must
  // follow a joint of the same finger.
  void ResolveMimics(int i, FingerModel* finger) {
    for (const Mimic& m : mimics_) {
      auto find = [&](const std::string& name) {
        for (int k = 0; k < finger->num_links(); ++k) {
          if (finger->joints[k].name == name) return k;
        }
        return -1;
      };
      const int k = find(m.joint), source = find(m.source);
      if (source < 0) {
        FingerFail(i, fmt::format("joint '{}' mimics joint '{}', which is not a movable joint of "
                                  "the same finger (coupled joints must follow a joint of their "
                                  "own finger)",
                                  m.joint, m.source));
      }
      JointModel& joint = finger->joints[k];
      joint.mimic = source;
      joint.mimic_multiplier = m.multiplier;
      joint.mimic_offset = m.offset;
    }
    mimics_.clear();
  }

  // `tip_radius: sphere`: the one sphere among the tip link's collision elements is the
  // fingertip (its centre the tip point, its radius the tip radius).
  void TipFromSphere(int i, const urdf::Link& link, const Eigen::Isometry3d& X_PC,
                     FingerModel* finger) const {
    const urdf::Sphere* found = nullptr;
    Eigen::Isometry3d X_PG = Eigen::Isometry3d::Identity();
    for (const urdf::CollisionSharedPtr& collision : Collisions(link)) {
      if (!collision->geometry || collision->geometry->type != urdf::Geometry::SPHERE) continue;
      if (found != nullptr) {
        FingerFail(i, fmt::format("tip_radius: sphere: tip link '{}' has more than one sphere "
                                  "collision element; give tip_offset and tip_radius instead",
                                  link.name));
      }
      found = static_cast<const urdf::Sphere*>(collision->geometry.get());
      X_PG = X_PC * ToIsometry(collision->origin);
    }
    if (found == nullptr) {
      FingerFail(i, fmt::format("tip_radius: sphere: tip link '{}' has no sphere collision "
                                "element",
                                link.name));
    }
    finger->p_LT = X_PG.translation();
    finger->tip_radius = found->radius;
    // HandModel adds the tip sphere back as the finger's tip capsule.
    std::erase_if(finger->capsules, [&](const Capsule& c) {
      return c.link == finger->num_links() - 1 && c.p_La == finger->p_LT &&
             c.p_Lb == finger->p_LT && c.radius == found->radius;
    });
  }

  JointModel MakeJoint(int i, const urdf::Joint& joint, bool first, const Eigen::Isometry3d& X_PJ,
                       Eigen::Isometry3d* X_HB) {
    if (joint.mimic) {
      mimics_.push_back({joint.name, joint.mimic->joint_name, joint.mimic->multiplier,
                         joint.mimic->offset});
    }
    if (!used_joints_.insert(joint.name).second) {
      FingerFail(i, fmt::format("joint '{}' is also in the chain of another finger: fingers "
                                "must not share joints",
                                joint.name));
    }
    JointModel out;
    out.name = joint.name;
    // The first joint's frame is the finger base: X_HB absorbs its origin and the fixed
    // joints before it.
    if (first) {
      *X_HB = X_PJ;
    } else {
      out.X_PJ = X_PJ;
    }
    out.axis_J = Eigen::Vector3d(joint.axis.x, joint.axis.y, joint.axis.z);
    if (joint.type == urdf::Joint::CONTINUOUS) {
      out.lower = -std::numbers::pi;
      out.upper = std::numbers::pi;
    } else {
      if (!joint.limits) {
        FingerFail(i, fmt::format("revolute joint '{}' has no <limit>", joint.name));
      }
      out.lower = joint.limits->lower;
      out.upper = joint.limits->upper;
    }
    return out;
  }

  // Collision geometry of `link`, whose frame is X_PC in the frame of movable link `index`.
  void AddCapsules(int i, const urdf::Link& link, int index, const Eigen::Isometry3d& X_PC,
                   std::vector<Capsule>* capsules) const {
    for (const urdf::CollisionSharedPtr& collision : Collisions(link)) {
      if (!collision->geometry) continue;
      const int type = collision->geometry->type;
      if (type != urdf::Geometry::CYLINDER && type != urdf::Geometry::SPHERE) {
        FingerFail(i, fmt::format("link '{}': {} collision geometry is not supported on finger "
                                  "links (only cylinder and sphere)",
                                  link.name, GeometryTypeName(type)));
      }
      if (index < 0) {
        FingerFail(i, fmt::format("link '{}' is fixed to the root link and has collision "
                                  "geometry: only the root link's box (the palm) is supported "
                                  "there",
                                  link.name));
      }
      const Eigen::Isometry3d X_PG = X_PC * ToIsometry(collision->origin);
      Capsule capsule;
      capsule.link = index;
      if (type == urdf::Geometry::CYLINDER) {
        const auto& cylinder = static_cast<const urdf::Cylinder&>(*collision->geometry);
        const Eigen::Vector3d half(0.0, 0.0, 0.5 * cylinder.length);
        capsule.p_La = X_PG * (-half);
        capsule.p_Lb = X_PG * half;
        capsule.radius = cylinder.radius;
      } else {
        const auto& sphere = static_cast<const urdf::Sphere&>(*collision->geometry);
        capsule.p_La = X_PG.translation();
        capsule.p_Lb = X_PG.translation();
        capsule.radius = sphere.radius;
      }
      capsules->push_back(capsule);
    }
  }

  const UrdfHandRequest& request_;
  const std::string file_;
  urdf::ModelInterfaceSharedPtr model_;
  std::set<std::string> used_joints_;
  // <mimic> elements of the finger being built.
  struct Mimic {
    std::string joint, source;
    double multiplier = 1.0, offset = 0.0;
  };
  std::vector<Mimic> mimics_;
};

HandModel LoadUrdfReferenceHand(const ConfigNode& node) {
  node.ExpectKeys({"urdf", "name", "root_link", "palm_pose", "palm", "fingers"});
  const ConfigNode urdf_node = node.Child("urdf");
  UrdfHandRequest request;
  request.urdf_file = node.ResolvePath(urdf_node.AsString());
  request.prefix = urdf_node.Where() + ": ";
  request.root_link = node.GetString("root_link", "");
  if (const auto name = node.Find("name")) request.name_override = name->AsString();
  if (const auto pose = node.Find("palm_pose")) request.X_WH = ReadPose(*pose);
  if (const auto palm = node.Find("palm")) {
    palm->ExpectKeys({"box"});
    request.palm_override = ReadPalmBox(palm->Child("box"));
  }
  request.fingers = ReadFingerList<UrdfFingerSpec>(node, [&](const ConfigNode& finger) {
    finger.ExpectKeys({"name", "tip_link", "tip_offset", "tip_length", "tip_radius"});
    UrdfFingerSpec spec;
    const ConfigNode name = finger.Child("name");
    spec.name = name.AsString();
    if (spec.name.empty()) name.Fail("a non-empty finger name");
    const ConfigNode tip_link = finger.Child("tip_link");
    spec.tip_link = tip_link.AsString();
    spec.tip_offset = finger.GetVector3("tip_offset", Eigen::Vector3d::Zero());
    spec.tip_length = ReadNonNegative(finger, "tip_length", 0.0);
    if (const auto radius = finger.Find("tip_radius")) {
      if (radius->AsString() == "sphere") {
        if (finger.Has("tip_offset")) {
          radius->Fail("a number: with `tip_radius: sphere` the tip link's sphere is the tip, so "
                       "`tip_offset` must not be given");
        }
        spec.tip_from_sphere = true;
      } else {
        spec.tip_radius = ReadNonNegative(finger, "tip_radius", 0.0);
      }
    }
    request.finger_prefix.push_back(
        fmt::format("{}: in {}", tip_link.Where(), request.urdf_file.string()));
    return spec;
  });
  return UrdfHandBuilder(request).Build();
}

}  // namespace

HandModel LoadHandFile(const std::filesystem::path& file) {
  return LoadHand(ConfigNode::LoadFile(file));
}

HandModel LoadHand(const ConfigNode& node) {
  if (!node.IsMap()) node.Fail("a hand description (a map)");
  if (node.Has("urdf")) return LoadUrdfReferenceHand(node);
  return LoadNativeHand(node);
}

HandModel LoadHandFromUrdf(const std::filesystem::path& urdf_file, const std::string& root_link,
                           const std::vector<UrdfFingerSpec>& fingers,
                           const Eigen::Isometry3d& X_WH) {
  UrdfHandRequest request;
  request.urdf_file = urdf_file;
  request.root_link = root_link;
  request.fingers = fingers;
  request.X_WH = X_WH;
  for (const UrdfFingerSpec& spec : fingers) {
    request.finger_prefix.push_back(fmt::format("{}: finger '{}'", urdf_file.string(), spec.name));
  }
  return UrdfHandBuilder(request).Build();
}

}  // namespace dexplan
