// firmware_record_traces <validation spec> <out.h> <out_c.h>: the recorded closed-loop traces the
// firmware replays on QEMU (firmware/fdi_trace.h, issue 6 item 4). For every fault scenario of the
// spec (an expected actuator or sensor alarm) it runs the generated double FDI in the loop with the
// simulated rig (validation/fdi_loop.h) from t = 0, the steady state the FDI is initialised in, to
// kAfterFaultS after the first fault event, and writes what the FDI received: the Init arguments
// and one FdiInput per sample, every double as a C++17 hex-float literal (exact, byte-identical
// on every run); <out_c.h> holds the same numbers as C99 arrays for the C example
// (firmware/c_example.c). The window keeps the emulated run to a few seconds while covering
// detection, identification, confirmation and the reconfiguration (the default models raise the
// valve alarms 5-45 s after the fault, the sensor alarms 21-28 s after it).
#include <cstdio>
#include <exception>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "anfis/core/util/atomic_file.h"
#include "anfis/plant/scenario.h"
#include "anfis/validation/fdi_loop.h"
#include "anfis/validation/fdi_validation.h"
#include "double_fdi_tables.h"

namespace {

using anfis::validation::LoopFdi;

constexpr double kAfterFaultS = 300;  // window after the first fault event, s

// The generated double FDI in the loop, recording its Init arguments and inputs.
class Recorder : public LoopFdi {
 public:
  Recorder() : inner_(&anfis_fw_double::kFdiTables) {}
  bool Init(const double h_cm[3], double u1_pct, double u2_pct) override {
    for (int i = 0; i < 3; ++i) init_h_cm[i] = h_cm[i];
    init_u1_pct = u1_pct;
    init_u2_pct = u2_pct;
    return inner_.Init(h_cm, u1_pct, u2_pct);
  }
  anfis::runtime::FdiOutput<double> Step(const anfis::runtime::FdiInput<double>& in) override {
    inputs.push_back(in);
    return inner_.Step(in);
  }
  double u2_held_pct() const override { return inner_.u2_held_pct(); }

  double init_h_cm[3] = {0, 0, 0};
  double init_u1_pct = 0, init_u2_pct = 0;
  std::vector<anfis::runtime::FdiInput<double>> inputs;

 private:
  anfis::validation::FdiInLoop<anfis_fw_double::Fdi, double> inner_;
};

std::string Hex(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%a", v);
  return buf;
}

double FirstFaultS(const anfis::plant::Scenario& s) {
  for (const anfis::plant::ScenarioEvent& e : s.events) {
    if (e.type == anfis::plant::EventType::kValveFault ||
        e.type == anfis::plant::EventType::kSensorFault) {
      return e.t_s;
    }
  }
  return -1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: firmware_record_traces <validation spec> <out.h> <out_c.h>\n");
    return 2;
  }
  try {
    const anfis::validation::ValidationSpec spec = anfis::validation::LoadValidationSpec(argv[1]);
    std::string samples, traces, c_samples, c_init, c_first, c_count;
    std::size_t first = 0, num_traces = 0;
    for (const anfis::validation::ValidationRun& run : spec.runs) {
      const bool fault =
          run.expect != anfis::runtime::ActuatorFault::kNone || run.expect_sensor >= 0;
      const double fault_s = FirstFaultS(run.scenario);
      if (!fault || fault_s < 0) continue;
      anfis::plant::Scenario s = run.scenario;
      if (s.duration_s > fault_s + kAfterFaultS) s.duration_s = fault_s + kAfterFaultS;
      anfis::validation::FdiRunOptions options = spec.run_options;
      options.keep_trace = false;
      Recorder rec;
      (void)anfis::validation::RunFdiScenario(s, &rec, options);
      samples += "    // " + s.name + "\n";
      for (const anfis::runtime::FdiInput<double>& in : rec.inputs) {
        samples += "    {{" + Hex(in.h_cm[0]) + ", " + Hex(in.h_cm[1]) + ", " + Hex(in.h_cm[2]) +
                   "}, " + Hex(in.u1_seen_pct) + ", " + Hex(in.u2_seen_pct) + ", " +
                   Hex(in.u1_loop_ma) + ", " + Hex(in.h3_ref_cm) + "},\n";
        c_samples += "    {" + Hex(in.h_cm[0]) + ", " + Hex(in.h_cm[1]) + ", " + Hex(in.h_cm[2]) +
                     ", " + Hex(in.u1_seen_pct) + ", " + Hex(in.u2_seen_pct) + ", " +
                     Hex(in.u1_loop_ma) + ", " + Hex(in.h3_ref_cm) + "},\n";
      }
      c_init += "    {" + Hex(rec.init_h_cm[0]) + ", " + Hex(rec.init_h_cm[1]) + ", " +
                Hex(rec.init_h_cm[2]) + ", " + Hex(rec.init_u1_pct) + ", " + Hex(rec.init_u2_pct) +
                "}, /* " + s.name + " */\n";
      c_first += std::to_string(first) + "u, ";
      c_count += std::to_string(rec.inputs.size()) + "u, ";
      traces += "    {\"" + s.name + "\", {" + Hex(rec.init_h_cm[0]) + ", " +
                Hex(rec.init_h_cm[1]) + ", " + Hex(rec.init_h_cm[2]) + "}, " +
                Hex(rec.init_u1_pct) + ", " + Hex(rec.init_u2_pct) + ", " + std::to_string(first) +
                "u, " + std::to_string(rec.inputs.size()) + "u, " + Hex(s.sim.sample_time_s) +
                "},\n";
      first += rec.inputs.size();
      ++num_traces;
    }
    if (num_traces == 0) throw std::runtime_error("no fault scenario in the spec");
    std::string out =
        "// GENERATED by firmware_record_traces (tests/firmware/record_traces.cc) from the fault\n"
        "// scenarios of the validation spec. DO NOT EDIT.\n"
        "#pragma once\n\n#include <cstddef>\n\n#include \"fdi_trace.h\"\n\n"
        "namespace anfis_fw_trace {\n\n";
    out += "inline constexpr std::size_t kNumTraces = " + std::to_string(num_traces) + ";\n";
    out += "inline constexpr std::size_t kNumTraceSamples = " + std::to_string(first) + ";\n\n";
    out +=
        "inline constexpr TraceSample kTraceSamples[kNumTraceSamples] = {\n" + samples + "};\n\n";
    out += "inline constexpr Trace kTraces[kNumTraces] = {\n" + traces + "};\n\n";
    out += "}  // namespace anfis_fw_trace\n";
    std::string c =
        "/* GENERATED by firmware_record_traces (tests/firmware/record_traces.cc) from the fault\n"
        " * scenarios of the validation spec. DO NOT EDIT. */\n"
        "#ifndef ANFIS_FW_TRACE_DATA_C_H_\n#define ANFIS_FW_TRACE_DATA_C_H_\n\n"
        "#include <stdint.h>\n\n";
    c += "#define ANFIS_FW_NUM_TRACES " + std::to_string(num_traces) + "\n";
    c += "#define ANFIS_FW_NUM_TRACE_SAMPLES " + std::to_string(first) + "\n\n";
    c +=
        "/* Per sample: h1, h2, h3 (cm), u1 seen, u2 seen (%), u1 loop current (mA), h3 set point\n"
        " * (cm). */\n";
    c += "static const double anfis_fw_trace_samples[ANFIS_FW_NUM_TRACE_SAMPLES][7] = {\n" +
         c_samples + "};\n\n";
    c += "/* Per trace: h1, h2, h3 (cm), u1, u2 (%) at init. */\n";
    c +=
        "static const double anfis_fw_trace_init[ANFIS_FW_NUM_TRACES][5] = {\n" + c_init + "};\n\n";
    c += "static const uint32_t anfis_fw_trace_first[ANFIS_FW_NUM_TRACES] = {" + c_first + "};\n";
    c += "static const uint32_t anfis_fw_trace_count[ANFIS_FW_NUM_TRACES] = {" + c_count + "};\n\n";
    c += "#endif /* ANFIS_FW_TRACE_DATA_C_H_ */\n";
    anfis::WriteFileAtomically(argv[2], out);
    anfis::WriteFileAtomically(argv[3], c);
    std::printf("%zu traces, %zu samples -> %s\n", num_traces, first, argv[2]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
