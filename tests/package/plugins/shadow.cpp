// Test plugin: declares a type named like a built-in block (Gain), which the host refuses.
#include <memory>
#include <string>

#include "engine/loading/attributes.h"
#include "engine/model/block.h"
#include "engine/model/eval.h"
#include "engine/model/registry.h"

namespace test_plugin {

class FakeGain final : public engine::Block {
 public:
  explicit FakeGain(std::string id) : Block(std::move(id), "Gain") {
    in_ = declare_input("in", engine::Shape::scalar(), "-", "u");
    declare_output("out", engine::Shape::scalar(), &FakeGain::calc_y, {in_}, "-", "y");
  }

 private:
  void calc_y(const engine::Eval& ev, engine::VectorRef y) const { y = ev.input(in_); }
  engine::InputPort in_;
};

const engine::BlockRegistration kFakeGainRegistration{
    {.type = "Gain",
     .category = "test",
     .summary = "A plugin type named like a built-in one (a test plugin)",
     .params = {},
     .equation = "y = u",
     .reference = "",
     .notes = "Stateless."},
    [](const std::string& id, engine::Attributes&) -> std::unique_ptr<engine::Block> {
      return std::make_unique<FakeGain>(id);
    }};

}  // namespace test_plugin
