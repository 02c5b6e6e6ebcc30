// The plant as an FMI 2.0 co-simulation slave: its variables and its behaviour,
// free of FMI types (fmi2_plant.cpp is the C glue, model_description_main.cpp
// writes modelDescription.xml from the same table). docs/fmu.md.
#pragma once

#include <array>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "abs_plant/plant.hpp"

namespace abs_fmu {

enum class Type { real, integer, boolean };
enum class Causality { parameter, input, output };

/// What an output reads from: the plant, its state after the last step, the
/// sensor readings taken at that communication point, and the pedal demand input.
struct Snapshot {
  const abs_plant::Plant& plant;
  const abs_plant::PlantState& st;
  const abs_plant::SensorReadings& r;
  double pedal_demand;
};

struct Variable {
  std::string name;
  unsigned vr = 0;  // value reference = index in variables(), unique over all types
  Type type = Type::real;
  Causality causality = Causality::output;
  std::string unit;  // "" for Integer / Boolean, "1" for dimensionless Real
  std::string description;
  double start = 0.0;  // parameters and inputs
  // Allowed values of a parameter (lo_open / hi_open: that end excluded).
  bool has_range = false;
  double lo = 0.0, hi = 0.0;
  bool lo_open = false, hi_open = false;
  int wheel = -1;            // per-wheel output: its wheel index
  bool feedthrough = false;  // output depends directly on the pedal_demand input
  std::function<double(const Snapshot&)> get;  // outputs
};

/// Every variable, in value-reference order.
const std::vector<Variable>& variables();

/// Value reference of a variable by name; throws std::out_of_range.
unsigned vr_of(const std::string& name);

/// A Real as modelDescription.xml and the GUID write it: "%.15g", or more
/// digits (up to 17) where 15 do not read back the same double.
std::string real_text(double v);

/// Deterministic GUID from the variable table (names, types, causality, start
/// values): the .so and modelDescription.xml agree by construction.
std::string guid();

/// Runway choices of the `runway` parameter (Table 1 read as Burckhardt).
constexpr int kRunwayCustom = 0, kRunwayDry = 1, kRunwayWet = 2, kRunwayIcy = 3;
/// Tyre models of the `tyre_model` parameter (custom runway only).
constexpr int kTyreBurckhardt = 0, kTyrePacejka = 1, kTyrePaperLiteral = 2;

/// The slave. Every method reports failure by returning false with a message
/// in `error` (never throws): the glue turns that into fmi2Error.
class Model {
 public:
  Model();

  /// Back to the start values; the plant is dropped.
  void reset();

  bool set(unsigned vr, double value, std::string& error);  // Real, Integer or Boolean (0/1)
  bool get(unsigned vr, double& value, std::string& error);

  /// Builds the plant from the parameters; sensors read at t = 0.
  bool initialize(std::string& error);
  /// One communication step [t, t + h]: the held inputs, then Plant::step(h),
  /// then the sensor readings at t + h.
  bool do_step(double t, double h, std::string& error);

  bool initialized() const { return plant_ != nullptr; }
  double time() const { return plant_ ? plant_->state().t : 0.0; }
  /// Warnings raised by the last set() (a non-finite input is held, not taken).
  const std::string& warning() const { return warning_; }

  /// The plant configuration the parameters describe; false + message if they do not make one.
  bool scenario(abs_plant::PlantConfig& sc, std::string& error) const;

 private:
  std::vector<double> values_;
  std::unique_ptr<abs_plant::Plant> plant_;
  abs_plant::SensorReadings readings_{};
  std::string warning_;
  unsigned vr_demand_;
  std::array<unsigned, abs_plant::kMaxWheels> vr_cmd_{};
};

}  // namespace abs_fmu
