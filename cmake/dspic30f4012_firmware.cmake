# The flashable image for the dsPIC30F4012, with either toolchain file.
# Targets: compass-dspic30f4012.elf (all), compass-dspic30f4012.hex (hex),
# and flash (MPLAB IPE's ipecmd with a PICkit).
enable_language(C ASM)

# -mconst-in-code: constants and string literals in program memory, read
# through PSV, as the RAM budget (README) assumes.
set(DSPIC_FLAGS -mcpu=${DSPIC_PART} -omf=elf -msmall-code -msmall-data -mconst-in-code)
include(${CMAKE_CURRENT_LIST_DIR}/core_sources.cmake)
include(${CMAKE_CURRENT_LIST_DIR}/dspic_optimization.cmake)
include(${CMAKE_CURRENT_LIST_DIR}/dspic_stack.cmake)
add_executable(compass-dspic30f4012
  ${COMPASS_CORE_SOURCES}
  hal/dspic30f4012/main.cpp
  hal/dspic30f4012/vectors.cpp
  hal/dspic30f4012/cpu_ops.s
  hal/dspic30f4012/config_words.s
)
target_include_directories(compass-dspic30f4012 PRIVATE include hal/dspic30f4012)
# compiler.h refuses this build on any compiler that is not a dsPIC one.
target_compile_definitions(compass-dspic30f4012 PRIVATE DSPIC_TARGET_BUILD=1)
target_compile_options(compass-dspic30f4012 PRIVATE ${DSPIC_FLAGS}
  $<$<COMPILE_LANGUAGE:CXX>:-std=c++14 -ffreestanding -fno-exceptions -fno-rtti -fno-threadsafe-statics ${DSPIC_OPTIMIZATION} -Wall -Wextra -Werror>)
target_link_options(compass-dspic30f4012 PRIVATE ${DSPIC_FLAGS}
  "-Wl,--script=${DSPIC_LINKER_SCRIPT},--heap=0,--stack=${DSPIC_STACK_RESERVE},--report-mem,-Map=compass-dspic30f4012.map")
set_target_properties(compass-dspic30f4012 PROPERTIES SUFFIX ".elf")
if(DSPIC_LINK_WITH_C_DRIVER)
  set_target_properties(compass-dspic30f4012 PROPERTIES LINKER_LANGUAGE C)
endif()

add_custom_command(OUTPUT compass-dspic30f4012.hex
  COMMAND ${DSPIC_BIN2HEX} $<TARGET_FILE:compass-dspic30f4012> -omf=elf
  DEPENDS compass-dspic30f4012
  COMMENT "bin2hex: compass-dspic30f4012.hex")
add_custom_target(hex ALL DEPENDS compass-dspic30f4012.hex)

# ipecmd: -TP tool (PPK4 = PICkit 4, PPK3 = PICkit 3), -P part, -M program
# every region, -F image, -OL release the part from reset afterwards.
set(IPECMD "/opt/microchip/mplabx/v6.20/mplab_platform/mplab_ipe/ipecmd.sh" CACHE FILEPATH "MPLAB IPE command line")
set(IPE_TOOL "PPK4" CACHE STRING "ipecmd -TP tool: PPK4 (PICkit 4) or PPK3 (PICkit 3)")
add_custom_target(flash
  COMMAND ${IPECMD} -TP${IPE_TOOL} -P${DSPIC_PART} -M -F${CMAKE_CURRENT_BINARY_DIR}/compass-dspic30f4012.hex -OL
  DEPENDS hex
  COMMENT "Flashing compass-dspic30f4012.hex with ${IPE_TOOL}"
  USES_TERMINAL)
