/* Start-up of the bare-metal FDI images for a Cortex-M4F (firmware/CMakeLists.txt): the vector
 * table, the reset handler and one fault handler. Written in assembly so that nothing runs before
 * the FPU is enabled (the hard-float code may use s0-s31 anywhere) and no C library start-up
 * (crt0, newlib's __libc_init_array) is linked.
 *
 * Reset: enable CP10/CP11 (the FPU), copy .data from flash, zero .bss, paint the stack region
 * below the current stack pointer with a pattern (semihosting.h: the images report how much of it
 * was overwritten, the measured worst-case stack), run the C++ constructors of .init_array, call
 * main() and exit through semihosting with its status. Every fault or unexpected exception exits
 * through semihosting with a failure status, so an emulated run always ends by itself. */
  .syntax unified
  .cpu cortex-m4
  .fpu fpv4-sp-d16
  .thumb

  .section .isr_vector, "a", %progbits
  .align 2
  .global anfis_fw_vectors
anfis_fw_vectors:
  .word _estack               /* initial stack pointer (linker script) */
  .word Reset_Handler
  .word Fault_Handler         /* NMI */
  .word Fault_Handler         /* HardFault */
  .word Fault_Handler         /* MemManage */
  .word Fault_Handler         /* BusFault */
  .word Fault_Handler         /* UsageFault */
  .word 0, 0, 0, 0            /* reserved */
  .word Fault_Handler         /* SVCall */
  .word Fault_Handler         /* DebugMonitor */
  .word 0                     /* reserved */
  .word Fault_Handler         /* PendSV */
  .word Fault_Handler         /* SysTick */

  .section .text.Reset_Handler, "ax", %progbits
  .align 2
  .global Reset_Handler
  .thumb_func
  .type Reset_Handler, %function
Reset_Handler:
  /* CPACR (0xE000ED88) bits 20-23: full access to CP10 and CP11. */
  ldr r0, =0xE000ED88
  ldr r1, [r0]
  orr r1, r1, #(0xF << 20)
  str r1, [r0]
  dsb
  isb
  /* .data: copy the initial values from flash. */
  ldr r0, =_sidata
  ldr r1, =_sdata
  ldr r2, =_edata
1:
  cmp r1, r2
  bhs 2f
  ldr r3, [r0], #4
  str r3, [r1], #4
  b 1b
2:
  /* .bss: zero. */
  ldr r1, =_sbss
  ldr r2, =_ebss
  movs r3, #0
3:
  cmp r1, r2
  bhs 4f
  str r3, [r1], #4
  b 3b
4:
  /* Stack region below sp: the paint pattern (anfis_fw_stack_used() counts what is left). */
  ldr r1, =_sstack
  mov r2, sp
  ldr r3, =ANFIS_FW_STACK_PAINT
5:
  cmp r1, r2
  bhs 6f
  str r3, [r1], #4
  b 5b
6:
  /* C++ constructors (static objects of the images). */
  ldr r4, =__init_array_start
  ldr r5, =__init_array_end
7:
  cmp r4, r5
  bhs 8f
  ldr r0, [r4], #4
  blx r0
  b 7b
8:
  bl main
  bl anfis_fw_exit
  b .
  .size Reset_Handler, . - Reset_Handler

  .section .text.Fault_Handler, "ax", %progbits
  .align 2
  .global Fault_Handler
  .thumb_func
  .type Fault_Handler, %function
Fault_Handler:
  /* SYS_EXIT (0x18) with ADP_Stopped_RunTimeErrorUnknown (0x20023): the emulator exits with 1. */
  movs r0, #0x18
  ldr r1, =0x20023
  bkpt 0xab
  b .
  .size Fault_Handler, . - Fault_Handler

  /* int anfis_fw_semihost(int operation, const void* argument): one ARM semihosting call
   * (r0 = operation, r1 = argument block, result in r0), trapped by the emulator or a debugger. */
  .section .text.anfis_fw_semihost, "ax", %progbits
  .align 2
  .global anfis_fw_semihost
  .thumb_func
  .type anfis_fw_semihost, %function
anfis_fw_semihost:
  bkpt 0xab
  bx lr
  .size anfis_fw_semihost, . - anfis_fw_semihost
