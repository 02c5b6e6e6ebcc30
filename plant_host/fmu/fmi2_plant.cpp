// FMI 2.0 co-simulation entry points of the plant (fmi2Functions.h from the
// fmpy package, found by plant_host/fmu/CMakeLists.txt). Every call checks its
// instance and state, and turns any failure into fmi2Error with a message
// through the master's logger: nothing here throws across the C boundary.
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <new>
#include <string>

#include "fmi2Functions.h"
#include "fmu_model.hpp"

namespace {

enum class State { instantiated, initialization, stepping, terminated, error };

struct Instance {
  std::string name;
  fmi2CallbackFunctions cb{};
  bool logging_on = false;
  State state = State::instantiated;
  abs_fmu::Model model;
};

const char* state_name(State s) {
  switch (s) {
    case State::instantiated:
      return "instantiated";
    case State::initialization:
      return "initialization mode";
    case State::stepping:
      return "step mode";
    case State::terminated:
      return "terminated";
    case State::error:
      return "error";
  }
  return "?";
}

void log(const Instance* in, fmi2Status status, const char* category, const std::string& msg) {
  if (!in || !in->cb.logger) return;
  if (status == fmi2OK && !in->logging_on) return;  // errors and warnings are always reported
  // The message is a printf format for masters that format it: escape every '%'.
  std::string fmt;
  for (char ch : msg) {
    fmt += ch;
    if (ch == '%') fmt += '%';
  }
  in->cb.logger(in->cb.componentEnvironment, in->name.c_str(), status, category, fmt.c_str());
}

fmi2Status fail(Instance* in, const std::string& where, const std::string& msg, bool fatal_to_instance = false) {
  log(in, fmi2Error, "logError", where + ": " + msg);
  if (fatal_to_instance) in->state = State::error;
  return fmi2Error;
}

Instance* as_instance(fmi2Component c) { return static_cast<Instance*>(c); }

bool allowed(Instance* in, const char* where, std::initializer_list<State> ok) {
  for (State s : ok)
    if (in->state == s) return true;
  log(in, fmi2Error, "logError", std::string(where) + " is not allowed in state " + state_name(in->state));
  return false;
}

template <typename T, typename Conv>
fmi2Status get_values(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, T value[], abs_fmu::Type type,
                      const char* where, Conv conv) {
  Instance* in = as_instance(c);
  if (!in) return fmi2Error;
  if (!allowed(in, where, {State::initialization, State::stepping, State::terminated, State::instantiated}))
    return fmi2Error;
  if (nvr > 0 && (!vr || !value)) return fail(in, where, "null value reference or value array");
  const auto& vars = abs_fmu::variables();
  try {
    for (size_t i = 0; i < nvr; ++i) {
      if (vr[i] >= vars.size() || vars[vr[i]].type != type)
        return fail(in, where, "value reference " + std::to_string(vr[i]) + " is not a variable of this type");
      double v = 0.0;
      std::string err;
      if (!in->model.get(vr[i], v, err)) return fail(in, where, vars[vr[i]].name + ": " + err);
      value[i] = conv(v);
    }
  } catch (const std::exception& e) {
    return fail(in, where, e.what());
  }
  return fmi2OK;
}

template <typename T, typename Conv>
fmi2Status set_values(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const T value[],
                      abs_fmu::Type type, const char* where, Conv conv) {
  Instance* in = as_instance(c);
  if (!in) return fmi2Error;
  if (!allowed(in, where, {State::instantiated, State::initialization, State::stepping})) return fmi2Error;
  if (nvr > 0 && (!vr || !value)) return fail(in, where, "null value reference or value array");
  const auto& vars = abs_fmu::variables();
  fmi2Status status = fmi2OK;
  try {
    for (size_t i = 0; i < nvr; ++i) {
      if (vr[i] >= vars.size() || vars[vr[i]].type != type)
        return fail(in, where, "value reference " + std::to_string(vr[i]) + " is not a variable of this type");
      std::string err;
      if (!in->model.set(vr[i], conv(value[i]), err)) return fail(in, where, err);
      if (!in->model.warning().empty()) {
        log(in, fmi2Warning, "logWarning", std::string(where) + ": " + in->model.warning());
        status = fmi2Warning;
      }
    }
  } catch (const std::exception& e) {
    return fail(in, where, e.what());
  }
  return status;
}

}  // namespace

extern "C" {

const char* fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char* fmi2GetVersion(void) { return fmi2Version; }

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean loggingOn, size_t, const fmi2String[]) {
  Instance* in = as_instance(c);
  if (!in) return fmi2Error;
  in->logging_on = loggingOn != fmi2False;
  return fmi2OK;
}

fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID, fmi2String,
                              const fmi2CallbackFunctions* functions, fmi2Boolean, fmi2Boolean loggingOn) {
  Instance probe;
  if (functions) probe.cb = *functions;
  probe.name = instanceName ? instanceName : "abs_plant";
  if (fmuType != fmi2CoSimulation) {
    log(&probe, fmi2Error, "logError", "fmi2Instantiate: this FMU supports co-simulation only");
    return nullptr;
  }
  const std::string guid = abs_fmu::guid();
  if (!fmuGUID || guid != fmuGUID) {
    log(&probe, fmi2Error, "logError",
        std::string("fmi2Instantiate: GUID ") + (fmuGUID ? fmuGUID : "(null)") + " is not this binary's " + guid);
    return nullptr;
  }
  try {
    Instance* in = new Instance;
    in->cb = probe.cb;
    in->name = probe.name;
    in->logging_on = loggingOn != fmi2False;
    return in;
  } catch (const std::exception& e) {
    log(&probe, fmi2Error, "logError", std::string("fmi2Instantiate: ") + e.what());
    return nullptr;
  }
}

void fmi2FreeInstance(fmi2Component c) { delete as_instance(c); }

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean, fmi2Real, fmi2Real startTime, fmi2Boolean, fmi2Real) {
  Instance* in = as_instance(c);
  if (!in) return fmi2Error;
  if (!allowed(in, "fmi2SetupExperiment", {State::instantiated})) return fmi2Error;
  if (startTime != 0.0)
    return fail(in, "fmi2SetupExperiment", "startTime must be 0 (t = 0 is brake application), got " + std::to_string(startTime));
  return fmi2OK;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component c) {
  Instance* in = as_instance(c);
  if (!in) return fmi2Error;
  if (!allowed(in, "fmi2EnterInitializationMode", {State::instantiated})) return fmi2Error;
  in->state = State::initialization;
  return fmi2OK;
}

fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
  Instance* in = as_instance(c);
  if (!in) return fmi2Error;
  if (!allowed(in, "fmi2ExitInitializationMode", {State::initialization})) return fmi2Error;
  std::string err;
  bool ok = false;
  try {
    ok = in->model.initialize(err);
  } catch (const std::exception& e) {
    err = e.what();
  }
  if (!ok) return fail(in, "fmi2ExitInitializationMode", err, true);
  in->state = State::stepping;
  log(in, fmi2OK, "logInfo", "fmi2ExitInitializationMode: plant built from the parameters, t = 0 is brake application");
  return fmi2OK;
}

fmi2Status fmi2Terminate(fmi2Component c) {
  Instance* in = as_instance(c);
  if (!in) return fmi2Error;
  if (!allowed(in, "fmi2Terminate", {State::stepping, State::initialization})) return fmi2Error;
  in->state = State::terminated;
  return fmi2OK;
}

fmi2Status fmi2Reset(fmi2Component c) {
  Instance* in = as_instance(c);
  if (!in) return fmi2Error;
  in->model.reset();
  in->state = State::instantiated;
  return fmi2OK;
}

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Real value[]) {
  return get_values(c, vr, nvr, value, abs_fmu::Type::real, "fmi2GetReal", [](double v) { return v; });
}
fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Integer value[]) {
  return get_values(c, vr, nvr, value, abs_fmu::Type::integer, "fmi2GetInteger",
                    [](double v) { return static_cast<fmi2Integer>(v); });
}
fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Boolean value[]) {
  return get_values(c, vr, nvr, value, abs_fmu::Type::boolean, "fmi2GetBoolean",
                    [](double v) { return v != 0.0 ? fmi2True : fmi2False; });
}
fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference[], size_t nvr, fmi2String[]) {
  Instance* in = as_instance(c);
  if (!in) return fmi2Error;
  return nvr == 0 ? fmi2OK : fail(in, "fmi2GetString", "this FMU has no String variables");
}

fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Real value[]) {
  return set_values(c, vr, nvr, value, abs_fmu::Type::real, "fmi2SetReal", [](fmi2Real v) { return v; });
}
fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Integer value[]) {
  return set_values(c, vr, nvr, value, abs_fmu::Type::integer, "fmi2SetInteger",
                    [](fmi2Integer v) { return static_cast<double>(v); });
}
fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Boolean value[]) {
  return set_values(c, vr, nvr, value, abs_fmu::Type::boolean, "fmi2SetBoolean",
                    [](fmi2Boolean v) { return v != fmi2False ? 1.0 : 0.0; });
}
fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference[], size_t nvr, const fmi2String[]) {
  Instance* in = as_instance(c);
  if (!in) return fmi2Error;
  return nvr == 0 ? fmi2OK : fail(in, "fmi2SetString", "this FMU has no String variables");
}

// canGetAndSetFMUstate = canSerializeFMUstate = providesDirectionalDerivative = false.
fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate*) {
  return fail(as_instance(c), "fmi2GetFMUstate", "not supported (canGetAndSetFMUstate = false)");
}
fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate) {
  return fail(as_instance(c), "fmi2SetFMUstate", "not supported (canGetAndSetFMUstate = false)");
}
fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate*) {
  return fail(as_instance(c), "fmi2FreeFMUstate", "not supported (canGetAndSetFMUstate = false)");
}
fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate, size_t*) {
  return fail(as_instance(c), "fmi2SerializedFMUstateSize", "not supported (canSerializeFMUstate = false)");
}
fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate, fmi2Byte[], size_t) {
  return fail(as_instance(c), "fmi2SerializeFMUstate", "not supported (canSerializeFMUstate = false)");
}
fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte[], size_t, fmi2FMUstate*) {
  return fail(as_instance(c), "fmi2DeSerializeFMUstate", "not supported (canSerializeFMUstate = false)");
}
fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference[], size_t,
                                        const fmi2ValueReference[], size_t, const fmi2Real[], fmi2Real[]) {
  return fail(as_instance(c), "fmi2GetDirectionalDerivative", "not supported (providesDirectionalDerivative = false)");
}

fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference[], size_t, const fmi2Integer[],
                                       const fmi2Real[]) {
  return fail(as_instance(c), "fmi2SetRealInputDerivatives", "not supported (maxOutputDerivativeOrder = 0)");
}
fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference[], size_t, const fmi2Integer[],
                                        fmi2Real[]) {
  return fail(as_instance(c), "fmi2GetRealOutputDerivatives", "not supported (maxOutputDerivativeOrder = 0)");
}

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint, fmi2Real communicationStepSize,
                      fmi2Boolean) {
  Instance* in = as_instance(c);
  if (!in) return fmi2Error;
  if (!allowed(in, "fmi2DoStep", {State::stepping})) return fmi2Error;
  std::string err;
  bool ok = false;
  try {
    ok = in->model.do_step(currentCommunicationPoint, communicationStepSize, err);
  } catch (const std::exception& e) {
    err = e.what();
  }
  if (!ok) return fail(in, "fmi2DoStep", err);
  return fmi2OK;
}

fmi2Status fmi2CancelStep(fmi2Component c) {
  return fail(as_instance(c), "fmi2CancelStep", "fmi2DoStep always completes synchronously");
}

fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind, fmi2Status*) {
  return fail(as_instance(c), "fmi2GetStatus", "not supported: fmi2DoStep never returns fmi2Pending");
}
fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real* value) {
  Instance* in = as_instance(c);
  if (!in) return fmi2Error;
  if (s == fmi2LastSuccessfulTime && value) {
    *value = in->model.time();
    return fmi2OK;
  }
  return fail(in, "fmi2GetRealStatus", "only fmi2LastSuccessfulTime is supported");
}
fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind, fmi2Integer*) {
  return fail(as_instance(c), "fmi2GetIntegerStatus", "not supported");
}
fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind, fmi2Boolean*) {
  return fail(as_instance(c), "fmi2GetBooleanStatus", "not supported");
}
fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind, fmi2String*) {
  return fail(as_instance(c), "fmi2GetStringStatus", "not supported");
}

}  // extern "C"
