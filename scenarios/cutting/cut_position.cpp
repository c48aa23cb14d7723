#include "scenarios/cutting/cut_position.hpp"

namespace rockdem {

Json BlockState::to_json() const {
  return {{"particles", particles},
          {"bonds", bonds},
          {"base_balls", base_balls},
          {"porosity", porosity},
          {"skin", skin},
          {"confine_height", confine_height},
          {"surface", surface},
          {"lateral_stress", lateral_stress},
          {"entry_x", entry_x},
          {"genesis_seconds", genesis_seconds}};
}

BlockState BlockState::from_json(const Json& j) {
  BlockState b;
  b.particles = j.at("particles").get<long>();
  b.bonds = j.at("bonds").get<long>();
  b.base_balls = j.at("base_balls").get<long>();
  b.porosity = j.at("porosity").get<double>();
  b.skin = j.at("skin").get<double>();
  b.confine_height = j.at("confine_height").get<double>();
  b.surface = j.at("surface").get<double>();
  b.lateral_stress = j.at("lateral_stress").get<double>();
  b.entry_x = j.at("entry_x").get<double>();
  b.genesis_seconds = j.at("genesis_seconds").get<double>();
  return b;
}

Json CutPosition::to_json() const {
  return {{"t0", t0},
          {"step0", step0},
          {"broken0", {broken_tension0, broken_shear0}},
          {"last_snapshot", last_snapshot},
          {"cut_seconds", cut_seconds},
          {"servo_height", servo_height},
          {"servo_vz", servo_vz},
          {"history", history}};
}

CutPosition CutPosition::from_json(const Json& j) {
  CutPosition p;
  p.t0 = j.at("t0").get<double>();
  p.step0 = j.at("step0").get<long>();
  p.broken_tension0 = j.at("broken0").at(0).get<long>();
  p.broken_shear0 = j.at("broken0").at(1).get<long>();
  p.last_snapshot = j.at("last_snapshot").get<long>();
  p.cut_seconds = j.at("cut_seconds").get<double>();
  p.servo_height = j.at("servo_height").get<std::vector<double>>();
  p.servo_vz = j.at("servo_vz").get<std::vector<double>>();
  p.history = j.at("history").get<std::vector<std::vector<double>>>();
  return p;
}

}  // namespace rockdem
