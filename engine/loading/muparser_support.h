#pragma once
/// muparser conventions shared by every expression in blocksim: diagram parameters
/// (engine/loading/expression.cpp), Fcn blocks and user paths (blocks/). One place defines the extra
/// functions, how parameters are bound as constants, and how `name[k]` indexing is written.

#include <functional>
#include <optional>
#include <string>

#include "engine/model/expr_tape.h"
#include "engine/loading/expression.h"
#include <muParser.h>

namespace engine::mup {

/// Defines muparser's constants _pi and _e as the correctly rounded doubles of pi and e
/// (std::numbers), the values of the expression language's pi and e.
void define_constants(mu::Parser& p);

/// Adds blocksim's functions to muparser's built-ins: atan2(y, x), floor, ceil, fmod, pow,
/// hypot; and the constants of define_constants.
void define_functions(mu::Parser& p);

/// Binds the scope's parameters as constants: scalars by name, the elements of vector
/// parameters as `name__k` (written `name[k]`, see rewrite_indexing). Names for which
/// `skip(name)` is true (e.g. a block's own variables) are left out.
void define_parameters(mu::Parser& p, const ExpressionScope& scope,
                       const std::function<bool(const std::string&)>& skip = {});

/// "name[k]" -> "name__k": muparser has no indexing, and '_' is a valid name character.
std::string rewrite_indexing(const std::string& text);

/// The inverse, for messages: "u1__2" -> "u1[2]".
std::string restore_indexing(const std::string& message);

/// The tape of p's compiled bytecode (p must have been evaluated once, which compiles it), with
/// `results` results (Eval's count). Its variables are numbered by address: the variable at
/// vars + i is variable i, for i < num_vars. Nothing when the bytecode has a token a tape does
/// not run (see ExprTape) or reads a variable outside that array. Each function token carries
/// its Taylor rule (ExprToken::rule; kNone for a function without one). `for_derivatives`: the
/// tape is to be differentiated (engine/model/expr_taylor.h), so the benchmarks' switch
/// BLOCKSIM_EXPR_TAPE=0 does not withhold it.
std::optional<ExprTape> tape_of(const mu::ParserBase& p, const double* vars, int num_vars,
                                int results, bool for_derivatives = false);

/// The name (as p defines it) of the first function of `tape` that has no Taylor rule, or
/// nothing when every one has: what a block that differentiates an expression refuses.
std::optional<std::string> function_without_rule(const mu::ParserBase& p, const ExprTape& tape);

}  // namespace engine::mup
