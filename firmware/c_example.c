/* Firmware in C calling the generated FDI through its C interface (issue 6 item 2), compiled with
 * arm-none-eabi-gcc -std=c99 -Wall -Wextra -Werror (and -Wpedantic -Wconversion) and linked with
 * the generated C++ (<scalar>_fdi.cc, <scalar>_fdi_c.cc). It replays the recorded fault scenarios
 * (fdi_trace_data_c.h) as a control task would run them, one step() per sample, and prints per
 * scenario the first sample with a candidate, with a confirmed actuator alarm and with a confirmed
 * sensor alarm (-1: none), the alarm and the failed sensor:
 *   C <trace> <first candidate> <first alarm> <alarm> <first sensor alarm> <sensor>
 * then "D <traces>" and exits 0 (1 when init() refused a trace). tests/firmware/qemu_trace_test.cc
 * compares these with the host's run of the same traces.
 *
 * The generated names carry the namespace as prefix (anfis_fw_float_init, anfis_fw_float_state,
 * ...); FDI(x) spells them for the scalar this image is built for. */
#include <stdint.h>

#include ANFIS_FW_C_HEADER
#include "fdi_trace_data_c.h"
#include "semihosting.h"

#define FW_CAT2(a, b) a##b
#define FW_CAT(a, b) FW_CAT2(a, b)
#define FDI(name) FW_CAT(ANFIS_FW_C_PREFIX, name)

typedef FDI(scalar) scalar;

/* Caller-owned state: a static object, no heap. */
static FDI(state) g_state;

static char* put_i32(char* p, int32_t v) {
  *p++ = ' ';
  if (v < 0) {
    *p++ = '-';
    return anfis_fw_put_u32(p, (uint32_t)(-v));
  }
  return anfis_fw_put_u32(p, (uint32_t)v);
}

int main(void) {
  char line[128];
  int status = 0;
  uint32_t t;
  for (t = 0; t < ANFIS_FW_NUM_TRACES; ++t) {
    const double* init = anfis_fw_trace_init[t];
    const scalar h0[3] = {(scalar)init[0], (scalar)init[1], (scalar)init[2]};
    int32_t first_candidate = -1, first_alarm = -1, first_sensor = -1;
    int32_t alarm = 0, sensor = -1;
    uint32_t k;
    char* p;
    if (FDI(init)(&g_state, h0, (scalar)init[3], (scalar)init[4]) !=
        FW_CAT(ANFIS_FW_C_MACRO, INIT_OK)) {
      status = 1;
      continue;
    }
    for (k = 0; k < anfis_fw_trace_count[t]; ++k) {
      const double* s = anfis_fw_trace_samples[anfis_fw_trace_first[t] + k];
      FDI(input) in;
      FDI(output) out;
      in.h_cm[0] = (scalar)s[0];
      in.h_cm[1] = (scalar)s[1];
      in.h_cm[2] = (scalar)s[2];
      in.u1_seen_pct = (scalar)s[3];
      in.u2_seen_pct = (scalar)s[4];
      in.u1_loop_ma = (scalar)s[5];
      in.h3_ref_cm = (scalar)s[6];
      FDI(step)(&g_state, &in, &out);
      if (out.candidate != 0 && first_candidate < 0) first_candidate = (int32_t)k;
      if (out.alarm != 0 && first_alarm < 0) {
        first_alarm = (int32_t)k;
        alarm = out.alarm;
      }
      if (out.failed_sensor >= 0 && first_sensor < 0) {
        first_sensor = (int32_t)k;
        sensor = out.failed_sensor;
      }
      /* A firmware task would now apply out.u1_cmd_pct and out.u2_cmd_pct to CV1 and CV2, and
       * stop pump P1 while out.isolate_cv1 is set. */
    }
    p = line;
    *p++ = 'C';
    p = put_i32(p, (int32_t)t);
    p = put_i32(p, first_candidate);
    p = put_i32(p, first_alarm);
    p = put_i32(p, alarm);
    p = put_i32(p, first_sensor);
    p = put_i32(p, sensor);
    *p++ = '\n';
    *p = '\0';
    anfis_fw_write(line);
  }
  {
    char* p = line;
    *p++ = 'D';
    p = put_i32(p, (int32_t)ANFIS_FW_NUM_TRACES);
    *p++ = '\n';
    *p = '\0';
    anfis_fw_write(line);
  }
  return status;
}
