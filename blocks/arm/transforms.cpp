#include "blocks/arm/transforms.h"

#include <cmath>
#include <memory>

#include "blocks/arm/kinematics.h"
#include "blocks/math/checks.h"
#include "engine/loading/attributes.h"
#include "engine/model/eval.h"
#include "engine/model/registry.h"

namespace blocks::arm {

using engine::Shape;

namespace {
const Shape kT = Shape::matrix(4, 4);
}

const engine::BlockRegistration kMakeTransformRegistration{
    {.type = "MakeTransform",
     .category = "arm",
     .summary = "Homogeneous transform T = [R k; 0 0 0 1] from a rotation and a translation",
     .params = {},
     .equation = "T = [R k; 0 0 0 1]; [p; 1] = T [p'; 1] (p = k + R p')",
     .reference = "SPEC 8.1 K-1, K-2, K-3 (EK-1, EK-2)",
     .notes = "Stateless; feeds through from R and k. R is not checked for orthonormality."},
    [](const std::string& id, engine::Attributes&) -> std::unique_ptr<engine::Block> {
      return std::make_unique<MakeTransform>(id);
    }};

const engine::BlockRegistration kSplitTransformRegistration{
    {.type = "SplitTransform",
     .category = "arm",
     .summary = "Rotation R and translation k of a homogeneous transform",
     .params = {},
     .equation = "T = [R k; 0 0 0 1]",
     .reference = "SPEC 8.1 K-3",
     .notes = "Stateless; feeds through from T."},
    [](const std::string& id, engine::Attributes&) -> std::unique_ptr<engine::Block> {
      return std::make_unique<SplitTransform>(id);
    }};

const engine::BlockRegistration kComposeTransformRegistration{
    {.type = "ComposeTransform",
     .category = "arm",
     .summary = "Product of homogeneous transforms in1 in2 ... inN",
     .ports = {{"in1..inN", "in", "4x4", "-, m", "^{k}_{k+1}T in chain order"}},
     .params = {{"inputs", "int", "2", "-", "number of factors N >= 2", "", "[2, 1000]"}},
     .equation = "out = in1 in2 ... inN  (^i_nT = prod_{k=i}^{n-1} ^k_{k+1}T)",
     .reference = "SPEC 8.1 K-6 (EK-3)",
     .notes = "Stateless; feeds through from every input."},
    [](const std::string& id, engine::Attributes& p) -> std::unique_ptr<engine::Block> {
      return std::make_unique<ComposeTransform>(id, p.get<int>("inputs"));
    }};

const engine::BlockRegistration kInvertTransformRegistration{
    {.type = "InvertTransform",
     .category = "arm",
     .summary = "Inverse of a rigid transform by K-4 (not a general matrix inverse)",
     .params = {},
     .equation = "T^-1 = [R^T, -R^T k; 0 0 0 1]",
     .reference = "SPEC 8.1 K-4",
     .notes = "Stateless; feeds through. Valid for rigid transforms only (R orthonormal)."},
    [](const std::string& id, engine::Attributes&) -> std::unique_ptr<engine::Block> {
      return std::make_unique<InvertTransform>(id);
    }};

const engine::BlockRegistration kApplyTransformRegistration{
    {.type = "ApplyTransform",
     .category = "arm",
     .summary = "Transform an object matrix: [Object]_n = T [Object]_s",
     .params = {},
     .equation = "out = T in",
     .reference = "SPEC 8.1 K-5",
     .notes = "Stateless; feeds through from T and in. N from the input."},
    [](const std::string& id, engine::Attributes&) -> std::unique_ptr<engine::Block> {
      return std::make_unique<ApplyTransform>(id);
    }};

const engine::BlockRegistration kCuboidSourceRegistration{
    {.type = "CuboidSource",
     .category = "arm",
     .summary = "The cuboid a x b x c of Doc B Fig 2.3 as a 4 x 8 object matrix",
     .params = {{"a", "double", "1", "m", "edge along x (> 0)", "", "> 0"},
                {"b", "double", "1", "m", "edge along y (> 0)", "", "> 0"},
                {"c", "double", "1", "m", "edge along z (> 0)", "", "> 0"}},
     .equation = "x: 0 0 a a 0 0 a a; y: 0 b b 0 0 b b 0; z: 0 0 0 0 c c c c; 1 ... 1",
     .reference = "SPEC 8.1 K-5",
     .notes = "No inputs; constant sample time."},
    [](const std::string& id, engine::Attributes& p) -> std::unique_ptr<engine::Block> {
      const double a = p.get<double>("a"), b = p.get<double>("b");
      return std::make_unique<CuboidSource>(id, a, b, p.get<double>("c"));
    }};

const engine::BlockRegistration kRelativeTransformRegistration{
    {.type = "RelativeTransform",
     .category = "arm",
     .summary = "Relative transform ^i_nT of a chain from its link transforms",
     .params = {{"i", "int", "0", "-", "first frame i >= 0", "", ">= 0"},
                {"n", "int", "", "-", "last frame n > i (n <= m)", "1", "i < n <= m"}},
     .equation = "^i_nT = prod_{k=i}^{n-1} ^k_{k+1}T; P^(i) = ^i_nT P^(n)",
     .reference = "SPEC 8.1 K-6 (EK-3, EK-5)",
     .notes = "Stateless; feeds through from links."},
    [](const std::string& id, engine::Attributes& p) -> std::unique_ptr<engine::Block> {
      const int i = p.get<int>("i");
      return std::make_unique<RelativeTransform>(id, i, p.require<int>("n"));
    }};

MakeTransform::MakeTransform(std::string id) : Block(std::move(id), "MakeTransform") {
  R_ = declare_input("R", Shape::matrix(3, 3), "-", "rotation (columns e_1 e_2 e_3, K-1)");
  k_ = declare_input("k", Shape::vector(3), "m", "origin of O_1 in O_0");
  declare_output("T", kT, &MakeTransform::calc, engine::Feedthrough::all(), "-, m", "T");
}

void MakeTransform::calc(const engine::Eval& ev, engine::VectorRef T) const {
  Eigen::Map<Eigen::Matrix4d>(T.data()) =
      make_transform(Eigen::Matrix3d(ev.input_matrix(R_)), Eigen::Vector3d(ev.input(k_)));  // K-3
}

SplitTransform::SplitTransform(std::string id) : Block(std::move(id), "SplitTransform") {
  T_ = declare_input("T", kT, "-, m", "T");
  declare_output("R", Shape::matrix(3, 3), &SplitTransform::calc_R, engine::Feedthrough::all(),
                 "-", "R");
  declare_output("k", Shape::vector(3), &SplitTransform::calc_k, engine::Feedthrough::all(), "m",
                 "k");
}

void SplitTransform::calc_R(const engine::Eval& ev, engine::VectorRef R) const {
  Eigen::Map<Eigen::Matrix3d>(R.data()) = ev.input_matrix(T_).topLeftCorner<3, 3>();  // K-3
}

void SplitTransform::calc_k(const engine::Eval& ev, engine::VectorRef k) const {
  k = ev.input_matrix(T_).topRightCorner<3, 1>();  // K-3
}

ComposeTransform::ComposeTransform(std::string id, int inputs)
    : Block(std::move(id), "ComposeTransform"), n_(checks::count("inputs", inputs, 2)) {
  for (int i = 1; i <= n_; ++i)
    declare_input("in" + std::to_string(i), kT, "-, m", "^{k}_{k+1}T in chain order");
  declare_output("out", kT, &ComposeTransform::calc, engine::Feedthrough::all(), "-, m",
                 "in1 in2 ... inN");
}

void ComposeTransform::calc(const engine::Eval& ev, engine::VectorRef out) const {
  Eigen::Matrix4d T = ev.input_matrix(engine::InputPort{0});
  for (int i = 1; i < n_; ++i) T = T * ev.input_matrix(engine::InputPort{i});  // K-6
  Eigen::Map<Eigen::Matrix4d>(out.data()) = T;
}

InvertTransform::InvertTransform(std::string id) : Block(std::move(id), "InvertTransform") {
  in_ = declare_input("in", kT, "-, m", "T = [R k; 0 1]");
  declare_output("out", kT, &InvertTransform::calc, engine::Feedthrough::all(), "-, m", "T^-1");
}

void InvertTransform::calc(const engine::Eval& ev, engine::VectorRef out) const {
  Eigen::Map<Eigen::Matrix4d>(out.data()) = invert_transform(ev.input_matrix(in_));  // K-4
}

ApplyTransform::ApplyTransform(std::string id) : Block(std::move(id), "ApplyTransform") {
  T_ = declare_input("T", kT, "-, m", "T");
  in_ = declare_input("in", Shape::inherited(), "m",
                      "object matrix, homogeneous columns [x y z 1]", "4xN");
  out_ = declare_output("out", Shape::inherited(), &ApplyTransform::calc,
                        engine::Feedthrough::all(), "m", "T in", "4xN");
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
  declare_output("out", Shape::matrix(4, 8), &CuboidSource::calc, engine::kNoFeedthrough, "m",
                 "columns P_0..P_7");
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
  links_ = declare_input("links", Shape::inherited(), "-, m",
                         "^k_{k+1}T, k = 0..m-1, side by side (DhChain links=\"true\")", "4x4m");
  declare_output("out", kT, &RelativeTransform::calc, engine::Feedthrough::all(), "-, m",
                 "^i_nT");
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
