// The URDF plant's checks and its front (plant/urdf_robot.hpp). DART itself lives in the
// module fxsmc_urdf.so (src/plant/urdf_dart_module.cpp), loaded on first use (core/module.hpp).
#include "fxsmc/plant/urdf_robot.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <tinyxml2.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <utility>

#include "fxsmc/core/error.hpp"
#include "fxsmc/core/module.hpp"
#include "urdf_module.hpp"

namespace fxsmc {

struct UrdfRobot::Impl {
  // This copy's own skeleton (cloned on copy, never shared). UrdfRobot's const evaluations set
  // its state before DART computes: the state behind const that one thread at a time may use.
  std::unique_ptr<urdf_module::Dynamics> dyn;
  std::vector<std::string> names;
  std::vector<double> damping, friction;
  std::vector<double> lower, upper;
  int n{0};
};

namespace {

const std::set<std::string>& movable_types() {
  static const std::set<std::string> t{"revolute", "continuous", "prismatic"};
  return t;
}

/// The URDF checked before DART reads it: DART prints a parser error and returns nothing, so
/// the element at fault is named here (file, line, element). Returns the file's text.
/// A joint's <limit lower upper> (both present and finite, lower <= upper; else none).
using Limits = std::map<std::string, std::pair<double, double>>;

bool check_urdf_xml(const UrdfRobotSpec& s, Validator& v, std::string& text,
                    std::vector<std::string>& movable, std::vector<std::string>& all_joints,
                    Limits& limits) {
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
    if (const auto* lim = j->FirstChildElement("limit"); lim != nullptr && jt != "continuous") {
      double lo = 0.0, hi = 0.0;
      if (lim->QueryDoubleAttribute("lower", &lo) == tinyxml2::XML_SUCCESS &&
          lim->QueryDoubleAttribute("upper", &hi) == tinyxml2::XML_SUCCESS) {
        if (!std::isfinite(lo) || !std::isfinite(hi) || lo > hi) {
          v.fail("plant.urdf", shown,
                 where(lim, fmt::format("<joint name=\"{}\"> <limit lower=\"{}\" upper=\"{}\">: "
                                        "needs finite lower <= upper",
                                        name, lo, hi)));
          ok = false;
        } else {
          limits[name] = {lo, hi};
        }
      }
    }
  }
  return ok;
}

}  // namespace

std::unique_ptr<UrdfRobot> UrdfRobot::load(const UrdfRobotSpec& s, Validator& v) {
  const std::size_t before = v.violations().size();
  std::string text;
  std::vector<std::string> movable, all_joints;
  Limits limits;
  if (!check_urdf_xml(s, v, text, movable, all_joints, limits)) return nullptr;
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

  std::string error;
  const auto load_fn = reinterpret_cast<urdf_module::LoadFn>(
      detail::module_symbol(urdf_module::kName, urdf_module::kEntry, error));
  if (load_fn == nullptr) {
    v.fail("plant.model", "\"urdf\"", "needs DART, which fxsmc loads from its module: " + error);
    return nullptr;
  }
  urdf_module::LoadArgs args;
  args.text = std::move(text);
  args.path = s.path;
  args.joints = names;
  args.gravity = s.gravity;
  args.mass_scale = s.mass_scale;
  urdf_module::Loaded got;
  load_fn(args, got);
  if (got.dynamics == nullptr) {
    v.fail("plant.urdf", "\"" + s.shown + "\"", got.error);
    return nullptr;
  }
  auto impl = std::make_unique<Impl>();
  impl->dyn = std::move(got.dynamics);
  impl->names = std::move(names);
  impl->damping = std::move(got.damping);
  impl->friction = std::move(got.friction);
  impl->n = static_cast<int>(impl->names.size());
  constexpr double kInf = std::numeric_limits<double>::infinity();
  for (const std::string& j : impl->names) {
    const auto it = limits.find(j);
    impl->lower.push_back(it == limits.end() ? -kInf : it->second.first);
    impl->upper.push_back(it == limits.end() ? kInf : it->second.second);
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
UrdfRobot::UrdfRobot(const UrdfRobot& o)
    : impl_(std::make_unique<Impl>(Impl{o.impl_->dyn->clone(), o.impl_->names, o.impl_->damping,
                                        o.impl_->friction, o.impl_->lower, o.impl_->upper,
                                        o.impl_->n})) {}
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
const std::vector<double>& UrdfRobot::urdf_lower() const noexcept { return impl_->lower; }
const std::vector<double>& UrdfRobot::urdf_upper() const noexcept { return impl_->upper; }

void UrdfRobot::forward_dynamics(const double* q, const double* qd, const double* tau,
                                 double* qdd) const noexcept {
  impl_->dyn->forward_dynamics(q, qd, tau, qdd);
}
void UrdfRobot::inverse_dynamics(const double* q, const double* qd, const double* qdd,
                                 double* tau) const noexcept {
  impl_->dyn->inverse_dynamics(q, qd, qdd, tau);
}
void UrdfRobot::mass_matrix(const double* q, double* m) const noexcept {
  impl_->dyn->mass_matrix(q, m);
}
void UrdfRobot::bias(const double* q, const double* qd, double* h) const noexcept {
  impl_->dyn->bias(q, qd, h);
}
void UrdfRobot::coriolis(const double* q, const double* qd, double* c) const noexcept {
  impl_->dyn->coriolis(q, qd, c);
}
void UrdfRobot::gravity(const double* q, double* g) const noexcept { impl_->dyn->gravity(q, g); }
double UrdfRobot::energy(const double* q, const double* qd) const noexcept {
  return impl_->dyn->energy(q, qd);
}

}  // namespace fxsmc
