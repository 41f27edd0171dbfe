; Instructions that C++ cannot express, for target_bus.h. dsPIC30F assembly
; (MPLAB XC16/XC-DSC assembler). Arguments arrive in W0, W1, W2; results
; return in W0. Not assembled on the host.

        .include "p30F4012.inc"
        .text

        .global _dspic_clrwdt
_dspic_clrwdt:
        clrwdt
        return

; uint16_t dspic_tblrdl(uint16_t page, uint16_t offset)
        .global _dspic_tblrdl
_dspic_tblrdl:
        mov     W0, TBLPAG
        tblrdl  [W1], W0
        return

; void dspic_tblwtl(uint16_t page, uint16_t offset, uint16_t value)
        .global _dspic_tblwtl
_dspic_tblwtl:
        mov     W0, TBLPAG
        tblwtl  W2, [W1]
        return

; The unlock sequence must reach NVMKEY on consecutive instructions with
; interrupts held off (DS70046, data EEPROM): DISI covers the next 5.
        .global _dspic_nvm_unlock_and_write
_dspic_nvm_unlock_and_write:
        disi    #5
        mov     #0x55, W0
        mov     W0, NVMKEY
        mov     #0xAA, W0
        mov     W0, NVMKEY
        bset    NVMCON, #15
        nop
        nop
        return

; A software reset: the part restarts with RCON.SWR set.
        .global _dspic_reset
_dspic_reset:
        reset

; target_bus.h's persistent words: .pbss is left alone by the start-up's
; clearing of .bss, so a record survives a watchdog reset.
        .section .pbss, persist
        .global _dspic_persistent
        .align  2
_dspic_persistent:
        .space  4

        .end
