// Test plugin: a block that throws where its attribute `throw_in` says, so that the host's
// handling of an exception from plugin code is seen: "constructor" throws in the factory,
// "constructor_int" throws an int there (no std::exception), "calc" in the output function,
// "calc_int" an int there, "derivatives" in calc_derivatives (from t >= at), "none" is a
// plain integrator of its input. Built twice (blocksim_test_throwing, blocksim_test_twin): two
// plugins declaring the same type.
#include <memory>
#include <stdexcept>
#include <string>

#include "engine/loading/attributes.h"
#include "engine/model/block.h"
#include "engine/model/eval.h"
#include "engine/model/registry.h"

namespace test_plugin {

class Thrower final : public engine::Block {
 public:
  Thrower(std::string id, std::string where, double at)
      : Block(std::move(id), "TestThrower"), where_(std::move(where)), at_(at) {
    if (where_ == "constructor") throw std::runtime_error("the test plugin's constructor throws");
    if (where_ == "constructor_int") throw 42;  // not a std::exception
    if (where_ != "calc" && where_ != "calc_int" && where_ != "derivatives" && where_ != "none")
      throw engine::ParameterError("throw_in", "expected constructor, constructor_int, calc, "
                                               "calc_int, derivatives or none, got '" + where_ + "'");
    in_ = declare_input("in", engine::Shape::scalar(), "-", "u");
    declare_output("out", engine::Shape::scalar(), &Thrower::calc_y, engine::kNoFeedthrough, "-",
                   "x");
    x_ = declare_state("x", Eigen::VectorXd::Zero(1));
  }

  void calc_derivatives(const engine::Eval& ev, engine::VectorRef xdot) const override {
    if (where_ == "derivatives" && ev.t() >= at_)
      throw std::runtime_error("the test plugin's derivatives throw");
    xdot[0] = ev.input(in_)[0];
  }

 private:
  void calc_y(const engine::Eval& ev, engine::VectorRef y) const {
    if (where_ == "calc" && ev.t() >= at_) throw std::runtime_error("the test plugin's calc throws");
    if (where_ == "calc_int" && ev.t() >= at_) throw 7;  // not a std::exception
    y = ev.state(x_);
  }

  std::string where_;
  double at_;
  engine::InputPort in_;
  engine::StateSlot x_;
};

const engine::BlockRegistration kThrowerRegistration{
    {.type = "TestThrower",
     .category = "test",
     .summary = "Integrator that throws where it is told to (a test plugin)",
     .params = {{"throw_in", "string", "none", "-",
                 "constructor, constructor_int, calc, calc_int, derivatives or none", "",
                 ""},
                {"at", "double", "0", "s", "calc and derivatives throw from this time on", "",
                 "finite"}},
     .equation = "x' = u, y = x",
     .reference = "",
     .notes = "State 'x'. No feedthrough."},
    [](const std::string& id, engine::Attributes& p) -> std::unique_ptr<engine::Block> {
      return std::make_unique<Thrower>(id, p.get<std::string>("throw_in"), p.get<double>("at"));
    }};

}  // namespace test_plugin
