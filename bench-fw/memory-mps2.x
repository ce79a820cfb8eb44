/* QEMU mps2-an385 / mps2-an386: 4 MiB SSRAM1 at 0 (code, vector table), 4 MiB SSRAM2/3 at
   0x20000000 (data, stack). */
MEMORY
{
  FLASH : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   : ORIGIN = 0x20000000, LENGTH = 4M
}
