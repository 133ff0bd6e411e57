// The footprint image (issue 6 item 3): the generated FDI, the runtime and the start-up, nothing
// else, so that its flash and RAM are those of the FDI (check_image.cmake). The inputs come from
// volatile memory and the outputs go to it, so the compiler keeps every computation; the image is
// linked and checked, not run (trace_main.cc runs the same FDI under QEMU).
#include <cstdint>

#include ANFIS_FW_TABLES_HEADER

namespace {

namespace gen = ANFIS_FW_NAMESPACE;
using Scalar = gen::Scalar;

gen::Fdi g_fdi;  // caller-owned state: .bss
volatile ::anfis::runtime::FdiInput<Scalar> g_input;
volatile Scalar g_u1_cmd_pct, g_u2_cmd_pct;
volatile std::uint32_t g_alarm;

}  // namespace

int main() {
  const Scalar h[3] = {g_input.h_cm[0], g_input.h_cm[1], g_input.h_cm[2]};
  if (g_fdi.Init(gen::kFdiTables, h, g_input.u1_seen_pct, g_input.u2_seen_pct) !=
      ::anfis::runtime::FdiInitStatus::kOk) {
    return 1;
  }
  for (;;) {
    ::anfis::runtime::FdiInput<Scalar> in{};
    for (int i = 0; i < 3; ++i) in.h_cm[i] = g_input.h_cm[i];
    in.u1_seen_pct = g_input.u1_seen_pct;
    in.u2_seen_pct = g_input.u2_seen_pct;
    in.u1_loop_ma = g_input.u1_loop_ma;
    in.h3_ref_cm = g_input.h3_ref_cm;
    const ::anfis::runtime::FdiOutput<Scalar> out = g_fdi.Step(in);
    g_u1_cmd_pct = out.u1_cmd_pct;
    g_u2_cmd_pct = out.u2_cmd_pct;
    g_alarm = static_cast<std::uint32_t>(out.alarm);
  }
}
