// DART lives in this file only (plant/urdf_robot.hpp is its pimpl).
#include "fxsmc/plant/urdf_robot.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <tinyxml2.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <dart/dynamics/BodyNode.hpp>
#include <dart/dynamics/DegreeOfFreedom.hpp>
#include <dart/dynamics/Joint.hpp>
#include <dart/dynamics/Skeleton.hpp>
#include <dart/dynamics/WeldJoint.hpp>
#include <dart/utils/urdf/DartLoader.hpp>
#include <fstream>
#include <set>
#include <sstream>

#include "fxsmc/core/error.hpp"

namespace fxsmc {

struct UrdfRobot::Impl {
  dart::dynamics::SkeletonPtr skel;
  std::vector<std::string> names;
  std::vector<dart::dynamics::DegreeOfFreedom*> dof;  ///< state order
  std::vector<double> damping, friction;
  int n{0};

  /// Points dof at the skeleton's DOFs of the controlled joints (after a clone).
  void bind() {
    dof.clear();
    for (const std::string& j : names) dof.push_back(skel->getJoint(j)->getDof(0));
    n = static_cast<int>(dof.size());
  }
  void set_state(const double* q, const double* qd) const noexcept {
    for (int i = 0; i < n; ++i) {
      const auto k = static_cast<std::size_t>(i);
      dof[k]->setPosition(q[i]);
      dof[k]->setVelocity(qd != nullptr ? qd[i] : 0.0);
    }
  }
  /// DART's index of controlled joint i (all DOFs of the skeleton are controlled ones).
  [[nodiscard]] std::size_t index(int i) const noexcept {
    return dof[static_cast<std::size_t>(i)]->getIndexInSkeleton();
  }
};

namespace {

const std::set<std::string>& movable_types() {
  static const std::set<std::string> t{"revolute", "continuous", "prismatic"};
  return t;
}

/// The URDF checked before DART reads it: DART prints a parser error and returns nothing, so
/// the element at fault is named here (file, line, element). Returns the file's text.
bool check_urdf_xml(const UrdfRobotSpec& s, Validator& v, std::string& text,
                    std::vector<std::string>& movable, std::vector<std::string>& all_joints) {
  const std::string shown = "\"" + s.shown + "\"";
  std::ifstream in(s.path, std::ios::binary);
  if (!in) {
    v.fail("plant.urdf", shown,
           fmt::format("cannot be opened for reading (looked for {}; a relative path is taken "
                       "from the configuration file's folder)",
                       s.path));
    return false;
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  text = ss.str();
  tinyxml2::XMLDocument doc;
  if (doc.Parse(text.c_str(), text.size()) != tinyxml2::XML_SUCCESS) {
    v.fail("plant.urdf", shown,
           fmt::format("is not well-formed XML: line {}: {} ({})", doc.ErrorLineNum(),
                       doc.ErrorName(), s.path));
    return false;
  }
  const tinyxml2::XMLElement* robot = doc.FirstChildElement("robot");
  if (robot == nullptr) {
    v.fail("plant.urdf", shown,
           fmt::format("has no <robot> element at its top: not a URDF ({})", s.path));
    return false;
  }
  const auto where = [&](const tinyxml2::XMLElement* e, const std::string& what) {
    return fmt::format("{} line {}: {}", s.path, e->GetLineNum(), what);
  };
  std::set<std::string> links;
  bool ok = true;
  for (const auto* l = robot->FirstChildElement("link"); l != nullptr;
       l = l->NextSiblingElement("link")) {
    const char* name = l->Attribute("name");
    if (name == nullptr) {
      v.fail("plant.urdf", shown, where(l, "<link> has no name attribute"));
      ok = false;
      continue;
    }
    links.insert(name);
    if (const auto* in_el = l->FirstChildElement("inertial")) {
      const auto* m = in_el->FirstChildElement("mass");
      double mass = 0.0;
      if (m == nullptr || m->QueryDoubleAttribute("value", &mass) != tinyxml2::XML_SUCCESS ||
          !std::isfinite(mass) || mass < 0.0) {
        v.fail("plant.urdf", shown,
               where(l, fmt::format("<link name=\"{}\"> <inertial> needs <mass value=\"...\"/> "
                                    "with a non-negative number (kg)",
                                    name)));
        ok = false;
      }
    }
  }
  for (const auto* j = robot->FirstChildElement("joint"); j != nullptr;
       j = j->NextSiblingElement("joint")) {
    const char* name = j->Attribute("name");
    const char* type = j->Attribute("type");
    if (name == nullptr || type == nullptr) {
      v.fail("plant.urdf", shown, where(j, "<joint> needs name and type attributes"));
      ok = false;
      continue;
    }
    const std::string jt(type);
    if (!movable_types().contains(jt) && jt != "fixed" && jt != "floating" && jt != "planar") {
      v.fail("plant.urdf", shown,
             where(j, fmt::format("<joint name=\"{}\" type=\"{}\">: the type is not one of "
                                  "revolute, continuous, prismatic, fixed, floating, planar",
                                  name, jt)));
      ok = false;
    }
    for (const char* tag : {"parent", "child"}) {
      const auto* e = j->FirstChildElement(tag);
      const char* link = e != nullptr ? e->Attribute("link") : nullptr;
      if (link == nullptr) {
        v.fail("plant.urdf", shown,
               where(j, fmt::format("<joint name=\"{}\"> has no <{} link=\"...\"/>", name, tag)));
        ok = false;
      } else if (!links.contains(link)) {
        v.fail("plant.urdf", shown,
               where(e, fmt::format("<joint name=\"{}\"> <{} link=\"{}\"/> names no <link> of "
                                    "the file",
                                    name, tag, link)));
        ok = false;
      }
    }
    all_joints.emplace_back(name);
    if (movable_types().contains(jt)) movable.emplace_back(name);
  }
  return ok;
}

}  // namespace

std::unique_ptr<UrdfRobot> UrdfRobot::load(const UrdfRobotSpec& s, Validator& v) {
  const std::size_t before = v.violations().size();
  std::string text;
  std::vector<std::string> movable, all_joints;
  if (!check_urdf_xml(s, v, text, movable, all_joints)) return nullptr;
  // The controlled joints: plant.joints, or every movable joint in file order.
  std::vector<std::string> names = s.joints.empty() ? movable : s.joints;
  for (std::size_t i = 0; i < s.joints.size(); ++i) {
    const std::string& j = s.joints[i];
    const bool known = std::find(movable.begin(), movable.end(), j) != movable.end();
    if (!known) {
      const bool exists = std::find(all_joints.begin(), all_joints.end(), j) != all_joints.end();
      v.fail(fmt::format("plant.joints[{}]", i), "\"" + j + "\"",
             fmt::format("{} in {} (its revolute, continuous and prismatic joints: {})",
                         exists ? "is not a revolute, continuous or prismatic joint"
                                : "names no <joint> of the URDF",
                         s.shown, fmt::join(movable, ", ")));
    } else if (std::count(s.joints.begin(), s.joints.end(), j) > 1) {
      v.fail(fmt::format("plant.joints[{}]", i), "\"" + j + "\"", "is listed more than once");
    }
  }
  if (names.empty()) {
    v.fail("plant.urdf", "\"" + s.shown + "\"",
           "has no revolute, continuous or prismatic joint to control");
  }
  if (v.violations().size() != before) return nullptr;

  dart::utils::DartLoader::Options opt;
  opt.mDefaultRootJointType = dart::utils::DartLoader::RootJointType::FIXED;
  // A link without <inertial> is massless (as URDF means it), not DART's default 1 kg.
  // (Set element by element: DART's constructor warns about a zero moment.) DART still warns
  // when it gives such a link to a body.
  opt.mDefaultInertia.setMass(0.0);
  for (const auto p : {dart::dynamics::Inertia::I_XX, dart::dynamics::Inertia::I_YY,
                       dart::dynamics::Inertia::I_ZZ}) {
    opt.mDefaultInertia.setParameter(p, 0.0);
  }
  dart::utils::DartLoader loader(opt);
  auto impl = std::make_unique<Impl>();
  impl->skel = loader.parseSkeletonString(text, dart::common::Uri::createFromPath(s.path));
  if (impl->skel == nullptr) {
    v.fail("plant.urdf", "\"" + s.shown + "\"",
           fmt::format("could not be read as a URDF by DART ({}; its parser's message is above)",
                       s.path));
    return nullptr;
  }
  // Lock (weld at q = 0) every joint with degrees of freedom that is not controlled.
  std::vector<std::string> lock;
  for (std::size_t i = 0; i < impl->skel->getNumJoints(); ++i) {
    const dart::dynamics::Joint* j = impl->skel->getJoint(i);
    if (j->getNumDofs() > 0 && std::find(names.begin(), names.end(), j->getName()) == names.end())
      lock.push_back(j->getName());
  }
  for (const std::string& j : lock) {
    impl->skel->getJoint(j)->getChildBodyNode()->changeParentJointType<dart::dynamics::WeldJoint>();
  }
  impl->names = names;
  impl->bind();
  for (dart::dynamics::DegreeOfFreedom* d : impl->dof) {
    impl->damping.push_back(d->getDampingCoefficient());
    impl->friction.push_back(d->getCoulombFriction());
    d->setDampingCoefficient(0.0);
    d->setSpringStiffness(0.0);
    d->setCoulombFriction(0.0);
    d->getJoint()->setLimitEnforcement(false);
  }
  impl->skel->setGravity(Eigen::Vector3d(s.gravity[0], s.gravity[1], s.gravity[2]));
  if (s.mass_scale != 1.0) {
    for (std::size_t i = 0; i < impl->skel->getNumBodyNodes(); ++i) {
      dart::dynamics::BodyNode* b = impl->skel->getBodyNode(i);
      dart::dynamics::Inertia in = b->getInertia();
      in.setMass(in.getMass() * s.mass_scale);
      in.setMoment(in.getMoment() * s.mass_scale);
      b->setInertia(in);
    }
  }
  return std::unique_ptr<UrdfRobot>(new UrdfRobot(std::move(impl)));
}

UrdfRobot UrdfRobot::load(const UrdfRobotSpec& s) {
  Validator v;
  std::unique_ptr<UrdfRobot> r = load(s, v);
  v.throw_if_any();
  return std::move(*r);
}

UrdfRobot::UrdfRobot(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
UrdfRobot::UrdfRobot(const UrdfRobot& o) : impl_(std::make_unique<Impl>(*o.impl_)) {
  impl_->skel = o.impl_->skel->cloneSkeleton();
  impl_->bind();
}
UrdfRobot& UrdfRobot::operator=(const UrdfRobot& o) {
  if (this != &o) *this = UrdfRobot(o);
  return *this;
}
UrdfRobot::UrdfRobot(UrdfRobot&&) noexcept = default;
UrdfRobot& UrdfRobot::operator=(UrdfRobot&&) noexcept = default;
UrdfRobot::~UrdfRobot() = default;

int UrdfRobot::dofs() const noexcept { return impl_->n; }
const std::vector<std::string>& UrdfRobot::joint_names() const noexcept { return impl_->names; }
const std::vector<double>& UrdfRobot::urdf_damping() const noexcept { return impl_->damping; }
const std::vector<double>& UrdfRobot::urdf_friction() const noexcept { return impl_->friction; }

void UrdfRobot::forward_dynamics(const double* q, const double* qd, const double* tau,
                                 double* qdd) const noexcept {
  const Impl& m = *impl_;
  m.set_state(q, qd);
  for (int i = 0; i < m.n; ++i) m.dof[static_cast<std::size_t>(i)]->setForce(tau[i]);
  m.skel->computeForwardDynamics();
  for (int i = 0; i < m.n; ++i) qdd[i] = m.dof[static_cast<std::size_t>(i)]->getAcceleration();
}

void UrdfRobot::inverse_dynamics(const double* q, const double* qd, const double* qdd,
                                 double* tau) const noexcept {
  const Impl& m = *impl_;
  m.set_state(q, qd);
  for (int i = 0; i < m.n; ++i) m.dof[static_cast<std::size_t>(i)]->setAcceleration(qdd[i]);
  m.skel->computeInverseDynamics(false, false, false);  // no external, damping, spring forces
  for (int i = 0; i < m.n; ++i) tau[i] = m.dof[static_cast<std::size_t>(i)]->getForce();
}

void UrdfRobot::mass_matrix(const double* q, double* out) const noexcept {
  const Impl& m = *impl_;
  m.set_state(q, nullptr);
  const Eigen::MatrixXd& mm = m.skel->getMassMatrix();
  for (int c = 0; c < m.n; ++c) {
    for (int r = 0; r < m.n; ++r) {
      out[c * m.n + r] =
          mm(static_cast<Eigen::Index>(m.index(r)), static_cast<Eigen::Index>(m.index(c)));
    }
  }
}

namespace {
void gather(const Eigen::VectorXd& x, const UrdfRobot::Impl& m, double* out) noexcept {
  for (int i = 0; i < m.n; ++i) out[i] = x[static_cast<Eigen::Index>(m.index(i))];
}
}  // namespace

void UrdfRobot::bias(const double* q, const double* qd, double* h) const noexcept {
  impl_->set_state(q, qd);
  gather(impl_->skel->getCoriolisAndGravityForces(), *impl_, h);
}
void UrdfRobot::coriolis(const double* q, const double* qd, double* c) const noexcept {
  impl_->set_state(q, qd);
  gather(impl_->skel->getCoriolisForces(), *impl_, c);
}
void UrdfRobot::gravity(const double* q, double* g) const noexcept {
  impl_->set_state(q, nullptr);
  gather(impl_->skel->getGravityForces(), *impl_, g);
}
double UrdfRobot::energy(const double* q, const double* qd) const noexcept {
  impl_->set_state(q, qd);
  // The potential from each body's centre of mass: DART 6.12's BodyNode::computePotentialEnergy
  // takes the body frame's origin instead (measured: 18.64 J for 31.39 J on planar3.urdf).
  const dart::dynamics::Skeleton& sk = *impl_->skel;
  double v = 0.0;
  for (std::size_t i = 0; i < sk.getNumBodyNodes(); ++i) {
    const dart::dynamics::BodyNode* b = sk.getBodyNode(i);
    v -= b->getMass() * sk.getGravity().dot(b->getCOM());
  }
  return sk.computeKineticEnergy() + v;
}

}  // namespace fxsmc
