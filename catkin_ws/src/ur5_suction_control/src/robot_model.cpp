#include "ur5_suction_control/robot_model.h"
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/frames_io.hpp>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <urdf_parser/urdf_parser.h>

namespace ur5sc {

namespace {
KDL::Frame toKdl(const urdf::Pose& p) {
  double x, y, z, w;
  p.rotation.getQuaternion(x, y, z, w);
  return KDL::Frame(KDL::Rotation::Quaternion(x, y, z, w),
                    KDL::Vector(p.position.x, p.position.y, p.position.z));
}
KDL::Vector toKdl(const urdf::Vector3& v) { return KDL::Vector(v.x, v.y, v.z); }

KDL::Joint toKdlJoint(const urdf::JointConstSharedPtr& j) {
  const KDL::Frame F = toKdl(j->parent_to_joint_origin_transform);
  switch (j->type) {
    case urdf::Joint::REVOLUTE:
    case urdf::Joint::CONTINUOUS:
      return KDL::Joint(j->name, F.p, F.M * toKdl(j->axis), KDL::Joint::RotAxis);
    case urdf::Joint::PRISMATIC:
      return KDL::Joint(j->name, F.p, F.M * toKdl(j->axis), KDL::Joint::TransAxis);
    case urdf::Joint::FIXED:
      return KDL::Joint(j->name, KDL::Joint::Fixed);
    default:
      throw std::runtime_error("URDF joint '" + j->name + "' has an unsupported type");
  }
}

void addChildren(const urdf::LinkConstSharedPtr& link, KDL::Tree& tree) {
  for (const auto& child : link->child_links) {
    const auto& j = child->parent_joint;
    KDL::Segment seg(child->name, toKdlJoint(j), toKdl(j->parent_to_joint_origin_transform));
    if (!tree.addSegment(seg, link->name))
      throw std::runtime_error("cannot add URDF link '" + child->name + "' to the KDL tree");
    addChildren(child, tree);
  }
}

Pose toEigen(const KDL::Frame& F) {
  Pose T = Pose::Identity();
  for (int r = 0; r < 3; ++r) {
    T.translation()[r] = F.p[r];
    for (int c = 0; c < 3; ++c) T.linear()(r, c) = F.M(r, c);
  }
  return T;
}
Pose toEigen(const urdf::Pose& p) {
  return toEigen(toKdl(p));
}
}  // namespace

KDL::Tree kdlTreeFromUrdf(const std::string& urdf_xml, std::string* root_name) {
  urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(urdf_xml);
  if (!model) throw std::runtime_error("URDF could not be parsed (urdfdom parseURDF failed)");
  const auto root = model->getRoot();
  KDL::Tree tree(root->name);
  addChildren(root, tree);
  if (root_name) *root_name = root->name;
  return tree;
}

RobotModel::RobotModel(const std::string& urdf_xml, const std::string& base_frame,
                       const std::string& tip_frame)
    : base_(base_frame), tip_(tip_frame) {
  urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(urdf_xml);
  if (!model) throw std::runtime_error("URDF could not be parsed (urdfdom parseURDF failed)");
  KDL::Tree tree = kdlTreeFromUrdf(urdf_xml);
  if (!tree.getChain(base_frame, tip_frame, chain_))
    throw std::runtime_error("URDF has no chain from '" + base_frame + "' to '" + tip_frame +
                             "'");
  if (chain_.getNrOfJoints() != kDof)
    throw std::runtime_error("chain " + base_frame + " -> " + tip_frame + " has " +
                             std::to_string(chain_.getNrOfJoints()) + " joints, expected 6");
  link_names_.push_back(base_frame);
  int jn = 0;
  for (unsigned i = 0; i < chain_.getNrOfSegments(); ++i) {
    const KDL::Segment& s = chain_.getSegment(i);
    link_names_.push_back(s.getName());
    if (s.getJoint().getType() == KDL::Joint::Fixed) continue;
    const auto uj = model->getJoint(s.getJoint().getName());
    if (!uj || !uj->limits)
      throw std::runtime_error("URDF joint '" + s.getJoint().getName() + "' has no <limit>");
    joint_names_.push_back(uj->name);
    lower_[jn] = uj->limits->lower;
    upper_[jn] = uj->limits->upper;
    vel_limits_[jn] = uj->limits->velocity;
    if (uj->type == urdf::Joint::CONTINUOUS) {
      lower_[jn] = -2 * M_PI;
      upper_[jn] = 2 * M_PI;
    }
    ++jn;
  }
  jac_solver_.reset(new KDL::ChainJntToJacSolver(chain_));
  // Collision capsules: cylinders (axis along the collision origin's z) and spheres.
  for (size_t fi = 0; fi < link_names_.size(); ++fi) {
    const auto link = model->getLink(link_names_[fi]);
    if (!link) continue;
    for (const auto& col : link->collision_array) {
      if (!col || !col->geometry) continue;
      const Pose O = toEigen(col->origin);
      Capsule c;
      c.link = link->name;
      c.frame_index = static_cast<int>(fi);
      if (col->geometry->type == urdf::Geometry::CYLINDER) {
        const auto* cyl = static_cast<const urdf::Cylinder*>(col->geometry.get());
        c.p0 = O * Eigen::Vector3d(0, 0, -cyl->length / 2);
        c.p1 = O * Eigen::Vector3d(0, 0, cyl->length / 2);
        c.radius = cyl->radius;
      } else if (col->geometry->type == urdf::Geometry::SPHERE) {
        const auto* sph = static_cast<const urdf::Sphere*>(col->geometry.get());
        c.p0 = c.p1 = O.translation();
        c.radius = sph->radius;
      } else {
        continue;
      }
      capsules_.push_back(c);
    }
  }
}

std::shared_ptr<RobotModel> RobotModel::fromFile(const std::string& urdf_path,
                                                 const std::string& base_frame,
                                                 const std::string& tip_frame) {
  std::ifstream f(urdf_path);
  if (!f) throw std::runtime_error("cannot read URDF file '" + urdf_path + "'");
  std::stringstream ss;
  ss << f.rdbuf();
  return std::make_shared<RobotModel>(ss.str(), base_frame, tip_frame);
}

Pose RobotModel::fk(const JointVector& q) const {
  KDL::Frame F = KDL::Frame::Identity();
  int j = 0;
  for (unsigned i = 0; i < chain_.getNrOfSegments(); ++i) {
    const KDL::Segment& s = chain_.getSegment(i);
    if (s.getJoint().getType() == KDL::Joint::Fixed) {
      F = F * s.pose(0.0);
    } else {
      F = F * s.pose(q[j++]);
    }
  }
  return toEigen(F);
}

std::vector<Pose> RobotModel::linkFrames(const JointVector& q) const {
  std::vector<Pose> out;
  out.reserve(chain_.getNrOfSegments() + 1);
  out.push_back(Pose::Identity());
  KDL::Frame F = KDL::Frame::Identity();
  int j = 0;
  for (unsigned i = 0; i < chain_.getNrOfSegments(); ++i) {
    const KDL::Segment& s = chain_.getSegment(i);
    F = F * s.pose(s.getJoint().getType() == KDL::Joint::Fixed ? 0.0 : q[j++]);
    out.push_back(toEigen(F));
  }
  return out;
}

Pose RobotModel::linkPose(const JointVector& q, const std::string& link) const {
  for (size_t i = 0; i < link_names_.size(); ++i)
    if (link_names_[i] == link) return linkFrames(q)[i];
  throw std::runtime_error("link '" + link + "' is not on the chain " + base_ + " -> " + tip_);
}

Eigen::Matrix<double, 6, 6> RobotModel::jacobian(const JointVector& q) const {
  KDL::JntArray jq(kDof);
  for (int i = 0; i < kDof; ++i) jq(i) = q[i];
  KDL::Jacobian J(kDof);
  jac_solver_->JntToJac(jq, J);
  return J.data;
}

bool RobotModel::withinLimits(const JointVector& q, double tol) const {
  for (int i = 0; i < kDof; ++i)
    if (!(q[i] >= lower_[i] - tol && q[i] <= upper_[i] + tol)) return false;
  return true;
}

}  // namespace ur5sc
