// Registry entries (documentation + XML factory) of the source blocks.

#include <memory>

#include "blocks/register_all.h"
#include "blocks/sources/clock.h"
#include "blocks/sources/constant.h"
#include "blocks/sources/ramp.h"
#include "blocks/sources/sine.h"
#include "blocks/sources/step.h"

namespace blocks {

void register_sources(engine::Registry& r) {
  r.add({.type = "Constant",
         .category = "sources",
         .summary = "Constant scalar, vector or matrix",
         .ports = {{"out", "out", "shape of value", "-", "the constant"}},
         .params = {{"value", "matrix", "", "-", "scalar, vector [a b c] or matrix [a b; c d]",
                     "[1 2 3]"}},
         .equation = "y = value",
         .reference = "",
         .notes = "Stateless; constant sample time (computed once before the run)."},
        [](const std::string& id, engine::Attributes& p) -> std::unique_ptr<engine::Block> {
          return std::make_unique<Constant>(id, p.require<Eigen::MatrixXd>("value"));
        });

  r.add({.type = "Clock",
         .category = "sources",
         .summary = "Simulation time",
         .ports = {{"out", "out", "1", "s", "t"}},
         .params = {},
         .equation = "y = t",
         .reference = "",
         .notes = "Stateless, continuous."},
        [](const std::string& id, engine::Attributes&) -> std::unique_ptr<engine::Block> {
          return std::make_unique<Clock>(id);
        });

  r.add({.type = "Ramp",
         .category = "sources",
         .summary = "Ramp starting at start_time",
         .ports = {{"out", "out", "1", "-", "y"}},
         .params = {{"slope", "double", "1", "1/s", "rate of rise after start_time", ""},
                    {"start_time", "double", "0", "s", "time the ramp starts", ""},
                    {"initial", "double", "0", "-", "output before start_time", ""}},
         .equation = "y = initial for t < start_time; initial + slope (t - start_time) after",
         .reference = "",
         .notes = "Memory 'started' switched at major steps only; zero crossing at "
                  "t = start_time, so the kink never lies inside a solver step."},
        [](const std::string& id, engine::Attributes& p) -> std::unique_ptr<engine::Block> {
          return std::make_unique<Ramp>(id, p.get<double>("slope", 1.0),
                                        p.get<double>("start_time", 0.0),
                                        p.get<double>("initial", 0.0));
        });

  r.add({.type = "Step",
         .category = "sources",
         .summary = "Step from `before` to `after` at t = time",
         .ports = {{"out", "out", "1", "-", "y"}},
         .params = {{"time", "double", "1", "s", "step time", ""},
                    {"before", "double", "0", "-", "output for t < time", ""},
                    {"after", "double", "1", "-", "output for t >= time", ""}},
         .equation = "y = before for t < time; after for t >= time",
         .reference = "",
         .notes = "Memory 'stepped' switched at major steps only (at t0 from t >= time, then "
                  "when the zero crossing t - time fires): the jump is never inside a step."},
        [](const std::string& id, engine::Attributes& p) -> std::unique_ptr<engine::Block> {
          return std::make_unique<Step>(id, p.get<double>("time", 1.0),
                                        p.get<double>("before", 0.0), p.get<double>("after", 1.0));
        });

  r.add({.type = "Sine",
         .category = "sources",
         .summary = "Sine wave of time",
         .ports = {{"out", "out", "1", "-", "y"}},
         .params = {{"amplitude", "double", "1", "-", "peak amplitude", ""},
                    {"frequency", "double", "1", "rad/s", "angular frequency", ""},
                    {"phase", "double", "0", "rad", "phase at t = 0", ""},
                    {"bias", "double", "0", "-", "constant added", ""}},
         .equation = "y = amplitude sin(frequency t + phase) + bias",
         .reference = "",
         .notes = "Stateless, continuous."},
        [](const std::string& id, engine::Attributes& p) -> std::unique_ptr<engine::Block> {
          return std::make_unique<Sine>(id, p.get<double>("amplitude", 1.0),
                                        p.get<double>("frequency", 1.0),
                                        p.get<double>("phase", 0.0), p.get<double>("bias", 0.0));
        });
}

}  // namespace blocks
