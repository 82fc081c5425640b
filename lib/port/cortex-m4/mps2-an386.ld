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
 * RAM, from the bottom: .data, .bss, then the heap (newlib _sbrk grows it
 * from `end` up to __heap_limit), then the stack region at the very top,
 * [__stack_limit, _estack), of __stack_size bytes. Two symbols can be set
 * from the link line, because a PROVIDE gives way to --defsym:
 *   __stack_size  bytes reserved for the main stack        [32 KiB]
 *   __heap_min    bytes the heap must at least have        [0]
 * The link fails with "RAM overflow" when .data + .bss + __heap_min +
 * __stack_size do not fit, so an oversized static buffer is caught at build
 * time, never at run time.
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
PROVIDE(__heap_min = 0);

_estack = ORIGIN(RAM) + LENGTH(RAM);       /* initial MSP; 8-byte aligned (AAPCS) */
__stack_limit = _estack - __stack_size;    /* lowest address the stack may use */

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
  __heap_limit = __stack_limit;            /* librdimon's _sbrk stops here */
  __stack = _estack;                       /* for newlib code that asks for it */

  ASSERT(__stack_size % 8 == 0, "__stack_size must be a multiple of 8 (AAPCS stack alignment)")
  ASSERT(end + __heap_min <= __stack_limit,
         "RAM overflow: .data + .bss + __heap_min + __stack_size exceed the board's RAM")
}
