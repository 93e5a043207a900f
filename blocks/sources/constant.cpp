#include "blocks/sources/constant.h"

#include "blocks/math/checks.h"
#include "engine/eval.h"

namespace blocks {

Constant::Constant(std::string id, Eigen::MatrixXd value)
    : Block(std::move(id), "Constant"), value_(std::move(value)) {
  if (value_.size() == 0)
    throw engine::ParameterError("value", "expected a non-empty scalar, vector or matrix");
  checks::finite("value", value_);
  const int r = static_cast<int>(value_.rows()), c = static_cast<int>(value_.cols());
  declare_output("out", engine::Shape::matrix(r, c), &Constant::calc_y, engine::kNoFeedthrough);
  set_sample_time(engine::SampleTime::constant());
}

void Constant::calc_y(const engine::Eval&, engine::VectorRef y) const {
  y = Eigen::Map<const Eigen::VectorXd>(value_.data(), value_.size());  // y = value
}

}  // namespace blocks
