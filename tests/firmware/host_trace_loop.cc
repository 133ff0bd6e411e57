// firmware_host_trace_loop float|double: the host build of the firmware's generated FDI over the
// recorded fault traces (fdi_trace_data.h), nothing else, for instruction counts of Step() on the
// host (BENCHMARKS.md: valgrind --tool=callgrind --toggle-collect='*FdiSystem*Step*'). Prints
// the steps taken and a checksum of the commands, so the work cannot be optimised away.
#include <cstdio>
#include <cstring>
#include <memory>

#include "double_fdi_tables.h"
#include "fdi_trace_data.h"
#include "float_fdi_tables.h"

namespace {

template <typename Fdi, typename T>
int Loop(const anfis::runtime::FdiTables<T>& tables) {
  auto fdi = std::make_unique<Fdi>();
  double checksum = 0;
  std::size_t steps = 0;
  for (const anfis_fw_trace::Trace& trace : anfis_fw_trace::kTraces) {
    T h[3];
    anfis_fw_trace::InitLevels(trace, h);
    if (fdi->Init(tables, h, static_cast<T>(trace.init_u1_pct),
                  static_cast<T>(trace.init_u2_pct)) != anfis::runtime::FdiInitStatus::kOk) {
      std::fprintf(stderr, "error: Init refused %s\n", trace.name);
      return 1;
    }
    for (std::uint32_t k = 0; k < trace.count; ++k) {
      const anfis_fw_trace::TraceSample& x = anfis_fw_trace::kTraceSamples[trace.first + k];
      const anfis::runtime::FdiInput<T> in = anfis_fw_trace::Input<T>(x);
      const anfis::runtime::FdiOutput<T> o = fdi->Step(in);
      checksum += static_cast<double>(o.u1_cmd_pct) + static_cast<double>(o.u2_cmd_pct);
      ++steps;
    }
  }
  std::printf("%zu steps, command checksum %.9g\n", steps, checksum);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 2 && std::strcmp(argv[1], "float") == 0) {
    return Loop<anfis_fw_float::Fdi>(anfis_fw_float::kFdiTables);
  }
  if (argc == 2 && std::strcmp(argv[1], "double") == 0) {
    return Loop<anfis_fw_double::Fdi>(anfis_fw_double::kFdiTables);
  }
  std::fprintf(stderr, "usage: firmware_host_trace_loop float|double\n");
  return 2;
}
