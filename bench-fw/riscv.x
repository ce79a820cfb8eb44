/* QEMU riscv32 virt with -bios none: the ELF is loaded into DRAM at 0x80000000 and entered at
   _start in machine mode. Everything (code, data, stack) lives in DRAM. */
OUTPUT_ARCH(riscv)
ENTRY(_start)

MEMORY
{
  RAM (rwx) : ORIGIN = 0x80000000, LENGTH = 16M
}

SECTIONS
{
  .text : ALIGN(4)
  {
    KEEP(*(.text.init))
    *(.text .text.*)
  } > RAM

  .rodata : ALIGN(4)
  {
    *(.srodata .srodata.*)
    *(.rodata .rodata.*)
  } > RAM

  .data : ALIGN(4)
  {
    *(.sdata .sdata.*)
    *(.data .data.*)
  } > RAM

  .bss (NOLOAD) : ALIGN(4)
  {
    __bss_start = .;
    *(.sbss .sbss.*)
    *(.bss .bss.*)
    *(COMMON)
    . = ALIGN(4);
    __bss_end = .;
  } > RAM

  /* 256 KiB of stack above the statics, painted and scanned by the firmware. */
  .stack (NOLOAD) : ALIGN(16)
  {
    _stack_end = .;
    . += 256K;
    . = ALIGN(16);
    _stack_start = .;
  } > RAM

  /DISCARD/ : { *(.eh_frame) *(.eh_frame_hdr) }
}
