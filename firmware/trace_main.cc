// The bare-metal trace image (issue 6 item 4): the generated FDI replays every recorded fault
// scenario (fdi_trace_data.h) on the emulated Cortex-M4F and prints, per sample, its decisions and
// estimates through semihosting, each number as the hex bits of the scalar so that the host test
// (tests/firmware/qemu_trace_test.cc) reads back exactly what the target computed.
//
// Lines (one semihosting write each):
//   T <trace> <samples>                                  a trace starts (Init was called)
//   I <FdiInitStatus>
//   S <k> <f_act> <mmo_active> <candidate> <alarm> <failed_sensor + 1> <reconfigured>
//     <x_hat[6]> <mmo_estimate[3][4]> <u1_cmd> <u2_cmd> <eta_a> <detection>
//   K <instructions> <ticks>     calibration: SysTick ticks of a loop of known instruction count
//   E <steps> <stack bytes> <systick ticks total (high, low word)> <max ticks per step>
// then the image exits with status 0 through semihosting (1 when Init refused a trace).
// The FDI object lives in .bss (caller-owned state, no heap); SysTick counts the processor clock
// around each Step(); under QEMU -icount the clock is virtual (2^shift ns per instruction), so
// the calibration line turns ticks into instructions (BENCHMARKS.md).
#include <cstdint>
#include <cstring>

#include ANFIS_FW_TABLES_HEADER
#include "fdi_trace_data.h"
#include "semihosting.h"

namespace {

namespace gen = ANFIS_FW_NAMESPACE;
using Scalar = gen::Scalar;

gen::Fdi g_fdi;
char g_line[640];

// SysTick (ARMv7-M system timer): 24-bit down counter on the processor clock.
volatile std::uint32_t* const kSysTickCsr = reinterpret_cast<volatile std::uint32_t*>(0xE000E010u);
volatile std::uint32_t* const kSysTickRvr = reinterpret_cast<volatile std::uint32_t*>(0xE000E014u);
volatile std::uint32_t* const kSysTickCvr = reinterpret_cast<volatile std::uint32_t*>(0xE000E018u);
constexpr std::uint32_t kSysTickMask = 0x00ffffffu;

// " <decimal>".
char* Count(char* p, std::uint32_t v) {
  *p++ = ' ';
  return anfis_fw_put_u32(p, v);
}
// " <hex bits>": 8 digits for a float, 16 for a double (most significant first).
char* Bits(char* p, Scalar v) {
  *p++ = ' ';
  if constexpr (sizeof(Scalar) == 4) {
    std::uint32_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    return anfis_fw_put_hex32(p, bits);
  } else {
    std::uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    p = anfis_fw_put_hex32(p, static_cast<std::uint32_t>(bits >> 32));
    return anfis_fw_put_hex32(p, static_cast<std::uint32_t>(bits));
  }
}
void EndLine(char* p) {
  *p++ = '\n';
  *p = '\0';
  anfis_fw_write(g_line);
}

// Ticks of `iterations` passes of a two-instruction loop (subs, bne).
std::uint32_t CalibrationTicks(std::uint32_t iterations) {
  const std::uint32_t before = *kSysTickCvr;
  __asm__ volatile("1:\n\tsubs %0, %0, #1\n\tbne 1b" : "+r"(iterations) : : "cc");
  const std::uint32_t after = *kSysTickCvr;
  return (before - after) & kSysTickMask;
}
constexpr std::uint32_t kCalibrationIterations = 1000000;

void PrintSample(std::uint32_t k, const ::anfis::runtime::FdiOutput<Scalar>& o) {
  char* p = g_line;
  *p++ = 'S';
  p = Count(p, k);
  p = Count(p, o.f_act ? 1u : 0u);
  p = Count(p, o.mmo_active ? 1u : 0u);
  p = Count(p, static_cast<std::uint32_t>(o.candidate));
  p = Count(p, static_cast<std::uint32_t>(o.alarm));
  p = Count(p, static_cast<std::uint32_t>(o.failed_sensor + 1));
  p = Count(p, o.reconfigured ? 1u : 0u);
  for (const Scalar x : o.x_hat) p = Bits(p, x);
  for (const auto& mmo : o.mmo_estimate) {
    for (const Scalar x : mmo) p = Bits(p, x);
  }
  p = Bits(p, o.u1_cmd_pct);
  p = Bits(p, o.u2_cmd_pct);
  p = Bits(p, o.eta_a);
  p = Bits(p, o.detection);
  EndLine(p);
}

}  // namespace

int main() {
  *kSysTickRvr = kSysTickMask;
  *kSysTickCvr = 0u;
  *kSysTickCsr = 5u;  // enable, processor clock, no interrupt
  std::uint32_t steps = 0;
  std::uint64_t ticks_total = 0;
  std::uint32_t ticks_max = 0;
  int status = 0;
  for (std::uint32_t t = 0; t < anfis_fw_trace::kNumTraces; ++t) {
    const anfis_fw_trace::Trace& trace = anfis_fw_trace::kTraces[t];
    char* p = g_line;
    *p++ = 'T';
    p = Count(p, t);
    p = Count(p, trace.count);
    EndLine(p);
    Scalar h[3];
    anfis_fw_trace::InitLevels(trace, h);
    const ::anfis::runtime::FdiInitStatus init =
        g_fdi.Init(gen::kFdiTables, h, static_cast<Scalar>(trace.init_u1_pct),
                   static_cast<Scalar>(trace.init_u2_pct));
    p = g_line;
    *p++ = 'I';
    p = Count(p, static_cast<std::uint32_t>(init));
    EndLine(p);
    if (init != ::anfis::runtime::FdiInitStatus::kOk) {
      status = 1;
      continue;
    }
    for (std::uint32_t k = 0; k < trace.count; ++k) {
      const ::anfis::runtime::FdiInput<Scalar> in =
          anfis_fw_trace::Input<Scalar>(anfis_fw_trace::kTraceSamples[trace.first + k]);
      const std::uint32_t before = *kSysTickCvr;
      const ::anfis::runtime::FdiOutput<Scalar> out = g_fdi.Step(in);
      const std::uint32_t after = *kSysTickCvr;
      const std::uint32_t ticks = (before - after) & kSysTickMask;  // counts down, wraps at 2^24
      ticks_total += ticks;
      if (ticks > ticks_max) ticks_max = ticks;
      ++steps;
      PrintSample(k, out);
    }
  }
  char* p = g_line;
  *p++ = 'K';
  p = Count(p, 2 * kCalibrationIterations);
  p = Count(p, CalibrationTicks(kCalibrationIterations));
  EndLine(p);
  p = g_line;
  *p++ = 'E';
  p = Count(p, steps);
  p = Count(p, anfis_fw_stack_used());
  p = Count(p, static_cast<std::uint32_t>(ticks_total >> 32));
  p = Count(p, static_cast<std::uint32_t>(ticks_total));
  p = Count(p, ticks_max);
  EndLine(p);
  return status;
}
