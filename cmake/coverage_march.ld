/* Coverage build only (INS_COVERAGE): the gcov counters of the code that
 * runs under the RAM march (bit/bit_march.c, bit/bit_hooks.c) are moved out
 * of .bss, below .data, so that the march neither overwrites them nor sees
 * them change. Everything else stays where GNU ld's default script puts it. */
SECTIONS
{
  .gcov_march (NOLOAD) :
  {
    *libins_bit.a:bit_march.c.o(.bss .bss.*)
    *libins_bit.a:bit_hooks.c.o(.bss .bss.*)
  }
}
INSERT BEFORE .data;
