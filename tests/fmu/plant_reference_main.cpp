// abs-plant-fmu-ref SCENARIO.toml COMMANDS.csv OUT.csv
//
// The reference the FMU is compared with (tests/fmu/fmu_tests.py): abs_plant::Plant
// built by the project's own scenario loader and driven directly, in the order of
// the closed loop (hil/src/closed_loop.cpp): sensors read at a period's start,
// the held commands set, one Plant::step.
//
// COMMANDS.csv: header "h,motor_cmd_0,motor_cmd_1,motor_cmd_2,motor_cmd_3,pedal_demand",
// then one row per step (numbers as C99 hex floats or decimals).
// OUT.csv: the state at t = 0, then after each step; every number as a C99 hex
// float (printf %a), so that a comparison is exact. Columns are named like the
// FMU's outputs; the list here is written out by hand on purpose (it does not
// use the FMU's table), so that the FMU's mapping is checked, not repeated.
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "abs_plant/plant.hpp"
#include "abs_hil/scenario.hpp"

namespace {

struct Row {
  std::vector<std::string> names;
  std::vector<double> values;
  void add(const std::string& n, double v) {
    names.push_back(n);
    values.push_back(v);
  }
};

Row snapshot(const abs_plant::Plant& plant, const abs_plant::SensorReadings& r, double demand) {
  const abs_plant::PlantState& st = plant.state();
  Row row;
  row.add("time", st.t);
  row.add("V", st.V);
  row.add("distance", st.s);
  row.add("ax", st.ax);
  row.add("nose_load", st.N_n);
  row.add("lift", st.lift);
  row.add("drag", st.drag);
  row.add("thrust", st.thrust);
  for (int w = 0; w < abs_plant::kMaxWheels; ++w) {
    const auto& ws = st.wheel[static_cast<std::size_t>(w)];
    const std::string i = "_" + std::to_string(w);
    const bool on = w < st.n_wheels;
    row.add("wheel_speed" + i, on ? ws.w : 0.0);
    row.add("slip" + i, on ? ws.slip : 0.0);
    row.add("mu" + i, on ? ws.mu : 0.0);
    row.add("friction_force" + i, on ? ws.F_f : 0.0);
    row.add("wheel_load" + i, on ? ws.N_m : 0.0);
    row.add("pressure" + i, on ? ws.P : 0.0);
    row.add("motor_speed" + i, on ? ws.w_act : 0.0);
    row.add("sensor_wheel_speed" + i, on ? r.wheel_speed_radps[static_cast<std::size_t>(w)] : 0.0);
    row.add("sensor_wheel_speed_valid" + i, on && r.wheel_speed_valid[static_cast<std::size_t>(w)] ? 1.0 : 0.0);
    row.add("sensor_pressure" + i, on ? r.pressure_pa[static_cast<std::size_t>(w)] : 0.0);
    row.add("sensor_pressure_valid" + i, on && r.pressure_valid[static_cast<std::size_t>(w)] ? 1.0 : 0.0);
  }
  row.add("sensor_ground_speed", r.ground_speed_mps);
  row.add("sensor_ground_speed_valid", r.ground_speed_valid ? 1.0 : 0.0);
  row.add("sensor_accel", r.accel_mps2);
  row.add("sensor_accel_valid", r.accel_valid ? 1.0 : 0.0);
  row.add("sensor_brake_demand", demand);
  row.add("stopped", st.V < plant.config().aircraft.stop_speed ? 1.0 : 0.0);
  row.add("rejected_commands", plant.rejected_commands());
  row.add("substeps_last", st.substeps_last);
  return row;
}

void write_row(std::ostream& o, const Row& row, bool header) {
  char buf[64];
  for (std::size_t i = 0; i < row.values.size(); ++i) {
    if (i) o << ',';
    if (header) {
      o << row.names[i];
    } else {
      std::snprintf(buf, sizeof buf, "%a", row.values[i]);
      o << buf;
    }
  }
  o << '\n';
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) {
    std::cerr << "usage: abs-plant-fmu-ref SCENARIO.toml COMMANDS.csv OUT.csv\n";
    return 2;
  }
  try {
    const abs_hil::Scenario sc = abs_hil::load_scenario(argv[1]);
    std::ifstream in(argv[2]);
    if (!in) {
      std::cerr << "abs-plant-fmu-ref: cannot read " << argv[2] << "\n";
      return 2;
    }
    std::ofstream out(argv[3]);
    if (!out) {
      std::cerr << "abs-plant-fmu-ref: cannot write " << argv[3] << "\n";
      return 2;
    }
    abs_plant::Plant plant(sc);
    abs_plant::SensorReadings r = plant.measure();
    Row row = snapshot(plant, r, 0.0);
    write_row(out, row, true);
    write_row(out, row, false);

    std::string line;
    std::getline(in, line);  // header
    int line_no = 1;
    while (std::getline(in, line)) {
      ++line_no;
      if (line.empty()) continue;
      std::vector<double> v;
      std::stringstream ss(line);
      std::string cell;
      while (std::getline(ss, cell, ',')) {
        char* end = nullptr;
        const double x = std::strtod(cell.c_str(), &end);
        if (end == cell.c_str()) {
          std::cerr << "abs-plant-fmu-ref: " << argv[2] << ":" << line_no << ": not a number: '" << cell << "'\n";
          return 2;
        }
        v.push_back(x);
      }
      if (v.size() != 2 + abs_plant::kMaxWheels) {
        std::cerr << "abs-plant-fmu-ref: " << argv[2] << ":" << line_no << ": expected "
                  << 2 + abs_plant::kMaxWheels << " numbers\n";
        return 2;
      }
      for (int w = 0; w < sc.aircraft.n_wheels; ++w) plant.set_motor_command(w, v[static_cast<std::size_t>(1 + w)]);
      plant.step(v[0]);
      r = plant.measure();
      write_row(out, snapshot(plant, r, v.back()), false);
    }
    return 0;
  } catch (const abs_hil::ScenarioError& e) {
    std::cerr << "abs-plant-fmu-ref: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "abs-plant-fmu-ref: " << e.what() << "\n";
    return 1;
  }
}
