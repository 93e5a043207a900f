#include "engine/muparser_support.h"

#include <cmath>
#include <regex>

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

}  // namespace

void define_functions(mu::Parser& p) {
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
  static const std::regex indexed(R"(\b([A-Za-z_]\w*)\[\s*(\d+)\s*\])");
  return std::regex_replace(text, indexed, "$1__$2");
}

std::string restore_indexing(const std::string& message) {
  static const std::regex rewritten(R"((\w+)__(\d+))");
  return std::regex_replace(message, rewritten, "$1[$2]");
}

}  // namespace engine::mup
