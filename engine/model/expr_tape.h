#pragma once
/// ExprTape: a muparser expression's compiled bytecode, copied out of the parser into our own
/// immutable array and run by evaluate() on the caller's stack.
///
/// muparser compiles an expression to reverse Polish bytecode (with its optimiser's folded
/// constants and fused tokens: x^2 as x*x, a*x + b as one token) and evaluates it on a stack
/// inside the parser object: one parser per workspace, and a call through its interpreter
/// per evaluation. The tape is that same bytecode, token for token (mup::tape_of,
/// engine/loading/muparser_support.h); evaluate() executes each token with the very C++ expression
/// muparser's interpreter (ParserBase::ParseCmdCodeBulk, 2.3.x) uses, and calls the same
/// function pointers, so a tape result equals the parser's to the last bit
/// (tests/engine/expr_tape_test.cpp). Only muparser parses; the tape holds no parser, no
/// pointer into one and no run state: it is shared like the model. Its variables are numbered
/// 0 .. vars - 1; the caller says where each one's value is (`var(i)`).
///
/// One change to the token sequence, which changes no operation: when there is no "?:" (whose
/// jumps count tokens), a push of a variable or a value followed by + - * / becomes one token
/// that applies the operator with that operand (the same operation on the same two values).
///
/// Not every bytecode is a tape: assignments (`x = 1`), string and bulk functions, callbacks
/// with user data, functions of more than 5 arguments and stacks deeper than kMaxStack stay
/// with the parser (tape_of returns nothing and the block keeps its per-workspace parser).
///
/// Built without FMA contraction in mind: the project compiles for baseline x86-64 (no
/// -march), like Debian's muparser, so `a * x + b` rounds twice in both.

#include <cmath>
#include <cstdint>
#include <vector>

namespace engine {

// clang-format off
enum class ExprCode : std::uint8_t {
  kLE, kGE, kNEQ, kEQ, kLT, kGT,  // comparisons: 1.0 or 0.0
  kAdd, kSub, kMul, kDiv, kPow,   // kPow: std::pow
  kAnd, kOr,                      // && and || of two values (non-zero is true)
  kIf, kElse, kEndIf,             // "?:" (jump: tokens to skip)
  kVar, kVal,                     // push var(v); push d2
  kVarPow2, kVarPow3, kVarPow4,   // push x*x, x*x*x, x*x*x*x (x = var(v))
  kVarMul,                        // push var(v) * d + d2
  kFun,                           // fn of argc (0..5) values
  kFunMulti,                      // fn(values, n) of n = argc values (sum, min, ...)
  // A push of var(v) or d2 fused with the binary operator after it: top op= operand
  kAddVar, kSubVar, kMulVar, kDivVar, kAddVal, kSubVal, kMulVal, kDivVal,
  kEnd,
};
// clang-format on

/// Which function a kFun / kFunMulti token calls, for the Taylor evaluation
/// (engine/model/expr_taylor.h): set by mup::tape_of from the function pointer; kNone for a
/// function that has no Taylor rule (evaluate() does not read it).
// clang-format off
enum class ExprFn : std::uint8_t {
  kNone,
  kSin, kCos, kTan, kAsin, kAcos, kAtan, kSinh, kCosh, kTanh, kAsinh, kAcosh, kAtanh,
  kExp, kLn, kLog10, kLog2, kSqrt, kAbs, kSign, kRint, kFloor, kCeil,
  kNeg, kPlus,                   // the unary operators - and +
  kAtan2, kFmod, kPow, kHypot,   // two arguments
  kSum, kAvg, kMin, kMax,        // variable argument count
};
// clang-format on

struct ExprToken {
  ExprCode code = ExprCode::kEnd;
  ExprFn rule = ExprFn::kNone;  ///< kFun / kFunMulti: the function (in code's padding)
  int argc = 0;  ///< kFun / kFunMulti: argument count
  int var = 0;   ///< kVar..kVarMul: variable index
  int jump = 0;  ///< kIf / kElse: tokens to skip
  double d = 0.0, d2 = 0.0;
  void (*fn)() = nullptr;  ///< kFun: double(*)(double...); kFunMulti: double(*)(const double*, int)
};

struct ExprTape {
  static constexpr int kMaxStack = 64;
  std::vector<ExprToken> tokens;  ///< ends with kEnd
  int vars = 0;                   ///< variables the tokens index
  int results = 1;                ///< comma-separated results: stack[1 .. results]
  int stack = 0;                  ///< stack slots needed (<= kMaxStack)
};

namespace expr_detail {
inline double call(const ExprToken& k, const double* a) {
  switch (k.argc) {
    case 0:
      return reinterpret_cast<double (*)()>(k.fn)();
    case 1:
      return reinterpret_cast<double (*)(double)>(k.fn)(a[0]);
    case 2:
      return reinterpret_cast<double (*)(double, double)>(k.fn)(a[0], a[1]);
    case 3:
      return reinterpret_cast<double (*)(double, double, double)>(k.fn)(a[0], a[1], a[2]);
    case 4:
      return reinterpret_cast<double (*)(double, double, double, double)>(k.fn)(a[0], a[1], a[2],
                                                                                a[3]);
    default:
      return reinterpret_cast<double (*)(double, double, double, double, double)>(k.fn)(
          a[0], a[1], a[2], a[3], a[4]);
  }
}
}  // namespace expr_detail

/// Runs the tape: y[k] = result k for k < ny (ny <= results); var(i) is variable i's value.
/// Allocates nothing (the stack is a local array).
template <class Var>
inline void evaluate(const ExprTape& tape, Var&& var, double* y, int ny) {
  double st[ExprTape::kMaxStack];
  int i = 0;  // the top; slot 0 is never used (muparser's layout: results from slot 1)
  // clang-format off
  for (const ExprToken* p = tape.tokens.data(); p->code != ExprCode::kEnd; ++p) {
    switch (p->code) {
      case ExprCode::kLE: --i; st[i] = st[i] <= st[i + 1]; continue;
      case ExprCode::kGE: --i; st[i] = st[i] >= st[i + 1]; continue;
      case ExprCode::kNEQ: --i; st[i] = st[i] != st[i + 1]; continue;
      case ExprCode::kEQ: --i; st[i] = st[i] == st[i + 1]; continue;
      case ExprCode::kLT: --i; st[i] = st[i] < st[i + 1]; continue;
      case ExprCode::kGT: --i; st[i] = st[i] > st[i + 1]; continue;
      case ExprCode::kAdd: --i; st[i] += st[i + 1]; continue;
      case ExprCode::kSub: --i; st[i] -= st[i + 1]; continue;
      case ExprCode::kMul: --i; st[i] *= st[i + 1]; continue;
      case ExprCode::kDiv: --i; st[i] /= st[i + 1]; continue;
      case ExprCode::kPow: --i; st[i] = std::pow(st[i], st[i + 1]); continue;  // MathImpl::Pow
      case ExprCode::kAnd: --i; st[i] = st[i] && st[i + 1]; continue;
      case ExprCode::kOr: --i; st[i] = st[i] || st[i + 1]; continue;
      case ExprCode::kIf:
        if (st[i--] == 0) p += p->jump;
        continue;
      case ExprCode::kElse: p += p->jump; continue;
      case ExprCode::kEndIf: continue;
      case ExprCode::kVar: st[++i] = var(p->var); continue;
      case ExprCode::kVal: st[++i] = p->d2; continue;
      case ExprCode::kVarPow2: {
        const double b = var(p->var);
        st[++i] = b * b;
        continue;
      }
      case ExprCode::kVarPow3: {
        const double b = var(p->var);
        st[++i] = b * b * b;
        continue;
      }
      case ExprCode::kVarPow4: {
        const double b = var(p->var);
        st[++i] = b * b * b * b;
        continue;
      }
      case ExprCode::kVarMul: st[++i] = var(p->var) * p->d + p->d2; continue;
      case ExprCode::kFun:
        i -= p->argc - 1;  // 0 arguments: one slot up
        st[i] = expr_detail::call(*p, st + i);
        continue;
      case ExprCode::kFunMulti:
        i -= p->argc - 1;
        st[i] = reinterpret_cast<double (*)(const double*, int)>(p->fn)(st + i, p->argc);
        continue;
      case ExprCode::kAddVar: st[i] += var(p->var); continue;
      case ExprCode::kSubVar: st[i] -= var(p->var); continue;
      case ExprCode::kMulVar: st[i] *= var(p->var); continue;
      case ExprCode::kDivVar: st[i] /= var(p->var); continue;
      case ExprCode::kAddVal: st[i] += p->d2; continue;
      case ExprCode::kSubVal: st[i] -= p->d2; continue;
      case ExprCode::kMulVal: st[i] *= p->d2; continue;
      case ExprCode::kDivVal: st[i] /= p->d2; continue;
      case ExprCode::kEnd: break;
    }
  }
  // clang-format on
  if (ny == 1)
    y[0] = st[1];
  else
    for (int k = 0; k < ny; ++k) y[k] = st[1 + k];
}

}  // namespace engine
