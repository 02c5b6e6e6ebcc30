// abs-plant-fmu-md OUT.xml: writes the FMU's modelDescription.xml from the
// variable table the FMU binary itself uses (fmu_model.cpp), so value
// references, start values, ranges and the GUID cannot drift apart.
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <string>

#include "fmu_model.hpp"

namespace {

std::string xml_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  }
  return o;
}

// Unit name -> BaseUnit attributes (SI exponents; factor for non-coherent units).
const std::map<std::string, std::string>& unit_table() {
  static const std::map<std::string, std::string> t = {
      {"1", ""},
      {"kg", "kg=\"1\""},
      {"m", "m=\"1\""},
      {"s", "s=\"1\""},
      {"m2", "m=\"2\""},
      {"m/s", "m=\"1\" s=\"-1\""},
      {"m/s2", "m=\"1\" s=\"-2\""},
      {"kg/m3", "kg=\"1\" m=\"-3\""},
      {"N", "kg=\"1\" m=\"1\" s=\"-2\""},
      {"N.s/m", "kg=\"1\" s=\"-1\""},
      {"kg.m2", "kg=\"1\" m=\"2\""},
      {"N.m.s", "kg=\"1\" m=\"2\" s=\"-1\""},
      {"N.m/Pa", "m=\"3\""},
      {"Pa", "kg=\"1\" m=\"-1\" s=\"-2\""},
      {"Pa/m", "kg=\"1\" m=\"-2\" s=\"-2\""},
      {"m/rev", "m=\"1\" rad=\"-1\" factor=\"0.15915494309189535\""},  // 1 m/rev = 1/(2 pi) m/rad
      {"rad/s", "rad=\"1\" s=\"-1\""},
  };
  return t;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: abs-plant-fmu-md OUT.xml\n";
    return 2;
  }
  using abs_fmu::Causality;
  using abs_fmu::Type;
  const auto& vars = abs_fmu::variables();

  std::map<std::string, bool> used;
  for (const auto& v : vars) {
    if (v.type != Type::real) continue;
    if (!unit_table().count(v.unit)) {
      std::cerr << "abs-plant-fmu-md: variable " << v.name << " has unit '" << v.unit << "' with no definition\n";
      return 2;
    }
    used[v.unit] = true;
  }

  std::ofstream o(argv[1]);
  if (!o) {
    std::cerr << "abs-plant-fmu-md: cannot write " << argv[1] << "\n";
    return 2;
  }
  o << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<fmiModelDescription fmiVersion=\"2.0\" modelName=\"abs_plant\" guid=\"" << abs_fmu::guid() << "\"\n"
    << "  description=\"Aircraft, wheel, tyre and EMA plant of the anti-skid BCU project (abs_plant::Plant), "
       "one Plant::step per communication step\"\n"
    << "  generationTool=\"abs-plant-fmu-md\" variableNamingConvention=\"flat\" numberOfEventIndicators=\"0\">\n"
    << "  <CoSimulation modelIdentifier=\"abs_plant\" canHandleVariableCommunicationStepSize=\"true\"\n"
    << "    canInterpolateInputs=\"false\" maxOutputDerivativeOrder=\"0\" canRunAsynchronuously=\"false\"\n"
    << "    canBeInstantiatedOnlyOncePerProcess=\"false\" canNotUseMemoryManagementFunctions=\"true\"\n"
    << "    canGetAndSetFMUstate=\"false\" canSerializeFMUstate=\"false\" providesDirectionalDerivative=\"false\"/>\n";
  o << "  <UnitDefinitions>\n";
  for (const auto& [name, base] : unit_table()) {
    if (!used.count(name)) continue;
    o << "    <Unit name=\"" << xml_escape(name) << "\">";
    if (!base.empty()) o << "<BaseUnit " << base << "/>";
    o << "</Unit>\n";
  }
  o << "  </UnitDefinitions>\n";
  o << "  <LogCategories>\n"
    << "    <Category name=\"logError\" description=\"bad parameters, calls in the wrong state, plant failures\"/>\n"
    << "    <Category name=\"logWarning\" description=\"non-finite inputs, rejected and held\"/>\n"
    << "    <Category name=\"logInfo\" description=\"initialisation\"/>\n"
    << "  </LogCategories>\n";
  o << "  <DefaultExperiment startTime=\"0\" stopTime=\"30\" stepSize=\"0.001\"/>\n";
  o << "  <ModelVariables>\n";
  for (const auto& v : vars) {
    o << "    <!-- index " << (v.vr + 1) << " -->\n";
    o << "    <ScalarVariable name=\"" << xml_escape(v.name) << "\" valueReference=\"" << v.vr << "\"";
    o << " description=\"" << xml_escape(v.description) << "\"";
    switch (v.causality) {
      case Causality::parameter:
        o << " causality=\"parameter\" variability=\"fixed\" initial=\"exact\">\n";
        break;
      case Causality::input:
        o << " causality=\"input\" variability=\"" << (v.type == Type::real ? "continuous" : "discrete") << "\">\n";
        break;
      case Causality::output:
        o << " causality=\"output\" variability=\"" << (v.type == Type::real ? "continuous" : "discrete")
          << "\" initial=\"calculated\">\n";
        break;
    }
    const bool has_start = v.causality != Causality::output;
    switch (v.type) {
      case Type::real:
        o << "      <Real unit=\"" << xml_escape(v.unit) << "\"";
        if (v.has_range) o << " min=\"" << abs_fmu::real_text(v.lo) << "\" max=\"" << abs_fmu::real_text(v.hi) << "\"";
        if (has_start) o << " start=\"" << abs_fmu::real_text(v.start) << "\"";
        o << "/>\n";
        break;
      case Type::integer:
        o << "      <Integer";
        if (v.has_range) o << " min=\"" << static_cast<long long>(v.lo) << "\" max=\"" << static_cast<long long>(v.hi) << "\"";
        if (has_start) o << " start=\"" << static_cast<long long>(v.start) << "\"";
        o << "/>\n";
        break;
      case Type::boolean:
        o << "      <Boolean";
        if (has_start) o << " start=\"" << (v.start != 0.0 ? "true" : "false") << "\"";
        o << "/>\n";
        break;
    }
    o << "    </ScalarVariable>\n";
  }
  o << "  </ModelVariables>\n";
  // ModelStructure: indices are 1-based positions in ModelVariables.
  const std::string demand_index = std::to_string(abs_fmu::vr_of("pedal_demand") + 1);
  o << "  <ModelStructure>\n    <Outputs>\n";
  for (const auto& v : vars)
    if (v.causality == Causality::output)
      o << "      <Unknown index=\"" << (v.vr + 1) << "\" dependencies=\"" << (v.feedthrough ? demand_index : "")
        << "\"/>\n";
  o << "    </Outputs>\n    <InitialUnknowns>\n";
  for (const auto& v : vars)
    if (v.causality == Causality::output) o << "      <Unknown index=\"" << (v.vr + 1) << "\"/>\n";
  o << "    </InitialUnknowns>\n  </ModelStructure>\n</fmiModelDescription>\n";
  o.close();
  if (!o) {
    std::cerr << "abs-plant-fmu-md: error writing " << argv[1] << "\n";
    return 2;
  }
  return 0;
}
