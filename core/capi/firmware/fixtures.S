/* The committed fixtures, byte for byte, in flash (the core parses any alignment: the first
 * lands where the assembler puts it). ci-step.sh puts tests/fixtures on the assembler's
 * include path (-Wa,-I,tests/fixtures). */
    .section .rodata.fixtures, "a"
    .global tiny_blob, tiny_blob_end, ripple_blob, ripple_blob_end, whirlpool_blob, whirlpool_blob_end
tiny_blob:
    .incbin "tiny.wsb"
tiny_blob_end:
ripple_blob:
    .incbin "tiny-ripple.wsb"
ripple_blob_end:
whirlpool_blob:
    .incbin "tiny-whirlpool.wsb"
whirlpool_blob_end:
