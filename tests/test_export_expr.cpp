// fxsmc export (issue 32): expression plants' f, g, delta1, delta2 and expression references
// translated into C++ (study/export_expr.hpp) evaluate as the library's evaluator (muParser,
// fxsmc::Expr) does, over random arguments: the translation, compiled by this build's host
// compiler, in double and in float.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <muParser.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "fxsmc/plant/expression.hpp"
#include "fxsmc/study/export_expr.hpp"

namespace fs = std::filesystem;
using namespace fxsmc;

namespace {

/// One expression in (t, x1, x2) and the box its random arguments are drawn from.
struct Case {
  const char* text;
  double lo[3];
  double hi[3];
  bool float_check{true};  ///< continuous and well conditioned there (the float bound applies)
};

constexpr double kT0 = 0.0, kT1 = 10.0;
#define BOX(a, b) \
  {kT0, a, -2.0}, { kT1, b, 2.0 }
#define ANY \
  {kT0, -2.0, -2.0}, { kT1, 2.0, 2.0 }
#define POS \
  {kT0, 0.01, 0.01}, { kT1, 5.0, 5.0 }

const ExprConstants kConstants = {{"k", 0.1}, {"m", 9.81}, {"l", 0.5}, {"n", 3.0}};

// Every operator and function of muParser 2.3.3's defaults, its precedence and associativity
// corners, constants, and the byte code optimiser's rewrites (folding, x^2..x^4, linear forms).
const std::vector<Case> kCases = {
    // operators
    {"x1 + x2", ANY},
    {"x1 - x2", ANY},
    {"x1 * x2", ANY},
    {"x1 / (x2 + 3)", ANY},
    {"x1 ^ x2", POS},
    {"-x1^2", ANY},
    {"2^3^2 * x1", ANY},
    {"x1^x2^2", POS},
    {"x1^-x2^2", POS},
    {"2^-x1^2", ANY},
    {"-x1 + x2", ANY},
    {"+x1 * x2", ANY},
    {"x1 - -x2", ANY},
    {"2*-x1^2", ANY},
    {"-x1*-x2", ANY},
    {"x1 < x2", ANY, false},
    {"x1 > x2", ANY, false},
    {"rint(x1) <= rint(x2)", ANY, false},
    {"rint(x1) >= rint(x2)", ANY, false},
    {"rint(x1) == rint(x2)", ANY, false},
    {"rint(x1) != rint(x2)", ANY, false},
    {"x1 < x2 == x2 < 0", ANY, false},
    {"x1 < x2 < 1", ANY, false},
    {"rint(x1) && x2 > 0", ANY, false},
    {"x1 > 0 || x2 > 0 && t > 5", ANY, false},
    {"(x1 > 0 || x2 > 0) && t > 5", ANY, false},
    {"x1 > 0 ? x2 : t > 5 ? 1 : -1", ANY, false},
    {"x1 > 0 ? x2 > 0 ? 1 : 2 : 3 * x2", ANY, false},
    {"x1 + x2 > 0 ? x1 : x2 * 2", ANY, false},
    {"rint(x1) ? t : x2", ANY, false},
    {"t > 5 ? 0.5 : 0.25", ANY, false},
    // functions
    {"sin(x1 * t)", ANY},
    {"cos(x1 + t)", ANY},
    {"tan(x1 / 2)", ANY},
    {"asin(x1 / 2)", ANY},
    {"acos(x1 / 2)", ANY},
    {"atan(x1 * 10)", ANY},
    {"atan2(x1, x2)", ANY, false},
    {"sinh(x1)", ANY},
    {"cosh(x1)", ANY},
    {"tanh(x1)", ANY},
    {"asinh(x1 * 10)", ANY},
    {"acosh(1 + x1^2)", ANY, false},
    {"atanh(x1 * 0.49)", ANY},
    {"log2(x1)", POS},
    {"log10(x1)", POS},
    {"log(x1)", POS},
    {"ln(x1 * x2)", POS},
    {"exp(x1)", ANY},
    {"sqrt(x1)", POS},
    {"sqrt(x1)", ANY, false},  // NaN for x1 < 0: NaN where muParser's is
    {"log(x1)", ANY, false},
    {"sign(x1)", ANY, false},
    {"sign(rint(x1))", ANY, false},
    {"rint(x1 * 3)", ANY, false},
    {"rint(rint(x1 * 4) / 2)", ANY, false},  // halves: rint rounds them up
    {"abs(x1)", ANY},
    {"sum(x1)", ANY},
    {"sum(x1, x2, t)", ANY},
    {"avg(x1, x2, t, 1)", ANY},
    {"min(x1)", ANY},
    {"min(x1, x2, t - 5)", ANY},
    {"max(x1, min(x2, 0.5), -t, 2 * x2)", ANY},
    {"max(x1, x2) - min(x1, sqrt(x2))", ANY, false},
    // constants
    {"k * x1 + m / (x2 + 3)", ANY},
    {"_pi * x1", ANY},
    {"2 * _pi * t", ANY},
    {"_e^x1", ANY},
    {"x1^n", ANY},
    {"-m / l * sin(x1) - k * x2", ANY},
    // the optimiser's rewrites
    {"x1 / 3", ANY},
    {"2 * x1 / 3", ANY},
    {"(x1 + 1) * 2", ANY},
    {"x1 + 2 + 3", ANY},
    {"2 + x1 - 3", ANY},
    {"x1 - x1 * 0.5", ANY},
    {"3 * x1 - x1", ANY},
    {"x1 + x1 + x1", ANY},
    {"x1^2", ANY},
    {"x1^3", ANY},
    {"x1^4", ANY},
    {"x1^5", ANY},
    {"x2^2 + x1^3", ANY},
    {"t^2 * x1", ANY},
    {"x1 * x1", ANY},
    {"-x1 / 7", ANY},
    {"x1 / -7", ANY},
    {"-(x1 + 0.1) * 3", ANY},
    {"1 / (x1 + 3)", ANY},
    {"(2 * 3 + 1) * x1 / (1 + 1)", ANY},
    {"0.5 * x1 * x2 + 0.25", ANY},
    {"x1 * (0.5 + x2)", ANY},
    {"(x1 - 1) / 3 * 2", ANY},
    {"(x1 + 0.1) * 3", ANY},
    {"x1 + 0.1 + 0.2", ANY},
    {"x1 * 3 * 0.1", ANY},
    {"0.3 - x1 * 0.1 + x1", ANY},
    {"x1 / 0.3 * 0.7", ANY},
    {"t * 3 * 0.1 + x1", ANY},
    {"2 * x1 / sqrt(2)", ANY},
    {"(x1 + 0.1) * sin(1) / 3", ANY},
    {"x1^(1 + 2)", ANY},
    {"x1^sqrt(9)", ANY},
    {"x1 / max(2, 3) * 3", ANY},
    {"(x1 + 1) * (1 ? 0.3 : 2)", ANY},
    {"(x1 + 1) * -0.3", ANY},
    {"(x1 + 1) * (2 < 3) * 0.3", ANY},
    {"+x1 * 3 / 7", ANY},
    {"(+x1 + 0.1) * 3", ANY},
    {"0.5 || 0 ? x1 : x2", ANY, false},
    {"2.5 && 0.5 ? x1 : x2", ANY, false},
    // typical plants
    {"-9.81 / 0.5 * sin(x1) - 0.1 * x2", ANY},
    {"1 / (0.5 + 0.1 * cos(x1)^2)", ANY},
    {"0.2 * sin(2 * t) * x1 + 0.1 * sign(x2)", ANY, false},
    {"sin(100 * t) * x1", ANY},
    {"t * x1 + t / 3", ANY},
    {"1.5e-2 * x1 + .5 * x2 + 2.", ANY},
};

#undef BOX
#undef ANY
#undef POS

int sh(const std::string& cmd) { return std::system(cmd.c_str()); }

fs::path fresh_dir(const std::string& name) {
  // Per process: other builds of the tree may run this test at the same time.
  fs::path d = fs::temp_directory_path() /
               ("fxsmc_test_export_expr_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

/// The flags of an exported folder's host build (tests/test_export.cpp), warnings that catch a
/// float build's silent double<->float conversions, and -fno-builtin: GCC would evaluate a libm
/// call of constant arguments at compile time (MPFR, correctly rounded) where glibc at run time,
/// as muParser calls it, may be an ulp off (sinh(sum(0.1, cos(0.1)))).
std::string compile(const fs::path& src, const fs::path& exe) {
  const std::string cxx = FXSMC_HOST_CXX;
  const std::string cmd =
      cxx +
      " -std=c++20 -O2 -fno-exceptions -fno-rtti -ffp-contract=off "
      "-fno-math-errno -fno-builtin -Wall -Wextra -Wconversion -Wdouble-promotion "
      "-Wshadow -Werror -I" FXSMC_SOURCE_DIR "/include " +
      src.string() + " -o " + exe.string();
  return sh(cmd) == 0 ? std::string() : cmd;
}

std::uint64_t ordered(double x) {
  std::uint64_t b = 0;
  std::memcpy(&b, &x, sizeof b);
  return (b >> 63U) != 0U ? ~b + 1U : b | (std::uint64_t{1} << 63U);  // -0 and +0 both 2^63
}
/// Units in the last place between a and b (0 for +0 and -0); both NaN: 0.
std::uint64_t ulps(double a, double b) {
  if (std::isnan(a) || std::isnan(b)) return std::isnan(a) && std::isnan(b) ? 0 : UINT64_MAX;
  const std::uint64_t x = ordered(a), y = ordered(b);
  return x > y ? x - y : y - x;
}

std::vector<std::vector<double>> read_rows(const fs::path& p) {
  std::vector<std::vector<double>> rows;
  std::ifstream in(p);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::vector<double> r;
    std::string w;
    while (ls >> w) r.push_back(std::strtod(w.c_str(), nullptr));  // hex floats: exact
    rows.push_back(r);
  }
  return rows;
}

/// Translates `texts` (in t, x1, x2, kConstants), compiles them as function templates and
/// evaluates them at `args` ({index of the text, t, x1, x2} each) in double and float: one row
/// {double value, float value} per argument; empty after a failure.
std::vector<std::vector<double>> run_translated(const fs::path& dir,
                                                const std::vector<std::string>& texts,
                                                const std::vector<std::vector<double>>& args) {
  const std::vector<std::string> vars = {"t", "x1", "x2"};
  std::string src = "#include <cmath>\n#include <cstdio>\n\n";
  std::string table_d, table_f;
  for (std::size_t i = 0; i < texts.size(); ++i) {
    std::string code;
    try {
      code = expr_to_cpp(texts[i], vars, kConstants);
    } catch (const std::invalid_argument& e) {
      ADD_FAILURE() << texts[i] << ": " << e.what();
      return {};
    }
    src += fmt::format(
        "// {}\ntemplate <class V>\nV e{}([[maybe_unused]] double t, [[maybe_unused]] V x1, "
        "[[maybe_unused]] V x2) noexcept {{\n  return {};\n}}\n",
        texts[i], i, code);
    table_d += fmt::format("e{}<double>, ", i);
    table_f += fmt::format("e{}<float>, ", i);
  }
  src +=
      "using Fd = double (*)(double, double, double) noexcept;\n"
      "using Ff = float (*)(double, float, float) noexcept;\n"
      "static const Fd kd[] = {" +
      table_d + "};\nstatic const Ff kf[] = {" + table_f + "};\n" +
      R"(int main(int argc, char** argv) {
  if (argc != 3) return 2;
  FILE* in = std::fopen(argv[1], "r");
  FILE* out = std::fopen(argv[2], "w");
  if (in == nullptr || out == nullptr) return 2;
  int i = 0;
  double t = 0.0, a = 0.0, b = 0.0;
  while (std::fscanf(in, "%d %la %la %la", &i, &t, &a, &b) == 4) {
    const float f = kf[i](t, static_cast<float>(a), static_cast<float>(b));
    std::fprintf(out, "%a %a\n", kd[i](t, a, b), static_cast<double>(f));
  }
  std::fclose(out);
  std::fclose(in);
  return 0;
}
)";
  std::ofstream(dir / "cases.cpp") << src;
  const std::string failed = compile(dir / "cases.cpp", dir / "cases");
  if (!failed.empty()) {
    ADD_FAILURE() << failed;
    return {};
  }
  {
    std::ofstream in(dir / "args.txt");
    for (const auto& a : args) in << fmt::format("{} {:a} {:a} {:a}\n", a[0], a[1], a[2], a[3]);
  }
  if (sh((dir / "cases").string() + " " + (dir / "args.txt").string() + " " +
         (dir / "out.txt").string()) != 0) {
    ADD_FAILURE() << "running " << (dir / "cases").string();
    return {};
  }
  return read_rows(dir / "out.txt");
}

constexpr int kDraws = 2000;  // random argument tuples per expression

}  // namespace

// Each expression, translated and compiled, returns muParser's value to the bit in double (+0
// and -0 counted equal; NaN where muParser's is NaN): the translation follows muParser's
// grammar, its MathImpl formulas and its byte code optimiser's rewrites, and the host compiler
// (-ffp-contract=off, no -ffast-math) performs the same IEEE operations. In float, within
// 2e-5 of max(1, |double value|) where the expression is continuous and well conditioned on its
// box (float's eps is 1.2e-7: a few roundings of the arguments and of each operation, times the
// condition numbers up to ~20 of the boxes' asinh(10 x), exp and pow).
TEST(ExportExpr, TranslationEvaluatesAsTheEvaluator) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "compiles the translation with the host compiler: the release build runs it";
#endif
  const std::vector<std::string> vars = {"t", "x1", "x2"};
  // The arguments: doubles drawn in each box (the float build gets them rounded to float).
  std::mt19937_64 rng(20261224);
  std::vector<std::string> texts;
  std::vector<std::vector<double>> args;
  for (std::size_t i = 0; i < kCases.size(); ++i) {
    texts.emplace_back(kCases[i].text);
    for (int k = 0; k < kDraws; ++k) {
      std::vector<double> a = {static_cast<double>(i), 0.0, 0.0, 0.0};
      for (std::size_t j = 0; j < 3; ++j) {
        std::uniform_real_distribution<double> u(kCases[i].lo[j], kCases[i].hi[j]);
        a[j + 1] = u(rng);
      }
      args.push_back(a);
    }
  }
  const fs::path dir = fresh_dir("cases");
  const auto rows = run_translated(dir, texts, args);
  ASSERT_EQ(rows.size(), args.size());
  for (auto& a : args) a.erase(a.begin());  // (t, x1, x2)

  double worst_float = 0.0;
  std::string worst_float_text;
  for (std::size_t i = 0; i < kCases.size(); ++i) {
    const Expr e(kCases[i].text, vars, kConstants);
    std::uint64_t max_ulp = 0;
    double max_float = 0.0;
    std::size_t nan = 0;
    for (int k = 0; k < kDraws; ++k) {
      const std::size_t r = i * kDraws + static_cast<std::size_t>(k);
      const std::vector<double>& a = args[r];
      const double want = e(a[0], a[1], a[2]);
      const double got = rows[r][0];
      const std::uint64_t d = ulps(got, want);
      if (d > max_ulp) {
        EXPECT_EQ(d, 0U) << kCases[i].text << " at t = " << a[0] << ", x1 = " << a[1]
                         << ", x2 = " << a[2] << ": translated " << got << ", muParser " << want
                         << "\n  as " << expr_to_cpp(kCases[i].text, vars, kConstants);
        max_ulp = d;
      }
      nan += std::isnan(want) ? 1U : 0U;
      if (kCases[i].float_check && std::isfinite(got)) {
        max_float = std::max(max_float, std::abs(rows[r][1] - got) / std::max(1.0, std::abs(got)));
      }
    }
    if (kCases[i].float_check) {
      EXPECT_LE(max_float, 2e-5) << kCases[i].text;
      EXPECT_EQ(nan, 0U) << kCases[i].text << ": NaN inside the box of a float-checked case";
      if (max_float > worst_float) {
        worst_float = max_float;
        worst_float_text = kCases[i].text;
      }
    }
  }
  std::printf("[          ] %zu expressions x %d arguments; float vs double: worst %.3g (%s)\n",
              kCases.size(), kDraws, worst_float, worst_float_text.c_str());
  if (!HasFailure()) fs::remove_all(dir);
}

namespace {
/// A random expression text over t, x1, x2, kConstants: operands written next to each other
/// without parentheses where the grammar allows, so the text's parse, not the generator's tree,
/// decides the precedence.
std::string random_text(std::mt19937_64& rng, int depth) {
  const auto pick = [&](std::size_t n) {
    return std::uniform_int_distribution<std::size_t>(0, n - 1)(rng);
  };
  static const std::vector<std::string> kLeaves = {"t",    "x1",  "x2", "2",   "0.5", "3",
                                                   "1e-1", ".25", "k",  "_pi", "n",   "x1"};
  static const std::vector<std::string> kBinary = {"+",  "-",  "*",  "/",  "^",  "<",
                                                   ">",  "<=", ">=", "==", "!=", "&&",
                                                   "||", "+",  "-",  "*",  "*",  "/"};
  if (depth == 0 || pick(4) == 0) return kLeaves[pick(kLeaves.size())];
  switch (pick(6)) {
    case 0: {  // a sign
      std::string a = random_text(rng, depth - 1);
      if (a[0] == '-' || a[0] == '+') a = "(" + a + ")";  // muParser refuses "--x"
      return (pick(3) == 0 ? "+" : "-") + a;
    }
    case 1:
      return "(" + random_text(rng, depth - 1) + ")";
    case 2:
      return random_text(rng, depth - 1) + " ? " + random_text(rng, depth - 1) + " : " +
             random_text(rng, depth - 1);
    case 3: {
      const std::vector<std::string>& funs = expr_cpp_functions();
      const std::string& f = funs[pick(funs.size())];
      const int argc = f == "atan2" ? 2
                       : (f == "sum" || f == "avg" || f == "min" || f == "max")
                           ? 1 + static_cast<int>(pick(4))
                           : 1;
      std::string s = f + "(";
      for (int k = 0; k < argc; ++k) s += (k > 0 ? ", " : "") + random_text(rng, depth - 1);
      return s + ")";
    }
    default:
      return random_text(rng, depth - 1) + " " + kBinary[pick(kBinary.size())] + " " +
             random_text(rng, depth - 1);
  }
}
}  // namespace

// 400 random expressions (every operator, function, sign and ?: mixed without parentheses), each
// at 200 random arguments in [-3, 3]: the translation returns muParser's value to the bit (NaN
// where it is NaN), as for the table of cases.
TEST(ExportExpr, RandomExpressionsEvaluateAsTheEvaluator) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "compiles the translation with the host compiler: the release build runs it";
#endif
  const std::vector<std::string> vars = {"t", "x1", "x2"};
  std::mt19937_64 rng(32);
  std::vector<std::string> texts;
  std::vector<Expr> exprs;
  while (texts.size() < 400) {
    std::string text = random_text(rng, 4);
    try {
      exprs.emplace_back(text, vars, kConstants);
    } catch (const std::invalid_argument&) {
      continue;  // muParser refuses it too: nothing to translate
    }
    texts.push_back(std::move(text));
  }
  constexpr int kPer = 200;
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  std::vector<std::vector<double>> args;
  for (std::size_t i = 0; i < texts.size(); ++i) {
    for (int k = 0; k < kPer; ++k) args.push_back({static_cast<double>(i), u(rng), u(rng), u(rng)});
  }
  const fs::path dir = fresh_dir("random");
  const auto rows = run_translated(dir, texts, args);
  ASSERT_EQ(rows.size(), args.size());
  std::size_t nan = 0;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const std::vector<double>& a = args[r];
    const std::size_t i = r / kPer;
    const double want = exprs[i](a[1], a[2], a[3]);
    nan += std::isnan(want) ? 1U : 0U;
    ASSERT_EQ(ulps(rows[r][0], want), 0U)
        << texts[i] << " at t = " << a[1] << ", x1 = " << a[2] << ", x2 = " << a[3]
        << ": translated " << rows[r][0] << ", muParser " << want << "\n  as "
        << expr_to_cpp(texts[i], vars, kConstants);
  }
  std::printf("[          ] %zu random expressions x %d arguments, %zu NaN values\n", texts.size(),
              kPer, nan);
  if (!HasFailure()) fs::remove_all(dir);
}

// muParser's default functions and operators are exactly the ones translated: an upgrade that
// adds one fails here rather than at `fxsmc export`.
TEST(ExportExpr, EveryDefaultFunctionAndOperatorIsTranslated) {
  mu::Parser p;
  std::vector<std::string> mu_funs;
  for (const auto& [name, cb] : p.GetFunDef()) {
    mu_funs.push_back(name);
    const int argc = cb.GetArgc();
    for (int n = argc < 0 ? 1 : argc; n <= (argc < 0 ? 4 : argc); ++n) {
      std::string text = name + "(x1";
      for (int k = 1; k < n; ++k) text += ", x2";
      text += ")";
      EXPECT_NO_THROW((void)expr_to_cpp(text, {"x1", "x2"}, {})) << text;
    }
  }
  std::vector<std::string> ours = expr_cpp_functions();
  std::sort(mu_funs.begin(), mu_funs.end());
  std::sort(ours.begin(), ours.end());
  EXPECT_EQ(mu_funs, ours);

  std::vector<std::string> ops;
  for (const char** o = p.GetOprtDef(); *o != nullptr; ++o) ops.emplace_back(*o);
  const std::vector<std::string> expected = {"<=", ">=", "!=", "==", "<", ">", "+", "-", "*",
                                             "/",  "^",  "&&", "||", "=", "(", ")", "?", ":"};
  EXPECT_EQ(ops, expected) << "muParser's built-in operators changed: see export_expr.cpp";
}

// What muParser accepts and the translation does not ("=" assigns to a variable, "," gives
// several results) and names muParser would not accept either: std::invalid_argument naming
// the token.
TEST(ExportExpr, UntranslatedTokensThrowNamingThem) {
  const std::vector<std::string> vars = {"t", "x1"};
  const auto message = [&](const std::string& text) {
    try {
      (void)expr_to_cpp(text, vars, {{"k", 1.0}});
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no throw");
  };
  EXPECT_NE(message("x1 = 3").find("\"=\""), std::string::npos) << message("x1 = 3");
  EXPECT_NE(message("x1, 2").find("\",\""), std::string::npos) << message("x1, 2");
  EXPECT_NE(message("x1 + foo").find("\"foo\""), std::string::npos) << message("x1 + foo");
  EXPECT_NE(message("bar(x1)").find("\"bar\""), std::string::npos) << message("bar(x1)");
  EXPECT_NE(message("--x1").find("\"-\""), std::string::npos) << message("--x1");
  EXPECT_NE(message("atan2(x1)").find("atan2"), std::string::npos) << message("atan2(x1)");
  EXPECT_NE(message("x1 $ 2").find("\"$\""), std::string::npos) << message("x1 $ 2");
  EXPECT_EQ(message("k * x1 + t"), "no throw");
  // The model helper names the key.
  ExpressionPlantSpec s;
  s.g = "1 + x2";  // g(t, x1) has no x2
  try {
    (void)expression_model_cpp(s, "M");
    ADD_FAILURE() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("plant.g"), std::string::npos) << e.what();
  }
}

// Literals read back to the same double: 17 significant digits, negative ones parenthesised.
TEST(ExportExpr, LiteralsKeepEveryBit) {
  const std::string c =
      expr_to_cpp("0.1 * x1 + 1e-300 * x2 + 123456789.123456789", {"x1", "x2"}, {});
  EXPECT_NE(c.find("0.10000000000000001"), std::string::npos) << c;
  EXPECT_NE(c.find("1e-300"), std::string::npos) << c;
  EXPECT_NE(expr_to_cpp("x1 - 0.3", {"x1"}, {}).find("(-0.29999999999999999)"), std::string::npos);
  EXPECT_NE(c.find("123456789.12345679"), std::string::npos) << c;
  EXPECT_EQ(expr_to_cpp("t * 2", {"t"}, {}, "double").find("V("), std::string::npos);
}

// The generated model struct (NominalModelFor<M<V>, V>, checked by the compiler) returns
// ExpressionModel's f, g, delta1, delta2 and eta in double to the bit, and the float struct
// within the float bound of the case test; the reference struct ExpressionReference's RefSample.
TEST(ExportExpr, ModelAndReferenceStructsMatchTheEvaluator) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "compiles the translation with the host compiler: the release build runs it";
#endif
  ExpressionPlantSpec s;
  s.constants = {{"m", 0.5}, {"lc", 0.3}, {"gr", 9.81}, {"b", 0.1}};
  s.f = "-gr / lc * sin(x1) - b / (m * lc^2) * x2 + 0.2 * sin(2 * _pi * t)";
  s.g = "1 / (m * lc^2) * (1 + 0.1 * cos(x1)^2)";
  s.delta1 = "0.1 * abs(x1) + 0.05 * xhat2^2";
  s.delta2 = "0.2 + 0.1 * abs(xhat2) + 0.01 * sin(t)";
  s.eta = 1.5;
  ExpressionReferenceSpec r;
  r.constants = {{"A", 0.5}, {"w", 2.0}};
  r.x1d = "A * sin(w * t)";
  r.x2d = "A * w * cos(w * t)";
  r.x2d_dot = "-A * w^2 * sin(w * t)";

  const fs::path dir = fresh_dir("model");
  std::string model, ref;
  ASSERT_NO_THROW(model = expression_model_cpp(s, "ExportedModel"));
  ASSERT_NO_THROW(ref = expression_reference_cpp(r, "ExportedReference"));
  std::ofstream(dir / "model.cpp") << "#include <cmath>\n#include <cstdio>\n"
                                   << "#include \"fxsmc/plant/concepts.hpp\"\n"
                                   << "#include \"fxsmc/plant/reference.hpp\"\n\n"
                                   << model << "\n"
                                   << ref << "\n"
                                   <<
      R"(static_assert(fxsmc::NominalModelFor<ExportedModel<double>, double>);
static_assert(fxsmc::NominalModelFor<ExportedModel<float>, float>);
static_assert(noexcept(ExportedReference{}(0.0).x1d));
int main(int argc, char** argv) {
  if (argc != 3) return 2;
  FILE* in = std::fopen(argv[1], "r");
  FILE* out = std::fopen(argv[2], "w");
  if (in == nullptr || out == nullptr) return 2;
  const ExportedModel<double> md;
  const ExportedModel<float> mf;
  const ExportedReference rf;
  double t = 0.0, a = 0.0, b = 0.0;
  while (std::fscanf(in, "%la %la %la", &t, &a, &b) == 3) {
    const float fa = static_cast<float>(a), fb = static_cast<float>(b);
    const fxsmc::RefSample q = rf(t);
    std::fprintf(out, "%a %a %a %a %a %a %a %a %a %a %a %a %a\n", md.f(t, a, b), md.g(t, a),
                 md.delta1(t, a, b), md.delta2(t, a, b), md.eta(),
                 static_cast<double>(mf.f(t, fa, fb)), static_cast<double>(mf.g(t, fa)),
                 static_cast<double>(mf.delta1(t, fa, fb)), static_cast<double>(mf.delta2(t, fa, fb)),
                 static_cast<double>(mf.eta()), q.x1d, q.x2d, q.x2d_dot);
  }
  std::fclose(out);
  std::fclose(in);
  return 0;
}
)";
  const std::string failed = compile(dir / "model.cpp", dir / "model");
  ASSERT_TRUE(failed.empty()) << failed << "\n" << model << ref;

  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> ut(0.0, 10.0), ux(-3.0, 3.0);
  std::vector<std::vector<double>> args;
  {
    std::ofstream in(dir / "args.txt");
    for (int k = 0; k < kDraws; ++k) {
      const std::vector<double> a = {ut(rng), ux(rng), ux(rng)};
      in << fmt::format("{:a} {:a} {:a}\n", a[0], a[1], a[2]);
      args.push_back(a);
    }
  }
  ASSERT_EQ(sh((dir / "model").string() + " " + (dir / "args.txt").string() + " " +
               (dir / "out.txt").string()),
            0);
  const auto rows = read_rows(dir / "out.txt");
  ASSERT_EQ(rows.size(), args.size());
  const ExpressionPlant plant = make_expression_plant(s, ExprProbe{});
  const ExpressionModel& m = plant.model();
  const ExpressionReference reference = make_expression_reference(r, 0.0);
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const double t = args[k][0], x1 = args[k][1], x2 = args[k][2];
    const std::vector<double> want = {m.f(t, x1, x2), m.g(t, x1), m.delta1(t, x1, x2),
                                      m.delta2(t, x1, x2), m.eta()};
    const RefSample q = reference(t);
    const std::vector<double> want_ref = {q.x1d, q.x2d, q.x2d_dot};
    for (std::size_t j = 0; j < 5; ++j) {
      ASSERT_EQ(ulps(rows[k][j], want[j]), 0U) << "member " << j << " at row " << k;
      EXPECT_LE(std::abs(rows[k][5 + j] - want[j]) / std::max(1.0, std::abs(want[j])), 2e-5)
          << "float member " << j << " at row " << k;
    }
    for (std::size_t j = 0; j < 3; ++j) {
      ASSERT_EQ(ulps(rows[k][10 + j], want_ref[j]), 0U) << "reference " << j << " at row " << k;
    }
  }
  if (!HasFailure()) fs::remove_all(dir);
}

// The translation compiles freestanding for a Cortex-M4F (arm-none-eabi-g++, the exported
// folder's flags, -Werror with -Wconversion -Wdouble-promotion) in float and double, and the
// object needs no heap, exceptions or RTTI (its undefined symbols are libm's functions only).
TEST(ExportExpr, CompilesForCortexM4WithoutHeap) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "cross-compiles the translation: the release build runs it";
#endif
  if (sh("command -v arm-none-eabi-g++ > /dev/null 2>&1") != 0) {
    GTEST_SKIP() << "arm-none-eabi-g++ is not installed (scripts/deps.sh installs it)";
  }
  ExpressionPlantSpec s;
  s.constants = kConstants;
  s.f = "-m / l * sin(x1) - k * x2 + 0.2 * sin(2 * _pi * t)";
  s.g = "1 / (l^2 + 0.1 * cos(x1)^2)";
  s.delta1 = "0.1 * abs(x1) + 0.05 * xhat2^2 + asinh(x1) + acosh(2 + x1^2) + atanh(x1 / 9)";
  s.delta2 = "max(0.2, sign(xhat2), rint(x1)) + log2(1 + x1^2) + (x1 > 0 && t < 1 ? 1 : 0)";
  ExpressionReferenceSpec r;
  r.x1d = "0.5 * sin(2 * t)";
  r.x2d = "cos(2 * t)";
  r.x2d_dot = "-2 * sin(2 * t)";
  const fs::path dir = fresh_dir("m4");
  std::string src = "#include <cmath>\n#include \"fxsmc/plant/reference.hpp\"\n\n" +
                    expression_model_cpp(s, "Model") + expression_reference_cpp(r, "Ref");
  for (std::size_t i = 0; i < kCases.size(); ++i) {
    src += fmt::format(
        "template <class V>\nV e{}([[maybe_unused]] double t, [[maybe_unused]] V x1, "
        "[[maybe_unused]] V x2) noexcept {{\n  return {};\n}}\n",
        i, expr_to_cpp(kCases[i].text, {"t", "x1", "x2"}, kConstants));
    src += fmt::format(
        "extern \"C\" float case_f{0}(double t, float a, float b) {{ return e{0}<float>(t, a, b); "
        "}}\nextern \"C\" double case_d{0}(double t, double a, double b) {{ return "
        "e{0}<double>(t, a, b); }}\n",
        i);
  }
  src += R"(extern "C" float model_f(double t, float a, float b) {
  const Model<float> m;
  return m.f(t, a, b) + m.g(t, a) + m.delta1(t, a, b) + m.delta2(t, a, b) + m.eta();
}
extern "C" double model_d(double t, double a, double b) {
  const Model<double> m;
  return m.f(t, a, b) + m.g(t, a) + m.delta1(t, a, b) + m.delta2(t, a, b) + m.eta();
}
extern "C" double ref_x1d(double t) { return Ref{}(t).x1d; }
)";
  std::ofstream(dir / "m4.cpp") << src;
  const std::string cmd =
      "cd " + dir.string() +
      " && arm-none-eabi-g++ -mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard "
      "-std=c++20 -O2 -fno-exceptions -fno-rtti -ffp-contract=off -fno-math-errno -Wall -Wextra "
      "-Wconversion -Wdouble-promotion -Wshadow -Werror -I" FXSMC_SOURCE_DIR
      "/include -c m4.cpp -o m4.o && arm-none-eabi-nm -u m4.o > undefined.txt";
  ASSERT_EQ(sh(cmd), 0) << cmd;
  std::ifstream in(dir / "undefined.txt");
  std::string line, names;
  while (std::getline(in, line)) {
    names += " " + line.substr(line.find_last_of(' ') + 1);
    for (const char* bad : {"malloc", "free", "_Znw", "_Zdl", "__cxa", "_ZTI", "printf"}) {
      EXPECT_EQ(line.find(bad), std::string::npos) << line;
    }
  }
  std::printf("[          ] undefined symbols of the Cortex-M4 object:%s\n", names.c_str());
  if (!HasFailure()) fs::remove_all(dir);
}
