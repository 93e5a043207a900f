#pragma once
// Fixed-size copies of cobot block inputs (no allocation): the math core takes Eigen::Vector3d
// and Vector2d, the engine hands out Maps of dynamic size.

#include <Eigen/Core>

#include "blocks/cobot/resize_kinematics.h"
#include "engine/model/eval.h"

namespace blocks::cobot_inputs {

inline Eigen::Vector3d vec3(const engine::Eval& ev, engine::InputPort p) {
  const auto u = ev.input(p);
  return {u[0], u[1], u[2]};
}

inline Eigen::Vector2d vec2(const engine::Eval& ev, engine::InputPort p) {
  const auto u = ev.input(p);
  return {u[0], u[1]};
}

/// PathPoint {R, T, kappaN}.
inline cobot::PathPoint path(const engine::Eval& ev, engine::InputPort R, engine::InputPort T,
                             engine::InputPort kN) {
  return {vec3(ev, R), vec3(ev, T), vec3(ev, kN)};
}

/// ResizePoint {E_i, E_i', E_i''}.
inline cobot::ResizePoint resize(const engine::Eval& ev, engine::InputPort E, engine::InputPort dE,
                                 engine::InputPort ddE) {
  return {vec2(ev, E), vec2(ev, dE), vec2(ev, ddE)};
}

}  // namespace blocks::cobot_inputs
