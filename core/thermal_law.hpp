#pragma once
// Temperature-dependent material and damage laws: pluggable scalings of the bond
// stiffness, the bond strengths and the contact friction as functions of temperature,
// for the thermal-damage effects the study does not model (its admitted gaps: elastic
// modulus and extra strength loss at high temperature) and that the sim-to-real gap
// diagnosis adds one at a time.
//
// A law maps the contact temperature T [K] (the mean of the two balls' temperatures) to
// factors applied where the quantities are used:
//   bond_stiffness - multiplies kn_b and ks_b in the incremental bond update and the bond
//                    thermal force (must lie in (0, 1]: the mechanical timestep is computed
//                    from the unscaled stiffnesses, so it stays stable);
//   bond_strength  - multiplies the tensile strength and the cohesion in the bond's
//                    strength check;
//   friction       - multiplies the ball-ball friction coefficient.
// The factors act on the current temperature ("tested hot"). Wall contacts are unscaled.
//
// Adding a law is one small header: a struct with `name`, `summary`, `params()` (name,
// default, meaning) and `eval(params, T)`, like core/thermal_law_linear_strength.hpp, plus
// one line `add<YourLaw>(r)` in core/thermal_law_registry.cpp. Laws are selected by name
// (`thermal_law.name`, parameters `thermal_law.<param>`); the default "none" is the
// identity and costs nothing in the kernels (no call is made).
#include <map>
#include <string>
#include <vector>

namespace rockdem {

struct ThermalFactors {
  double bond_stiffness = 1.0;
  double bond_strength = 1.0;
  double friction = 1.0;
};

struct ThermalLawParam {
  std::string name;
  double value;     // default
  std::string doc;  // meaning and unit
};

using ThermalLawEval = ThermalFactors (*)(const double* params, double temperature);

// A law chosen by name with its parameter values (in the order of its params()).
struct ThermalLaw {
  std::string name = "none";
  std::vector<double> params;
  ThermalLawEval eval = nullptr;  // nullptr: the identity ("none"), skipped by the kernels

  bool active() const { return eval != nullptr; }
  ThermalFactors operator()(double temperature) const {
    return eval ? eval(params.data(), temperature) : ThermalFactors{};
  }
};

struct ThermalLawInfo {
  std::string summary;
  std::vector<ThermalLawParam> params;
  ThermalLawEval eval = nullptr;
  bool identity = false;
};

// The laws known by name (one explicit registration function, no static initialisers).
const std::map<std::string, ThermalLawInfo>& thermal_law_registry();

// The law `name` with `values` overriding its defaults. Throws std::invalid_argument for an
// unknown name (listing the known ones), an unknown parameter, or factors outside their
// ranges (checked from 0 to 3000 K).
ThermalLaw make_thermal_law(const std::string& name, const std::map<std::string, double>& values = {});

}  // namespace rockdem
