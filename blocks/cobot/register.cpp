// Registry entries (documentation + XML factory) of the resize-kinematics blocks (Doc A,
// chapters 4 and 5; SPEC sections 2, 3, 4.1-4.7).

#include <memory>
#include <string>

#include "blocks/cobot/arc_length_source.h"
#include "blocks/cobot/forced_resize.h"
#include "blocks/cobot/ref_wheel_position.h"
#include "blocks/cobot/resize_reference.h"
#include "blocks/cobot/steering_rate.h"
#include "blocks/cobot/wheel_kinematics.h"
#include "blocks/cobot/wheel_speed.h"
#include "blocks/cobot/wheel_tangent.h"
#include "blocks/cobot/workspace_reference.h"
#include "blocks/register_all.h"
#include "engine/model/registry.h"

namespace blocks {
namespace {

using engine::Attributes;
using engine::ParamDoc;
using engine::PortDoc;
using Made = std::unique_ptr<engine::Block>;

PortDoc port(std::string name, std::string dir, std::string size, std::string unit,
             std::string what) {
  return {std::move(name), std::move(dir), std::move(size), std::move(unit), std::move(what)};
}

// "prototype" | "offset" with d and l_u (WheelTangent, WheelCurvature, RefWheelPosition).
std::unique_ptr<const cobot::WheelGeometry> geometry_from(Attributes& p) {
  const std::string kind = p.get<std::string>("geometry", "prototype");
  const double d = p.get<double>("d", 0.0);
  const double l_u = p.get<double>("l_u", 1.0);
  return make_wheel_geometry(kind, d, l_u);
}

const std::vector<ParamDoc> kGeometryParams = {
    {"geometry", "string", "prototype", "-",
     "wheel operator: prototype (eqs. (5.1), (5.2): r_i = [X, Y] + l_i e_r) | offset "
     "(r_i = [X, Y] + l_i e_r + d e_t)",
     ""},
    {"d", "double", "0", "m",
     "perpendicular wheel offset from the slide, towards e_t (offset only; must be 0 for "
     "prototype)",
     ""},
    {"l_u", "double", "1", "m/rad", "unit constant: theta = R_3 / l_u", ""}};

const std::vector<PortDoc> kResizePorts = {
    port("E", "out", "2", "m, rad", "E_i = [l_i, alpha_i]"),
    port("dE", "out", "2", "-, rad/m", "E_i' = [l_i', 0]"),
    port("ddE", "out", "2", "1/m, rad/m^2", "E_i'' = [l_i'', 0]")};

std::vector<PortDoc> with(std::vector<PortDoc> a, const std::vector<PortDoc>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

Made make_workspace_reference(const std::string& id, Attributes& p) {
  return std::make_unique<WorkspaceReference>(id, read_path_params(p), &p.scope());
}

Made make_free_resize(const std::string& id, Attributes& p) {
  FreeResize::Params q;
  q.l0 = p.get<double>("l0", q.l0);
  q.alpha = p.require<double>("alpha");
  q.s0 = p.get<double>("s0", q.s0);
  q.w = p.get<double>("w", q.w);
  q.dl = p.get<double>("dl", q.dl);
  const std::string profile = p.get<std::string>("profile", "bump");
  if (profile == "bump") {
    q.profile = cobot::ResizeProfile::kBump;
  } else if (profile == "smoothstep") {
    q.profile = cobot::ResizeProfile::kSmoothstep;
  } else {
    throw engine::ParameterError("profile",
                                 "attribute 'profile': expected 'bump' or "
                                 "'smoothstep', got '" +
                                     profile + "'");
  }
  return std::make_unique<FreeResize>(id, q);
}

}  // namespace

void register_cobot(engine::Registry& r) {
  r.add({.type = "ArcLengthSource",
         .category = "cobot",
         .summary = "Arc length s = s0 + U t of the reference motion, and its speed U",
         .ports = {port("s", "out", "1", "m", "arc length"),
                   port("U", "out", "1", "m/s", "workspace speed ds/dt (constant)")},
         .params = {{"U", "double", "0.5", "m/s", "speed (signed; SPEC 5.1: 0.5)", ""},
                    {"s0", "double", "0", "m", "arc length at t = 0", ""}},
         .equation = "s = s0 + U t",
         .reference = "Fig 5.7; S-60",
         .notes = "No inputs, no state; s depends on time only."},
        [](const std::string& id, Attributes& p) -> Made {
          return std::make_unique<ArcLengthSource>(id, p.get<double>("U", 0.5),
                                                   p.get<double>("s0", 0.0));
        });

  r.add({.type = "WorkspaceReference",
         .category = "cobot",
         .summary = "Workspace reference R(s), T = dR/ds, kappaN = d2R/ds2: line, helix or user",
         .ports = {port("s", "in", "1", "m", "arc length"),
                   port("R", "out", "3", "m", "R = [X, Y, l_u theta]"),
                   port("T", "out", "3", "-", "T = dR/ds (|T| = 1)"),
                   port("kN", "out", "3", "1/m", "kappaN = d2R/ds2")},
         .params = path_param_docs(),
         .equation = "line: R = [x0 + s cos h, y0 + s sin h, l_u theta0], T = [cos h, sin h, 0], "
                     "kN = 0; helix (k = sqrt(a^2+c^2), p = s/k): R = [a cos p, a sin p, c p], "
                     "T = dR/ds, kN = [-(a/k^2) cos p, -(a/k^2) sin p, 0]; user: the expressions",
         .reference = "Fig 5.2; (5.64)-(5.66) / S-57; (5.67)-(5.69) / S-58",
         .notes = "Every parameter is accepted whatever the path (the Fig 5.2 subsystem forwards "
                  "all); those of other kinds are ignored. Stateless; feeds through from s. "
                  "User path: check warnings when T differs from the central difference of R, "
                  "kN from that of T (h = 1e-4 m, relative 1e-5) or |T| from 1 (1e-6) at 21 "
                  "points of check_range."},
        make_workspace_reference);

  r.add({.type = "FreeResize",
         .category = "cobot",
         .summary = "Free-resize reference E_i(s) with analytic derivatives (proposal P-1)",
         .ports = with({port("s", "in", "1", "m", "arc length")}, kResizePorts),
         .params = {{"l0", "double", "0.2", "m", "base size", ""},
                    {"alpha", "double", "", "rad", "module angle alpha_i", "-pi/6"},
                    {"s0", "double", "0", "m", "start of the resize window", ""},
                    {"w", "double", "1", "m", "window length (> 0)", ""},
                    {"dl", "double", "0", "m",
                     "peak (bump) or final (smoothstep) size change; 0 = constant size", ""},
                    {"profile", "string", "bump", "-",
                     "bump: 64 x^3 (1-x)^3 (expand and retract) | smoothstep: 6x^5 - 15x^4 + "
                     "10x^3 (monotone)",
                     ""}},
         .equation = "x = (s - s0)/w; l = l0 + dl b(x), l' = dl b'(x)/w, l'' = dl b''(x)/w^2",
         .reference = "Fig 5.3; SPEC 5.2 proposal P-1",
         .notes = "Stateless; feeds through from s. C^2: l, l', l'' continuous."},
        make_free_resize);

  r.add({.type = "ConstantSize",
         .category = "cobot",
         .summary = "Constant resize reference E_i = [l, alpha], E_i' = E_i'' = 0",
         .ports = with({port("s", "in", "1", "m", "arc length (unused; generator interface)")},
                       kResizePorts),
         .params = {{"l", "double", "0.2", "m", "size l_i", ""},
                    {"alpha", "double", "", "rad", "module angle alpha_i", "pi/2"}},
         .equation = "E = [l, alpha], dE = ddE = 0",
         .reference = "Fig 5.3; E-5.4.1",
         .notes = "Stateless; no feedthrough (the outputs do not depend on s)."},
        [](const std::string& id, Attributes& p) -> Made {
          const double l = p.get<double>("l", 0.2);
          return std::make_unique<ConstantSize>(id, l, p.require<double>("alpha"));
        });

  r.add({.type = "DiscAngle",
         .category = "cobot",
         .summary = "Swash-plate disc angle beta(s) and its derivatives (forced resize)",
         .ports = {port("s", "in", "1", "m", "arc length"), port("beta", "out", "1", "rad", "beta"),
                   port("dbeta", "out", "1", "rad/m", "beta'"),
                   port("ddbeta", "out", "1", "rad/m^2", "beta''")},
         .params = {{"c_amp", "double", "0.1", "rad", "amplitude", ""},
                    {"c_freq", "double", "3", "rad/m", "spatial frequency", ""},
                    {"c_off", "double", "0.2", "rad", "offset", ""}},
         .equation = "beta = c_amp sin(c_freq s) + c_off, beta' = c_amp c_freq cos(c_freq s), "
                     "beta'' = -c_amp c_freq^2 sin(c_freq s)",
         .reference = "Fig 5.17; (5.70) / S-59; units ER-11 reading A",
         .notes = "Stateless; feeds through from s."},
        [](const std::string& id, Attributes& p) -> Made {
          const double amp = p.get<double>("c_amp", 0.1);
          const double freq = p.get<double>("c_freq", 3.0);
          return std::make_unique<DiscAngle>(id, amp, freq, p.get<double>("c_off", 0.2));
        });

  r.add({.type = "SwashPlate",
         .category = "cobot",
         .summary = "Swash-plate slider-crank: size l(beta) and its chain-rule derivatives",
         .ports = {port("beta", "in", "1", "rad", "disc (crank) angle"),
                   port("dbeta", "in", "1", "rad/m", "beta' (or beta_dot in rad/s, Fig 7.4)"),
                   port("ddbeta", "in", "1", "rad/m^2", "beta'' (or beta_ddot)"),
                   port("l", "out", "1", "m", "l(beta)"),
                   port("dl", "out", "1", "-", "l' = l_b beta' (or l_dot in m/s)"),
                   port("ddl", "out", "1", "1/m", "l'' = l_bb beta'^2 + l_b beta''")},
         .params = {{"d_r", "double", "0.1475", "m", "connecting-rod length (> 0)", ""},
                    {"d_c", "double", "0.125", "m",
                     "crank radius, 0 < d_c < d_r (else l is undefined for some beta)", ""}},
         .equation = "l = d_r sqrt(1 - d_c^2 sin^2 beta / d_r^2) + d_c cos beta; dl = l_b dbeta; "
                     "ddl = l_bb dbeta^2 + l_b ddbeta",
         .reference = "Fig 5.17, Fig 7.4; (3.5) / S-5, S-6, S-7, S-8",
         .notes = "Stateless. l feeds through from beta, dl from beta and dbeta, ddl from all. "
                  "The chain rule holds for any parameter: time derivatives in, time "
                  "derivatives out."},
        [](const std::string& id, Attributes& p) -> Made {
          const double d_r = p.get<double>("d_r", 0.1475);
          return std::make_unique<SwashPlate>(id, d_r, p.get<double>("d_c", 0.125));
        });

  r.add({.type = "ResizeAssemble",
         .category = "cobot",
         .summary = "Assemble E_i = [l, alpha], E_i' = [l', 0], E_i'' = [l'', 0]",
         .ports = with({port("l", "in", "1", "m", "size l"), port("dl", "in", "1", "-", "l'"),
                        port("ddl", "in", "1", "1/m", "l''")},
                       kResizePorts),
         .params = {{"alpha", "double", "", "rad", "module angle alpha_i (constant)", "-pi/6"}},
         .equation = "E = [l, alpha], dE = [dl, 0], ddE = [ddl, 0]",
         .reference = "Fig 5.17 (Assemble); SPEC 4.7",
         .notes = "Stateless; E feeds through from l, dE from dl, ddE from ddl."},
        [](const std::string& id, Attributes& p) -> Made {
          return std::make_unique<ResizeAssemble>(id, p.require<double>("alpha"));
        });

  const std::vector<PortDoc> tangent_inputs = {
      port("R", "in", "3", "m", "R = [X, Y, l_u theta]"), port("T", "in", "3", "-", "T = dR/ds"),
      port("E", "in", "2", "m, rad", "E_i = [l_i, alpha_i]"),
      port("dE", "in", "2", "-, rad/m", "E_i'")};

  r.add({.type = "WheelTangent",
         .category = "cobot",
         .summary = "Wheel tangent t_i, Jacobians J_i(R), J_i(E) and speed ratio ds/ds_i",
         .ports = with(tangent_inputs,
                       {port("t_i", "out", "2", "-", "wheel unit tangent"),
                        port("J_R", "out", "2x3", "-", "J_i(R) = dr_i/dR (column-major)"),
                        port("J_E", "out", "2x2", "-, m/rad", "J_i(E) = dr_i/dE_i (column-major)"),
                        port("sigma_i", "out", "1", "-", "sigma_i = ds/ds_i")}),
         .params = kGeometryParams,
         .equation = "Q_i = |J_R T + J_E E'|^2, sigma_i = Q_i^(-1/2), t_i = (J_R T + J_E E') "
                     "sigma_i",
         .reference = "Fig 5.4; (4.4)-(4.6), (4.13) corrected / S-16, S-17, S-23 (ER-1)",
         .notes = "Stateless. J_R, J_E feed through from R, E; t_i, sigma_i from all inputs. "
                  "t_i, sigma_i throw when |v_i| < 1e-9 (SPEC 2.9 guard)."},
        [](const std::string& id, Attributes& p) -> Made {
          return std::make_unique<WheelTangent>(id, geometry_from(p));
        });

  r.add({.type = "WheelCurvature",
         .category = "cobot",
         .summary = "Wheel curvature vector kappa_i n_i by the chapter-4 route",
         .ports = {port("R", "in", "3", "m", "R"), port("T", "in", "3", "-", "T = dR/ds"),
                   port("kN", "in", "3", "1/m", "kappaN = d2R/ds2"),
                   port("E", "in", "2", "m, rad", "E_i"), port("dE", "in", "2", "-, rad/m", "E_i'"),
                   port("ddE", "in", "2", "1/m, rad/m^2", "E_i''"),
                   port("kn_i", "out", "2", "1/m", "kappa_i n_i = dt_i/ds_i")},
         .params = kGeometryParams,
         .equation = "kn_i = M_R T s^2 + J_R kN s^2 + J_R T s'' + M_E E' s^2 + J_E E'' s^2 + "
                     "J_E E' s'' (s = sigma_i, s'' = d2s/ds_i^2 = -(dQ_i/ds_i)/(2 Q_i^1.5))",
         .reference = "Fig 5.4; (4.15)-(4.31) corrected / S-28..S-36, S-30 (ER-3..ER-6)",
         .notes = "Stateless; feeds through from all inputs. Throws when |v_i| < 1e-9."},
        [](const std::string& id, Attributes& p) -> Made {
          return std::make_unique<WheelCurvature>(id, geometry_from(p));
        });

  r.add(
      {.type = "WheelSpeed",
       .category = "cobot",
       .summary = "Wheel speed u_i = U / sigma_i",
       .ports = {port("U", "in", "1", "m/s", "workspace speed"),
                 port("sigma_i", "in", "1", "-", "ds/ds_i from WheelTangent"),
                 port("u_i", "out", "1", "m/s", "wheel speed ds_i/dt")},
       .params = {},
       .equation = "u_i = U / sigma_i",
       .reference = "Fig 5.4; (4.14) corrected / S-24 (ER-2)",
       .notes = "Stateless; feeds through from both inputs. Throws unless sigma_i > 0."},
      [](const std::string& id, Attributes&) -> Made { return std::make_unique<WheelSpeed>(id); });

  r.add({.type = "SteeringRate",
         .category = "cobot",
         .summary = "Steering rate phi_dot_i = u_i t_i x kappa_i n_i",
         .ports = {port("u_i", "in", "1", "m/s", "wheel speed"),
                   port("t_i", "in", "2", "-", "wheel unit tangent"),
                   port("kn_i", "in", "2", "1/m", "wheel curvature vector"),
                   port("phi_dot_i", "out", "1", "rad/s", "world steering rate")},
         .params = {},
         .equation = "phi_dot_i = u_i (t_x kn_y - t_y kn_x)",
         .reference = "Fig 5.4; (4.1) / S-13 (ER-7)",
         .notes = "Stateless; feeds through from all inputs."},
        [](const std::string& id, Attributes&) -> Made {
          return std::make_unique<SteeringRate>(id);
        });

  r.add({.type = "RefWheelPosition",
         .category = "cobot",
         .summary = "Reference wheel position r_i = L_i(R, E_i)",
         .ports = {port("R", "in", "3", "m", "R = [X, Y, l_u theta]"),
                   port("E", "in", "2", "m, rad", "E_i = [l_i, alpha_i]"),
                   port("r_i", "out", "2", "m", "wheel position")},
         .params = kGeometryParams,
         .equation = "r_i = [X, Y] + l_i e_r (prototype); + d e_t (offset)",
         .reference = "Fig 5.6; (4.2), (5.1), (5.2) / S-14, S-73",
         .notes = "Stateless; feeds through from R and E. Defined everywhere (no guard)."},
        [](const std::string& id, Attributes& p) -> Made {
          return std::make_unique<RefWheelPosition>(id, geometry_from(p));
        });

  r.add({.type = "WheelKinematics",
         .category = "cobot",
         .summary = "Closed-form wheel kinematics (prototype): tangent, curvature, speeds, angle",
         .ports = {port("R", "in", "3", "m", "R"), port("T", "in", "3", "-", "T = dR/ds"),
                   port("kN", "in", "3", "1/m", "kappaN"), port("E", "in", "2", "m, rad", "E_i"),
                   port("dE", "in", "2", "-, rad/m", "E_i'"),
                   port("ddE", "in", "2", "1/m, rad/m^2", "E_i''"),
                   port("U", "in", "1", "m/s", "workspace speed"),
                   port("t_i", "out", "2", "-", "wheel unit tangent"),
                   port("kn_i", "out", "2", "1/m", "wheel curvature vector"),
                   port("sigma_i", "out", "1", "-", "ds/ds_i"),
                   port("u_i", "out", "1", "m/s", "wheel speed"),
                   port("phi_dot_i", "out", "1", "rad/s", "world steering rate"),
                   port("r_i", "out", "2", "m", "wheel position"),
                   port("phi_i", "out", "1", "rad", "atan2(t_i,y, t_i,x) in (-pi, pi]")},
         .params = {{"l_u", "double", "1", "m/rad", "unit constant: theta = R_3 / l_u", ""}},
         .equation = "v_i = T_xy + l' e_r + l omega e_t, a_i = kN_xy + (l'' - l omega^2) e_r + "
                     "(2 l' omega + l omega') e_t; sigma_i = 1/|v_i|, t_i = v_i/|v_i|, kn_i = "
                     "a_i/|v_i|^2 - (v_i.a_i) v_i/|v_i|^4, u_i = U |v_i|, phi_dot_i = U (v_i x "
                     "a_i)/|v_i|^2",
         .reference = "SPEC 2.9: S-39..S-49; S-73, S-75",
         .notes = "Stateless. r_i feeds through from R, E; t_i, sigma_i, phi_i from R, T, E, dE; "
                  "u_i also from U; kn_i from R, T, kN, E, dE, ddE; phi_dot_i from all. All "
                  "outputs but r_i throw when |v_i| < 1e-9 (SPEC 2.9 guard)."},
        [](const std::string& id, Attributes& p) -> Made {
          return std::make_unique<WheelKinematics>(id, p.get<double>("l_u", 1.0));
        });
}

}  // namespace blocks
