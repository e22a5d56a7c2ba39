#include "fxsmc/io/schema.hpp"
#include "fxsmc/io/json.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>

namespace fxsmc {

Gains table1_gains(Method m) noexcept {
  Gains g;  // FFSMC column; FTSMC and OFSMC differ in a, b, iota, r only (Table 1)
  if (m == Method::kFtsmc) {
    g.a = {14, 14, 30, 10};
    g.b = {14, 14, 30, 10};
  } else if (m == Method::kOfsmc) {
    g.a = {35, 35, 30, 10};
    g.b = {35, 35, 30, 10};
    g.iota = {1.0, 1.0};
    g.r = {1.0, 1.0};
  }
  return g;
}

RunConfig default_config(Method m) {
  RunConfig c;
  c.controller.method = m;
  c.controller.gains = table1_gains(m);
  c.two_link.gains = {c.controller.gains, c.controller.gains};
  c.initial.xhat11 = c.initial.xhat2;
  return c;
}

namespace {

constexpr std::string_view kBadName = "is not one of the accepted names";
constexpr std::string_view kBadLength = "has the wrong number of elements";

// Enum names, in the order the messages list them (core/enum_names.hpp, declared with each enum).
constexpr auto kMethods = enum_choices<Method>();
constexpr auto kIntegrators = enum_choices<Integrator>();
constexpr auto kDerivatives = enum_choices<DerivativeSource>();
constexpr auto kModes = enum_choices<ControllerMode>();
constexpr auto kSwitchings = enum_choices<Switching>();
constexpr auto kPlants = enum_choices<PlantKind>();
constexpr auto kEntries = enum_choices<DisturbanceEntry>();
constexpr auto kReferences = enum_choices<ReferenceKind>();
const std::array<std::string_view, 1> kSinusoid{"sinusoid"};
constexpr auto kDiscretisations = enum_choices<LevantDiscretisation>();
constexpr auto kNoises = enum_choices<NoiseKind>();
constexpr auto kUrdfNominals = enum_choices<UrdfNominal>();
constexpr auto kUrdfLimits = enum_choices<UrdfLimits>();

template <class T, std::size_t N>
std::vector<T> vec(const std::array<T, N>& a) {
  return {a.begin(), a.end()};
}
template <class T>
std::vector<T> vec(const std::vector<T>& a) {
  return a;
}
// A per-joint array of plant.model = "urdf": any length (validate() checks it against the
// URDF's joint count).
template <class T>
std::string_view store(std::vector<T>& out, const KeyValue& v) {
  out = std::get<std::vector<T>>(v);
  return {};
}
template <class T, std::size_t N>
std::string_view store(std::array<T, N>& out, const KeyValue& v) {
  const auto& x = std::get<std::vector<T>>(v);
  if (x.size() != N) return kBadLength;
  std::copy(x.begin(), x.end(), out.begin());
  return {};
}
const std::string& text(const KeyValue& v) { return std::get<std::string>(v); }

}  // namespace

// The macros paste member paths (c.path), which cannot be parenthesised.
// NOLINTBEGIN(bugprone-macro-parentheses)
// Accessors: FXSMC_KEY_<type>(member path of RunConfig) expands to `.get = ..., .set = ...`.
#define FXSMC_KEY_SCALAR(T, path)                                  \
  .get = [](const RunConfig& c) -> KeyValue { return c.path; },    \
  .set = [](RunConfig& c, const KeyValue& v) -> std::string_view { \
    c.path = std::get<T>(v);                                       \
    return {};                                                     \
  }
#define FXSMC_KEY_F(path) FXSMC_KEY_SCALAR(double, path)
#define FXSMC_KEY_I(path) FXSMC_KEY_SCALAR(int, path)
#define FXSMC_KEY_B(path) FXSMC_KEY_SCALAR(bool, path)
#define FXSMC_KEY_S(path) FXSMC_KEY_SCALAR(std::string, path)
#define FXSMC_KEY_A(path)                                            \
  .get = [](const RunConfig& c) -> KeyValue { return vec(c.path); }, \
  .set = [](RunConfig& c, const KeyValue& v) -> std::string_view { return store(c.path, v); }
// A per-joint array of two-link: element i is member `m` of joint i's struct `aos[i]`.
#define FXSMC_KEY_J(aos, m)                                        \
  .get = [](const RunConfig& c) -> KeyValue {                      \
    return std::vector<double>{c.aos[0].m, c.aos[1].m};            \
  },                                                               \
  .set = [](RunConfig& c, const KeyValue& v) -> std::string_view { \
    const auto& x = std::get<std::vector<double>>(v);              \
    if (x.size() != 2) return kBadLength;                          \
    c.aos[0].m = x[0];                                             \
    c.aos[1].m = x[1];                                             \
    return {};                                                     \
  }
#define FXSMC_KEY_SA(path)                                         \
  .get = [](const RunConfig& c) -> KeyValue { return c.path; },    \
  .set = [](RunConfig& c, const KeyValue& v) -> std::string_view { \
    c.path = std::get<std::vector<std::string>>(v);                \
    return {};                                                     \
  }
#define FXSMC_KEY_E(to_name, parse, path)                                             \
  .get = [](const RunConfig& c) -> KeyValue { return std::string(to_name(c.path)); }, \
  .set = [](RunConfig& c, const KeyValue& v) -> std::string_view {                    \
    return parse(text(v), c.path) ? std::string_view{} : kBadName;                    \
  }

namespace {

using S = KeyScope;
using T = KeyType;

// [jointN.gains] follow [gains]: `follow` is "gains." there and "" for [gains] itself.
#define FXSMC_FOLLOWS(follow, x) \
  (sizeof(follow) == 1 ? std::string_view() : std::string_view(follow x))
// The [gains] keys (eq. 12-15, Table 1), for `[gains]` and for `[jointN.gains]` of two-link.
#define FXSMC_GAIN_KEYS(pre, sc, g, follow)                                                   \
  ConfigKey{.name = pre "a",                                                                  \
            .type = T::kFloatArray,                                                           \
            .length = 4,                                                                      \
            .scope = sc,                                                                      \
            .rule = "each > 0 (eq. 12)",                                                      \
            .help = "a_1..a_4 of A_j(rho) = a_j rho^(p_j/q_j)",                               \
            .follows = FXSMC_FOLLOWS(follow, "a"),                                            \
            FXSMC_KEY_A(g.a),                                                                 \
            .explore = Explore{0.1, 100.0, true, 0}},                                         \
      ConfigKey{.name = pre "b",                                                              \
                .type = T::kFloatArray,                                                       \
                .length = 4,                                                                  \
                .scope = sc,                                                                  \
                .rule = "each > 0 (eq. 12)",                                                  \
                .help = "b_1..b_4 of B_j(rho) = b_j rho^(m_j/n_j) (FTSMC does not use them)", \
                .follows = FXSMC_FOLLOWS(follow, "b"),                                        \
                FXSMC_KEY_A(g.b),                                                             \
                .explore = Explore{0.1, 100.0, true, 0}},                                     \
      ConfigKey{.name = pre "p",                                                              \
                .type = T::kIntArray,                                                         \
                .length = 4,                                                                  \
                .scope = sc,                                                                  \
                .rule = "odd, 0 < p_j < q_j (Remark 7)",                                      \
                .help = "numerators of p_j/q_j",                                              \
                .follows = FXSMC_FOLLOWS(follow, "p"),                                        \
                FXSMC_KEY_A(g.p),                                                             \
                .explore = Explore{1, 201, false, 2}},                                        \
      ConfigKey{.name = pre "q",                                                              \
                .type = T::kIntArray,                                                         \
                .length = 4,                                                                  \
                .scope = sc,                                                                  \
                .rule = "odd (Remark 7)",                                                     \
                .help = "denominators of p_j/q_j",                                            \
                .follows = FXSMC_FOLLOWS(follow, "q"),                                        \
                FXSMC_KEY_A(g.q),                                                             \
                .explore = Explore{1, 201, false, 2}},                                        \
      ConfigKey{.name = pre "m",                                                              \
                .type = T::kIntArray,                                                         \
                .length = 4,                                                                  \
                .scope = sc,                                                                  \
                .rule = "odd, n_j < m_j < 2 n_j (Remark 7)",                                  \
                .help = "numerators of m_j/n_j",                                              \
                .follows = FXSMC_FOLLOWS(follow, "m"),                                        \
                FXSMC_KEY_A(g.m),                                                             \
                .explore = Explore{1, 301, false, 2}},                                        \
      ConfigKey{.name = pre "n",                                                              \
                .type = T::kIntArray,                                                         \
                .length = 4,                                                                  \
                .scope = sc,                                                                  \
                .rule = "odd, positive (Remark 7)",                                           \
                .help = "denominators of m_j/n_j",                                            \
                .follows = FXSMC_FOLLOWS(follow, "n"),                                        \
                FXSMC_KEY_A(g.n),                                                             \
                .explore = Explore{1, 201, false, 2}},                                        \
      ConfigKey{.name = pre "iota",                                                           \
                .type = T::kFloatArray,                                                       \
                .length = 2,                                                                  \
                .scope = sc,                                                                  \
                .rule = "each > 0 (eq. 13)",                                                  \
                .help = "iota_1, iota_2 of eq. (13) (\"t_i\")",                               \
                .follows = FXSMC_FOLLOWS(follow, "iota"),                                     \
                FXSMC_KEY_A(g.iota),                                                          \
                .explore = Explore{1e-3, 10.0, true, 0}},                                     \
      ConfigKey{.name = pre "r",                                                              \
                .type = T::kFloatArray,                                                       \
                .length = 2,                                                                  \
                .scope = sc,                                                                  \
                .rule = "each > 0 (eq. 15)",                                                  \
                .help = "r_1, r_2 of the disturbance observer",                               \
                .follows = FXSMC_FOLLOWS(follow, "r"),                                        \
                FXSMC_KEY_A(g.r),                                                             \
                .explore = Explore{1e-3, 10.0, true, 0}},                                     \
      ConfigKey{.name = pre "c",                                                              \
                .type = T::kFloatArray,                                                       \
                .length = 5,                                                                  \
                .scope = sc,                                                                  \
                .rule = "each > 0 (eq. 14)",                                                  \
                .help = "c_1..c_5 of the state observer (\"c_v\")",                           \
                .follows = FXSMC_FOLLOWS(follow, "c"),                                        \
                FXSMC_KEY_A(g.c),                                                             \
                .explore = Explore{1e-6, 1.0, true, 0}},                                      \
      ConfigKey{.name = pre "beta1",                                                          \
                .type = T::kFloat,                                                            \
                .scope = sc,                                                                  \
                .rule = "0 < beta1 < 1 (eq. 13)",                                             \
                .help = "beta1 of the reaching law",                                          \
                .follows = FXSMC_FOLLOWS(follow, "beta1"),                                    \
                FXSMC_KEY_F(g.beta1),                                                         \
                .explore = Explore{0.01, 0.99, false, 0}},                                    \
      ConfigKey{.name = pre "beta2",                                                          \
                .type = T::kFloat,                                                            \
                .scope = sc,                                                                  \
                .rule = "beta2 > 1 (eq. 13)",                                                 \
                .help = "beta2 of the reaching law",                                          \
                .follows = FXSMC_FOLLOWS(follow, "beta2"),                                    \
                FXSMC_KEY_F(g.beta2),                                                         \
                .explore = Explore{1.01, 3.0, false, 0}},                                     \
      ConfigKey {                                                                             \
    .name = pre "singularity_eps", .type = T::kFloat, .scope = sc, .rule = "> 0",             \
    .help = "|e1| floor inside dA1/dt (interp-9, not in the paper)",                          \
    .follows = FXSMC_FOLLOWS(follow, "singularity_eps"), FXSMC_KEY_F(g.singularity_eps),      \
    .explore = Explore {                                                                      \
      1e-12, 1e-3, true, 0                                                                    \
    }                                                                                         \
  }

// NOLINTEND(bugprone-macro-parentheses)

const std::array kKeys{
    ConfigKey{.name = "method",
              .type = T::kEnum,
              .scope = S::kAll,
              .help = "the controller: FFSMC (eq. 12-15), FTSMC (eq. 25-28) or OFSMC (Remark 5)",
              .choices = kMethods,
              FXSMC_KEY_E(to_string, parse_method, controller.method),
              .structural = true},
    // [simulation]
    ConfigKey{.name = "simulation.t0",
              .type = T::kFloat,
              .scope = S::kAll,
              .unit = "s",
              .help = "start time",
              FXSMC_KEY_F(sim.t0),
              .structural = true},
    ConfigKey{.name = "simulation.t_final",
              .type = T::kFloat,
              .scope = S::kAll,
              .unit = "s",
              .rule = "> t0 and > 0",
              .help = "end time t_f (the paper never states it, interp-6)",
              FXSMC_KEY_F(sim.t_final),
              .explore = Explore{1.0, 30.0, false, 0}},
    ConfigKey{.name = "simulation.step",
              .type = T::kFloat,
              .scope = S::kAll,
              .unit = "s",
              .rule = "> 0, divides t_final - t0, at most 1e7 steps",
              .help = "fixed step (Section 5: ode4, 0.001)",
              FXSMC_KEY_F(sim.step),
              .explore = Explore{1e-4, 1e-2, true, 0},
              .structural = true},
    ConfigKey{.name = "simulation.max_abs",
              .type = T::kFloat,
              .scope = S::kAll,
              .rule = "> 0",
              .help = "a state or output beyond this magnitude counts as diverged",
              FXSMC_KEY_F(sim.max_abs),
              .structural = true},
    ConfigKey{.name = "simulation.integrator",
              .type = T::kEnum,
              .scope = S::kAll,
              .help = "rk4 = ode4 (the paper), euler",
              .choices = kIntegrators,
              FXSMC_KEY_E(to_string, parse_integrator, sim.integrator),
              .structural = true},
    ConfigKey{.name = "simulation.derivatives",
              .type = T::kEnum,
              .scope = S::kAll,
              .rule = "not \"oracle\" in sampled mode; \"known-input\" in sampled mode only",
              .help = "where the controller's x1', x1'' come from (interp-7); oracle reads the "
                      "true x2 and d (a diagnostic); absent: known-input in sampled mode (one "
                      "joint), backward-difference otherwise",
              .choices = kDerivatives,
              FXSMC_KEY_E(to_string, parse_derivative_source, controller.derivatives),
              .structural = true},
    ConfigKey{.name = "simulation.controller_mode",
              .type = T::kEnum,
              .scope = S::kAll,
              .help = "continuous: the controller in every RK4 stage (Simulink fixed-step); "
                      "sampled: zero-order hold at simulation.sample_time",
              .choices = kModes,
              FXSMC_KEY_E(to_string, parse_enum, sim.mode),
              .structural = true},
    ConfigKey{.name = "simulation.sample_time",
              .type = T::kFloat,
              .scope = S::kAll,
              .unit = "s",
              .rule = "a whole multiple of simulation.step; sampled mode only",
              .help = "controller period in sampled mode; 0 = simulation.step",
              FXSMC_KEY_F(sim.sample_time),
              .explore = Explore{1e-4, 5e-2, true, 0}},
    ConfigKey{.name = "simulation.switching",
              .type = T::kEnum,
              .scope = S::kAll,
              .rule = "\"implicit\" in sampled mode only",
              .help = "sampled mode: the switching terms (OFSMC's reaching law, Q sign(sigma), "
                      "u1', h1) by forward Euler over a sample (explicit) or solved at its end "
                      "with the designer's model (implicit, docs/discretisation.md); absent: "
                      "implicit in sampled mode (every derivative source), explicit in "
                      "continuous mode",
              .choices = kSwitchings,
              FXSMC_KEY_E(to_string, parse_enum, sim.switching)},
    // [gains]: the default is the method's column of Table 1.
    FXSMC_GAIN_KEYS("gains.", S::kAll, controller.gains, ""),
    // [plant]
    ConfigKey{.name = "plant.model",
              .type = T::kEnum,
              .scope = S::kAll,
              .help = "manipulator (eq. 31-36), expression (docs/plants.md), two-link or urdf "
                      "(docs/robots.md)",
              .choices = kPlants,
              FXSMC_KEY_E(to_string, parse_enum, plant_kind),
              .structural = true},
    ConfigKey{.name = "plant.g_min",
              .type = T::kFloat,
              .scope = S::kAll,
              .rule = ">= 0",
              .help = "|g| <= g_min stops the run (eq. 8: g invertible)",
              FXSMC_KEY_F(sim.g_min),
              .structural = true},
    ConfigKey{.name = "plant.J",
              .type = T::kFloat,
              .scope = S::kManipulator,
              .unit = "kg m^2",
              .rule = "> 0 (g = 1/J, eq. 8)",
              .help = "rotation inertia, eq. (32)",
              FXSMC_KEY_F(plant.J),
              .explore = Explore{0.1, 10.0, true, 0}},
    ConfigKey{.name = "plant.B",
              .type = T::kFloat,
              .scope = S::kManipulator,
              .unit = "N m s/rad",
              .rule = ">= 0",
              .help = "damping, eq. (32)",
              FXSMC_KEY_F(plant.B),
              .explore = Explore{0.0, 10.0, false, 0}},
    ConfigKey{.name = "plant.MGL",
              .type = T::kFloat,
              .scope = S::kManipulator,
              .unit = "kg m^2/s^2",
              .help = "M G L, eq. (32)",
              FXSMC_KEY_F(plant.MGL),
              .explore = Explore{0.0, 50.0, false, 0}},
    ConfigKey{.name = "plant.eta",
              .type = T::kFloat,
              .scope = S::kManipulator,
              .unit = "rad/s",
              .rule = "> 0 (Assumption 1)",
              .help = "bound on |x2| (Table 1)",
              FXSMC_KEY_F(plant.eta),
              .explore = Explore{0.1, 10.0, true, 0}},
    ConfigKey{.name = "plant.d_dot_bound",
              .type = T::kFloat,
              .scope = S::kManipulator,
              .rule = ">= 0 (eq. 36)",
              .help = "|d'| bound in delta2 (interp-5)",
              FXSMC_KEY_F(plant.d_dot_bound),
              .explore = Explore{0.1, 10.0, true, 0}},
    ConfigKey{.name = "plant.d_norm_gain",
              .type = T::kFloat,
              .scope = S::kManipulator,
              .help = "d = d_norm_gain ||x|| + d_sin_amp sin(d_sin_freq t), eq. (35)",
              FXSMC_KEY_F(plant.d_norm_gain),
              .explore = Explore{0.0, 1.0, false, 0}},
    ConfigKey{.name = "plant.d_sin_amp",
              .type = T::kFloat,
              .scope = S::kManipulator,
              .unit = "N m",
              .help = "eq. (35)",
              FXSMC_KEY_F(plant.d_sin_amp),
              .explore = Explore{0.0, 1.0, false, 0}},
    ConfigKey{.name = "plant.d_sin_freq",
              .type = T::kFloat,
              .scope = S::kManipulator,
              .unit = "rad/s",
              .rule = ">= 0",
              .help = "eq. (35)",
              FXSMC_KEY_F(plant.d_sin_freq),
              .explore = Explore{0.1, 100.0, true, 0}},
    ConfigKey{.name = "plant.disturbance_entry",
              .type = T::kEnum,
              .scope = S::kManipulator,
              .help = "eq33: x2' = f + g u + d; eq31: d enters as a torque (interp-4)",
              .choices = kEntries,
              FXSMC_KEY_E(to_string, parse_enum, plant.entry),
              .structural = true},
    ConfigKey{.name = "plant.f",
              .type = T::kExpression,
              .scope = S::kExpressionPlant,
              .help = "f(t, x1, x2) of eq. (8)",
              .required = "when plant.model = \"expression\" (f in t, x1, x2)",
              FXSMC_KEY_S(expression_plant.f)},
    ConfigKey{.name = "plant.g",
              .type = T::kExpression,
              .scope = S::kExpressionPlant,
              .rule = "|g| > plant.g_min (eq. 8)",
              .help = "g(t, x1) of eq. (8)",
              .required = "when plant.model = \"expression\" (g in t, x1)",
              FXSMC_KEY_S(expression_plant.g)},
    ConfigKey{.name = "plant.d",
              .type = T::kExpression,
              .scope = S::kExpressionPlant,
              .help = "d(t, x1, x2), the true disturbance (plant only)",
              .required = "when plant.model = \"expression\" (d in t, x1, x2)",
              FXSMC_KEY_S(expression_plant.d)},
    ConfigKey{.name = "plant.delta1",
              .type = T::kExpression,
              .scope = S::kExpressionPlant,
              .help = "delta1(t, x1, xhat2) of Assumption 2",
              .required = "when plant.model = \"expression\" (delta1 in t, x1, xhat2)",
              FXSMC_KEY_S(expression_plant.delta1)},
    ConfigKey{.name = "plant.delta2",
              .type = T::kExpression,
              .scope = S::kExpressionPlant,
              .help = "delta2(t, x1, xhat2) of Assumption 2",
              .required = "when plant.model = \"expression\" (delta2 in t, x1, xhat2)",
              FXSMC_KEY_S(expression_plant.delta2)},
    ConfigKey{.name = "plant.eta",
              .type = T::kFloat,
              .scope = S::kExpressionPlant,
              .unit = "rad/s",
              .rule = "> 0 (Assumption 1)",
              .help = "bound on |x2|",
              FXSMC_KEY_F(expression_plant.eta),
              .explore = Explore{0.1, 10.0, true, 0}},
    ConfigKey{.name = "plant.m",
              .type = T::kFloatArray,
              .length = 2,
              .scope = S::kTwoLink,
              .unit = "kg",
              .rule = "> 0",
              .help = "link masses",
              FXSMC_KEY_A(two_link.params.m)},
    ConfigKey{.name = "plant.l",
              .type = T::kFloatArray,
              .length = 2,
              .scope = S::kTwoLink,
              .unit = "m",
              .rule = "> 0",
              .help = "link lengths",
              FXSMC_KEY_A(two_link.params.l)},
    ConfigKey{.name = "plant.lc",
              .type = T::kFloatArray,
              .length = 2,
              .scope = S::kTwoLink,
              .unit = "m",
              .rule = "in [0, plant.l]",
              .help = "joint to centre of mass",
              FXSMC_KEY_A(two_link.params.lc)},
    ConfigKey{.name = "plant.I",
              .type = T::kFloatArray,
              .length = 2,
              .scope = S::kTwoLink,
              .unit = "kg m^2",
              .rule = ">= 0; m lc^2 + I > 0",
              .help = "link inertia about its centre of mass",
              FXSMC_KEY_A(two_link.params.I)},
    ConfigKey{.name = "plant.damping",
              .type = T::kFloatArray,
              .length = 2,
              .scope = S::kTwoLink,
              .unit = "N m s/rad",
              .rule = ">= 0",
              .help = "viscous joint friction",
              FXSMC_KEY_A(two_link.params.damping)},
    ConfigKey{.name = "plant.gravity",
              .type = T::kFloat,
              .scope = S::kTwoLink,
              .unit = "m/s^2",
              .rule = ">= 0",
              .help = "0: horizontal plane",
              FXSMC_KEY_F(two_link.params.gravity)},
    ConfigKey{.name = "plant.nominal_q2",
              .type = T::kFloat,
              .scope = S::kTwoLink,
              .unit = "rad",
              .help = "elbow angle of the nominal (designer's) model",
              FXSMC_KEY_F(two_link.params.nominal_q2)},
    ConfigKey{.name = "plant.eta",
              .type = T::kFloatArray,
              .length = 2,
              .scope = S::kTwoLink,
              .unit = "rad/s",
              .rule = "> 0 (Assumption 1)",
              .help = "|q_i'| bounds",
              FXSMC_KEY_A(two_link.params.eta),
              .explore = Explore{0.1, 10.0, true, 0}},
    ConfigKey{.name = "plant.d_dot_bound",
              .type = T::kFloatArray,
              .length = 2,
              .scope = S::kTwoLink,
              .rule = ">= 0 (eq. 36)",
              .help = "|d'| term of delta2",
              FXSMC_KEY_A(two_link.params.d_dot_bound),
              .explore = Explore{0.1, 10.0, true, 0}},
    ConfigKey{.name = "plant.d_norm_gain",
              .type = T::kFloatArray,
              .length = 2,
              .scope = S::kTwoLink,
              .help = "torque d_norm_gain ||(q_i, q_i')||, eq. (35) form",
              FXSMC_KEY_A(two_link.params.d_norm_gain),
              .explore = Explore{0.0, 1.0, false, 0}},
    ConfigKey{.name = "plant.d_sin_amp",
              .type = T::kFloatArray,
              .length = 2,
              .scope = S::kTwoLink,
              .unit = "N m",
              .help = "torque d_sin_amp sin(d_sin_freq t)",
              FXSMC_KEY_A(two_link.params.d_sin_amp),
              .explore = Explore{0.0, 1.0, false, 0}},
    ConfigKey{.name = "plant.d_sin_freq",
              .type = T::kFloatArray,
              .length = 2,
              .scope = S::kTwoLink,
              .unit = "rad/s",
              .rule = ">= 0",
              .help = "eq. (35) form",
              FXSMC_KEY_A(two_link.params.d_sin_freq),
              .explore = Explore{0.1, 100.0, true, 0}},
    // plant.model = "urdf" (docs/robots.md): arrays have one element per controlled joint; an
    // empty array (the default) gives every joint the value in its help.
    ConfigKey{.name = "plant.urdf",
              .type = T::kString,
              .scope = S::kUrdf,
              .rule = "a readable URDF file",
              .help = "the robot's URDF, relative to the configuration file's folder",
              .required = "when plant.model = \"urdf\" (the robot's URDF file)",
              FXSMC_KEY_S(urdf.file)},
    ConfigKey{.name = "plant.joints",
              .type = T::kStringArray,
              .scope = S::kUrdf,
              .rule = "revolute, continuous or prismatic joints of the URDF, each once",
              .help = "joints to control, in state order; the others are locked at their zero "
                      "(empty: every movable joint in file order)",
              FXSMC_KEY_SA(urdf.joints)},
    ConfigKey{.name = "plant.gravity",
              .type = T::kFloatArray,
              .length = 3,
              .scope = S::kUrdf,
              .unit = "m/s^2",
              .rule = "finite",
              .help = "gravity in the URDF's world frame",
              FXSMC_KEY_A(urdf.gravity)},
    ConfigKey{.name = "plant.damping",
              .type = T::kFloatArray,
              .scope = S::kUrdf,
              .unit = "N m s/rad",
              .rule = ">= 0",
              .help = "viscous joint friction B_i, also in the nominal f_i (empty: the URDF's "
                      "<dynamics damping>)",
              FXSMC_KEY_A(urdf.damping)},
    ConfigKey{.name = "plant.coulomb",
              .type = T::kFloatArray,
              .scope = S::kUrdf,
              .unit = "N m",
              .rule = ">= 0",
              .help = "Coulomb friction F_i sign(dq_i) (empty: the URDF's <dynamics friction>)",
              FXSMC_KEY_A(urdf.coulomb)},
    ConfigKey{.name = "plant.tau_d",
              .type = T::kStringArray,
              .scope = S::kUrdf,
              .unit = "N m",
              .rule = "expressions in t, q_i, dq_i (i: the joint's number)",
              .help = "external torque per joint, the truth (empty: none)",
              FXSMC_KEY_SA(urdf.tau_d)},
    ConfigKey{.name = "plant.delta1",
              .type = T::kStringArray,
              .scope = S::kUrdf,
              .unit = "rad/s^2",
              .rule = "expressions in t, x1, xhat2, non-negative (Assumption 2)",
              .help = "delta1_i >= |f_i(t, xhat) - f_i(t, x)| per joint (empty: derived from the "
                      "nominal model, eq. 36's form)",
              FXSMC_KEY_SA(urdf.delta1)},
    ConfigKey{.name = "plant.delta2",
              .type = T::kStringArray,
              .scope = S::kUrdf,
              .unit = "rad/s^3",
              .rule = "expressions in t, x1, xhat2, non-negative (Assumption 2)",
              .help = "delta2_i >= |f_i'(t, xhat) - f_i'(t, x)| per joint (empty: derived from "
                      "the nominal model, eq. 36's form)",
              FXSMC_KEY_SA(urdf.delta2)},
    ConfigKey{.name = "plant.eta",
              .type = T::kFloatArray,
              .scope = S::kUrdf,
              .unit = "rad/s",
              .rule = "> 0 (Assumption 1)",
              .help = "bound on |dq_i| (empty: 1)",
              FXSMC_KEY_A(urdf.eta),
              .explore = Explore{0.1, 10.0, true, 0}},
    ConfigKey{.name = "plant.d_dot_bound",
              .type = T::kFloatArray,
              .scope = S::kUrdf,
              .rule = ">= 0 (eq. 36)",
              .help = "|d'| term of delta2, eq. (36) form (empty: 1.1)",
              FXSMC_KEY_A(urdf.d_dot_bound),
              .explore = Explore{0.1, 10.0, true, 0}},
    ConfigKey{.name = "plant.nominal_q",
              .type = T::kFloatArray,
              .scope = S::kUrdf,
              .unit = "rad",
              .rule = "finite",
              .help = "configuration qbar of the nominal models Jbar_i = 1/[M(qbar)^-1]_ii "
                      "(empty: 0)",
              FXSMC_KEY_A(urdf.nominal_q)},
    ConfigKey{.name = "plant.nominal",
              .type = T::kEnum,
              .scope = S::kUrdf,
              .help = "the controllers' model: fixed (decoupled, at plant.nominal_q), diagonal "
                      "or computed-torque (DART's Mhat, hhat at the measured q and the "
                      "observers' xhat2; docs/robots.md)",
              .choices = kUrdfNominals,
              FXSMC_KEY_E(to_string, parse_urdf_nominal, urdf.nominal)},
    ConfigKey{.name = "plant.nominal_scale",
              .type = T::kFloat,
              .scope = S::kUrdf,
              .rule = "> 0",
              .help = "every link's mass and inertia x this in the controllers' model only (a "
                      "model error; 1: exact)",
              FXSMC_KEY_F(urdf.nominal_scale)},
    ConfigKey{.name = "plant.limits",
              .type = T::kEnum,
              .scope = S::kUrdf,
              .help = "the URDF's <limit lower upper> in the true dynamics: ignore (not applied), "
                      "spring (past a limit, -k penetration - b q', never pulling outwards)",
              .choices = kUrdfLimits,
              FXSMC_KEY_E(to_string, parse_urdf_limits, urdf.limits)},
    ConfigKey{.name = "plant.limit_stiffness",
              .type = T::kFloat,
              .scope = S::kUrdf,
              .unit = "N m/rad",
              .rule = "> 0 with plant.limits = \"spring\" (required there), else unused",
              .help = "k of the joint-limit spring",
              FXSMC_KEY_F(urdf.limit_stiffness)},
    ConfigKey{.name = "plant.limit_damping",
              .type = T::kFloat,
              .scope = S::kUrdf,
              .unit = "N m s/rad",
              .rule = ">= 0",
              .help = "b of the joint-limit spring (acts only past a limit)",
              FXSMC_KEY_F(urdf.limit_damping)},
    // [jointN.gains]: default = the [gains] value (Table 1 of the method unless given).
    FXSMC_GAIN_KEYS("joint1.gains.", S::kTwoLink, two_link.gains[0], "gains."),
    FXSMC_GAIN_KEYS("joint2.gains.", S::kTwoLink, two_link.gains[1], "gains."),
    ConfigKey{.name = "reference.amplitude",
              .type = T::kFloatArray,
              .length = 2,
              .scope = S::kTwoLink,
              .unit = "rad",
              .help = "q_id = offset + amplitude cos(omega t + phase)",
              FXSMC_KEY_J(two_link.reference, amplitude),
              .explore = Explore{0.0, 3.0, false, 0}},
    ConfigKey{.name = "reference.omega",
              .type = T::kFloatArray,
              .length = 2,
              .scope = S::kTwoLink,
              .unit = "rad/s",
              .rule = ">= 0",
              .help = "per joint",
              FXSMC_KEY_J(two_link.reference, omega),
              .explore = Explore{0.1, 10.0, true, 0}},
    ConfigKey{.name = "reference.phase",
              .type = T::kFloatArray,
              .length = 2,
              .scope = S::kTwoLink,
              .unit = "rad",
              .help = "per joint",
              FXSMC_KEY_J(two_link.reference, phase),
              .explore = Explore{-3.15, 3.15, false, 0}},
    ConfigKey{.name = "reference.offset",
              .type = T::kFloatArray,
              .length = 2,
              .scope = S::kTwoLink,
              .unit = "rad",
              .help = "per joint",
              FXSMC_KEY_J(two_link.reference, offset),
              .explore = Explore{-3.0, 3.0, false, 0}},
    ConfigKey{.name = "reference.amplitude",
              .type = T::kFloatArray,
              .scope = S::kUrdf,
              .unit = "rad",
              .help = "per joint (empty: 0)",
              FXSMC_KEY_A(urdf.amplitude),
              .explore = Explore{0.0, 3.0, false, 0}},
    ConfigKey{.name = "reference.omega",
              .type = T::kFloatArray,
              .scope = S::kUrdf,
              .unit = "rad/s",
              .rule = ">= 0",
              .help = "per joint (empty: 0)",
              FXSMC_KEY_A(urdf.omega),
              .explore = Explore{0.1, 10.0, true, 0}},
    ConfigKey{.name = "reference.phase",
              .type = T::kFloatArray,
              .scope = S::kUrdf,
              .unit = "rad",
              .help = "per joint (empty: 0)",
              FXSMC_KEY_A(urdf.phase),
              .explore = Explore{-3.15, 3.15, false, 0}},
    ConfigKey{.name = "reference.offset",
              .type = T::kFloatArray,
              .scope = S::kUrdf,
              .unit = "rad",
              .help = "per joint (empty: 0)",
              FXSMC_KEY_A(urdf.offset),
              .explore = Explore{-3.0, 3.0, false, 0}},
    ConfigKey{.name = "constants",
              .type = T::kConstants,
              .scope = S::kAll,
              .rule = "identifiers, not a variable or built-in name; finite numbers",
              .help = "[constants] name = number, usable in every expression",
              .get = [](const RunConfig&) -> KeyValue { return std::string(); },
              .set = [](RunConfig&, const KeyValue&) -> std::string_view { return {}; },
              .structural_value = [](const RunConfig& c) -> KeyValue {
                // one reference per batch: an expression reference's constants
                std::vector<std::string> v;
                if (c.reference_kind != ReferenceKind::kExpression) return v;
                for (const auto& [name, value] : c.expression_reference.constants)
                  v.push_back(fmt::format("{}={}", name, value));
                return v;
              }},
    // [reference]
    ConfigKey{.name = "reference.model",
              .type = T::kEnum,
              .scope = S::kTwoLink,
              .help = "per joint q_id = offset + amplitude cos(omega t + phase)",
              .choices = kSinusoid,
              .get = [](const RunConfig&) -> KeyValue { return std::string("sinusoid"); },
              .set = [](RunConfig&, const KeyValue&) -> std::string_view { return {}; },
              .structural = true},
    ConfigKey{.name = "reference.model",
              .type = T::kEnum,
              .scope = S::kUrdf,
              .help = "per joint q_id = offset + amplitude cos(omega t + phase)",
              .choices = kSinusoid,
              .get = [](const RunConfig&) -> KeyValue { return std::string("sinusoid"); },
              .set = [](RunConfig&, const KeyValue&) -> std::string_view { return {}; },
              .structural = true},
    ConfigKey{.name = "reference.model",
              .type = T::kEnum,
              .scope = S::kManipulator,
              .help = "paper: x1d = amplitude cos(omega t + phase), eq. (35); expression: in t",
              .choices = kReferences,
              FXSMC_KEY_E(to_string, parse_enum, reference_kind),
              .structural = true},
    ConfigKey{.name = "reference.model",
              .type = T::kEnum,
              .scope = S::kExpressionPlant,
              .help = "paper: x1d = amplitude cos(omega t + phase), eq. (35); expression: in t",
              .choices = kReferences,
              .required = "when plant.model = \"expression\": a plant of your own has no default "
                          "reference; give reference.model = \"expression\" with reference.x1d, "
                          "reference.x2d and reference.x2d_dot in t (docs/plants.md), or "
                          "reference.model = \"paper\" for eq. (35)'s cos t",
              FXSMC_KEY_E(to_string, parse_enum, reference_kind),
              .structural = true},
    ConfigKey{.name = "reference.amplitude",
              .type = T::kFloat,
              .scope = S::kPaperReference,
              .unit = "rad",
              .rule = "|amplitude| <= simulation.max_abs",
              .help = "eq. (35)",
              FXSMC_KEY_F(reference.amplitude),
              .explore = Explore{0.0, 3.0, false, 0},
              .structural = true},
    ConfigKey{.name = "reference.omega",
              .type = T::kFloat,
              .scope = S::kPaperReference,
              .unit = "rad/s",
              .rule = ">= 0",
              .help = "eq. (35)",
              FXSMC_KEY_F(reference.omega),
              .explore = Explore{0.1, 10.0, true, 0},
              .structural = true},
    ConfigKey{.name = "reference.phase",
              .type = T::kFloat,
              .scope = S::kPaperReference,
              .unit = "rad",
              .help = "eq. (35)",
              FXSMC_KEY_F(reference.phase),
              .explore = Explore{-3.15, 3.15, false, 0},
              .structural = true},
    ConfigKey{.name = "reference.x1d",
              .type = T::kExpression,
              .scope = S::kExpressionReference,
              .help = "x1d(t)",
              .required = "when reference.model = \"expression\" (in t)",
              FXSMC_KEY_S(expression_reference.x1d),
              .structural = true},
    ConfigKey{.name = "reference.x2d",
              .type = T::kExpression,
              .scope = S::kExpressionReference,
              .help = "x2d(t) = x1d'",
              .required = "when reference.model = \"expression\" (in t)",
              FXSMC_KEY_S(expression_reference.x2d),
              .structural = true},
    ConfigKey{.name = "reference.x2d_dot",
              .type = T::kExpression,
              .scope = S::kExpressionReference,
              .help = "x2d'(t)",
              .required = "when reference.model = \"expression\" (in t)",
              FXSMC_KEY_S(expression_reference.x2d_dot),
              .structural = true},
    // [initial] (eq. 34); two-link: arrays [joint1, joint2].
    ConfigKey{.name = "initial.x1",
              .type = T::kFloatArray,
              .length = 2,
              .scope = S::kTwoLink,
              .unit = "rad",
              .rule = "|x| <= simulation.max_abs",
              .help = "q(0)",
              FXSMC_KEY_J(two_link.initial, x1),
              .explore = Explore{-3.0, 3.0, false, 0}},
    ConfigKey{.name = "initial.x2",
              .type = T::kFloatArray,
              .length = 2,
              .scope = S::kTwoLink,
              .unit = "rad/s",
              .help = "q'(0)",
              FXSMC_KEY_J(two_link.initial, x2),
              .explore = Explore{-3.0, 3.0, false, 0}},
    ConfigKey{.name = "initial.xhat1",
              .type = T::kFloatArray,
              .length = 2,
              .scope = S::kTwoLink,
              .help = "observer state",
              FXSMC_KEY_J(two_link.initial, xhat1),
              .explore = Explore{-3.0, 3.0, false, 0}},
    ConfigKey{.name = "initial.xhat2",
              .type = T::kFloatArray,
              .length = 2,
              .scope = S::kTwoLink,
              .help = "observer state",
              FXSMC_KEY_J(two_link.initial, xhat2),
              .explore = Explore{-3.0, 3.0, false, 0}},
    ConfigKey{.name = "initial.h",
              .type = T::kFloatArray,
              .length = 2,
              .scope = S::kTwoLink,
              .help = "disturbance observer state",
              FXSMC_KEY_J(two_link.initial, h),
              .explore = Explore{-3.0, 3.0, false, 0}},
    ConfigKey{.name = "initial.xhat11",
              .type = T::kFloatArray,
              .length = 2,
              .scope = S::kTwoLink,
              .help = "x-hat11 (estimates x2; interp-8)",
              .follows = "initial.xhat2",
              FXSMC_KEY_J(two_link.initial, xhat11)},
    ConfigKey{.name = "initial.u1",
              .type = T::kFloatArray,
              .length = 2,
              .scope = S::kTwoLink,
              .help = "integral part of u (interp-8)",
              FXSMC_KEY_J(two_link.initial, u1)},
    ConfigKey{.name = "initial.x1",
              .type = T::kFloatArray,
              .scope = S::kUrdf,
              .unit = "rad",
              .rule = "|x| <= simulation.max_abs",
              .help = "q(0) (empty: 0); the controllers' other states start at 0",
              FXSMC_KEY_A(urdf.x1),
              .explore = Explore{-3.0, 3.0, false, 0}},
    ConfigKey{.name = "initial.x2",
              .type = T::kFloatArray,
              .scope = S::kUrdf,
              .unit = "rad/s",
              .rule = "|x| <= simulation.max_abs",
              .help = "q'(0) (empty: 0)",
              FXSMC_KEY_A(urdf.x2),
              .explore = Explore{-3.0, 3.0, false, 0}},
    ConfigKey{.name = "initial.xhat1",
              .type = T::kFloatArray,
              .scope = S::kUrdf,
              .rule = "|x| <= simulation.max_abs",
              .help = "x-hat1(0) (empty: 0)",
              FXSMC_KEY_A(urdf.xhat1),
              .explore = Explore{-3.0, 3.0, false, 0}},
    ConfigKey{.name = "initial.xhat2",
              .type = T::kFloatArray,
              .scope = S::kUrdf,
              .rule = "|x| <= simulation.max_abs",
              .help = "x-hat2(0), also x-hat11(0) (empty: 0)",
              FXSMC_KEY_A(urdf.xhat2),
              .explore = Explore{-3.0, 3.0, false, 0}},
    ConfigKey{.name = "initial.x1",
              .type = T::kFloat,
              .scope = S::kSingleJoint,
              .unit = "rad",
              .rule = "|x| <= simulation.max_abs (also every other initial value)",
              .help = "x1(0), eq. (34)",
              FXSMC_KEY_F(initial.x1),
              .explore = Explore{-3.0, 3.0, false, 0}},
    ConfigKey{.name = "initial.x2",
              .type = T::kFloat,
              .scope = S::kSingleJoint,
              .unit = "rad/s",
              .help = "x2(0), eq. (34)",
              FXSMC_KEY_F(initial.x2),
              .explore = Explore{-3.0, 3.0, false, 0}},
    ConfigKey{.name = "initial.xhat1",
              .type = T::kFloat,
              .scope = S::kSingleJoint,
              .help = "x-hat1(0), eq. (34)",
              FXSMC_KEY_F(initial.xhat1),
              .explore = Explore{-3.0, 3.0, false, 0}},
    ConfigKey{.name = "initial.xhat2",
              .type = T::kFloat,
              .scope = S::kSingleJoint,
              .help = "x-hat2(0), eq. (34)",
              FXSMC_KEY_F(initial.xhat2),
              .explore = Explore{-3.0, 3.0, false, 0}},
    ConfigKey{.name = "initial.h",
              .type = T::kFloat,
              .scope = S::kSingleJoint,
              .help = "h(0), eq. (34)",
              FXSMC_KEY_F(initial.h),
              .explore = Explore{-3.0, 3.0, false, 0}},
    ConfigKey{.name = "initial.xhat11",
              .type = T::kFloat,
              .scope = S::kSingleJoint,
              .help = "x-hat11(0), not in the paper (interp-8)",
              .follows = "initial.xhat2",
              FXSMC_KEY_F(initial.xhat11)},
    ConfigKey{.name = "initial.u1",
              .type = T::kFloat,
              .scope = S::kSingleJoint,
              .help = "u1(0), not in the paper (interp-8)",
              FXSMC_KEY_F(initial.u1)},
    // [metrics]
    ConfigKey{.name = "metrics.convergence_tol",
              .type = T::kFloat,
              .scope = S::kAll,
              .rule = "> 0",
              .help = "|error| <= tol from then on counts as converged (interp-10)",
              FXSMC_KEY_F(metrics.convergence_tol),
              .explore = Explore{1e-4, 0.1, true, 0},
              .structural = true},
    ConfigKey{.name = "metrics.hf_cutoff_hz",
              .type = T::kFloat,
              .scope = S::kAll,
              .unit = "Hz",
              .rule = "> 0",
              .help = "chattering: share of power above this frequency",
              FXSMC_KEY_F(metrics.hf_cutoff_hz),
              .structural = true},
    ConfigKey{.name = "metrics.steady_from",
              .type = T::kFloat,
              .scope = S::kAll,
              .unit = "s",
              .rule = ">= 0",
              .help = "chattering indexes use t >= steady_from",
              FXSMC_KEY_F(metrics.steady_from),
              .structural = true},
    // [output]
    ConfigKey{.name = "output.every",
              .type = T::kInt,
              .scope = S::kAll,
              .rule = ">= 1",
              .help = "keep every N-th sample in the written time series (metrics use all)",
              FXSMC_KEY_I(output.decimation)},
    ConfigKey{.name = "output.decimation",
              .type = T::kInt,
              .scope = S::kAll,
              .rule = ">= 1",
              .help = "the former name of output.every",
              .alias_of = "output.every",
              FXSMC_KEY_I(output.decimation)},
    // [levant]: simulation.derivatives = "levant" (Levant's robust exact differentiator).
    ConfigKey{.name = "levant.order",
              .type = T::kInt,
              .scope = S::kAll,
              .rule = "2..5 (s2 needs x1''; Levant's coefficient table)",
              .help = "differentiator order",
              FXSMC_KEY_I(extras.levant.order)},
    ConfigKey{.name = "levant.lipschitz",
              .type = T::kFloat,
              .scope = S::kAll,
              .unit = "rad/s^(n+1)",
              .rule = "> 0",
              .help = "L bounds |x1^(order+1)|",
              FXSMC_KEY_F(extras.levant.lipschitz),
              .explore = Explore{1.0, 1e6, true, 0}},
    ConfigKey{.name = "levant.lipschitz_q",
              .type = T::kFloat,
              .scope = S::kAll,
              .rule = ">= 0",
              .help = "L of the q' differentiator; 0 = levant.lipschitz",
              FXSMC_KEY_F(extras.levant.lipschitz_q)},
    ConfigKey{.name = "levant.discretisation",
              .type = T::kEnum,
              .scope = S::kAll,
              .help = "homogeneous or euler",
              .choices = kDiscretisations,
              FXSMC_KEY_E(to_string, parse_levant_discretisation, extras.levant.discretisation)},
    // [known_input]: simulation.derivatives = "known-input" (control/known_input.hpp).
    ConfigKey{.name = "known_input.lipschitz",
              .type = T::kFloat,
              .scope = S::kAll,
              .unit = "rad/s^3",
              .rule = "> 0",
              .help = "L bounds |w'|, w = f(x2) - f(x̂2) + d the part of x1'' the controller does "
                      "not know (the paper: |d'| <= 1.1)",
              FXSMC_KEY_F(extras.known_input.lipschitz),
              .explore = Explore{0.1, 100.0, true, 0}},
    ConfigKey{.name = "known_input.noise",
              .type = T::kFloat,
              .scope = S::kAll,
              .unit = "rad",
              .rule = ">= 0",
              .help = "the bound on the x1 measurement noise the observer is designed for "
                      "(sets its accuracy bound; docs/discretisation.md)",
              FXSMC_KEY_F(extras.known_input.noise)},
    ConfigKey{
        .name = "known_input.accuracy",
        .type = T::kFloat,
        .scope = S::kAll,
        .rule = ">= 0; > 0: the derived bound 6 L max(Ts, (noise/L)^(1/3)) must not exceed it",
        .help = "largest accepted error of the unknown-part estimate; 0 = no requirement",
        FXSMC_KEY_F(extras.known_input.accuracy)},
    // [measurement]: the x1 sensor (all off by default).
    ConfigKey{.name = "measurement.noise",
              .type = T::kEnum,
              .scope = S::kAll,
              .help = "additive x1 noise",
              .choices = kNoises,
              FXSMC_KEY_E(to_string, parse_noise_kind, extras.measurement.noise),
              // a batch shares whether the sensor is active at all (noise, quantisation or
              // delay); its parameters are per lane
              .structural_value = [](const RunConfig& c) -> KeyValue {
                return c.extras.measurement.active();
              }},
    ConfigKey{.name = "measurement.noise_std",
              .type = T::kFloat,
              .scope = S::kAll,
              .unit = "rad",
              .rule = ">= 0",
              .help = "gaussian noise standard deviation",
              FXSMC_KEY_F(extras.measurement.noise_std),
              .explore = Explore{0.0, 1e-2, false, 0}},
    ConfigKey{.name = "measurement.noise_bound",
              .type = T::kFloat,
              .scope = S::kAll,
              .unit = "rad",
              .rule = ">= 0",
              .help = "uniform noise bound",
              FXSMC_KEY_F(extras.measurement.noise_bound),
              .explore = Explore{0.0, 1e-2, false, 0}},
    ConfigKey{.name = "measurement.seed",
              .type = T::kInt,
              .scope = S::kAll,
              .rule = ">= 0",
              .help = "noise seed (joint i of a multi-joint plant: seed + i - 1)",
              .get = [](const RunConfig& c) -> KeyValue {
                return static_cast<int>(c.extras.measurement.seed);
              },
              .set = [](RunConfig& c, const KeyValue& v) -> std::string_view {
                const int s = std::get<int>(v);
                if (s < 0) return "must be non-negative";
                c.extras.measurement.seed = static_cast<std::uint64_t>(s);
                return {};
              }},
    ConfigKey{.name = "measurement.counts_per_rev",
              .type = T::kInt,
              .scope = S::kAll,
              .rule = ">= 0",
              .help = "encoder counts per revolution; 0 = no quantisation",
              .get = [](const RunConfig& c) -> KeyValue {
                return static_cast<int>(c.extras.measurement.counts_per_rev);
              },
              .set = [](RunConfig& c, const KeyValue& v) -> std::string_view {
                c.extras.measurement.counts_per_rev = std::get<int>(v);
                return {};
              }},
    ConfigKey{.name = "measurement.delay_samples",
              .type = T::kInt,
              .scope = S::kAll,
              .rule = "whole samples, bounded",
              .help = "x1 sensor delay",
              FXSMC_KEY_I(extras.measurement.delay_samples),
              .explore = Explore{0, 20, false, 1}},
    // [actuator]
    ConfigKey{.name = "actuator.u_max",
              .type = T::kFloat,
              .scope = S::kAll,
              .unit = "N m",
              .rule = ">= 0",
              .help = "saturation |u| <= u_max; 0 = off",
              FXSMC_KEY_F(extras.actuator.u_max),
              .explore = Explore{0.0, 500.0, false, 0}},
    ConfigKey{.name = "actuator.anti_windup",
              .type = T::kBool,
              .scope = S::kAll,
              .help = "the observers see sat(u), u1 integrates conditionally (not the paper's)",
              FXSMC_KEY_B(extras.actuator.anti_windup),
              // a batch shares whether the laws run anti-windup (u_limit > 0); u_max is per lane
              .structural_value = [](const RunConfig& c) -> KeyValue {
                return c.controller.u_limit > 0.0;
              }},
    ConfigKey{.name = "output.mat",
              .type = T::kBool,
              .scope = S::kAll,
              .help = "also write timeseries.mat (MAT v5, the CSV's columns)",
              FXSMC_KEY_B(output.mat)},
};

#undef FXSMC_GAIN_KEYS
#undef FXSMC_FOLLOWS

}  // namespace

#undef FXSMC_KEY_SCALAR
#undef FXSMC_KEY_F
#undef FXSMC_KEY_I
#undef FXSMC_KEY_B
#undef FXSMC_KEY_S
#undef FXSMC_KEY_A
#undef FXSMC_KEY_J
#undef FXSMC_KEY_SA
#undef FXSMC_KEY_E

std::span<const ConfigKey> config_keys() { return kKeys; }

bool applies(const ConfigKey& k, const RunConfig& c) noexcept {
  const bool two = c.plant_kind == PlantKind::kTwoLink;
  const bool multi = two || c.plant_kind == PlantKind::kUrdf;
  switch (k.scope) {
    case KeyScope::kAll:
      return true;
    case KeyScope::kManipulator:
      return c.plant_kind == PlantKind::kManipulator;
    case KeyScope::kExpressionPlant:
      return c.plant_kind == PlantKind::kExpression;
    case KeyScope::kTwoLink:
      return two;
    case KeyScope::kUrdf:
      return c.plant_kind == PlantKind::kUrdf;
    case KeyScope::kSingleJoint:
      return !multi;
    case KeyScope::kPaperReference:
      return !multi && c.reference_kind == ReferenceKind::kPaper;
    case KeyScope::kExpressionReference:
      return c.reference_kind == ReferenceKind::kExpression;
  }
  return false;
}

const ConfigKey* find_key(std::string_view name, const RunConfig& c) noexcept {
  for (const ConfigKey& k : kKeys) {
    if (k.name == name && applies(k, c)) return &k;
  }
  return nullptr;
}

const ConfigKey* find_key(std::string_view name) noexcept {
  for (const ConfigKey& k : kKeys) {
    if (k.name == name) return &k;
  }
  return nullptr;
}

bool is_run_config_name(std::string_view top) noexcept {
  return std::any_of(kKeys.begin(), kKeys.end(), [&](const ConfigKey& k) {
    return k.name == top || (k.name.size() > top.size() && k.name.substr(0, top.size()) == top &&
                             k.name[top.size()] == '.');
  });
}

nlohmann::json to_json(const KeyValue& v) {
  return std::visit([](const auto& x) { return nlohmann::json(x); }, v);
}

nlohmann::json config_echo(const RunConfig& c) {
  nlohmann::json j = nlohmann::json::object();
  for (const ConfigKey& k : kKeys) {
    if (!applies(k, c) || !k.alias_of.empty()) continue;
    nlohmann::json value = k.type == KeyType::kConstants
                               ? nlohmann::json(c.expression_plant.constants)
                               : to_json(k.get(c));
    std::string pointer(1, '/');
    pointer += k.name;
    std::replace(pointer.begin(), pointer.end(), '.', '/');
    j[nlohmann::json::json_pointer(pointer)] = std::move(value);
  }
  return j;
}

namespace {

std::string type_text(const ConfigKey& k) {
  switch (k.type) {
    case KeyType::kFloat:
      return "float";
    case KeyType::kInt:
      return "integer";
    case KeyType::kBool:
      return "bool";
    case KeyType::kEnum: {
      std::string s;
      for (const std::string_view c : k.choices)
        s += (s.empty() ? "" : ", ") + fmt::format("`\"{}\"`", c);
      return "one of " + s;
    }
    case KeyType::kFloatArray:
      return k.length == 0 ? std::string("floats, one per joint")
                           : fmt::format("{} floats", k.length);
    case KeyType::kIntArray:
      return fmt::format("{} integers", k.length);
    case KeyType::kExpression:
      return "expression (string)";
    case KeyType::kString:
      return "string";
    case KeyType::kStringArray:
      return "strings, one per joint";
    case KeyType::kConstants:
      return "table";
  }
  return "";
}

}  // namespace

std::string_view scope_condition(KeyScope s) noexcept {
  switch (s) {
    case KeyScope::kAll:
      return "";
    case KeyScope::kManipulator:
      return "plant.model = \"manipulator\"";
    case KeyScope::kExpressionPlant:
      return "plant.model = \"expression\"";
    case KeyScope::kTwoLink:
      return "plant.model = \"two-link\"";
    case KeyScope::kUrdf:
      return "plant.model = \"urdf\"";
    case KeyScope::kSingleJoint:
      return "plant.model = \"manipulator\" or \"expression\"";
    case KeyScope::kPaperReference:
      return "reference.model = \"paper\"";
    case KeyScope::kExpressionReference:
      return "reference.model = \"expression\"";
  }
  return "";
}

namespace {

std::string default_text(const ConfigKey& k) {
  if (!k.required.empty()) return "required";
  if (!k.alias_of.empty()) return fmt::format("(alias of `{}`)", k.alias_of);
  if (k.type == KeyType::kConstants) return "(none)";
  RunConfig d[3] = {default_config(Method::kFfsmc), default_config(Method::kFtsmc),
                    default_config(Method::kOfsmc)};
  for (RunConfig& c : d) {  // the scope's model, so that the key applies
    if (k.scope == KeyScope::kTwoLink) c.plant_kind = PlantKind::kTwoLink;
    if (k.scope == KeyScope::kUrdf) c.plant_kind = PlantKind::kUrdf;
    if (k.scope == KeyScope::kExpressionPlant) c.plant_kind = PlantKind::kExpression;
    if (k.scope == KeyScope::kExpressionReference) c.reference_kind = ReferenceKind::kExpression;
  }
  const std::string f = to_json(k.get(d[0])).dump();
  const std::string t = to_json(k.get(d[1])).dump();
  const std::string o = to_json(k.get(d[2])).dump();
  std::string s = (f == t && f == o) || k.name == "method"
                      ? fmt::format("`{}`", f)
                      : fmt::format("ffsmc `{}`, ftsmc `{}`, ofsmc `{}`", f, t, o);
  if (!k.follows.empty()) s = fmt::format("`{}` ({})", k.follows, s);
  // A default that follows controller_mode (read_all in io/config.cpp applies it).
  if (k.name == "simulation.switching") {
    s = "`\"implicit\"` in sampled mode, `\"explicit\"` in continuous mode";
  }
  if (k.name == "simulation.derivatives") {
    s = "`\"known-input\"` in sampled mode (one joint), `\"backward-difference\"` otherwise";
  }
  return s;
}

}  // namespace

nlohmann::json schema_json() {
  static constexpr std::array<std::string_view, 10> kTypeNames{
      "float",     "int",        "bool",      "enum",   "float_array",
      "int_array", "expression", "constants", "string", "string_array"};
  static_assert(static_cast<std::size_t>(KeyType::kStringArray) + 1 == kTypeNames.size());
  static constexpr std::array<std::string_view, 8> kScopeNames{
      "all",  "manipulator",  "expression-plant", "two-link",
      "urdf", "single-joint", "paper-reference",  "expression-reference"};
  static_assert(static_cast<std::size_t>(KeyScope::kExpressionReference) + 1 == kScopeNames.size());
  nlohmann::json keys = nlohmann::json::array();
  for (const ConfigKey& k : kKeys) {
    nlohmann::json j{{"name", k.name},
                     {"type", kTypeNames.at(static_cast<std::size_t>(k.type))},
                     {"length", k.length},
                     {"scope", kScopeNames.at(static_cast<std::size_t>(k.scope))},
                     {"applies_when", scope_condition(k.scope)},
                     {"unit", k.unit},
                     {"rule", k.rule},
                     {"help", k.help},
                     {"choices", std::vector<std::string_view>(k.choices.begin(), k.choices.end())},
                     {"follows", k.follows},
                     {"required", k.required},
                     {"alias_of", k.alias_of},
                     {"default", default_text(k)}};
    j["explore"] = k.explore.lo == k.explore.hi ? nlohmann::json(nullptr)
                                                : nlohmann::json{{"lo", k.explore.lo},
                                                                 {"hi", k.explore.hi},
                                                                 {"log", k.explore.log},
                                                                 {"step", k.explore.step}};
    keys.push_back(std::move(j));
  }
  return keys;
}

std::string config_reference_markdown() {
  std::string md =
      "# Configuration keys\n\n"
      "Generated by `fxsmc config-reference` from the key table (src/io/schema.cpp); the "
      "test ConfigReference.DocsConfigMdIsTheGeneratedText fails when this page differs. Every key "
      "is optional unless its "
      "default says \"required\". Array elements can be set alone: `--set gains.a[0]=8`. A "
      "configuration without `[gains]` runs its method's column of Table 1. metrics.json echoes "
      "every key under \"run\" with the value used, and lists under \"run\".\"defaults\" the "
      "keys that took their default (neither the file nor `--set` gave them). A key of another "
      "model (`plant.f` without `plant.model = \"expression\"`) is an error.\n\n"
      "Required keys:\n\n";
  for (const ConfigKey& k : kKeys) {
    if (k.required.empty()) continue;
    const std::string_view when =
        k.required.substr(0, std::min(k.required.find(" ("), k.required.find(':')));
    md += fmt::format("- `{}` {}\n", k.name, when);
  }
  const auto section_of = [](std::string_view name) {
    const auto dot = name.rfind('.');
    return dot == std::string_view::npos ? std::string_view() : name.substr(0, dot);
  };
  std::vector<std::string_view> sections;  // in first-appearance order
  for (const ConfigKey& k : kKeys) {
    if (std::find(sections.begin(), sections.end(), section_of(k.name)) == sections.end())
      sections.push_back(section_of(k.name));
  }
  for (const std::string_view sec : sections) {
    md += fmt::format("\n## {}\n\n",
                      sec.empty() ? std::string("(top level)") : fmt::format("[{}]", sec));
    md += "| key | type | unit | default | rule | meaning |\n|---|---|---|---|---|---|\n";
    for (const ConfigKey& k : kKeys) {
      if (section_of(k.name) != sec) continue;
      std::string help(k.help);
      if (const std::string_view s = scope_condition(k.scope); !s.empty())
        help += fmt::format(" ({})", s);
      md += fmt::format("| `{}` | {} | {} | {} | {} | {} |\n", k.name, type_text(k), k.unit,
                        default_text(k), k.rule, help);
    }
  }
  return md;
}

std::string schema_json_text() { return schema_json().dump(2); }

}  // namespace fxsmc
