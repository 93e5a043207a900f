#include "blocks/arm/transforms.h"

#include <cmath>

#include "blocks/arm/kinematics.h"
#include "blocks/math/checks.h"
#include "engine/model/eval.h"

namespace blocks::arm {

using engine::Shape;

namespace {
const Shape kT = Shape::matrix(4, 4);
}

MakeTransform::MakeTransform(std::string id) : Block(std::move(id), "MakeTransform") {
  R_ = declare_input("R", Shape::matrix(3, 3));
  k_ = declare_input("k", Shape::vector(3), "m");
  declare_output("T", kT, &MakeTransform::calc);
}

void MakeTransform::calc(const engine::Eval& ev, engine::VectorRef T) const {
  Eigen::Map<Eigen::Matrix4d>(T.data()) =
      make_transform(Eigen::Matrix3d(ev.input_matrix(R_)), Eigen::Vector3d(ev.input(k_)));  // K-3
}

SplitTransform::SplitTransform(std::string id) : Block(std::move(id), "SplitTransform") {
  T_ = declare_input("T", kT);
  declare_output("R", Shape::matrix(3, 3), &SplitTransform::calc_R);
  declare_output("k", Shape::vector(3), &SplitTransform::calc_k, engine::Feedthrough::all(), "m");
}

void SplitTransform::calc_R(const engine::Eval& ev, engine::VectorRef R) const {
  Eigen::Map<Eigen::Matrix3d>(R.data()) = ev.input_matrix(T_).topLeftCorner<3, 3>();  // K-3
}

void SplitTransform::calc_k(const engine::Eval& ev, engine::VectorRef k) const {
  k = ev.input_matrix(T_).topRightCorner<3, 1>();  // K-3
}

ComposeTransform::ComposeTransform(std::string id, int inputs)
    : Block(std::move(id), "ComposeTransform"), n_(checks::count("inputs", inputs, 2)) {
  for (int i = 1; i <= n_; ++i) declare_input("in" + std::to_string(i), kT);
  declare_output("out", kT, &ComposeTransform::calc);
}

void ComposeTransform::calc(const engine::Eval& ev, engine::VectorRef out) const {
  Eigen::Matrix4d T = ev.input_matrix(engine::InputPort{0});
  for (int i = 1; i < n_; ++i) T = T * ev.input_matrix(engine::InputPort{i});  // K-6
  Eigen::Map<Eigen::Matrix4d>(out.data()) = T;
}

InvertTransform::InvertTransform(std::string id) : Block(std::move(id), "InvertTransform") {
  in_ = declare_input("in", kT);
  declare_output("out", kT, &InvertTransform::calc);
}

void InvertTransform::calc(const engine::Eval& ev, engine::VectorRef out) const {
  Eigen::Map<Eigen::Matrix4d>(out.data()) = invert_transform(ev.input_matrix(in_));  // K-4
}

ApplyTransform::ApplyTransform(std::string id) : Block(std::move(id), "ApplyTransform") {
  T_ = declare_input("T", kT);
  in_ = declare_input("in", Shape::inherited());
  out_ = declare_output("out", Shape::inherited(), &ApplyTransform::calc);
}

void ApplyTransform::infer_sizes(engine::SizeContext& ctx) const {
  const Shape s = ctx.input(in_);
  if (!s.known()) return;
  if (s.rows != 4) {
    ctx.fail("input 'in' must be a 4 x N object matrix (K-5: homogeneous columns [x y z 1]), "
             "got " + s.str());
    return;
  }
  ctx.set_output(out_, s);
}

void ApplyTransform::calc(const engine::Eval& ev, engine::VectorRef out) const {
  const auto obj = ev.input_matrix(in_);
  Eigen::Map<Eigen::MatrixXd>(out.data(), 4, obj.cols()).noalias() =
      ev.input_matrix(T_) * obj;  // K-5: [Object]_n = T [Object]_s
}

CuboidSource::CuboidSource(std::string id, double a, double b, double c)
    : Block(std::move(id), "CuboidSource"), a_(a), b_(b), c_(c) {
  for (const auto& [name, v] : {std::pair{"a", a}, {"b", b}, {"c", c}})
    if (!(v > 0.0) || !std::isfinite(v))
      throw engine::ParameterError(name, std::string("expected a finite edge length ") + name +
                                             " > 0 m, got " + checks::num(v));
  declare_output("out", Shape::matrix(4, 8), &CuboidSource::calc, engine::kNoFeedthrough, "m");
  set_sample_time(engine::SampleTime::constant());
}

void CuboidSource::calc(const engine::Eval&, engine::VectorRef out) const {
  Eigen::Map<Eigen::Matrix<double, 4, 8>>(out.data()) = cuboid(a_, b_, c_);  // K-5
}

RelativeTransform::RelativeTransform(std::string id, int i, int n)
    : Block(std::move(id), "RelativeTransform"), i_(i), n_(n) {
  if (i < 0 || n <= i)
    throw engine::ParameterError("n", "expected 0 <= i < n (K-6: ^i_nT for i < n), got i = " +
                                          std::to_string(i) + ", n = " + std::to_string(n));
  links_ = declare_input("links", Shape::inherited());
  declare_output("out", kT, &RelativeTransform::calc);
}

void RelativeTransform::infer_sizes(engine::SizeContext& ctx) const {
  const Shape s = ctx.input(links_);
  if (!s.known()) return;
  if (s.rows != 4 || s.cols % 4 != 0 || s.cols / 4 < n_)
    ctx.fail("input 'links' must hold the link transforms ^k_{k+1}T side by side (4 x 4m with "
             "m >= n = " + std::to_string(n_) + "), got " + s.str());
}

void RelativeTransform::calc(const engine::Eval& ev, engine::VectorRef out) const {
  Eigen::Map<Eigen::Matrix4d>(out.data()) =
      relative_transform(ev.input_matrix(links_), i_, n_);  // K-6
}

}  // namespace blocks::arm
