/* Probes of the image checks (check_image.cmake), built but never shipped: each one violates one
 * rule, and tests/firmware/CMakeLists.txt expects the check of its image to fail with that rule's
 * message, so the checks are shown to catch what they claim to.
 *   ANFIS_FW_PROBE_HEAP       links malloc and free
 *   ANFIS_FW_PROBE_RECURSION  the stack root calls itself */
#include <stdint.h>
#include <stdlib.h>

volatile int32_t g_probe_sink;

#if defined(ANFIS_FW_PROBE_RECURSION)
/* Not a tail call, and compiled with -O0 (CMakeLists.txt), so the recursion stays. */
int32_t anfis_fw_probe_root(int32_t n) { return n <= 0 ? 0 : 1 + anfis_fw_probe_root(n - 1); }
#else
int32_t anfis_fw_probe_root(int32_t n) {
  int32_t* p = (int32_t*)malloc(sizeof(int32_t));
  int32_t r;
  if (p == NULL) return -1;
  *p = n;
  r = *p;
  free(p);
  return r;
}
#endif

int main(void) {
  g_probe_sink = anfis_fw_probe_root(g_probe_sink);
  return 0;
}
