/* ARM MPS2 AN386 (Cortex-M4F) as emulated by QEMU `-machine mps2-an386`:
   ZBT SSRAM1, 4 MiB at 0x0000_0000 (code, vector table), and
   ZBT SSRAM2/3, 4 MiB at 0x2000_0000 (data). */
MEMORY
{
  FLASH : ORIGIN = 0x00000000, LENGTH = 4096K
  RAM   : ORIGIN = 0x20000000, LENGTH = 4096K
}
