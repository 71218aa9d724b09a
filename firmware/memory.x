/* QEMU mps2-an386 (ARM MPS2 with the AN386 FPGA image, Cortex-M4F): 4 MiB of ZBT SSRAM at
   0x00000000 holds the code, 4 MiB of SSRAM at 0x20000000 the data and the stack. */
MEMORY
{
  FLASH : ORIGIN = 0x00000000, LENGTH = 4M
  RAM : ORIGIN = 0x20000000, LENGTH = 4M
}
