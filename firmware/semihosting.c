/* Minimal ARM semihosting (semihosting.h). */
#include "semihosting.h"

/* Operation numbers and exit reasons of the ARM semihosting specification. */
enum {
  kSysWrite0 = 0x04,
  kSysExit = 0x18,
  kApplicationExit = 0x20026,
  kRunTimeErrorUnknown = 0x20023
};

/* Linker script symbols: the stack region and its paint pattern. */
extern uint32_t _sstack[];
extern uint32_t _estack[];
extern uint32_t ANFIS_FW_STACK_PAINT[];

void anfis_fw_write(const char* text) { (void)anfis_fw_semihost(kSysWrite0, text); }

void anfis_fw_exit(int status) {
  /* On AArch32 the argument of SYS_EXIT is the reason itself, not a pointer to a block. */
  (void)anfis_fw_semihost(
      kSysExit, (const void*)(uintptr_t)(status == 0 ? kApplicationExit : kRunTimeErrorUnknown));
  for (;;) {
  }
}

uint32_t anfis_fw_stack_used(void) {
  const uint32_t paint = (uint32_t)(uintptr_t)ANFIS_FW_STACK_PAINT;
  const uint32_t* p = _sstack;
  while (p < _estack && *p == paint) ++p;
  return (uint32_t)((uintptr_t)_estack - (uintptr_t)p);
}

char* anfis_fw_put_hex32(char* out, uint32_t value) {
  static const char kDigits[] = "0123456789abcdef";
  int shift;
  for (shift = 28; shift >= 0; shift -= 4) *out++ = kDigits[(value >> (unsigned)shift) & 0xfu];
  return out;
}

char* anfis_fw_put_u32(char* out, uint32_t value) {
  char digits[10];
  int n = 0;
  do {
    digits[n++] = (char)('0' + (int)(value % 10u));
    value /= 10u;
  } while (value != 0u);
  while (n > 0) *out++ = digits[--n];
  return out;
}
