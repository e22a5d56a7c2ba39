/// @file
/// fxsmc export (issue 32): an expression plant's nominal model (f, g, delta1, delta2, eta) and an
/// expression reference (x1d, x2d, x2d_dot) translated into C++ source for the exported folder,
/// which evaluates as the library's evaluator (muParser 2.3.3 as src/plant/expression.cpp sets it
/// up) does. A small recursive-descent parser of its own; the text was already accepted by
/// muParser at load, so a failure here means something muParser accepts that is not translated.
///
/// The translation follows muParser 2.3.3 to the operation:
///  - grammar and precedence (muParserDef.h): ?: (lowest, right-assoc) < || < && < comparisons
///    (left-assoc) < + - < * / < unary - + (one sign, binds looser than ^: -x^2 = -(x^2)) < ^
///    (right-assoc: 2^3^2 = 2^9); comparisons and && || give 1 or 0; a ?: condition is true when
///    it is != 0 (NaN is true);
///  - the functions as muParser's MathImpl computes them (muParserTemplateMagic.h), not as
///    <cmath> does: asinh(v) = log(v + sqrt(v*v + 1)), acosh, atanh likewise, log2(v) =
///    log(v)/log(2), log = ln (natural), abs(v) = v >= 0 ? v : -v, rint(v) = floor(v + 0.5),
///    sign(NaN) = sign(0) = 0, min/max as std::min/std::max folded left, sum/avg from 0;
///  - the byte code optimiser's rewrites (muParserBytecode.cpp): operators and fixed-arity
///    functions of constants folded (its quirk included: && and || of two constants fold as of
///    ints, "0.5 || 0" is 0), x^2, x^3, x^4 of a variable as x*x, x*x*x, x*x*x*x, and the linear
///    forms x*a + b of one variable ("2*x/3" is x*(2/3), "(x+0.1)*3" is x*3 + 0.3, "x/3" stays a
///    division, "-x" is a call, "+x" is x) evaluated as it does.
/// On the host (glibc's libm, no -ffast-math, -ffp-contract=off) the double translation returns
/// muParser's value to the bit (tests/test_export_expr.cpp); a target's libm (newlib) rounds sin,
/// exp, pow, ... its own way, within its ulps.
///
/// Types: the emitted text is for a context where `V` (double or float) is the scalar type and
/// the variable named `t` is a double (the exported struct's `double t`); the other variables are
/// of type V. Subexpressions that depend on t only (or on nothing) are evaluated in double and
/// converted to V once, where they meet a V operand: t grows over a run (at t = 1000 s a float's
/// step is 6e-5 s, so sin(50 t) in float would be off by 3e-3), while t-only terms are few. Every
/// number and constant is written with 17 significant digits (it reads back to the same double),
/// so a float build rounds each literal once, from that double.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "fxsmc/plant/expression.hpp"

namespace fxsmc {

/// `text` (a muParser expression over `vars` and `constants`, plus _pi and _e) as a C++
/// expression over variables named as in `vars` (see the file comment for the types). Its type
/// is `result_type` (the text "V" or "double"): a result that depends on t only is converted to
/// it. The emitted code needs <cmath> only. Throws std::invalid_argument naming the token on an
/// unknown name, a token it does not translate (the assignment `=`, a top-level `,`) or a syntax
/// error; the message has no key (the caller adds it).
[[nodiscard]] std::string expr_to_cpp(std::string_view text, const std::vector<std::string>& vars,
                                      const ExprConstants& constants,
                                      std::string_view result_type = "V");

/// The function names expr_to_cpp translates (muParser 2.3.3's defaults: tests compare them
/// with mu::Parser::GetFunDef()).
[[nodiscard]] const std::vector<std::string>& expr_cpp_functions();

/// The nominal model of `s` as a struct template satisfying NominalModelFor<Name<V>, V>
/// (plant/concepts.hpp):
///   template <class V> struct Name {
///     V f(double t, V x1, V x2) const noexcept;  V g(double t, V x1) const noexcept;
///     V delta1(double t, V x1, V xhat2) const noexcept;  V delta2(...);  V eta() const noexcept;
///   };
/// Needs <cmath> before it. Throws std::invalid_argument "plant.<key>: <why>".
[[nodiscard]] std::string expression_model_cpp(const ExpressionPlantSpec& s,
                                               const std::string& struct_name);

/// The reference of `s` as `struct Name { fxsmc::RefSample operator()(double t) const noexcept;
/// };` (plant/reference.hpp; all in double). Needs <cmath> and fxsmc/plant/reference.hpp before
/// it. Throws std::invalid_argument "reference.<key>: <why>".
[[nodiscard]] std::string expression_reference_cpp(const ExpressionReferenceSpec& s,
                                                   const std::string& struct_name);

}  // namespace fxsmc
