# The stack the dsPIC image's link reserves (--stack), in bytes: the
# deepest of the three stack estimates in README's Budgets table and a
# margin of 80 B, for what XC-DSC's frames may add to the measured ones.
# The linker then refuses an image whose static RAM grows into it. Written
# by tools/budgets.sh from the estimates; ctest Budget.Table fails when it
# is not what they give, and Budget.StackReserve links the image with it
# in the part's 2 KB (tools/bench/dspic_flash_xc16.py --check-stack-reserve).
set(DSPIC_STACK_MARGIN 80)
set(DSPIC_STACK_RESERVE 528)
