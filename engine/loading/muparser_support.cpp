#include "engine/loading/muparser_support.h"

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <map>
#include <numbers>
#include <regex>
#include <utility>

namespace engine::mup {
namespace {

double fn_atan2(double y, double x) {
  return std::atan2(y, x);
}
double fn_floor(double x) {
  return std::floor(x);
}
double fn_ceil(double x) {
  return std::ceil(x);
}
double fn_fmod(double x, double y) {
  return std::fmod(x, y);
}
double fn_pow(double x, double y) {
  return std::pow(x, y);
}
double fn_hypot(double x, double y) {
  return std::hypot(x, y);
}

// The Taylor rule of each function pointer a tape can call: the functions of define_functions
// and muparser's built-ins, found by name in a parser that has them, and the unary minus (an
// infix operator, found by compiling "-x"). Built once; read-only after.
const std::map<void (*)(), ExprFn>& fn_rules() {
  static const std::map<void (*)(), ExprFn> rules = [] {
    static const std::pair<const char*, ExprFn> kNames[] = {
        {"sin", ExprFn::kSin},     {"cos", ExprFn::kCos},     {"tan", ExprFn::kTan},
        {"asin", ExprFn::kAsin},   {"acos", ExprFn::kAcos},   {"atan", ExprFn::kAtan},
        {"sinh", ExprFn::kSinh},   {"cosh", ExprFn::kCosh},   {"tanh", ExprFn::kTanh},
        {"asinh", ExprFn::kAsinh}, {"acosh", ExprFn::kAcosh}, {"atanh", ExprFn::kAtanh},
        {"exp", ExprFn::kExp},     {"ln", ExprFn::kLn},       {"log", ExprFn::kLn},
        {"log10", ExprFn::kLog10}, {"log2", ExprFn::kLog2},   {"sqrt", ExprFn::kSqrt},
        {"abs", ExprFn::kAbs},     {"sign", ExprFn::kSign},   {"rint", ExprFn::kRint},
        {"floor", ExprFn::kFloor}, {"ceil", ExprFn::kCeil},   {"atan2", ExprFn::kAtan2},
        {"fmod", ExprFn::kFmod},   {"pow", ExprFn::kPow},     {"hypot", ExprFn::kHypot},
        {"sum", ExprFn::kSum},     {"avg", ExprFn::kAvg},     {"min", ExprFn::kMin},
        {"max", ExprFn::kMax}};
    std::map<void (*)(), ExprFn> out;
    mu::Parser p;
    define_functions(p);
    const auto& defs = p.GetFunDef();
    for (const auto& [name, rule] : kNames) {
      const auto it = defs.find(name);
      if (it != defs.end() && it->second.GetAddr() != nullptr)
        out[reinterpret_cast<void (*)()>(it->second.GetAddr())] = rule;
    }
    double x = 0.5;
    p.DefineVar("x", &x);
    p.SetExpr("-x");
    p.Eval();
    const mu::ParserByteCode& bc = p.GetByteCode();
    for (std::size_t i = 0; i < bc.GetSize(); ++i)
      if (bc.GetBase()[i].Cmd == mu::cmFUNC && bc.GetBase()[i].Fun.argc == 1)
        out[reinterpret_cast<void (*)()>(bc.GetBase()[i].Fun.cb._pRawFun)] = ExprFn::kNeg;
    return out;
  }();
  return rules;
}

// "push a variable or a value; + - * /" as one token (see ExprTape), unless there are jumps.
void fuse_operands(std::vector<ExprToken>& tokens) {
  for (const ExprToken& k : tokens)
    if (k.code == ExprCode::kIf || k.code == ExprCode::kElse)
      return;
  const auto fused = [](ExprCode op, bool var) {
    switch (op) {
      case ExprCode::kAdd:
        return var ? ExprCode::kAddVar : ExprCode::kAddVal;
      case ExprCode::kSub:
        return var ? ExprCode::kSubVar : ExprCode::kSubVal;
      case ExprCode::kMul:
        return var ? ExprCode::kMulVar : ExprCode::kMulVal;
      case ExprCode::kDiv:
        return var ? ExprCode::kDivVar : ExprCode::kDivVal;
      default:
        return ExprCode::kEnd;
    }
  };
  std::size_t w = 0;
  for (std::size_t r = 0; r < tokens.size(); ++r) {
    const ExprToken& k = tokens[r];
    if (w > 0 && (tokens[w - 1].code == ExprCode::kVar || tokens[w - 1].code == ExprCode::kVal)) {
      const ExprCode f = fused(k.code, tokens[w - 1].code == ExprCode::kVar);
      if (f != ExprCode::kEnd) {
        tokens[w - 1].code = f;
        continue;
      }
    }
    tokens[w++] = k;
  }
  tokens.resize(w);
}

}  // namespace

void define_constants(mu::Parser& p) {
  // muparser's own names, as the doubles closest to pi and e (its built-in _pi is a truncated
  // 3.141592653589 under GCC), so that _pi == pi and _e == e exactly.
  p.DefineConst("_pi", std::numbers::pi);
  p.DefineConst("_e", std::numbers::e);
}

void define_functions(mu::Parser& p) {
  define_constants(p);
  p.DefineFun("atan2", fn_atan2);
  p.DefineFun("floor", fn_floor);
  p.DefineFun("ceil", fn_ceil);
  p.DefineFun("fmod", fn_fmod);
  p.DefineFun("pow", fn_pow);
  p.DefineFun("hypot", fn_hypot);
}

void define_parameters(mu::Parser& p, const ExpressionScope& scope,
                       const std::function<bool(const std::string&)>& skip) {
  for (const std::string& name : scope.names()) {
    const Value* v = scope.find(name);
    if (!v || (skip && skip(name)))
      continue;
    if (v->size() == 1) {
      p.DefineConst(name, (*v)(0, 0));
    } else if (v->cols() == 1) {
      for (Eigen::Index k = 0; k < v->rows(); ++k) {
        const std::string element = name + "__" + std::to_string(k + 1);
        if (!(skip && skip(element)))
          p.DefineConst(element, (*v)(k, 0));
      }
    }
  }
}

std::string rewrite_indexing(const std::string& text) {
  // The replacement of the regex \b([A-Za-z_]\w*)\[\s*(\d+)\s*\] by "$1__$2", scanned by
  // hand (a std::regex costs more to build than a whole small diagram takes to load):
  // a match starts at the start of a word, so each word is either one name or copied as is.
  const auto word = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; };
  const auto space = [](char c) { return std::isspace(static_cast<unsigned char>(c)) != 0; };
  const auto digit = [](char c) { return c >= '0' && c <= '9'; };
  const std::size_t n = text.size();
  std::string out;
  out.reserve(n + 8);
  std::size_t i = 0;
  while (i < n) {
    if (!word(text[i])) {
      out += text[i++];
      continue;
    }
    std::size_t e = i;
    while (e < n && word(text[e])) ++e;
    const bool name = std::isalpha(static_cast<unsigned char>(text[i])) || text[i] == '_';
    std::size_t j = e;
    if (name && j < n && text[j] == '[') {
      ++j;
      while (j < n && space(text[j])) ++j;
      const std::size_t d = j;
      while (j < n && digit(text[j])) ++j;
      const std::size_t de = j;
      while (j < n && space(text[j])) ++j;
      if (de > d && j < n && text[j] == ']') {
        out.append(text, i, e - i).append("__").append(text, d, de - d);
        i = j + 1;
        continue;
      }
    }
    out.append(text, i, e - i);
    i = e;
  }
  return out;
}

std::string restore_indexing(const std::string& message) {
  static const std::regex rewritten(R"((\w+)__(\d+))");
  return std::regex_replace(message, rewritten, "$1[$2]");
}

std::optional<ExprTape> tape_of(const mu::ParserBase& p, const double* vars, int num_vars,
                                int results, bool for_derivatives) {
  // The benchmarks' switch (bench/README.md): BLOCKSIM_EXPR_TAPE=0 leaves every expression
  // with its parser (not one that is differentiated: only a tape has derivatives).
  static const bool off = [] {
    const char* v = std::getenv("BLOCKSIM_EXPR_TAPE");
    return v != nullptr && std::strcmp(v, "0") == 0;
  }();
  if (off && !for_derivatives)
    return std::nullopt;
  const mu::ParserByteCode& bc = p.GetByteCode();
  const std::size_t n = bc.GetSize();
  if (n == 0 || results < 1 || bc.GetMaxStackSize() + 1 > ExprTape::kMaxStack ||
      static_cast<std::size_t>(results) + 1 > ExprTape::kMaxStack)
    return std::nullopt;
  ExprTape tape;
  tape.vars = num_vars;
  tape.results = results;
  tape.stack = static_cast<int>(bc.GetMaxStackSize()) + 1;
  tape.tokens.reserve(n);
  const mu::SToken* base = bc.GetBase();
  for (std::size_t i = 0; i < n; ++i) {
    const mu::SToken& t = base[i];
    ExprToken k;
    const auto var = [&]() {
      const std::ptrdiff_t v = t.Val.ptr - vars;
      if (t.Val.ptr == nullptr || v < 0 || v >= num_vars)
        return false;
      k.var = static_cast<int>(v);
      return true;
    };
    switch (t.Cmd) {
      case mu::cmLE:
        k.code = ExprCode::kLE;
        break;
      case mu::cmGE:
        k.code = ExprCode::kGE;
        break;
      case mu::cmNEQ:
        k.code = ExprCode::kNEQ;
        break;
      case mu::cmEQ:
        k.code = ExprCode::kEQ;
        break;
      case mu::cmLT:
        k.code = ExprCode::kLT;
        break;
      case mu::cmGT:
        k.code = ExprCode::kGT;
        break;
      case mu::cmADD:
        k.code = ExprCode::kAdd;
        break;
      case mu::cmSUB:
        k.code = ExprCode::kSub;
        break;
      case mu::cmMUL:
        k.code = ExprCode::kMul;
        break;
      case mu::cmDIV:
        k.code = ExprCode::kDiv;
        break;
      case mu::cmPOW:
        k.code = ExprCode::kPow;
        break;
      case mu::cmLAND:
        k.code = ExprCode::kAnd;
        break;
      case mu::cmLOR:
        k.code = ExprCode::kOr;
        break;
      case mu::cmIF:
      case mu::cmELSE: {
        k.code = t.Cmd == mu::cmIF ? ExprCode::kIf : ExprCode::kElse;
        k.jump = t.Oprt.offset;
        const std::ptrdiff_t to = static_cast<std::ptrdiff_t>(i) + k.jump;
        if (to < 0 || to >= static_cast<std::ptrdiff_t>(n) - 1)
          return std::nullopt;  // a jump must land on a token before the end
        break;
      }
      case mu::cmENDIF:
        k.code = ExprCode::kEndIf;
        break;
      case mu::cmVAL:
        k.code = ExprCode::kVal;
        k.d2 = t.Val.data2;
        break;
      case mu::cmVAR:
      case mu::cmVARPOW2:
      case mu::cmVARPOW3:
      case mu::cmVARPOW4:
      case mu::cmVARMUL:
        if (!var())
          return std::nullopt;
        k.code = t.Cmd == mu::cmVAR       ? ExprCode::kVar
                 : t.Cmd == mu::cmVARPOW2 ? ExprCode::kVarPow2
                 : t.Cmd == mu::cmVARPOW3 ? ExprCode::kVarPow3
                 : t.Cmd == mu::cmVARPOW4 ? ExprCode::kVarPow4
                                          : ExprCode::kVarMul;
        k.d = t.Val.data;
        k.d2 = t.Val.data2;
        break;
      case mu::cmFUNC:
        if (t.Fun.cb._pUserData != nullptr || t.Fun.cb._pRawFun == nullptr || t.Fun.argc > 5)
          return std::nullopt;
        k.fn = reinterpret_cast<void (*)()>(t.Fun.cb._pRawFun);
        if (const auto r = fn_rules().find(k.fn); r != fn_rules().end())
          k.rule = r->second;
        if (t.Fun.argc >= 0) {
          k.code = ExprCode::kFun;
          k.argc = t.Fun.argc;
        } else {  // a variable argument count, stored negated
          k.code = ExprCode::kFunMulti;
          k.argc = -t.Fun.argc;
        }
        break;
      case mu::cmEND:
        k.code = ExprCode::kEnd;
        break;
      default:  // assignment, string and bulk functions, anything newer
        return std::nullopt;
    }
    tape.tokens.push_back(k);
    if (k.code == ExprCode::kEnd)
      break;
  }
  if (tape.tokens.empty() || tape.tokens.back().code != ExprCode::kEnd)
    return std::nullopt;
  fuse_operands(tape.tokens);
  return tape;
}

std::optional<std::string> function_without_rule(const mu::ParserBase& p, const ExprTape& tape) {
  for (const ExprToken& k : tape.tokens) {
    if ((k.code != ExprCode::kFun && k.code != ExprCode::kFunMulti) || k.rule != ExprFn::kNone)
      continue;
    for (const auto& [name, cb] : p.GetFunDef())
      if (reinterpret_cast<void (*)()>(cb.GetAddr()) == k.fn)
        return name;
    return std::string("an operator");
  }
  return std::nullopt;
}

}  // namespace engine::mup
