#include "fxsmc/study/export_expr.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <memory>
#include <stdexcept>
#include <utility>

namespace fxsmc {

namespace {

// muParser 2.3.3's default functions (Parser::InitFun) and their arity (-1: variadic, >= 1).
struct FunInfo {
  const char* name;
  int argc;
};
constexpr FunInfo kFunctions[] = {
    {"sin", 1},   {"cos", 1},  {"tan", 1},  {"asin", 1},  {"acos", 1},  {"atan", 1},  {"atan2", 2},
    {"sinh", 1},  {"cosh", 1}, {"tanh", 1}, {"asinh", 1}, {"acosh", 1}, {"atanh", 1}, {"log2", 1},
    {"log10", 1}, {"log", 1},  {"ln", 1},   {"exp", 1},   {"sqrt", 1},  {"sign", 1},  {"rint", 1},
    {"abs", 1},   {"sum", -1}, {"avg", -1}, {"min", -1},  {"max", -1}};

const FunInfo* find_function(std::string_view name) {
  for (const FunInfo& f : kFunctions) {
    if (name == f.name) return &f;
  }
  return nullptr;
}

struct Token {
  enum class Kind { kNum, kName, kOp, kEnd } kind{Kind::kEnd};
  std::string text;
  std::size_t pos{0};
  double value{0.0};
};

[[noreturn]] void fail(const std::string& what, std::size_t pos) {
  throw std::invalid_argument(fmt::format("{} at position {} (positions count from 0)", what, pos));
}

// As muParser's token reader for the default parser: numbers as std::istream >> double reads
// them (digits, one '.', an exponent; never a sign: a leading '-' is the unary operator), names
// of [A-Za-z0-9_], the built-in operators.
std::vector<Token> tokenize(std::string_view s) {
  std::vector<Token> out;
  std::size_t i = 0;
  const auto digit = [&](std::size_t k) {
    return k < s.size() && std::isdigit(static_cast<unsigned char>(s[k])) != 0;
  };
  while (true) {
    while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i])) != 0) ++i;
    Token t;
    t.pos = i;
    if (i >= s.size()) {
      out.push_back(t);
      return out;
    }
    const char c = s[i];
    if (digit(i) || (c == '.' && digit(i + 1))) {
      std::size_t k = i;
      while (digit(k)) ++k;
      if (k < s.size() && s[k] == '.') {
        ++k;
        while (digit(k)) ++k;
      }
      if (k < s.size() && (s[k] == 'e' || s[k] == 'E')) {
        std::size_t e = k + 1;
        if (e < s.size() && (s[e] == '+' || s[e] == '-')) ++e;
        if (digit(e)) {
          while (digit(e)) ++e;
          k = e;
        }
      }
      t.kind = Token::Kind::kNum;
      t.text = std::string(s.substr(i, k - i));
      t.value = std::strtod(t.text.c_str(), nullptr);  // correctly rounded, as the stream's
      i = k;
    } else if (std::isalpha(static_cast<unsigned char>(c)) != 0 || c == '_') {
      std::size_t k = i;
      while (k < s.size() && (std::isalnum(static_cast<unsigned char>(s[k])) != 0 || s[k] == '_'))
        ++k;
      t.kind = Token::Kind::kName;
      t.text = std::string(s.substr(i, k - i));
      i = k;
    } else {
      static constexpr const char* kTwo[] = {"<=", ">=", "!=", "==", "&&", "||"};
      t.kind = Token::Kind::kOp;
      for (const char* op : kTwo) {
        if (s.substr(i, 2) == op) t.text = op;
      }
      if (t.text.empty()) {
        if (std::string_view("<>+-*/^?:(),=").find(c) == std::string_view::npos)
          fail(fmt::format("unexpected character \"{}\"", c), i);
        t.text = std::string(1, c);
      }
      i += t.text.size();
    }
    out.push_back(std::move(t));
  }
}

struct Node {
  enum class Kind { kNum, kVar, kUnary, kBinary, kTernary, kCall } kind{Kind::kNum};
  double value{0.0};  ///< kNum (numbers and constants)
  std::string name;   ///< kVar: the variable; kUnary, kBinary: the operator; kCall: the function
  std::vector<Node> kids;
};

// Recursive descent over muParser 2.3.3's precedence (muParserDef.h, EOprtPrecedence).
class Parser {
 public:
  Parser(std::string_view text, const std::vector<std::string>& vars, const ExprConstants& cs)
      : toks_(tokenize(text)), vars_(vars), constants_(cs) {}

  Node parse() {
    Node n = ternary();
    if (is(",")) fail("\",\" outside a function call (several results) is not translated", pos());
    if (peek().kind != Token::Kind::kEnd)
      fail(fmt::format("unexpected \"{}\"", peek().text), pos());
    return n;
  }

 private:
  [[nodiscard]] const Token& peek() const { return toks_[i_]; }
  [[nodiscard]] std::size_t pos() const { return peek().pos; }
  [[nodiscard]] bool is(std::string_view op) const {
    return peek().kind == Token::Kind::kOp && peek().text == op;
  }
  bool take(std::string_view op) {
    if (!is(op)) return false;
    ++i_;
    return true;
  }
  static Node binary(std::string op, Node a, Node b) {
    Node n;
    n.kind = Node::Kind::kBinary;
    n.name = std::move(op);
    n.kids.push_back(std::move(a));
    n.kids.push_back(std::move(b));
    return n;
  }

  // c ? a : b, the lowest, right-associative: a ? b : c ? d : e = a ? b : (c ? d : e).
  Node ternary() {
    Node c = lor();
    if (!take("?")) return c;
    Node n;
    n.kind = Node::Kind::kTernary;
    n.kids.push_back(std::move(c));
    n.kids.push_back(ternary());
    if (!take(":")) fail("\"?\" without its \":\"", pos());
    n.kids.push_back(ternary());
    return n;
  }
  Node lor() {
    Node l = land();
    while (take("||")) l = binary("||", std::move(l), land());
    return l;
  }
  Node land() {
    Node l = cmp();
    while (take("&&")) l = binary("&&", std::move(l), cmp());
    return l;
  }
  Node cmp() {
    Node l = add();
    while (true) {
      std::string op;
      for (const char* o : {"<=", ">=", "!=", "==", "<", ">"}) {
        if (op.empty() && is(o)) op = o;
      }
      if (op.empty()) return l;
      ++i_;
      l = binary(op, std::move(l), add());
    }
  }
  Node add() {
    Node l = mul();
    while (is("+") || is("-")) {
      std::string op = peek().text;
      ++i_;
      l = binary(op, std::move(l), mul());
    }
    return l;
  }
  Node mul() {
    Node l = unary();
    while (is("*") || is("/")) {
      std::string op = peek().text;
      ++i_;
      l = binary(op, std::move(l), unary());
    }
    return l;
  }
  // One sign (muParser refuses "--x"), looser than ^: -x^2 = -(x^2).
  Node unary() {
    if (is("-") || is("+")) {
      Node n;
      n.kind = Node::Kind::kUnary;
      n.name = peek().text;
      ++i_;
      n.kids.push_back(power());
      return n;
    }
    return power();
  }
  // Right-associative, its exponent may carry a sign: 2^-3^2 = 2^(-(3^2)).
  Node power() {
    Node base = primary();
    if (!take("^")) return base;
    return binary("^", std::move(base), unary());
  }
  Node primary() {
    const Token& t = peek();
    if (t.kind == Token::Kind::kNum) {
      ++i_;
      Node n;
      n.value = t.value;
      return n;
    }
    if (t.kind == Token::Kind::kName) {
      ++i_;
      if (is("(")) return call(t);
      Node n;
      if (std::find(vars_.begin(), vars_.end(), t.text) != vars_.end()) {
        n.kind = Node::Kind::kVar;
        n.name = t.text;
        return n;
      }
      // src/plant/expression.cpp: _pi and _e to double precision, then the [constants] table
      // (which may redefine them).
      if (const auto it = constants_.find(t.text); it != constants_.end()) {
        n.value = it->second;
        return n;
      }
      if (t.text == "_pi") {
        n.value = 3.14159265358979323846;
        return n;
      }
      if (t.text == "_e") {
        n.value = 2.71828182845904523536;
        return n;
      }
      if (find_function(t.text) != nullptr)
        fail(fmt::format("function \"{}\" without its \"(\"", t.text), t.pos);
      fail(fmt::format("unknown name \"{}\"", t.text), t.pos);
    }
    if (take("(")) {
      Node n = ternary();
      if (!take(")")) fail("missing \")\"", pos());
      return n;
    }
    if (is("=")) fail("\"=\" (assignment) is not translated", pos());
    if (t.kind == Token::Kind::kEnd) fail("unexpected end of expression", pos());
    fail(fmt::format("unexpected \"{}\"", t.text), t.pos);
  }
  Node call(const Token& name) {
    const FunInfo* f = find_function(name.text);
    if (f == nullptr) fail(fmt::format("unknown function \"{}\"", name.text), name.pos);
    ++i_;  // "("
    Node n;
    n.kind = Node::Kind::kCall;
    n.name = name.text;
    if (!is(")")) {
      n.kids.push_back(ternary());
      while (take(",")) n.kids.push_back(ternary());
    }
    if (!take(")")) fail(fmt::format("missing \")\" of \"{}\"", name.text), pos());
    const int argc = static_cast<int>(n.kids.size());
    if ((f->argc > 0 && argc != f->argc) || argc == 0)
      fail(fmt::format("wrong number of arguments of \"{}\"", name.text), name.pos);
    return n;
  }

  std::vector<Token> toks_;
  std::size_t i_{0};
  const std::vector<std::string>& vars_;
  const ExprConstants& constants_;
};

/// A double as a C++ literal that reads back to it (17 significant digits).
std::string literal(double v) {
  if (std::isnan(v)) return "__builtin_nan(\"\")";
  if (std::isinf(v)) return v > 0 ? "__builtin_inf()" : "(-__builtin_inf())";
  std::string s = fmt::format("{:.17g}", v);
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  return v < 0 || (v == 0 && std::signbit(v)) ? "(" + s + ")" : s;
}

// One translated subexpression. `kind` mirrors what muParser's byte code holds for it
// (muParserBytecode.cpp): a value (cmVAL, folded constants), a variable (cmVAR), a linear form
// x*f + o of one variable (cmVARMUL) or anything else.
struct Emit {
  enum class Kind { kVal, kVar, kLin, kOther } kind{Kind::kOther};
  std::string code;
  bool is_v{false};  ///< of type V (depends on a variable other than t); else double
  double val{0.0};   ///< kVal
  std::string var;   ///< kVar, kLin
  double f{1.0}, o{0.0};
};

class Emitter {
 public:
  explicit Emitter(std::string double_var) : double_var_(std::move(double_var)) {}

  [[nodiscard]] Emit emit(const Node& n) const {
    switch (n.kind) {
      case Node::Kind::kNum:
        return val(n.value);
      case Node::Kind::kVar: {
        Emit e;
        e.kind = Emit::Kind::kVar;
        e.code = n.name;
        e.is_v = n.name != double_var_;
        e.var = n.name;
        return e;
      }
      case Node::Kind::kUnary: {
        Emit a = emit(n.kids[0]);
        // A sign "+" leaves no trace in the byte code (+x*3/7 is x*(3/7), as x*3/7); a "-" of a
        // value is folded (ParserByteCode::AddFun), of anything else it is a function call.
        if (n.name == "+") return a;
        if (a.kind == Emit::Kind::kVal) return val(-a.val);
        return other("(-" + a.code + ")", a.is_v);
      }
      case Node::Kind::kBinary:
        return binary(n.name, emit(n.kids[0]), emit(n.kids[1]));
      case Node::Kind::kTernary: {
        Emit c = emit(n.kids[0]);
        Emit a = emit(n.kids[1]);
        Emit b = emit(n.kids[2]);
        const bool v = a.is_v || b.is_v;
        return other(
            fmt::format("({} != {} ? {} : {})", c.code, lit_code(0.0, c.is_v), as(a, v), as(b, v)),
            v);
      }
      case Node::Kind::kCall:
        return call(n);
    }
    return {};
  }

  /// e converted to V (when `v`) or left in double.
  [[nodiscard]] static std::string as(const Emit& e, bool v) {
    if (!v || e.is_v) return e.code;
    if (e.kind == Emit::Kind::kVal) return "V(" + literal(e.val) + ")";
    return "static_cast<V>(" + e.code + ")";  // V(lambda(...)) is misparsed by GCC
  }

 private:
  static std::string lit_code(double x, bool v) { return v ? "V(" + literal(x) + ")" : literal(x); }
  static Emit val(double x) {
    Emit e;
    e.kind = Emit::Kind::kVal;
    e.val = x;
    e.code = literal(x);
    return e;
  }
  static Emit other(std::string code, bool v) {
    Emit e;
    e.code = std::move(code);
    e.is_v = v;
    return e;
  }
  // x*f + o as cmVARMUL evaluates it (*ptr * f + o); x*1 and +(-0) left out (exact).
  [[nodiscard]] Emit lin(const std::string& var, double f, double o) const {
    Emit e;
    e.kind = Emit::Kind::kLin;
    e.var = var;
    e.f = f;
    e.o = o;
    e.is_v = var != double_var_;
    std::string c = var;
    if (f != 1.0) c = fmt::format("{} * {}", c, lit_code(f, e.is_v));
    if (!(o == 0.0 && std::signbit(o))) c = fmt::format("{} + {}", c, lit_code(o, e.is_v));
    e.code = "(" + c + ")";
    return e;
  }

  static double fold(const std::string& op, double a, double b) {
    if (op == "+") return a + b;
    if (op == "-") return a - b;
    if (op == "*") return a * b;
    if (op == "/") return a / b;
    if (op == "^") return std::pow(a, b);
    if (op == "<") return a < b ? 1.0 : 0.0;
    if (op == ">") return a > b ? 1.0 : 0.0;
    if (op == "<=") return a <= b ? 1.0 : 0.0;
    if (op == ">=") return a >= b ? 1.0 : 0.0;
    if (op == "==") return a == b ? 1.0 : 0.0;
    if (op == "!=") return a != b ? 1.0 : 0.0;
    // ParserByteCode::ConstantFolding takes && and || of two values as of ints ((int)x && (int)y):
    // "0.5 || 0" folds to 0, while x || 0 at x = 0.5 is 1. Truncation as the int conversion (NaN
    // and out of range: x86's INT_MIN, true).
    const bool ia = std::trunc(a) != 0.0;
    const bool ib = std::trunc(b) != 0.0;
    if (op == "&&") return ia && ib ? 1.0 : 0.0;
    return ia || ib ? 1.0 : 0.0;  // ||
  }

  // A function of values at translation, as MathImpl<double> computes it (the formulas the
  // emitted code uses).
  static double fold_call(const std::string& f, double v, double w) {
    if (f == "sin") return std::sin(v);
    if (f == "cos") return std::cos(v);
    if (f == "tan") return std::tan(v);
    if (f == "asin") return std::asin(v);
    if (f == "acos") return std::acos(v);
    if (f == "atan") return std::atan(v);
    if (f == "atan2") return std::atan2(v, w);
    if (f == "sinh") return std::sinh(v);
    if (f == "cosh") return std::cosh(v);
    if (f == "tanh") return std::tanh(v);
    if (f == "asinh") return std::log(v + std::sqrt(v * v + 1.0));
    if (f == "acosh") return std::log(v + std::sqrt(v * v - 1.0));
    if (f == "atanh") return 0.5 * std::log((1.0 + v) / (1.0 - v));
    if (f == "log" || f == "ln") return std::log(v);
    if (f == "log2") return std::log(v) / std::log(2.0);
    if (f == "log10") return std::log10(v);
    if (f == "exp") return std::exp(v);
    if (f == "sqrt") return std::sqrt(v);
    if (f == "abs") return v >= 0.0 ? v : -v;
    if (f == "rint") return std::floor(v + 0.5);
    if (f == "sign") return v < 0.0 ? -1.0 : (v > 0.0 ? 1.0 : 0.0);
    throw std::logic_error("export_expr: no fold for " + f);
  }

  [[nodiscard]] Emit binary(const std::string& op, const Emit& a, const Emit& b) const {
    using K = Emit::Kind;
    // ParserByteCode::AddOp: two values fold; a variable's linear forms combine.
    if (a.kind == K::kVal && b.kind == K::kVal) return val(fold(op, a.val, b.val));
    const auto varlike = [](const Emit& e) { return e.kind == K::kVar || e.kind == K::kLin; };
    const auto fo = [](const Emit& e) {
      return e.kind == K::kVal ? std::pair{0.0, e.val} : std::pair{e.f, e.o};
    };
    if (op == "+" || op == "-") {
      const bool ok = (varlike(a) && b.kind == K::kVal) || (a.kind == K::kVal && varlike(b)) ||
                      (varlike(a) && varlike(b) && a.var == b.var);
      if (ok) {
        const double s = op == "-" ? -1.0 : 1.0;
        const auto [fa, oa] = fo(a);
        const auto [fb, ob] = fo(b);
        return lin(varlike(a) ? a.var : b.var, fa + s * fb, oa + s * ob);
      }
    } else if (op == "*") {
      if (varlike(a) && b.kind == K::kVal) return lin(a.var, a.f * b.val, a.o * b.val);
      if (a.kind == K::kVal && varlike(b)) return lin(b.var, b.f * a.val, b.o * a.val);
    } else if (op == "/") {
      if (a.kind == K::kLin && b.kind == K::kVal && b.val != 0.0)
        return lin(a.var, a.f / b.val, a.o / b.val);
    } else if (op == "^") {
      if (a.kind == K::kVar && b.kind == K::kVal &&
          (b.val == 2.0 || b.val == 3.0 || b.val == 4.0)) {
        std::string c = a.code;  // cmVARPOW2..4: x*x, x*x*x, x*x*x*x
        for (int k = 1; k < static_cast<int>(b.val); ++k) c += " * " + a.code;
        return other("(" + c + ")", a.is_v);
      }
    }
    const bool v = a.is_v || b.is_v;
    const std::string l = as(a, v);
    const std::string r = as(b, v);
    const std::string ty = v ? "V" : "double";
    if (op == "^") return other(fmt::format("std::pow({}, {})", l, r), v);
    if (op == "+" || op == "-" || op == "*" || op == "/")
      return other(fmt::format("({} {} {})", l, op, r), v);
    if (op == "&&" || op == "||") {
      const std::string z = v ? "V(0)" : "0.0";
      return other(fmt::format("static_cast<{}>({} != {} {} {} != {})", ty, l, z, op, r, z), v);
    }
    return other(fmt::format("static_cast<{}>({} {} {})", ty, l, op, r), v);  // comparisons: 1 or 0
  }

  [[nodiscard]] Emit call(const Node& n) const {
    std::vector<Emit> args;
    bool v = false;
    for (const Node& k : n.kids) {
      args.push_back(emit(k));
      v = v || args.back().is_v;
    }
    const std::string& f = n.name;
    // ParserByteCode::AddFun folds a function of fixed arity whose arguments are all values.
    const FunInfo* info = find_function(f);
    if (info != nullptr && info->argc > 0 &&
        std::all_of(args.begin(), args.end(),
                    [](const Emit& e) { return e.kind == Emit::Kind::kVal; }))
      return val(fold_call(f, args[0].val, args.size() > 1 ? args[1].val : 0.0));
    std::vector<std::string> a;
    a.reserve(args.size());
    for (const Emit& e : args) a.push_back(as(e, v));
    // As muParserTemplateMagic.h's MathImpl<double> computes them.
    static constexpr const char* kStd[][2] = {
        {"sin", "sin"},   {"cos", "cos"},   {"tan", "tan"},    {"asin", "asin"},
        {"acos", "acos"}, {"atan", "atan"}, {"sinh", "sinh"},  {"cosh", "cosh"},
        {"tanh", "tanh"}, {"log", "log"},   {"ln", "log"},     {"log10", "log10"},
        {"exp", "exp"},   {"sqrt", "sqrt"}, {"atan2", "atan2"}};
    for (const auto& s : kStd) {
      if (f == s[0]) return other(fmt::format("std::{}({})", s[1], fmt::join(a, ", ")), v);
    }
    const auto unary = [&](const char* body) {
      return other(fmt::format("[](auto v) noexcept {{ return {}; }}({})", body, a[0]), v);
    };
    if (f == "asinh") return unary("std::log(v + std::sqrt(v * v + decltype(v)(1)))");
    if (f == "acosh") return unary("std::log(v + std::sqrt(v * v - decltype(v)(1)))");
    if (f == "atanh")
      return unary("decltype(v)(0.5) * std::log((decltype(v)(1) + v) / (decltype(v)(1) - v))");
    if (f == "log2") return unary("std::log(v) / std::log(decltype(v)(2))");
    if (f == "abs") return unary("v >= decltype(v)(0) ? v : -v");
    if (f == "rint") return unary("std::floor(v + decltype(v)(0.5))");
    if (f == "sign")
      return unary(
          "v < decltype(v)(0) ? decltype(v)(-1) : (v > decltype(v)(0) ? decltype(v)(1) : "
          "decltype(v)(0))");
    const std::string ty = v ? "V" : "double";
    if (f == "sum" || f == "avg") {  // T fRes = 0; fRes += a[i]; (avg: / argc)
      std::string s = ty + "(0)";
      for (const std::string& x : a) s += " + " + x;
      if (f == "sum") return other("(" + s + ")", v);
      return other(fmt::format("(({}) / {}({}))", s, ty, a.size()), v);
    }
    // min, max: fRes = a[0]; fRes = std::min(fRes, a[i]) for each i (std::min(x, y): y < x ? y
    // : x; std::max(x, y): x < y ? y : x).
    const std::string pick = f == "min" ? "[](auto x, auto y) noexcept { return y < x ? y : x; }"
                                        : "[](auto x, auto y) noexcept { return x < y ? y : x; }";
    std::string s = a[0];
    for (std::size_t i = 1; i < a.size(); ++i) s = fmt::format("{}({}, {})", pick, s, a[i]);
    return other(s, v);
  }

  std::string double_var_;
};

}  // namespace

std::string expr_to_cpp(std::string_view text, const std::vector<std::string>& vars,
                        const ExprConstants& constants, std::string_view result_type) {
  const Node n = Parser(text, vars, constants).parse();
  const Emit e = Emitter("t").emit(n);
  if (e.is_v || result_type == "double") return e.code;
  if (e.kind == Emit::Kind::kVal) return fmt::format("{}({})", result_type, literal(e.val));
  return fmt::format("static_cast<{}>({})", result_type, e.code);
}

const std::vector<std::string>& expr_cpp_functions() {
  static const std::vector<std::string> kNames = [] {
    std::vector<std::string> v;
    for (const FunInfo& f : kFunctions) v.emplace_back(f.name);
    return v;
  }();
  return kNames;
}

namespace {
// The text for a // comment: one line.
std::string one_line(std::string s) {
  std::replace(s.begin(), s.end(), '\n', ' ');
  std::replace(s.begin(), s.end(), '\r', ' ');
  return s;
}

std::string translate(const std::string& key, const std::string& text, const std::string& vars_key,
                      const ExprConstants& cs, std::string_view result_type) {
  try {
    return expr_to_cpp(text, expr_vars(vars_key), cs, result_type);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(fmt::format("{} = \"{}\": {}", key, text, e.what()));
  }
}
}  // namespace

std::string expression_model_cpp(const ExpressionPlantSpec& s, const std::string& struct_name) {
  const ExprConstants& cs = s.constants;
  return fmt::format(
      "// The nominal model of the configuration's expression plant (plant.f, g, delta1, delta2,\n"
      "// eta), translated from its muParser expressions by fxsmc export. t in double; a term of\n"
      "// t alone is evaluated in double and converted to V where it meets a V.\n"
      "template <class V>\n"
      "struct {0} {{\n"
      "  // f = {1}\n"
      "  V f([[maybe_unused]] double t, [[maybe_unused]] V x1, [[maybe_unused]] V x2) const "
      "noexcept {{\n    return {2};\n  }}\n"
      "  // g = {3}\n"
      "  V g([[maybe_unused]] double t, [[maybe_unused]] V x1) const noexcept {{\n"
      "    return {4};\n  }}\n"
      "  // delta1 = {5}\n"
      "  V delta1([[maybe_unused]] double t, [[maybe_unused]] V x1, [[maybe_unused]] V xhat2) "
      "const noexcept {{\n    return {6};\n  }}\n"
      "  // delta2 = {7}\n"
      "  V delta2([[maybe_unused]] double t, [[maybe_unused]] V x1, [[maybe_unused]] V xhat2) "
      "const noexcept {{\n    return {8};\n  }}\n"
      "  V eta() const noexcept {{ return V({9}); }}\n"
      "}};\n",
      struct_name, one_line(s.f), translate("plant.f", s.f, "f", cs, "V"), one_line(s.g),
      translate("plant.g", s.g, "g", cs, "V"), one_line(s.delta1),
      translate("plant.delta1", s.delta1, "delta1", cs, "V"), one_line(s.delta2),
      translate("plant.delta2", s.delta2, "delta2", cs, "V"), literal(s.eta));
}

std::string expression_reference_cpp(const ExpressionReferenceSpec& s,
                                     const std::string& struct_name) {
  const ExprConstants& cs = s.constants;
  return fmt::format(
      "// The configuration's expression reference, translated by fxsmc export (in double).\n"
      "struct {0} {{\n"
      "  // x1d = {1}; x2d = {3}; x2d_dot = {5}\n"
      "  fxsmc::RefSample operator()([[maybe_unused]] double t) const noexcept {{\n"
      "    return {{{2}, {4}, {6}}};\n  }}\n"
      "}};\n",
      struct_name, one_line(s.x1d), translate("reference.x1d", s.x1d, "x1d", cs, "double"),
      one_line(s.x2d), translate("reference.x2d", s.x2d, "x2d", cs, "double"), one_line(s.x2d_dot),
      translate("reference.x2d_dot", s.x2d_dot, "x2d_dot", cs, "double"));
}

}  // namespace fxsmc
