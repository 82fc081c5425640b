/*
 * mps2-an386.ld - memory layout for QEMU's mps2-an386 board (ARM MPS2 with
 * the AN386 Cortex-M4F image), used by every GADPP program that runs there:
 * the core's test vectors and the sensor-node firmware.
 *
 * Board memory (QEMU hw/arm/mps2.c):
 *   0x00000000  ZBT SSRAM1, 4 MiB   "FLASH": vector table, code, constants
 *   0x20000000  ZBT SSRAM2/3, 4 MiB "RAM": .data, .bss, heap, stack
 * At reset the core loads MSP from word 0 and PC from word 1 of the table
 * at address 0 (VTOR = 0), so .isr_vector must come first.
 *
 * RAM, from the bottom: .data, .bss, the heap (newlib _sbrk grows it from
 * `end` up to __heap_limit), the handler stack, and the thread stack at the
 * very top:
 *   [__handler_stack_limit, __stack_limit)  MSP: exceptions and interrupts
 *   [__stack_limit, _estack)                PSP: main() and everything it calls
 * Reset_Handler runs main() on the process stack (PSP), so that when the
 * thread stack overflows, the fault can still be taken and reported on the
 * separate handler stack. The lowest __stack_guard_size bytes of the thread
 * stack, [__stack_limit, __stack_guard_end), are an MPU no-access region:
 * running into them faults at once ("stack overflow" on stderr, exit 99)
 * instead of silently overwriting the heap and .bss. (A frame larger than
 * the guard can still jump past it; the stack meter in port.c reports a
 * region used to its end.) Symbols that can be set from the link line,
 * because a PROVIDE gives way to --defsym:
 *   __stack_size          thread stack, guard included, multiple of 256  [32 KiB]
 *   __handler_stack_size  handler stack, multiple of 8                   [4 KiB]
 *   __heap_min            bytes the heap must at least have              [0]
 * The link fails with "RAM overflow" when .data + .bss + __heap_min + both
 * stacks do not fit, so an oversized static buffer is caught at build time.
 *
 * How to link a program against it (see lib/port/cortex-m4/port.mk):
 *   arm-none-eabi-gcc -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16 \
 *     app.o $(BUILD)/cortex-m4/port/startup.o $(BUILD)/cortex-m4/port/port.o  \
 *     $(BUILD)/cortex-m4/libgadpp.a                                          \
 *     -T lib/port/cortex-m4/mps2-an386.ld -nostartfiles --specs=rdimon.specs \
 *     -Wl,--gc-sections -Wl,--defsym=__stack_size=16384 -lm -o app.elf
 * -nostartfiles: startup.c's Reset_Handler replaces newlib's crt0, which
 * would move the stack to wherever the semihosting host says (RECIPES 5.4).
 * --specs=rdimon.specs: newlib with semihosting syscalls (printf reaches
 * QEMU's stdout, exit() its exit status). Run with
 *   timeout 120 qemu-system-arm -M mps2-an386 -nographic -monitor none \
 *     -semihosting-config enable=on,target=native -kernel app.elf
 * The fault handlers in startup.c print the fault and exit with status 99.
 */
ENTRY(Reset_Handler)

MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}

PROVIDE(__stack_size = 32K);
PROVIDE(__handler_stack_size = 4K);
PROVIDE(__heap_min = 0);
__stack_guard_size = 256;                  /* power of two: the MPU region's size and alignment */

_estack = ORIGIN(RAM) + LENGTH(RAM);       /* top of the thread stack (PSP) */
__stack_limit = _estack - __stack_size;    /* its lowest address; the guard starts here */
__stack_guard_end = __stack_limit + __stack_guard_size;
__handler_stack_top = __stack_limit;       /* initial MSP, word 0 of the vector table */
__handler_stack_limit = __handler_stack_top - __handler_stack_size;

SECTIONS
{
  .isr_vector : { KEEP(*(.isr_vector)) } > FLASH

  .text :
  {
    *(.text*)
    KEEP(*(.init)) KEEP(*(.fini))
    *(.rodata*)
    . = ALIGN(4);
  } > FLASH

  .ARM.extab : { *(.ARM.extab* .gnu.linkonce.armextab.*) } > FLASH
  .ARM.exidx : { __exidx_start = .; *(.ARM.exidx* .gnu.linkonce.armexidx.*) __exidx_end = .; } > FLASH

  .preinit_array : { PROVIDE_HIDDEN(__preinit_array_start = .); KEEP(*(.preinit_array*)) PROVIDE_HIDDEN(__preinit_array_end = .); } > FLASH
  .init_array    : { PROVIDE_HIDDEN(__init_array_start = .); KEEP(*(SORT(.init_array.*))) KEEP(*(.init_array*)) PROVIDE_HIDDEN(__init_array_end = .); } > FLASH
  .fini_array    : { PROVIDE_HIDDEN(__fini_array_start = .); KEEP(*(SORT(.fini_array.*))) KEEP(*(.fini_array*)) PROVIDE_HIDDEN(__fini_array_end = .); } > FLASH

  /* .data lives in RAM but is loaded in FLASH; Reset_Handler copies it. */
  _sidata = LOADADDR(.data);
  .data :
  {
    . = ALIGN(4);
    _sdata = .;
    *(.data*)
    . = ALIGN(4);
    _edata = .;
  } > RAM AT> FLASH

  .bss (NOLOAD) :
  {
    . = ALIGN(4);
    _sbss = .; __bss_start__ = .;
    *(.bss*) *(COMMON)
    . = ALIGN(4);
    _ebss = .; __bss_end__ = .;
  } > RAM

  . = ALIGN(8);
  end = .; __end__ = .; _end = .;          /* newlib _sbrk: the heap starts here */
  __heap_limit = __handler_stack_limit;    /* librdimon's _sbrk stops here */
  __stack = _estack;                       /* for newlib code that asks for it */

  ASSERT(__stack_size % __stack_guard_size == 0,
         "__stack_size must be a multiple of 256 (the MPU guard region's alignment)")
  ASSERT(__stack_size >= 2 * __stack_guard_size, "__stack_size must be at least 512")
  ASSERT(__handler_stack_size % 8 == 0, "__handler_stack_size must be a multiple of 8 (AAPCS)")
  ASSERT(end + __heap_min <= __handler_stack_limit,
         "RAM overflow: .data + .bss + __heap_min + __handler_stack_size + __stack_size exceed the board's RAM")
}
