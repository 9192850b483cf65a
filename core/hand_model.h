// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Geometry>

namespace dexplan {

/// Largest number of joints one finger may have; fixes the size of allocation-free buffers.
inline constexpr int kMaxFingerJoints = 8;

/// Joint vector of one finger (size = the finger's joint count, no heap allocation).
using FingerJointVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxFingerJoints, 1>;
/// Fingertip position Jacobian of one finger, 3 x (joint count), no heap allocation.
using FingerJacobian = Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMaxFingerJoints>;

/// One revolute joint of a finger chain, in the URDF convention: the joint frame J sits at
/// `X_PJ` in the frame P of the previous link (the finger base for the first joint); the
/// child link frame L is J rotated by q about `axis_J`.
struct JointModel {
  std::string name;
  Eigen::Isometry3d X_PJ = Eigen::Isometry3d::Identity();
  Eigen::Vector3d axis_J = Eigen::Vector3d::UnitZ();  ///< unit axis in J
  double lower = 0.0;  ///< rad
  double upper = 0.0;  ///< rad, >= lower
  /// A coupled joint (URDF `<mimic>`): its angle is mimic_multiplier q_s + mimic_offset,
  /// where q_s is the angle of joint `mimic` of the same finger (an index into
  /// FingerModel::joints, of a joint that is not coupled itself). -1: an independent joint.
  /// A coupled joint is not a coordinate of the finger's joint vector.
  int mimic = -1;
  double mimic_multiplier = 1.0;
  double mimic_offset = 0.0;

  bool coupled() const { return mimic >= 0; }
};

/// A capsule of collision geometry attached to link frame `link` (the child link of joint
/// `link` of its finger): the segment from p_La to p_Lb, inflated by `radius` (m).
struct Capsule {
  int link = 0;
  Eigen::Vector3d p_La = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_Lb = Eigen::Vector3d::Zero();
  double radius = 0.0;
  /// The fingertip sphere (FingerModel::tip_radius > 0), which HandModel appends as the last
  /// capsule of its finger: a point capsule at the tip point. Collision checks treat it as
  /// the surface that touches the object at the contact (CollisionWorld).
  bool is_tip = false;
};

/// A serial chain of revolute joints ending in a fingertip: a sphere of radius `tip_radius`
/// centred at the tip point, or a sharp point (radius 0).
///
/// The finger's joint vector q (what IK solves for, plans store and every `q` in the API
/// means) holds its independent joints, in chain order; coupled joints (JointModel::mimic)
/// follow from them. Without coupled joints q is every joint's angle.
struct FingerModel {
  std::string name;
  /// Finger base frame B in the palm frame H.
  Eigen::Isometry3d X_HB = Eigen::Isometry3d::Identity();
  std::vector<JointModel> joints;  ///< 1..kMaxFingerJoints, base to tip
  /// Collision geometry of the links; with tip_radius > 0 the last one is the fingertip
  /// sphere (Capsule::is_tip), added by HandModel.
  std::vector<Capsule> capsules;
  /// Fingertip point in the last link's frame: the centre of the fingertip sphere. Forward
  /// kinematics, the IK target and the fingertip Jacobian all refer to this point.
  Eigen::Vector3d p_LT = Eigen::Vector3d::Zero();
  /// Radius (m) of the fingertip sphere; 0 is a sharp point. A contact at surface point p
  /// with outward unit normal n puts the tip point at p + tip_radius n (TipCentreAt).
  double tip_radius = 0.0;
  /// Length (m) of the distal stretch ending at the tip that may touch the object when the
  /// finger grasps; collision checks exclude only this stretch of the distal link.
  double tip_length = 0.0;

  /// Length of the joint vector: the independent joints.
  int num_joints() const {
    int n = 0;
    for (const JointModel& joint : joints) n += joint.coupled() ? 0 : 1;
    return n;
  }
  /// Number of joints in the chain, coupled ones included (and of link frames: the child
  /// link of joint k is link k, Capsule::link).
  int num_links() const { return static_cast<int>(joints.size()); }
  /// Index into `joints` of joint-vector coordinate `k` (filled by HandModel).
  std::vector<int> coordinate_joints;
  /// Per joint of the chain, the joint-vector coordinate it is or follows (filled by
  /// HandModel).
  std::vector<int> joint_coordinates;
  /// Limits of the joint-vector coordinates: an independent joint's own limits narrowed so
  /// that every joint coupled to it stays within its limits too (filled by HandModel).
  std::vector<double> coordinate_lower, coordinate_upper;

  /// Angles of every joint of the chain (size num_links()) at joint vector `q`.
  FingerJointVector JointAngles(const Eigen::Ref<const Eigen::VectorXd>& q) const;

  /// Where the tip point must be for the fingertip to touch a surface at `p` with outward
  /// unit normal `n` (both in one frame): p + tip_radius n, the sphere's centre; p itself
  /// for a sharp tip. The contact then lies on the sphere, opposite n from its centre.
  Eigen::Vector3d TipCentreAt(const Eigen::Vector3d& p, const Eigen::Vector3d& n) const {
    return p + tip_radius * n;
  }
};

/// The palm: a box, motionless, in the palm frame H.
struct PalmModel {
  Eigen::Isometry3d X_HBox = Eigen::Isometry3d::Identity();  ///< box centre and axes in H
  Eigen::Vector3d size = Eigen::Vector3d::Zero();            ///< full edge lengths (m)
};

/// An immutable multi-fingered hand: a motionless palm and serial finger chains.
///
/// Kinematics are evaluated with HandData / FingerData workspaces (see
/// UpdateFingerKinematics), never by allocating in the model. Units: metres, radians.
class HandModel {
 public:
  HandModel() = default;
  /// Builds and validates a hand; throws InputError naming `source` if a finger has no joints
  /// or more than kMaxFingerJoints, a limit is reversed or non-finite, an axis is zero, or
  /// two fingers share a name.
  HandModel(std::string name, Eigen::Isometry3d X_WH, PalmModel palm,
            std::vector<FingerModel> fingers, const std::string& source = "hand");

  const std::string& name() const { return name_; }
  /// Palm frame H in the world frame W.
  const Eigen::Isometry3d& X_WH() const { return X_WH_; }
  const PalmModel& palm() const { return palm_; }
  int num_fingers() const { return static_cast<int>(fingers_.size()); }
  const FingerModel& finger(int i) const { return fingers_.at(i); }
  const std::vector<FingerModel>& fingers() const { return fingers_; }
  int num_joints(int finger) const { return fingers_.at(finger).num_joints(); }
  /// Sum of the joint counts of all fingers.
  int total_joints() const;
  /// Index of the finger called `name`, or -1.
  int FindFinger(std::string_view name) const;
  /// Lower and upper joint limits of a finger.
  FingerJointVector LowerLimits(int finger) const;
  FingerJointVector UpperLimits(int finger) const;
  /// Mid-range joint configuration of a finger.
  FingerJointVector MidConfiguration(int finger) const;
  /// True if every q[k] lies in [lower_k - tol, upper_k + tol].
  bool WithinLimits(int finger, const Eigen::Ref<const Eigen::VectorXd>& q,
                    double tol = 0.0) const;

 private:
  std::string name_;
  Eigen::Isometry3d X_WH_ = Eigen::Isometry3d::Identity();
  PalmModel palm_;
  std::vector<FingerModel> fingers_;
};

/// Workspace of one finger's kinematics: all world-frame quantities of the last
/// UpdateFingerKinematics() call. Indexed by the chain's joints (coupled ones included);
/// `coordinate` and `scale` map each to the joint-vector coordinate it moves with.
struct FingerData {
  int num_joints = 0;       ///< joints in the chain, coupled ones included
  int num_coordinates = 0;  ///< length of the joint vector
  std::array<int, kMaxFingerJoints> coordinate{};  ///< joint-vector coordinate of joint k
  std::array<double, kMaxFingerJoints> scale{};    ///< d(angle k) / d(its coordinate)
  std::array<Eigen::Isometry3d, kMaxFingerJoints> X_WL;  ///< link frames in W
  std::array<Eigen::Vector3d, kMaxFingerJoints> axis_W;  ///< joint axes in W
  std::array<Eigen::Vector3d, kMaxFingerJoints> p_WJ;    ///< joint origins in W
  Eigen::Vector3d p_WT = Eigen::Vector3d::Zero();        ///< fingertip in W
};

/// Preallocated kinematics workspace of a whole hand, one FingerData per finger.
struct HandData {
  explicit HandData(const HandModel& model) : fingers(model.num_fingers()) {}
  std::vector<FingerData> fingers;
};

/// Forward kinematics of one finger at joint configuration `q` (size = its joint count):
/// fills link frames, joint axes and origins and the fingertip, all in W. Allocation-free.
void UpdateFingerKinematics(const HandModel& model, int finger,
                            const Eigen::Ref<const Eigen::VectorXd>& q, FingerData* data);

/// Fingertip position in W at configuration `q`. Allocation-free.
Eigen::Vector3d FingertipPosition(const HandModel& model, int finger,
                                  const Eigen::Ref<const Eigen::VectorXd>& q);

/// Fingertip position Jacobian d p_WT / d q (3 x joint-vector length) from kinematics
/// already computed in `data`: joint k contributes scale_k axis_W[k] x (p_WT - p_WJ[k]) to
/// the column of its coordinate. Allocation-free.
void FingertipJacobian(const FingerData& data, FingerJacobian* J_WT);

/// n x n matrix (n = joint-vector length) of one finger's fingertip Hessian contracted with
/// `mu`: H(i, j) = mu · d²p_WT / dq_i dq_j, from kinematics already computed in `data`.
/// Per pair of chain joints k <= l, mu · axis_k x (axis_l x (p_WT - p_WJ[l])), scaled and
/// summed into their coordinates. Allocation-free.
using FingerHessian = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxFingerJoints,
                                    kMaxFingerJoints>;
void FingertipHessian(const FingerData& data, const Eigen::Vector3d& mu, FingerHessian* H);


}  // namespace dexplan
