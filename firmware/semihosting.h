/* Minimal ARM semihosting for the bare-metal FDI images (QEMU -semihosting-config enable=on):
 * text output and exit, and the stack high-water mark. No newlib stdio (printf would link malloc);
 * numbers are printed as hex bit patterns so that the host reads back exactly what the target
 * computed. C99 and C++. */
#ifndef ANFIS_FIRMWARE_SEMIHOSTING_H_
#define ANFIS_FIRMWARE_SEMIHOSTING_H_

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* One semihosting call (startup.S). */
int anfis_fw_semihost(int operation, const void* argument);

/* Writes the NUL-terminated text to the host console (SYS_WRITE0). */
void anfis_fw_write(const char* text);

/* Ends the run (SYS_EXIT): status 0 -> ADP_Stopped_ApplicationExit (QEMU exits 0), anything else
 * -> ADP_Stopped_RunTimeErrorUnknown (QEMU exits 1). Does not return. */
void anfis_fw_exit(int status);

/* Bytes of the stack region (linker script) overwritten since reset: startup.S paints it with a
 * pattern, this counts from the bottom up to the first word that differs. */
uint32_t anfis_fw_stack_used(void);

/* Appends to out, which must have room: `value` as 8 lower-case hex digits, or a decimal. Return
 * the position after the last character written (no terminator). */
char* anfis_fw_put_hex32(char* out, uint32_t value);
char* anfis_fw_put_u32(char* out, uint32_t value);

#ifdef __cplusplus
}
#endif

#endif /* ANFIS_FIRMWARE_SEMIHOSTING_H_ */
