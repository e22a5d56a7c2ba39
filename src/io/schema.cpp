#include "fxsmc/io/schema.hpp"
#include "fxsmc/io/json.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <iterator>
#include <optional>
#include <type_traits>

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
  c.joint_gains.fill(c.controller.gains);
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
// A [plant.truth] key (std::optional): absent, it reads as its model key (ConfigKey::follows).
#define FXSMC_KEY_TRUTH(T, path, model)                                           \
  .get = [](const RunConfig& c) -> KeyValue { return c.path.value_or(c.model); }, \
  .set = [](RunConfig& c, const KeyValue& v) -> std::string_view {                \
    c.path = std::get<T>(v);                                                      \
    return {};                                                                    \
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
using C = KeyCheck::Kind;
using Broken = std::vector<std::string>;

// ---- Relations: the rules that compare a key with others (KeyCheck::kRelation) ----

/// Upper bound on the number of steps of one run (every sample is kept in memory, about 200
/// bytes each: 1e7 steps are ~2 GB).
constexpr double kMaxSteps = 1e7;

void t_final_rule(const RunConfig& c, std::size_t /*i*/, Broken& out) {
  const SimSettings& s = c.sim;
  if (!(s.t_final > s.t0)) {
    out.push_back(fmt::format("must be greater than simulation.t0 = {}", s.t0));
  } else if (!(s.t_final > 0.0)) {
    out.emplace_back("must be positive (t_f > 0)");
  }
}

void step_rule(const RunConfig& c, std::size_t /*i*/, Broken& out) {
  const SimSettings& s = c.sim;
  if (!(s.step > 0.0)) out.emplace_back("must be positive");
  if (!(s.step > 0.0 && s.t_final > s.t0)) return;
  const double span = s.t_final - s.t0;
  if (!(s.step <= span)) out.push_back(fmt::format("must not exceed t_final - t0 = {}", span));
  const double n = std::round(span / s.step);
  if (!(std::abs(n * s.step - span) <= 1e-9 * span)) {
    out.push_back(fmt::format("must divide t_final - t0 = {} into a whole number of steps", span));
  }
  if (!(n <= kMaxSteps)) {
    out.push_back(fmt::format("gives {:.3g} steps over t_final - t0 = {}; at most {:g} are allowed",
                              n, span, kMaxSteps));
  }
}

// Sampled mode (issue 8): the controller's period; continuous mode has none.
void sample_time_rule(const RunConfig& c, std::size_t /*i*/, Broken& out) {
  const SimSettings& s = c.sim;
  if (s.mode != ControllerMode::kSampled) {
    if (s.sample_time != 0.0)
      out.emplace_back("is only used with simulation.controller_mode = \"sampled\"");
    return;
  }
  const double ts = s.sample_time == 0.0 ? s.step : s.sample_time;
  if (!(ts > 0.0)) out.emplace_back("must be positive (s)");
  if (ts > 0.0 && s.step > 0.0) {
    const double m = std::round(ts / s.step);
    if (!(m >= 1.0 && std::abs(m * s.step - ts) <= 1e-9 * ts)) {
      out.push_back(
          fmt::format("must be a whole multiple of simulation.step = {}", format_value(s.step)));
    }
  }
}

void derivatives_rule(const RunConfig& c, std::size_t /*i*/, Broken& out) {
  const bool sampled = c.sim.mode == ControllerMode::kSampled;
  if (sampled && c.controller.derivatives == DerivativeSource::kOracle) {
    out.emplace_back(
        "is not allowed with simulation.controller_mode = \"sampled\" (the deployable "
        "controller never reads x2 or d)");
  }
  if (!sampled && c.controller.derivatives == DerivativeSource::kKnownInput) {
    out.emplace_back(
        "is only available with simulation.controller_mode = \"sampled\" (the observer "
        "runs at the sample time)");
  }
}

void switching_rule(const RunConfig& c, std::size_t /*i*/, Broken& out) {
  if (c.sim.mode != ControllerMode::kSampled && c.sim.switching == Switching::kImplicit) {
    out.emplace_back(
        "is only used with simulation.controller_mode = \"sampled\" (the continuous "
        "controller has no sample to solve over)");
  }
}

void lc_rule(const RunConfig& c, std::size_t i, Broken& out) {
  const TwoLinkParams& p = c.two_link.params;
  if (!(p.lc[i] >= 0.0 && p.lc[i] <= p.l[i]))
    out.push_back(fmt::format("must lie in [0, plant.l[{}] = {}] (m)", i, p.l[i]));
}

void link_inertia_rule(const RunConfig& c, std::size_t i, Broken& out) {
  const TwoLinkParams& p = c.two_link.params;
  if (!(p.I[i] >= 0.0)) out.emplace_back("must be non-negative (kg m^2)");
  if (!(p.m[i] <= 0.0 || p.I[i] < 0.0 || p.m[i] * p.lc[i] * p.lc[i] + p.I[i] > 0.0))
    out.emplace_back("and m lc^2 must not both be 0 (the link needs inertia about its joint)");
}

// The multi-joint loops (sim/multi_loop.hpp, sim/multi_sampled.hpp) have no anti-windup: refuse,
// never ignore, it.
void anti_windup_rule(const RunConfig& c, std::size_t /*i*/, Broken& out) {
  const bool multi = c.plant_kind == PlantKind::kTwoLink || c.plant_kind == PlantKind::kUrdf;
  if (multi && c.extras.actuator.anti_windup) {
    out.push_back(fmt::format(
        "is not supported with plant.model = \"{}\" (single-joint only): the saturation acts "
        "on each joint's torque, which the laws do not command directly",
        to_string(c.plant_kind)));
  }
}

void limit_stiffness_rule(const RunConfig& c, std::size_t /*i*/, Broken& out) {
  if (c.urdf.limits == UrdfLimits::kSpring && !(c.urdf.limit_stiffness > 0.0)) {
    out.emplace_back(
        "must be positive with plant.limits = \"spring\" (N m/rad; there is no default: the "
        "spring's stiffness is the robot's, not fxsmc's)");
  }
}

// [plant.truth] of the manipulator: checked where it differs from its model key (equal, the
// model key's own check speaks; a file with plant.J = 0 gets one message, not two).
void truth_j_rule(const RunConfig& c, std::size_t /*i*/, Broken& out) {
  const std::optional<double>& j = c.plant.truth.J;
  if (j && *j != c.plant.J && !(*j > 0.0))
    out.emplace_back("must be positive (g = 1/J must not vanish, eq. 8)");
}
void truth_b_rule(const RunConfig& c, std::size_t /*i*/, Broken& out) {
  const std::optional<double>& b = c.plant.truth.B;
  if (b && *b != c.plant.B && !(*b >= 0.0)) out.emplace_back("must be non-negative");
}

constexpr KeyCheck kPositive{C::kPositive};
constexpr KeyCheck kNonNegative{C::kNonNegative};
constexpr KeyCheck kWithinMaxAbs{C::kWithinMaxAbs};
// The keys every plant kind declares (each kind's row holds its accessor and default).
constexpr KeyCheck kEtaCheck{C::kPositive, "(Assumption 1)"};
constexpr KeyCheck kDDotCheck{C::kNonNegative, "(eq. 36)"};
constexpr KeyCheck kDampingCheck{C::kNonNegative, "(N m s/rad)"};
constexpr KeyCheck relation(void (*f)(const RunConfig&, std::size_t, Broken&)) {
  return KeyCheck{C::kRelation, {}, f};
}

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
            .help =                                                                           \
                "a_1..a_4 of A_j(rho) = a_j rho^(p_j/q_j); a URDF robot's default a_1, a_2 "  \
                "are twice Table 1's (docs/robots.md)",                                       \
            .follows = FXSMC_FOLLOWS(follow, "a"),                                            \
            FXSMC_KEY_A(g.a),                                                                 \
            .explore = Explore{0.1, 100.0, true, 0},                                          \
            .breaks = "[0, 1, 1, 1]"},                                                        \
      ConfigKey{.name = pre "b",                                                              \
                .type = T::kFloatArray,                                                       \
                .length = 4,                                                                  \
                .scope = sc,                                                                  \
                .rule = "each > 0 (eq. 12)",                                                  \
                .help = "b_1..b_4 of B_j(rho) = b_j rho^(m_j/n_j) (FTSMC does not use them)", \
                .follows = FXSMC_FOLLOWS(follow, "b"),                                        \
                FXSMC_KEY_A(g.b),                                                             \
                .explore = Explore{0.1, 100.0, true, 0},                                      \
                .breaks = "[0, 1, 1, 1]"},                                                    \
      ConfigKey{.name = pre "p",                                                              \
                .type = T::kIntArray,                                                         \
                .length = 4,                                                                  \
                .scope = sc,                                                                  \
                .rule = "odd, 0 < p_j < q_j (Remark 7)",                                      \
                .help = "numerators of p_j/q_j",                                              \
                .follows = FXSMC_FOLLOWS(follow, "p"),                                        \
                FXSMC_KEY_A(g.p),                                                             \
                .explore = Explore{1, 201, false, 2},                                         \
                .breaks = "[2, 1, 1, 1]"},                                                    \
      ConfigKey{.name = pre "q",                                                              \
                .type = T::kIntArray,                                                         \
                .length = 4,                                                                  \
                .scope = sc,                                                                  \
                .rule = "odd (Remark 7)",                                                     \
                .help = "denominators of p_j/q_j",                                            \
                .follows = FXSMC_FOLLOWS(follow, "q"),                                        \
                FXSMC_KEY_A(g.q),                                                             \
                .explore = Explore{1, 201, false, 2},                                         \
                .breaks = "[2, 103, 103, 103]"},                                              \
      ConfigKey{.name = pre "m",                                                              \
                .type = T::kIntArray,                                                         \
                .length = 4,                                                                  \
                .scope = sc,                                                                  \
                .rule = "odd, n_j < m_j < 2 n_j (Remark 7)",                                  \
                .help = "numerators of m_j/n_j",                                              \
                .follows = FXSMC_FOLLOWS(follow, "m"),                                        \
                FXSMC_KEY_A(g.m),                                                             \
                .explore = Explore{1, 301, false, 2},                                         \
                .breaks = "[2, 1, 1, 1]"},                                                    \
      ConfigKey{.name = pre "n",                                                              \
                .type = T::kIntArray,                                                         \
                .length = 4,                                                                  \
                .scope = sc,                                                                  \
                .rule = "odd, positive (Remark 7)",                                           \
                .help = "denominators of m_j/n_j",                                            \
                .follows = FXSMC_FOLLOWS(follow, "n"),                                        \
                FXSMC_KEY_A(g.n),                                                             \
                .explore = Explore{1, 201, false, 2},                                         \
                .breaks = "[-1, 1, 1, 1]"},                                                   \
      ConfigKey{.name = pre "iota",                                                           \
                .type = T::kFloatArray,                                                       \
                .length = 2,                                                                  \
                .scope = sc,                                                                  \
                .rule = "each > 0 (eq. 13)",                                                  \
                .help = "iota_1, iota_2 of eq. (13) (\"t_i\")",                               \
                .follows = FXSMC_FOLLOWS(follow, "iota"),                                     \
                FXSMC_KEY_A(g.iota),                                                          \
                .explore = Explore{1e-3, 10.0, true, 0},                                      \
                .breaks = "[0, 1]"},                                                          \
      ConfigKey{.name = pre "r",                                                              \
                .type = T::kFloatArray,                                                       \
                .length = 2,                                                                  \
                .scope = sc,                                                                  \
                .rule = "each > 0 (eq. 15)",                                                  \
                .help = "r_1, r_2 of the disturbance observer",                               \
                .follows = FXSMC_FOLLOWS(follow, "r"),                                        \
                FXSMC_KEY_A(g.r),                                                             \
                .explore = Explore{1e-3, 10.0, true, 0},                                      \
                .breaks = "[0, 1]"},                                                          \
      ConfigKey{.name = pre "c",                                                              \
                .type = T::kFloatArray,                                                       \
                .length = 5,                                                                  \
                .scope = sc,                                                                  \
                .rule = "each > 0 (eq. 14)",                                                  \
                .help =                                                                       \
                    "c_1..c_5 of the state observer (\"c_v\"); a URDF robot's default c_1 "   \
                    "is 5 (docs/robots.md)",                                                  \
                .follows = FXSMC_FOLLOWS(follow, "c"),                                        \
                FXSMC_KEY_A(g.c),                                                             \
                .explore = Explore{1e-6, 1.0, true, 0},                                       \
                .breaks = "[0, 1, 1, 1, 1]"},                                                 \
      ConfigKey{.name = pre "beta1",                                                          \
                .type = T::kFloat,                                                            \
                .scope = sc,                                                                  \
                .rule = "0 < beta1 < 1 (eq. 13)",                                             \
                .help = "beta1 of the reaching law",                                          \
                .follows = FXSMC_FOLLOWS(follow, "beta1"),                                    \
                FXSMC_KEY_F(g.beta1),                                                         \
                .explore = Explore{0.01, 0.99, false, 0},                                     \
                .breaks = "1"},                                                               \
      ConfigKey{.name = pre "beta2",                                                          \
                .type = T::kFloat,                                                            \
                .scope = sc,                                                                  \
                .rule = "beta2 > 1 (eq. 13)",                                                 \
                .help = "beta2 of the reaching law",                                          \
                .follows = FXSMC_FOLLOWS(follow, "beta2"),                                    \
                FXSMC_KEY_F(g.beta2),                                                         \
                .explore = Explore{1.01, 3.0, false, 0},                                      \
                .breaks = "1"},                                                               \
      ConfigKey {                                                                             \
    .name = pre "singularity_eps", .type = T::kFloat, .scope = sc, .rule = "> 0",             \
    .help = "|e1| floor inside dA1/dt (interp-9, not in the paper)",                          \
    .follows = FXSMC_FOLLOWS(follow, "singularity_eps"), FXSMC_KEY_F(g.singularity_eps),      \
    .explore = Explore{1e-12, 1e-3, true, 0}, .breaks = "0"                                   \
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
              .explore = Explore{1.0, 30.0, false, 0},
              .check = relation(t_final_rule),
              .breaks = "0"},
    ConfigKey{.name = "simulation.step",
              .type = T::kFloat,
              .scope = S::kAll,
              .unit = "s",
              .rule = "> 0, divides t_final - t0, at most 1e7 steps",
              .help = "fixed step (Section 5: ode4, 0.001)",
              FXSMC_KEY_F(sim.step),
              .explore = Explore{1e-4, 1e-2, true, 0},
              .structural = true,
              .check = relation(step_rule),
              .breaks = "0.3"},
    ConfigKey{.name = "simulation.max_abs",
              .type = T::kFloat,
              .scope = S::kAll,
              .help = "a state or output beyond this magnitude counts as diverged",
              FXSMC_KEY_F(sim.max_abs),
              .structural = true,
              .check = kPositive,
              .breaks = "0"},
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
              .structural = true,
              .check = relation(derivatives_rule),
              .breaks = "\"known-input\""},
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
              .explore = Explore{1e-4, 5e-2, true, 0},
              .check = relation(sample_time_rule),
              .breaks = "0.01"},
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
              FXSMC_KEY_E(to_string, parse_enum, sim.switching),
              .structural = true,  // a batch of sampled runs shares it (always explicit else)
              .check = relation(switching_rule),
              .breaks = "\"implicit\""},
    // [gains]: the default is the method's column of Table 1 (a URDF robot's c1, a1, a2:
    // config.cpp).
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
              .help = "|g| <= g_min stops the run (eq. 8: g invertible)",
              FXSMC_KEY_F(sim.g_min),
              .structural = true,
              .check = kNonNegative,
              .breaks = "-1"},
    ConfigKey{.name = "plant.position_unit",
              .type = T::kString,
              .scope = S::kAll,
              .help = "unit of x1 and x1d, for labels only (x2 is it per s, d and f per s^2; the "
                      "computations take SI values): \"m\" for a linear axis",
              FXSMC_KEY_S(output.position_unit)},
    ConfigKey{.name = "plant.input_unit",
              .type = T::kString,
              .scope = S::kAll,
              .help = "unit of u and u_cmd, for labels only: \"A\" for a current-commanded "
                      "motor, \"N\" for a linear axis",
              FXSMC_KEY_S(output.input_unit)},
    ConfigKey{.name = "plant.J",
              .type = T::kFloat,
              .scope = S::kManipulator,
              .unit = "kg m^2",
              .help = "rotation inertia, eq. (32)",
              FXSMC_KEY_F(plant.J),
              .explore = Explore{0.1, 10.0, true, 0},
              .check = KeyCheck{C::kPositive, "(g = 1/J must not vanish, eq. 8)"},
              .breaks = "0"},
    ConfigKey{.name = "plant.B",
              .type = T::kFloat,
              .scope = S::kManipulator,
              .unit = "N m s/rad",
              .help = "damping, eq. (32)",
              FXSMC_KEY_F(plant.B),
              .explore = Explore{0.0, 10.0, false, 0},
              .check = kNonNegative,
              .breaks = "-1"},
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
              .help = "bound on |x2| (Table 1)",
              FXSMC_KEY_F(plant.eta),
              .explore = Explore{0.1, 10.0, true, 0},
              .check = kEtaCheck,
              .breaks = "0"},
    ConfigKey{.name = "plant.d_dot_bound",
              .type = T::kFloat,
              .scope = S::kManipulator,
              .help = "|d'| bound in delta2 (interp-5)",
              FXSMC_KEY_F(plant.d_dot_bound),
              .explore = Explore{0.1, 10.0, true, 0},
              .check = kDDotCheck,
              .breaks = "-1"},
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
              .help = "eq. (35)",
              FXSMC_KEY_F(plant.d_sin_freq),
              .explore = Explore{0.1, 100.0, true, 0},
              .check = kNonNegative,
              .breaks = "-1"},
    ConfigKey{.name = "plant.disturbance_entry",
              .type = T::kEnum,
              .scope = S::kManipulator,
              .help = "eq33: x2' = f + g u + d; eq31: d enters as a torque (interp-4)",
              .choices = kEntries,
              FXSMC_KEY_E(to_string, parse_enum, plant.entry),
              .structural = true},
    // [plant.truth] (docs/plants.md, "Model error"): the simulated joint's J, B, MGL; the
    // controller's model (f, g, delta1, delta2 of eq. 33, 36) keeps plant.J, plant.B, plant.MGL.
    ConfigKey{.name = "plant.truth.J",
              .type = T::kFloat,
              .scope = S::kManipulator,
              .unit = "kg m^2",
              .rule = "> 0 (g = 1/J must not vanish, eq. 8), where it differs from plant.J",
              .help = "the simulated joint's inertia (model error: the controller keeps plant.J)",
              .follows = "plant.J",
              FXSMC_KEY_TRUTH(double, plant.truth.J, plant.J),
              .explore = Explore{0.1, 10.0, true, 0},
              .check = relation(truth_j_rule),
              .breaks = "0"},
    ConfigKey{.name = "plant.truth.B",
              .type = T::kFloat,
              .scope = S::kManipulator,
              .unit = "N m s/rad",
              .rule = ">= 0, where it differs from plant.B",
              .help = "the simulated joint's damping (model error: the controller keeps plant.B)",
              .follows = "plant.B",
              FXSMC_KEY_TRUTH(double, plant.truth.B, plant.B),
              .explore = Explore{0.0, 10.0, false, 0},
              .check = relation(truth_b_rule),
              .breaks = "-1"},
    ConfigKey{.name = "plant.truth.MGL",
              .type = T::kFloat,
              .scope = S::kManipulator,
              .unit = "kg m^2/s^2",
              .help = "the simulated joint's M G L (model error: the controller keeps plant.MGL)",
              .follows = "plant.MGL",
              FXSMC_KEY_TRUTH(double, plant.truth.MGL, plant.MGL),
              .explore = Explore{0.0, 50.0, false, 0}},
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
              FXSMC_KEY_S(expression_plant.g),
              .breaks = "\"0\""},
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
              .help = "bound on |x2|",
              FXSMC_KEY_F(expression_plant.eta),
              .explore = Explore{0.1, 10.0, true, 0},
              .check = kEtaCheck,
              .breaks = "0"},
    // [plant.truth] (docs/plants.md, "Model error"): the simulated plant's f, g, d; the
    // controller's model keeps plant.f, plant.g (and never sees d).
    ConfigKey{.name = "plant.truth.f",
              .type = T::kExpression,
              .scope = S::kExpressionPlant,
              .help = "the simulated plant's f(t, x1, x2) (model error: the controller keeps "
                      "plant.f)",
              .follows = "plant.f",
              FXSMC_KEY_TRUTH(std::string, expression_plant.truth.f, expression_plant.f)},
    ConfigKey{.name = "plant.truth.g",
              .type = T::kExpression,
              .scope = S::kExpressionPlant,
              .rule = "|g| > plant.g_min at the initial conditions (eq. 8)",
              .help = "the simulated plant's g(t, x1) (model error: the controller keeps plant.g)",
              .follows = "plant.g",
              FXSMC_KEY_TRUTH(std::string, expression_plant.truth.g, expression_plant.g),
              .breaks = "\"0\""},
    ConfigKey{.name = "plant.truth.d",
              .type = T::kExpression,
              .scope = S::kExpressionPlant,
              .help = "the simulated plant's d(t, x1, x2, u), u the applied input (replaces "
                      "plant.d)",
              .follows = "plant.d",
              FXSMC_KEY_TRUTH(std::string, expression_plant.truth.d, expression_plant.d)},
    ConfigKey{.name = "plant.d_dot_bound",
              .type = T::kFloat,
              .scope = S::kExpressionPlant,
              .unit = "rad/s^3",
              .help = "bound on |d'| (as the manipulator's); given, the derivative sources' "
                      "bounds are derived from it and `fxsmc check` checks it "
                      "(docs/discretisation.md, \"Bounds for your plant\")",
              FXSMC_KEY_F(expression_plant.d_dot_bound),
              .explore = Explore{0.1, 100.0, true, 0},
              .check = kDDotCheck,
              .breaks = "-1"},
    ConfigKey{.name = "plant.m",
              .type = T::kFloatArray,
              .length = 2,
              .scope = S::kTwoLink,
              .unit = "kg",
              .help = "link masses",
              FXSMC_KEY_A(two_link.params.m),
              .check = KeyCheck{C::kPositive, "(kg)"},
              .breaks = "[0, 1]"},
    ConfigKey{.name = "plant.l",
              .type = T::kFloatArray,
              .length = 2,
              .scope = S::kTwoLink,
              .unit = "m",
              .help = "link lengths",
              FXSMC_KEY_A(two_link.params.l),
              .check = KeyCheck{C::kPositive, "(m)"},
              .breaks = "[0, 1]"},
    ConfigKey{.name = "plant.lc",
              .type = T::kFloatArray,
              .length = 2,
              .scope = S::kTwoLink,
              .unit = "m",
              .rule = "in [0, plant.l]",
              .help = "joint to centre of mass",
              FXSMC_KEY_A(two_link.params.lc),
              .check = relation(lc_rule),
              .breaks = "[5, 0.1]"},
    ConfigKey{.name = "plant.I",
              .type = T::kFloatArray,
              .length = 2,
              .scope = S::kTwoLink,
              .unit = "kg m^2",
              .rule = ">= 0; m lc^2 + I > 0",
              .help = "link inertia about its centre of mass",
              FXSMC_KEY_A(two_link.params.I),
              .check = relation(link_inertia_rule),
              .breaks = "[-1, 0.1]"},
    ConfigKey{.name = "plant.damping",
              .type = T::kFloatArray,
              .length = 2,
              .scope = S::kTwoLink,
              .unit = "N m s/rad",
              .help = "viscous joint friction",
              FXSMC_KEY_A(two_link.params.damping),
              .check = kDampingCheck,
              .breaks = "[-1, 0]"},
    ConfigKey{.name = "plant.gravity",
              .type = T::kFloat,
              .scope = S::kTwoLink,
              .unit = "m/s^2",
              .help = "0: horizontal plane",
              FXSMC_KEY_F(two_link.params.gravity),
              .check = KeyCheck{C::kNonNegative, "(m/s^2)"},
              .breaks = "-1"},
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
              .help = "|q_i'| bounds",
              FXSMC_KEY_A(two_link.params.eta),
              .explore = Explore{0.1, 10.0, true, 0},
              .check = kEtaCheck,
              .breaks = "[0, 1]"},
    ConfigKey{.name = "plant.d_dot_bound",
              .type = T::kFloatArray,
              .length = 2,
              .scope = S::kTwoLink,
              .help = "|d'| term of delta2",
              FXSMC_KEY_A(two_link.params.d_dot_bound),
              .explore = Explore{0.1, 10.0, true, 0},
              .check = kDDotCheck,
              .breaks = "[-1, 1]"},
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
              .help = "eq. (35) form",
              FXSMC_KEY_A(two_link.params.d_sin_freq),
              .explore = Explore{0.1, 100.0, true, 0},
              .check = kNonNegative,
              .breaks = "[-1, 1]"},
    // plant.model = "urdf" (docs/robots.md): arrays have one element per controlled joint; an
    // empty array (the default) gives every joint the value in its help.
    ConfigKey{.name = "plant.urdf",
              .type = T::kString,
              .scope = S::kUrdf,
              .rule = "a readable URDF file",
              .help = "the robot's URDF, relative to the configuration file's folder",
              .required = "when plant.model = \"urdf\" (the robot's URDF file)",
              FXSMC_KEY_S(urdf.file),
              .breaks = "\"no_such_robot.urdf\""},
    ConfigKey{.name = "plant.joints",
              .type = T::kStringArray,
              .scope = S::kUrdf,
              .rule = "revolute, continuous or prismatic joints of the URDF, each once",
              .help = "joints to control, in state order; the others are locked at their zero "
                      "(empty: every movable joint in file order)",
              FXSMC_KEY_SA(urdf.joints),
              .breaks = "[\"no_such_joint\"]"},
    ConfigKey{.name = "plant.gravity",
              .type = T::kFloatArray,
              .length = 3,
              .scope = S::kUrdf,
              .unit = "m/s^2",
              .rule = "finite",
              .help = "gravity in the URDF's world frame",
              FXSMC_KEY_A(urdf.gravity),
              .breaks = "[nan, 0, 0]"},
    ConfigKey{.name = "plant.damping",
              .type = T::kFloatArray,
              .scope = S::kUrdf,
              .unit = "N m s/rad",
              .help = "viscous joint friction B_i, also in the nominal f_i (empty: the URDF's "
                      "<dynamics damping>)",
              FXSMC_KEY_A(urdf.damping),
              .check = kDampingCheck,
              .breaks = "[-1]"},
    ConfigKey{.name = "plant.coulomb",
              .type = T::kFloatArray,
              .scope = S::kUrdf,
              .unit = "N m",
              .help = "Coulomb friction F_i sign(dq_i) (empty: the URDF's <dynamics friction>)",
              FXSMC_KEY_A(urdf.coulomb),
              .check = KeyCheck{C::kNonNegative, "(N m)"},
              .breaks = "[-1]"},
    ConfigKey{.name = "plant.tau_d",
              .type = T::kStringArray,
              .scope = S::kUrdf,
              .unit = "N m",
              .rule = "expressions in t, q_i, dq_i (i: the joint's number)",
              .help = "external torque per joint, the truth (empty: none)",
              FXSMC_KEY_SA(urdf.tau_d),
              .breaks = "[\"q_1 +\"]"},
    ConfigKey{.name = "plant.delta1",
              .type = T::kStringArray,
              .scope = S::kUrdf,
              .unit = "rad/s^2",
              .rule = "expressions in t, x1, xhat2, non-negative (Assumption 2)",
              .help = "delta1_i >= |f_i(t, xhat) - f_i(t, x)| per joint (empty: derived from the "
                      "nominal model, eq. 36's form)",
              FXSMC_KEY_SA(urdf.delta1),
              .breaks = "[\"-1\"]"},
    ConfigKey{.name = "plant.delta2",
              .type = T::kStringArray,
              .scope = S::kUrdf,
              .unit = "rad/s^3",
              .rule = "expressions in t, x1, xhat2, non-negative (Assumption 2)",
              .help = "delta2_i >= |f_i'(t, xhat) - f_i'(t, x)| per joint (empty: derived from "
                      "the nominal model, eq. 36's form)",
              FXSMC_KEY_SA(urdf.delta2),
              .breaks = "[\"-1\"]"},
    ConfigKey{.name = "plant.eta",
              .type = T::kFloatArray,
              .scope = S::kUrdf,
              .unit = "rad/s",
              .help = "bound on |dq_i| (empty: 1)",
              FXSMC_KEY_A(urdf.eta),
              .explore = Explore{0.1, 10.0, true, 0},
              .check = kEtaCheck,
              .breaks = "[0]"},
    ConfigKey{.name = "plant.d_dot_bound",
              .type = T::kFloatArray,
              .scope = S::kUrdf,
              .help = "|d'| term of delta2, eq. (36) form (empty: 1.1)",
              FXSMC_KEY_A(urdf.d_dot_bound),
              .explore = Explore{0.1, 10.0, true, 0},
              .check = kDDotCheck,
              .breaks = "[-1]"},
    ConfigKey{.name = "plant.nominal_q",
              .type = T::kFloatArray,
              .scope = S::kUrdf,
              .unit = "rad",
              .rule = "finite",
              .help = "configuration qbar of the nominal models Jbar_i = 1/[M(qbar)^-1]_ii "
                      "(empty: 0)",
              FXSMC_KEY_A(urdf.nominal_q),
              .breaks = "[nan]"},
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
              .help = "every link's mass and inertia x this in the controllers' model only (a "
                      "model error; 1: exact)",
              FXSMC_KEY_F(urdf.nominal_scale),
              .check = kPositive,
              .breaks = "0"},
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
              FXSMC_KEY_F(urdf.limit_stiffness),
              .check = relation(limit_stiffness_rule),
              .breaks = "0",
              .breaks_with = "plant.limits=\"spring\""},
    ConfigKey{.name = "plant.limit_damping",
              .type = T::kFloat,
              .scope = S::kUrdf,
              .unit = "N m s/rad",
              .help = "b of the joint-limit spring (acts only past a limit)",
              FXSMC_KEY_F(urdf.limit_damping),
              .check = kDampingCheck,
              .breaks = "-1"},
    // [jointN.gains]: default = the [gains] value (Table 1 of the method unless given).
    // [jointN.gains] of a multi-joint plant, by joint number (state order: a URDF robot's
    // plant.joints, or its movable joints in file order); joints 3-7 are a URDF robot's.
    FXSMC_GAIN_KEYS("joint1.gains.", S::kMultiJoint, joint_gains[0], "gains."),
    FXSMC_GAIN_KEYS("joint2.gains.", S::kMultiJoint, joint_gains[1], "gains."),
    FXSMC_GAIN_KEYS("joint3.gains.", S::kUrdf, joint_gains[2], "gains."),
    FXSMC_GAIN_KEYS("joint4.gains.", S::kUrdf, joint_gains[3], "gains."),
    FXSMC_GAIN_KEYS("joint5.gains.", S::kUrdf, joint_gains[4], "gains."),
    FXSMC_GAIN_KEYS("joint6.gains.", S::kUrdf, joint_gains[5], "gains."),
    FXSMC_GAIN_KEYS("joint7.gains.", S::kUrdf, joint_gains[6], "gains."),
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
              .help = "per joint",
              FXSMC_KEY_J(two_link.reference, omega),
              .explore = Explore{0.1, 10.0, true, 0},
              .check = kNonNegative,
              .breaks = "[-1, 1]"},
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
              .help = "per joint (empty: 0)",
              FXSMC_KEY_A(urdf.omega),
              .explore = Explore{0.1, 10.0, true, 0},
              .check = kNonNegative,
              .breaks = "[-1]"},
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
              .help = "eq. (35)",
              FXSMC_KEY_F(reference.amplitude),
              .explore = Explore{0.0, 3.0, false, 0},
              .structural = true,
              .check = kWithinMaxAbs,
              .breaks = "1e12"},
    ConfigKey{.name = "reference.omega",
              .type = T::kFloat,
              .scope = S::kPaperReference,
              .unit = "rad/s",
              .help = "eq. (35)",
              FXSMC_KEY_F(reference.omega),
              .explore = Explore{0.1, 10.0, true, 0},
              .structural = true,
              .check = kNonNegative,
              .breaks = "-1"},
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
              .help = "q(0)",
              FXSMC_KEY_J(two_link.initial, x1),
              .explore = Explore{-3.0, 3.0, false, 0},
              .check = kWithinMaxAbs,
              .breaks = "[1e12, 0]"},
    ConfigKey{.name = "initial.x2",
              .type = T::kFloatArray,
              .length = 2,
              .scope = S::kTwoLink,
              .unit = "rad/s",
              .help = "q'(0)",
              FXSMC_KEY_J(two_link.initial, x2),
              .explore = Explore{-3.0, 3.0, false, 0},
              .check = kWithinMaxAbs,
              .breaks = "[1e12, 0]"},
    ConfigKey{.name = "initial.xhat1",
              .type = T::kFloatArray,
              .length = 2,
              .scope = S::kTwoLink,
              .help = "observer state",
              FXSMC_KEY_J(two_link.initial, xhat1),
              .explore = Explore{-3.0, 3.0, false, 0},
              .check = kWithinMaxAbs,
              .breaks = "[1e12, 0]"},
    ConfigKey{.name = "initial.xhat2",
              .type = T::kFloatArray,
              .length = 2,
              .scope = S::kTwoLink,
              .help = "observer state",
              FXSMC_KEY_J(two_link.initial, xhat2),
              .explore = Explore{-3.0, 3.0, false, 0},
              .check = kWithinMaxAbs,
              .breaks = "[1e12, 0]"},
    ConfigKey{.name = "initial.h",
              .type = T::kFloatArray,
              .length = 2,
              .scope = S::kTwoLink,
              .help = "disturbance observer state",
              FXSMC_KEY_J(two_link.initial, h),
              .explore = Explore{-3.0, 3.0, false, 0},
              .check = kWithinMaxAbs,
              .breaks = "[1e12, 0]"},
    ConfigKey{.name = "initial.xhat11",
              .type = T::kFloatArray,
              .length = 2,
              .scope = S::kTwoLink,
              .help = "x-hat11 (estimates x2; interp-8)",
              .follows = "initial.xhat2",
              FXSMC_KEY_J(two_link.initial, xhat11),
              .check = kWithinMaxAbs,
              .breaks = "[1e12, 0]"},
    ConfigKey{.name = "initial.u1",
              .type = T::kFloatArray,
              .length = 2,
              .scope = S::kTwoLink,
              .help = "integral part of u (interp-8)",
              FXSMC_KEY_J(two_link.initial, u1),
              .check = kWithinMaxAbs,
              .breaks = "[1e12, 0]"},
    ConfigKey{.name = "initial.x1",
              .type = T::kFloatArray,
              .scope = S::kUrdf,
              .unit = "rad",
              .help = "q(0) (empty: 0); the controllers' other states start at 0",
              FXSMC_KEY_A(urdf.x1),
              .explore = Explore{-3.0, 3.0, false, 0},
              .check = kWithinMaxAbs,
              .breaks = "[1e12]"},
    ConfigKey{.name = "initial.x2",
              .type = T::kFloatArray,
              .scope = S::kUrdf,
              .unit = "rad/s",
              .help = "q'(0) (empty: 0)",
              FXSMC_KEY_A(urdf.x2),
              .explore = Explore{-3.0, 3.0, false, 0},
              .check = kWithinMaxAbs,
              .breaks = "[1e12]"},
    ConfigKey{.name = "initial.xhat1",
              .type = T::kFloatArray,
              .scope = S::kUrdf,
              .help = "x-hat1(0) (empty: 0)",
              FXSMC_KEY_A(urdf.xhat1),
              .explore = Explore{-3.0, 3.0, false, 0},
              .check = kWithinMaxAbs,
              .breaks = "[1e12]"},
    ConfigKey{.name = "initial.xhat2",
              .type = T::kFloatArray,
              .scope = S::kUrdf,
              .help = "x-hat2(0), also x-hat11(0) (empty: 0)",
              FXSMC_KEY_A(urdf.xhat2),
              .explore = Explore{-3.0, 3.0, false, 0},
              .check = kWithinMaxAbs,
              .breaks = "[1e12]"},
    ConfigKey{.name = "initial.x1",
              .type = T::kFloat,
              .scope = S::kSingleJoint,
              .unit = "rad",
              .help = "x1(0), eq. (34)",
              FXSMC_KEY_F(initial.x1),
              .explore = Explore{-3.0, 3.0, false, 0},
              .check = kWithinMaxAbs,
              .breaks = "1e12"},
    ConfigKey{.name = "initial.x2",
              .type = T::kFloat,
              .scope = S::kSingleJoint,
              .unit = "rad/s",
              .help = "x2(0), eq. (34)",
              FXSMC_KEY_F(initial.x2),
              .explore = Explore{-3.0, 3.0, false, 0},
              .check = kWithinMaxAbs,
              .breaks = "1e12"},
    ConfigKey{.name = "initial.xhat1",
              .type = T::kFloat,
              .scope = S::kSingleJoint,
              .help = "x-hat1(0), eq. (34)",
              FXSMC_KEY_F(initial.xhat1),
              .explore = Explore{-3.0, 3.0, false, 0},
              .check = kWithinMaxAbs,
              .breaks = "1e12"},
    ConfigKey{.name = "initial.xhat2",
              .type = T::kFloat,
              .scope = S::kSingleJoint,
              .help = "x-hat2(0), eq. (34)",
              FXSMC_KEY_F(initial.xhat2),
              .explore = Explore{-3.0, 3.0, false, 0},
              .check = kWithinMaxAbs,
              .breaks = "1e12"},
    ConfigKey{.name = "initial.h",
              .type = T::kFloat,
              .scope = S::kSingleJoint,
              .help = "h(0), eq. (34)",
              FXSMC_KEY_F(initial.h),
              .explore = Explore{-3.0, 3.0, false, 0},
              .check = kWithinMaxAbs,
              .breaks = "1e12"},
    ConfigKey{.name = "initial.xhat11",
              .type = T::kFloat,
              .scope = S::kSingleJoint,
              .help = "x-hat11(0), not in the paper (interp-8)",
              .follows = "initial.xhat2",
              FXSMC_KEY_F(initial.xhat11),
              .check = kWithinMaxAbs,
              .breaks = "1e12"},
    ConfigKey{.name = "initial.u1",
              .type = T::kFloat,
              .scope = S::kSingleJoint,
              .help = "u1(0), not in the paper (interp-8)",
              FXSMC_KEY_F(initial.u1),
              .check = kWithinMaxAbs,
              .breaks = "1e12"},
    // [metrics]
    ConfigKey{.name = "metrics.convergence_tol",
              .type = T::kFloat,
              .scope = S::kAll,
              .help = "|error| <= tol from then on counts as converged (interp-10)",
              FXSMC_KEY_F(metrics.convergence_tol),
              .explore = Explore{1e-4, 0.1, true, 0},
              .structural = true,
              .check = kPositive,
              .breaks = "0"},
    ConfigKey{.name = "metrics.hf_cutoff_hz",
              .type = T::kFloat,
              .scope = S::kAll,
              .unit = "Hz",
              .help = "chattering: share of power above this frequency",
              FXSMC_KEY_F(metrics.hf_cutoff_hz),
              .structural = true,
              .check = kPositive,
              .breaks = "0"},
    ConfigKey{.name = "metrics.steady_from",
              .type = T::kFloat,
              .scope = S::kAll,
              .unit = "s",
              .help = "chattering indexes use t >= steady_from",
              FXSMC_KEY_F(metrics.steady_from),
              .structural = true,
              .check = kNonNegative,
              .breaks = "-1"},
    // [output]
    ConfigKey{.name = "output.every",
              .type = T::kInt,
              .scope = S::kAll,
              .help = "keep every N-th sample in the written time series (metrics use all)",
              FXSMC_KEY_I(output.decimation),
              .check = KeyCheck{C::kAtLeastOne},
              .breaks = "0"},
    ConfigKey{.name = "output.decimation",
              .type = T::kInt,
              .scope = S::kAll,
              .help = "the former name of output.every",
              .alias_of = "output.every",
              FXSMC_KEY_I(output.decimation),
              .check = KeyCheck{C::kAtLeastOne}},
    // [levant]: simulation.derivatives = "levant" (Levant's robust exact differentiator).
    ConfigKey{.name = "levant.order",
              .type = T::kInt,
              .scope = S::kAll,
              .rule = "2..5 (s2 needs x1''; Levant's coefficient table)",
              .help = "differentiator order",
              FXSMC_KEY_I(extras.levant.order),
              .breaks = "1",
              .breaks_with = "simulation.derivatives=\"levant\""},
    ConfigKey{.name = "levant.lipschitz",
              .type = T::kFloat,
              .scope = S::kAll,
              .unit = "rad/s^(n+1)",
              .rule = "> 0",
              .help = "L bounds |x1^(order+1)|",
              FXSMC_KEY_F(extras.levant.lipschitz),
              .explore = Explore{1.0, 1e6, true, 0},
              .breaks = "0",
              .breaks_with = "simulation.derivatives=\"levant\""},
    ConfigKey{.name = "levant.lipschitz_q",
              .type = T::kFloat,
              .scope = S::kAll,
              .rule = ">= 0",
              .help = "L of the q' differentiator; 0 = levant.lipschitz",
              FXSMC_KEY_F(extras.levant.lipschitz_q),
              .breaks = "-1",
              .breaks_with = "simulation.derivatives=\"levant\""},
    ConfigKey{.name = "levant.noise",
              .type = T::kFloat,
              .scope = S::kAll,
              .unit = "rad",
              .rule = ">= 0",
              .help = "the bound on the x1 measurement noise the differentiator is designed for "
                      "(sets its accuracy bound, warned when unusable; docs/discretisation.md)",
              FXSMC_KEY_F(extras.levant.noise),
              .breaks = "-1",
              .breaks_with = "simulation.derivatives=\"levant\""},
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
              .explore = Explore{0.1, 100.0, true, 0},
              .breaks = "0",
              .breaks_with =
                  "simulation.controller_mode=\"sampled\"; simulation.derivatives=\"known-input\""},
    ConfigKey{.name = "known_input.noise",
              .type = T::kFloat,
              .scope = S::kAll,
              .unit = "rad",
              .rule = ">= 0",
              .help = "the bound on the x1 measurement noise the observer is designed for "
                      "(sets its accuracy bound; docs/discretisation.md)",
              FXSMC_KEY_F(extras.known_input.noise),
              .breaks = "-1",
              .breaks_with =
                  "simulation.controller_mode=\"sampled\"; simulation.derivatives=\"known-input\""},
    ConfigKey{
        .name = "known_input.accuracy",
        .type = T::kFloat,
        .scope = S::kAll,
        .rule = ">= 0; > 0: the derived bound 6 L max(Ts, (noise/L)^(1/3)) must not exceed it",
        .help = "largest accepted error of the unknown-part estimate; 0 = no requirement",
        FXSMC_KEY_F(extras.known_input.accuracy),
        .breaks = "1e-9",
        .breaks_with =
            "simulation.controller_mode=\"sampled\"; simulation.derivatives=\"known-input\""},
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
              .explore = Explore{0.0, 1e-2, false, 0},
              .breaks = "-1"},
    ConfigKey{.name = "measurement.noise_bound",
              .type = T::kFloat,
              .scope = S::kAll,
              .unit = "rad",
              .rule = ">= 0",
              .help = "uniform noise bound",
              FXSMC_KEY_F(extras.measurement.noise_bound),
              .explore = Explore{0.0, 1e-2, false, 0},
              .breaks = "-1"},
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
              },
              .breaks = "-1"},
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
              },
              .breaks = "-1"},
    ConfigKey{.name = "measurement.delay_samples",
              .type = T::kInt,
              .scope = S::kAll,
              .rule = "whole samples, bounded",
              .help = "x1 sensor delay",
              FXSMC_KEY_I(extras.measurement.delay_samples),
              .explore = Explore{0, 20, false, 1},
              .breaks = "-1"},
    // [actuator]
    ConfigKey{.name = "actuator.u_max",
              .type = T::kFloat,
              .scope = S::kAll,
              .unit = "N m",
              .rule = ">= 0",
              .help = "saturation |u| <= u_max; 0 = off",
              FXSMC_KEY_F(extras.actuator.u_max),
              .explore = Explore{0.0, 500.0, false, 0},
              .breaks = "-1"},
    ConfigKey{.name = "actuator.anti_windup",
              .type = T::kBool,
              .scope = S::kAll,
              .rule = "false with plant.model = \"two-link\" or \"urdf\" (single-joint only)",
              .help = "the observers see sat(u), u1 integrates conditionally (not the paper's)",
              FXSMC_KEY_B(extras.actuator.anti_windup),
              // a batch shares whether the laws run anti-windup (u_limit > 0); u_max is per lane
              .structural_value = [](const RunConfig& c) -> KeyValue {
                return c.controller.u_limit > 0.0;
              },
              .check = relation(anti_windup_rule),
              .breaks = "true"},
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
    case KeyScope::kMultiJoint:
      return multi;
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
    case KeyScope::kMultiJoint:
      return "plant.model = \"two-link\" or \"urdf\"";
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
    if (k.scope == KeyScope::kTwoLink || k.scope == KeyScope::kMultiJoint)
      c.plant_kind = PlantKind::kTwoLink;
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
  // Defaults that fit the paper's plant only: another plant derives them from its stated bounds
  // or is refused (issue 30; apply_sampled_defaults in io/config.cpp).
  if (k.name == "known_input.lipschitz" || k.name == "levant.lipschitz_q") {
    s += " for the paper's plant; another plant: derived, plant.d_dot_bound + max delta2 at "
         "|xhat2| = plant.eta (echoed in run.derived), or required";
  }
  if (k.name == "levant.lipschitz") s += " for the paper's plant; another plant: required";
  if (k.name == "plant.d_dot_bound" && k.scope == KeyScope::kExpressionPlant) s = "(not stated)";
  return s;
}

}  // namespace

nlohmann::json schema_json() {
  static constexpr std::array<std::string_view, 10> kTypeNames{
      "float",     "int",        "bool",      "enum",   "float_array",
      "int_array", "expression", "constants", "string", "string_array"};
  static_assert(static_cast<std::size_t>(KeyType::kStringArray) + 1 == kTypeNames.size());
  static constexpr std::array<std::string_view, 9> kScopeNames{
      "all",          "manipulator",     "expression-plant",     "two-link",   "urdf",
      "single-joint", "paper-reference", "expression-reference", "multi-joint"};
  static_assert(static_cast<std::size_t>(KeyScope::kMultiJoint) + 1 == kScopeNames.size());
  nlohmann::json keys = nlohmann::json::array();
  for (const ConfigKey& k : kKeys) {
    nlohmann::json j{{"name", k.name},
                     {"type", kTypeNames.at(static_cast<std::size_t>(k.type))},
                     {"length", k.length},
                     {"scope", kScopeNames.at(static_cast<std::size_t>(k.scope))},
                     {"applies_when", scope_condition(k.scope)},
                     {"unit", k.unit},
                     {"rule", key_rule(k)},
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
                        default_text(k), key_rule(k), help);
    }
  }
  return md;
}

std::string schema_json_text() { return schema_json().dump(2); }

std::string check_message(const KeyCheck& check, const RunConfig& c) {
  std::string m;
  switch (check.kind) {
    case C::kNone:
    case C::kRelation:
      return {};
    case C::kPositive:
      m = "must be positive";
      break;
    case C::kNonNegative:
      m = "must be non-negative";
      break;
    case C::kAtLeastOne:
      m = "must be at least 1";
      break;
    case C::kWithinMaxAbs:
      m = fmt::format("must not exceed simulation.max_abs = {} in magnitude", c.sim.max_abs);
      break;
  }
  if (!check.why.empty()) fmt::format_to(std::back_inserter(m), " {}", check.why);
  return m;
}

std::string key_rule(const ConfigKey& k) {
  std::string r;
  switch (k.check.kind) {
    case C::kNone:
    case C::kRelation:
      return std::string(k.rule);
    case C::kPositive:
      r = "> 0";
      break;
    case C::kNonNegative:
      r = ">= 0";
      break;
    case C::kAtLeastOne:
      r = ">= 1";
      break;
    case C::kWithinMaxAbs:
      r = "|x| <= simulation.max_abs";
      break;
  }
  if (!k.check.why.empty()) fmt::format_to(std::back_inserter(r), " {}", k.check.why);
  return r;
}

namespace {

bool holds(C kind, double x, const RunConfig& c) {
  switch (kind) {
    case C::kPositive:
      return x > 0.0;
    case C::kNonNegative:
      return x >= 0.0;
    case C::kAtLeastOne:
      return x >= 1.0;
    case C::kWithinMaxAbs:
      return std::abs(x) <= c.sim.max_abs;
    case C::kNone:
    case C::kRelation:
      break;
  }
  return true;
}

/// The elements of a key's value as numbers and as the messages print them.
struct Element {
  double x{0.0};
  std::string text;
};

std::vector<Element> elements(const KeyValue& value) {
  std::vector<Element> out;
  const auto number = [&](double x) { out.push_back({x, format_value(x)}); };
  const auto integer = [&](int n) { out.push_back({static_cast<double>(n), std::to_string(n)}); };
  std::visit(
      [&](const auto& x) {
        using V = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<V, double>) {
          number(x);
        } else if constexpr (std::is_same_v<V, int>) {
          integer(x);
        } else if constexpr (std::is_same_v<V, bool>) {
          out.push_back({x ? 1.0 : 0.0, x ? "true" : "false"});
        } else if constexpr (std::is_same_v<V, std::string>) {
          out.push_back({0.0, fmt::format("\"{}\"", x)});
        } else if constexpr (std::is_same_v<V, std::vector<double>>) {
          for (const double e : x) number(e);
        } else if constexpr (std::is_same_v<V, std::vector<int>>) {
          for (const int e : x) integer(e);
        } else {
          for (const std::string& e : x) out.push_back({0.0, fmt::format("\"{}\"", e)});
        }
      },
      value);
  return out;
}

}  // namespace

void check_keys(const RunConfig& c, Validator& v) {
  Broken broken;
  for (const ConfigKey& k : kKeys) {
    // An alias is the same value as the key it names: checked once, under that key's name.
    if (k.check.kind == C::kNone || !k.alias_of.empty() || !applies(k, c)) continue;
    const std::vector<Element> xs = elements(k.get(c));
    const bool array = k.type == KeyType::kFloatArray || k.type == KeyType::kIntArray ||
                       k.type == KeyType::kStringArray;
    std::string_view shown = k.name;  // the name the file used
    for (const std::string& a : c.aliased) {
      if (const ConfigKey* alias = find_key(a); alias != nullptr && alias->alias_of == k.name)
        shown = alias->name;
    }
    for (std::size_t i = 0; i < xs.size(); ++i) {
      const std::string name = array ? fmt::format("{}[{}]", shown, i) : std::string(shown);
      if (k.check.kind == C::kRelation) {
        broken.clear();
        k.check.relation(c, i, broken);
        for (const std::string& m : broken) v.fail(name, xs[i].text, m);
      } else if (!holds(k.check.kind, xs[i].x, c)) {
        v.fail(name, xs[i].text, check_message(k.check, c));
      }
    }
  }
}

}  // namespace fxsmc
