// The generated FDI on an emulated Cortex-M4F (issue 6 item 4): QEMU's mps2-an386 runs the trace
// images of the firmware build (firmware/trace_main.cc) over the recorded closed-loop fault
// scenarios (fdi_trace_data.h) and prints every decision and estimate as hex bits; the same
// traces run here through the host build of the same generated code.
//
// Per scalar: the emulated run ends by itself (semihosting exit 0) within a timeout; every trace
// starts (Init kOk); at every sample F_ACT, the MMO activity, the candidate, the alarm, the failed
// sensor and the reconfiguration are identical to the host's; the estimates (x12 ... x32), the
// MMO copies and the commands are within a stated bound of the host's: 1e-9 cm for double (the
// generated-vs-interpreter bound of issue 4; the C libraries' exp/log may differ in the last bit),
// and for float the float error bound of issue 4 (tests/codegen/generated_loop_test.cc:
// 5e-3 cm for the estimates, 1e-2 cm for the MMO copies), also against the host's double run.
// The C example image (firmware/c_example.c) runs the same traces through the C interface; its
// first candidate, first alarm, alarm, first sensor alarm and sensor per trace must be those of
// the host build's C interface (<scalar>_fdi_c.cc compiled here) on the same traces.
// The stack the image used (painted at reset) stays within the static bound of Step() the
// firmware build computed plus the frame of main() (its -fstack-usage file).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "double_fdi_c.h"
#include "double_fdi_tables.h"
#include "fdi_trace_data.h"
#include "float_fdi_c.h"
#include "float_fdi_tables.h"

namespace {

constexpr double kDoubleBoundCm = 1e-9;
constexpr double kFloatEstimateBoundCm = 5e-3;  // issue 4, generated_loop_test.cc
constexpr double kFloatMmoBoundCm = 1e-2;       // issue 4, generated_loop_test.cc
constexpr int kQemuTimeoutS = 300;              // the run takes a few seconds

// What one sample decided and estimated, in double.
struct Sample {
  int f_act = 0, mmo_active = 0, candidate = 0, alarm = 0, failed_sensor = 0, reconfigured = 0;
  double x_hat[6] = {};
  double mmo[3][4] = {};
  double u1_cmd = 0, u2_cmd = 0;
};

struct Run {
  std::vector<std::vector<Sample>> traces;
  std::vector<int> init_status;
  long steps = -1, stack_bytes = -1;
  double ticks_total = 0, ticks_max = 0;
  double calibration_instructions = 0, calibration_ticks = 0;  // the K line
};

template <typename T>
double FromBits(const std::string& hex) {
  if (hex.size() != 2 * sizeof(T)) throw std::runtime_error("bad hex field " + hex);
  T v;
  if constexpr (sizeof(T) == 4) {
    const auto bits = static_cast<std::uint32_t>(std::stoul(hex, nullptr, 16));
    std::memcpy(&v, &bits, sizeof v);
  } else {
    const auto bits = static_cast<std::uint64_t>(std::stoull(hex, nullptr, 16));
    std::memcpy(&v, &bits, sizeof v);
  }
  return static_cast<double>(v);
}

// Parses the image's output (firmware/trace_main.cc).
template <typename T>
Run Parse(const std::string& text) {
  Run r;
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    std::istringstream f(line);
    std::string tag;
    f >> tag;
    if (tag == "T") {
      r.traces.emplace_back();
    } else if (tag == "I") {
      int status = -1;
      f >> status;
      r.init_status.push_back(status);
    } else if (tag == "S" && !r.traces.empty()) {
      Sample s;
      long k = 0;
      f >> k >> s.f_act >> s.mmo_active >> s.candidate >> s.alarm >> s.failed_sensor >>
          s.reconfigured;
      std::string hex;
      for (double& x : s.x_hat) f >> hex, x = FromBits<T>(hex);
      for (auto& row : s.mmo) {
        for (double& x : row) f >> hex, x = FromBits<T>(hex);
      }
      f >> hex, s.u1_cmd = FromBits<T>(hex);
      f >> hex, s.u2_cmd = FromBits<T>(hex);
      if (!f) throw std::runtime_error("short sample line: " + line);
      if (static_cast<std::size_t>(k) != r.traces.back().size()) {
        throw std::runtime_error("sample out of order: " + line);
      }
      r.traces.back().push_back(s);
    } else if (tag == "K") {
      f >> r.calibration_instructions >> r.calibration_ticks;
    } else if (tag == "E") {
      unsigned long hi = 0, lo = 0, max = 0;
      f >> r.steps >> r.stack_bytes >> hi >> lo >> max;
      r.ticks_total = static_cast<double>(hi) * 4294967296.0 + static_cast<double>(lo);
      r.ticks_max = static_cast<double>(max);
    }
  }
  return r;
}

// Runs the image under QEMU; returns its output and sets the exit status.
std::string RunQemu(const std::string& elf, int* status) {
  // Semihosting output to stdout through a chardev (without one QEMU writes it to stderr).
  const std::string cmd = "timeout " + std::to_string(kQemuTimeoutS) + " " + ANFIS_QEMU_ARM +
                          " -machine mps2-an386 -display none -monitor none -serial none"
                          " -chardev stdio,id=semihosting -icount shift=0"
                          " -semihosting-config enable=on,target=native,chardev=semihosting"
                          " -kernel " +
                          elf + " < /dev/null";
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) {
    *status = -1;
    return "";
  }
  std::string out;
  char buf[1 << 16];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
  *status = pclose(p);
  return out;
}

// The host build of the same generated code over the same trace.
template <typename Fdi, typename Tables>
std::vector<Sample> RunHost(const Tables& tables, const anfis_fw_trace::Trace& trace,
                            int* init_status) {
  using T = typename std::remove_reference<decltype(tables.params.u2_held_pct)>::type;
  auto fdi = std::make_unique<Fdi>();
  T h[3];
  anfis_fw_trace::InitLevels(trace, h);
  *init_status = static_cast<int>(
      fdi->Init(tables, h, static_cast<T>(trace.init_u1_pct), static_cast<T>(trace.init_u2_pct)));
  std::vector<Sample> out;
  for (std::uint32_t k = 0; k < trace.count; ++k) {
    const anfis_fw_trace::TraceSample& x = anfis_fw_trace::kTraceSamples[trace.first + k];
    const anfis::runtime::FdiInput<T> in = anfis_fw_trace::Input<T>(x);
    const anfis::runtime::FdiOutput<T> o = fdi->Step(in);
    Sample s;
    s.f_act = o.f_act;
    s.mmo_active = o.mmo_active;
    s.candidate = static_cast<int>(o.candidate);
    s.alarm = static_cast<int>(o.alarm);
    s.failed_sensor = o.failed_sensor + 1;
    s.reconfigured = o.reconfigured;
    for (int i = 0; i < 6; ++i) s.x_hat[i] = static_cast<double>(o.x_hat[i]);
    for (int i = 0; i < 3; ++i) {
      for (int m = 0; m < 4; ++m) s.mmo[i][m] = static_cast<double>(o.mmo_estimate[i][m]);
    }
    s.u1_cmd = static_cast<double>(o.u1_cmd_pct);
    s.u2_cmd = static_cast<double>(o.u2_cmd_pct);
    out.push_back(s);
  }
  return out;
}

struct Diff {
  std::size_t decision_mismatches = 0, first_mismatch = 0;
  double estimate_cm = 0, mmo_cm = 0, command_pct = 0;
  std::size_t alarms = 0, failed_sensor = 0, mmo_samples = 0;  // in the reference
};

Diff Compare(const std::vector<Sample>& ref, const std::vector<Sample>& got) {
  Diff d;
  EXPECT_EQ(ref.size(), got.size());
  for (std::size_t k = 0; k < std::min(ref.size(), got.size()); ++k) {
    const Sample& a = ref[k];
    const Sample& b = got[k];
    if ((a.f_act != b.f_act || a.mmo_active != b.mmo_active || a.candidate != b.candidate ||
         a.alarm != b.alarm || a.failed_sensor != b.failed_sensor ||
         a.reconfigured != b.reconfigured) &&
        d.decision_mismatches++ == 0) {
      d.first_mismatch = k;
    }
    for (int i = 0; i < 6; ++i) {
      d.estimate_cm = std::max(d.estimate_cm, std::fabs(a.x_hat[i] - b.x_hat[i]));
    }
    if (a.mmo_active && b.mmo_active) {
      ++d.mmo_samples;
      for (int i = 0; i < 3; ++i) {
        for (int m = 0; m < 4; ++m)
          d.mmo_cm = std::max(d.mmo_cm, std::fabs(a.mmo[i][m] - b.mmo[i][m]));
      }
    }
    d.command_pct =
        std::max({d.command_pct, std::fabs(a.u1_cmd - b.u1_cmd), std::fabs(a.u2_cmd - b.u2_cmd)});
    d.alarms += a.alarm != 0;
    d.failed_sensor += a.failed_sensor != 0;
  }
  return d;
}

// "key value" lines of the firmware build's report of an image (firmware/check_image.cmake).
long ReportValue(const std::string& path, const std::string& key) {
  std::ifstream in(path);
  std::string k;
  std::string v;
  while (in >> k && std::getline(in, v)) {
    if (k == key) return std::stol(v);
  }
  ADD_FAILURE() << key << " not in " << path;
  return -1;
}

// Frame of main() from GCC's -fstack-usage output of trace_main.cc.
long MainFrameBytes(const std::string& su_path) {
  std::ifstream in(su_path);
  std::string line;
  const std::string key = ":int main()\t";  // <file>:<line>:<column>:int main()\t<bytes>\t<kind>
  while (std::getline(in, line)) {
    const std::size_t pos = line.find(key);
    if (pos != std::string::npos) return std::stol(line.substr(pos + key.size()));
  }
  ADD_FAILURE() << "no main() in " << su_path;
  return -1;
}

template <typename T, typename Fdi, typename Tables>
void CheckImage(const char* scalar, const Tables& tables) {
  const std::string dir = ANFIS_FW_BUILD_DIR;
  const std::string elf = dir + "/fdi_trace_" + scalar + ".elf";
  int status = 0;
  const std::string text = RunQemu(elf, &status);
  ASSERT_EQ(status, 0) << "QEMU did not exit cleanly; output:\n" << text.substr(0, 2000);
  const Run run = Parse<T>(text);
  ASSERT_EQ(run.traces.size(), anfis_fw_trace::kNumTraces);
  ASSERT_EQ(run.init_status.size(), anfis_fw_trace::kNumTraces);
  EXPECT_EQ(static_cast<std::size_t>(run.steps), anfis_fw_trace::kNumTraceSamples);

  Diff worst, worst_vs_double;
  for (std::size_t t = 0; t < anfis_fw_trace::kNumTraces; ++t) {
    const anfis_fw_trace::Trace& trace = anfis_fw_trace::kTraces[t];
    SCOPED_TRACE(trace.name);
    EXPECT_EQ(run.init_status[t], 0);
    int host_status = -1, double_status = -1;
    const std::vector<Sample> host = RunHost<Fdi>(tables, trace, &host_status);
    const std::vector<Sample> host_double =
        RunHost<anfis_fw_double::Fdi>(anfis_fw_double::kFdiTables, trace, &double_status);
    ASSERT_EQ(host_status, 0);
    ASSERT_EQ(double_status, 0);
    const Diff d = Compare(host, run.traces[t]);
    const Diff dd = Compare(host_double, run.traces[t]);
    EXPECT_EQ(d.decision_mismatches, 0u) << "first at sample " << d.first_mismatch;
    std::printf(
        "%-28s %s on QEMU vs host %s: %zu samples, %zu decision mismatches, |dx| %.3g cm, "
        "MMO %.3g cm, |du| %.3g %%; vs host double: |dx| %.3g cm, MMO %.3g cm, %zu decision "
        "mismatches\n",
        trace.name, scalar, scalar, host.size(), d.decision_mismatches, d.estimate_cm, d.mmo_cm,
        d.command_pct, dd.estimate_cm, dd.mmo_cm, dd.decision_mismatches);
    worst.estimate_cm = std::max(worst.estimate_cm, d.estimate_cm);
    worst.mmo_cm = std::max(worst.mmo_cm, d.mmo_cm);
    worst.command_pct = std::max(worst.command_pct, d.command_pct);
    worst.alarms += d.alarms;
    worst.failed_sensor += d.failed_sensor;
    worst.mmo_samples += d.mmo_samples;
    worst_vs_double.estimate_cm = std::max(worst_vs_double.estimate_cm, dd.estimate_cm);
    worst_vs_double.mmo_cm = std::max(worst_vs_double.mmo_cm, dd.mmo_cm);
  }
  // The traces exercise what is compared: alarms, a sensor alarm, the MMO copies.
  EXPECT_GT(worst.alarms, 0u);
  EXPECT_GT(worst.failed_sensor, 0u);
  EXPECT_GT(worst.mmo_samples, 0u);
  if (sizeof(T) == 8) {
    EXPECT_LE(worst.estimate_cm, kDoubleBoundCm);
    EXPECT_LE(worst.mmo_cm, kDoubleBoundCm);
    EXPECT_LE(worst.command_pct, kDoubleBoundCm);
  } else {
    EXPECT_LT(worst.estimate_cm, kFloatEstimateBoundCm);
    EXPECT_LT(worst.mmo_cm, kFloatMmoBoundCm);
    EXPECT_LT(worst_vs_double.estimate_cm, kFloatEstimateBoundCm);
    EXPECT_LT(worst_vs_double.mmo_cm, kFloatMmoBoundCm);
    EXPECT_GT(worst_vs_double.estimate_cm, 0.0);  // the image really computes in float
  }

  // Stack: measured on the target against the static analysis of the build.
  const long step_bound = ReportValue(elf + ".report", "step_stack_bound_bytes");
  const long main_frame =
      MainFrameBytes(dir + "/CMakeFiles/fdi_trace_" + scalar + ".elf.dir/trace_main.cc.su");
  EXPECT_GT(run.stack_bytes, 0);
  EXPECT_LE(run.stack_bytes, step_bound + main_frame);
  // Instructions: QEMU -icount shift=0 advances the virtual clock 1 ns per instruction, SysTick
  // counts that clock; the calibration loop gives the instructions per tick.
  ASSERT_GT(run.calibration_ticks, 0.0);
  const double per_tick = run.calibration_instructions / run.calibration_ticks;
  std::printf(
      "%s image: %ld steps, stack used %ld B (static bound of Step() %ld B + main() %ld B); "
      "%.2f instructions per SysTick tick; Step(): %.0f instructions on average, %.0f at most "
      "(+-%.0f)\n",
      scalar, run.steps, run.stack_bytes, step_bound, main_frame, per_tick,
      run.ticks_total * per_tick / static_cast<double>(run.steps), run.ticks_max * per_tick,
      per_tick);
}

// First events of a trace through the C interface (firmware/c_example.c prints the same).
struct FirstEvents {
  long candidate = -1, alarm_at = -1, alarm = 0, sensor_at = -1, sensor = -1;
};

template <typename State, typename Input, typename Output, typename Scalar, typename Init,
          typename Step>
FirstEvents RunHostC(const anfis_fw_trace::Trace& trace, Init init, Step step) {
  static State state;  // caller-owned, as in the firmware
  const Scalar h[3] = {static_cast<Scalar>(trace.init_h_cm[0]),
                       static_cast<Scalar>(trace.init_h_cm[1]),
                       static_cast<Scalar>(trace.init_h_cm[2])};
  EXPECT_EQ(init(&state, h, static_cast<Scalar>(trace.init_u1_pct),
                 static_cast<Scalar>(trace.init_u2_pct)),
            0);
  FirstEvents e;
  for (std::uint32_t k = 0; k < trace.count; ++k) {
    const anfis_fw_trace::TraceSample& x = anfis_fw_trace::kTraceSamples[trace.first + k];
    Input in{};
    for (int i = 0; i < 3; ++i) in.h_cm[i] = static_cast<Scalar>(x.h_cm[i]);
    in.u1_seen_pct = static_cast<Scalar>(x.u1_seen_pct);
    in.u2_seen_pct = static_cast<Scalar>(x.u2_seen_pct);
    in.u1_loop_ma = static_cast<Scalar>(x.u1_loop_ma);
    in.h3_ref_cm = static_cast<Scalar>(x.h3_ref_cm);
    Output out{};
    step(&state, &in, &out);
    if (out.candidate != 0 && e.candidate < 0) e.candidate = k;
    if (out.alarm != 0 && e.alarm_at < 0) e.alarm_at = k, e.alarm = out.alarm;
    if (out.failed_sensor >= 0 && e.sensor_at < 0) e.sensor_at = k, e.sensor = out.failed_sensor;
  }
  return e;
}

template <typename State, typename Input, typename Output, typename Scalar, typename Init,
          typename Step>
void CheckCExample(const char* scalar, Init init, Step step) {
  const std::string elf = std::string(ANFIS_FW_BUILD_DIR) + "/fdi_c_example_" + scalar + ".elf";
  int status = 0;
  const std::string text = RunQemu(elf, &status);
  ASSERT_EQ(status, 0) << "QEMU did not exit cleanly; output:\n" << text.substr(0, 2000);
  std::istringstream lines(text);
  std::string line;
  std::size_t t = 0, done = 0, alarms = 0, sensors = 0;
  while (std::getline(lines, line)) {
    std::istringstream f(line);
    std::string tag;
    f >> tag;
    if (tag == "D") {
      f >> done;
      continue;
    }
    if (tag != "C") continue;
    ASSERT_LT(t, anfis_fw_trace::kNumTraces);
    FirstEvents got;
    std::size_t index = 0;
    f >> index >> got.candidate >> got.alarm_at >> got.alarm >> got.sensor_at >> got.sensor;
    ASSERT_TRUE(f) << line;
    EXPECT_EQ(index, t);
    const anfis_fw_trace::Trace& trace = anfis_fw_trace::kTraces[t];
    const FirstEvents host = RunHostC<State, Input, Output, Scalar>(trace, init, step);
    EXPECT_EQ(got.candidate, host.candidate) << trace.name;
    EXPECT_EQ(got.alarm_at, host.alarm_at) << trace.name;
    EXPECT_EQ(got.alarm, host.alarm) << trace.name;
    EXPECT_EQ(got.sensor_at, host.sensor_at) << trace.name;
    EXPECT_EQ(got.sensor, host.sensor) << trace.name;
    std::printf("C example %s %-28s candidate at %ld, alarm %ld at %ld, sensor %ld at %ld\n",
                scalar, trace.name, got.candidate, got.alarm, got.alarm_at, got.sensor,
                got.sensor_at);
    alarms += host.alarm != 0;
    sensors += host.sensor >= 0;
    ++t;
  }
  EXPECT_EQ(t, anfis_fw_trace::kNumTraces);
  EXPECT_EQ(done, anfis_fw_trace::kNumTraces);
  EXPECT_GT(alarms, 0u);  // the comparison covers alarms and sensor alarms
  EXPECT_GT(sensors, 0u);
}

TEST(FirmwareOnQemu, FloatImageDecidesLikeTheHostBuildWithinTheFloatBound) {
  CheckImage<float, anfis_fw_float::Fdi>("float", anfis_fw_float::kFdiTables);
}

TEST(FirmwareOnQemu, DoubleImageDecidesLikeTheHostBuild) {
  CheckImage<double, anfis_fw_double::Fdi>("double", anfis_fw_double::kFdiTables);
}

TEST(FirmwareCExampleOnQemu, FloatImageRaisesTheHostsAlarmsAtTheSameSamples) {
  CheckCExample<anfis_fw_float_state, anfis_fw_float_input, anfis_fw_float_output, float>(
      "float", anfis_fw_float_init, anfis_fw_float_step);
}

TEST(FirmwareCExampleOnQemu, DoubleImageRaisesTheHostsAlarmsAtTheSameSamples) {
  CheckCExample<anfis_fw_double_state, anfis_fw_double_input, anfis_fw_double_output, double>(
      "double", anfis_fw_double_init, anfis_fw_double_step);
}

}  // namespace
