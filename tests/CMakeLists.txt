find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(compass_tests
  core/accuracy_estimate_test.cpp
  core/angle_test.cpp
  core/fixed_point_test.cpp
  core/heading_chain_test.cpp
  core/lowpass_test.cpp
  core/nmea_test.cpp
  core/pendulum_test.cpp
  core/sentences_test.cpp
  core/settings_test.cpp
  core/trig_test.cpp
  core/vector_heading_test.cpp
  core/calibration_test.cpp
  core/heading_tracker_test.cpp
  core/outputs_test.cpp
  core/alarms_test.cpp
  core/bam_test.cpp
  core/commands_test.cpp
  core/sea_compensation_test.cpp
  core/conic_fit_test.cpp
  core/clear_state_test.cpp
  core/words_test.cpp
  hal/dspic30f4012/adc_sampler_test.cpp
  hal/dspic30f4012/atomic_bits_test.cpp
  hal/dspic30f4012/board_test.cpp
  hal/dspic30f4012/config_words_test.cpp
  hal/dspic30f4012/data_eeprom_test.cpp
  hal/dspic30f4012/i2c_master_test.cpp
  hal/dspic30f4012/persistence_test.cpp
  hal/dspic30f4012/serial_interface_test.cpp
  hal/dspic30f4012/sfr_map_test.cpp
  hal/dspic30f4012/uart1_test.cpp
  hal/host/stream_test.cpp
  hal/host/replay_test.cpp
  tools/paper_replay_test.cpp
  tools/raw_sentence_test.cpp
  tools/replay_cli_test.cpp
  tools/receive_line_test.cpp
  support/nmea_check.cpp
)
target_include_directories(compass_tests PRIVATE support)
target_link_libraries(compass_tests PRIVATE compass_host GTest::gtest_main)
target_compile_definitions(compass_tests PRIVATE
  COMPASS_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  COMPASS_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  COMPASS_REPLAY_BIN="$<TARGET_FILE:compass-replay>")
add_dependencies(compass_tests compass-replay)
compass_host_target(compass_tests)
gtest_discover_tests(compass_tests DISCOVERY_TIMEOUT 60)

# The dsPIC build description, configured against stand-in tools.
add_test(NAME TargetBuild.ConfiguresWithBothToolchains
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/target_build/configure_with_stub_tools.sh)

# The AVR proxy against compass-replay, byte for byte; then the dsPIC's RAM
# estimated from the dsPIC layout and the proxies' deepest stack.
# The images come from the avr-proxy preset (tools/test-all.sh builds it
# first).
set(COMPASS_PROXY_BUILD_DIR ${CMAKE_SOURCE_DIR}/build/avr-proxy CACHE PATH "avr-proxy preset build")
include(${CMAKE_SOURCE_DIR}/cmake/proxy_manifest.cmake)
# The images are built by a fixture, so that ctest alone runs these tests
# (it configures and builds the avr-proxy preset, which needs avr-g++:
# tools/install-deps.sh).
add_test(NAME AvrProxy.Build
  COMMAND sh -c "cmake --preset avr-proxy >/dev/null && cmake --build --preset avr-proxy"
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(AvrProxy.Build PROPERTIES FIXTURES_SETUP avr_proxy_images TIMEOUT 900)
function(compass_proxy_image stream replay_args table_options part csv_name)
  add_test(NAME AvrProxy.MatchesHostByteForByte.${stream}
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/avr_proxy/proxy_matches_host.sh
      $<TARGET_FILE:avr-run> $<TARGET_FILE:compass-replay>
      ${COMPASS_PROXY_BUILD_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/data ${stream} "${replay_args}" ${part} ${csv_name})
  set_tests_properties(AvrProxy.MatchesHostByteForByte.${stream} PROPERTIES TIMEOUT 300
    FIXTURES_REQUIRED avr_proxy_images LABELS avr-proxy)
endfunction()
compass_for_each_proxy_image()
add_test(NAME AvrProxy.NoFloatNoHeap
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/avr_proxy/no_float_no_heap.sh ${COMPASS_PROXY_BUILD_DIR})
add_test(NAME Budget.DspicRam
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/avr_proxy/dspic_ram_estimate.sh $<TARGET_FILE:avr-run> ${COMPASS_PROXY_BUILD_DIR})
set_tests_properties(Budget.DspicRam PROPERTIES TIMEOUT 600 FIXTURES_REQUIRED avr_proxy_images)
set_tests_properties(AvrProxy.NoFloatNoHeap PROPERTIES FIXTURES_REQUIRED avr_proxy_images)
# The dsPIC stack's call-graph estimate: its walk on graphs counted by hand,
# and on the firmware's image.
add_test(NAME Budget.StackEstimate COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/tools/dspic_stack_estimate_test.py)
# README's Budgets table must be what a fresh run gives (tools/budgets.sh).
# It and the flash bounds skip (77) without the XC16 toolchain; .ci/run
# sets COMPASS_REQUIRE_XC16, which makes that a failure.
add_test(NAME Budget.Table COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tools/budgets.py --check)
set_tests_properties(Budget.Table PROPERTIES TIMEOUT 1200 FIXTURES_REQUIRED "avr_proxy_images;dspic_run_bench"
  SKIP_RETURN_CODE 77)
# The budgets' bounds (issue: the image fits the part), each a test that
# fails above it: flash at each licence's optimization, measured with
# XC16's code generator, and the worst update's share of the CPU.
foreach(licence free pro)
  add_test(NAME Budget.Flash.${licence}
    COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tools/bench/dspic_flash_xc16.py -O ${licence}
      --max-words 14745 --work ${CMAKE_BINARY_DIR}/xc16-bound-${licence})
  set_tests_properties(Budget.Flash.${licence} PROPERTIES TIMEOUT 900 SKIP_RETURN_CODE 77)
endforeach()
# The stack's reserve (cmake/dspic_stack.cmake) guards the RAM at link
# time: the image links in the part's 2 KB with it and as much more static
# RAM as is spare, and 2 B more than that is refused.
add_test(NAME Budget.StackReserve
  COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tools/bench/dspic_flash_xc16.py --check-stack-reserve
    --work ${CMAKE_BINARY_DIR}/xc16-stack)
set_tests_properties(Budget.StackReserve PROPERTIES TIMEOUT 900 SKIP_RETURN_CODE 77 LABELS xc16)
# RAM: XC16's static RAM and the deepest of the three stack estimates,
# within the 1,700 B bound (issue 34).
add_test(NAME Budget.Ram COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tools/budgets.py --check-ram
  --work ${CMAKE_BINARY_DIR}/xc16-ram)
set_tests_properties(Budget.Ram PROPERTIES TIMEOUT 1200 FIXTURES_REQUIRED "avr_proxy_images;dspic_run_bench"
  SKIP_RETURN_CODE 77 LABELS "avr-proxy;xc16")
# The worst update on the instruction model (the default build's image run
# by dspic-run), within 25 % of Fcy; PRO's printed beside it.
add_test(NAME Budget.Cpu COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tools/budgets.py --check-cpu
  --work ${CMAKE_BINARY_DIR}/xc16-cpu)
set_tests_properties(Budget.Cpu PROPERTIES TIMEOUT 900 FIXTURES_REQUIRED dspic_run_bench SKIP_RETURN_CODE 77)
# GCC's torture suite on the dsPIC model against the AVR (docs/torture.md).
include(${CMAKE_SOURCE_DIR}/tools/torture/torture.cmake)

# The dsPIC30F CPU model (hal/host/dspic_model/cpu, docs/dspic_model.md):
# each instruction's results, flags and cycles against DS70157's
# definitions; its decoder against xc16-objdump on every word of the
# firmware image, at the Free and PRO levels.
add_executable(dspic_cpu_tests
  dspic_model/cpu_alu_test.cpp
  dspic_model/cpu_exception_test.cpp
  dspic_model/cpu_flow_test.cpp
  dspic_model/cpu_memory_test.cpp
  dspic_model/cpu_test_support.cpp
)
target_include_directories(dspic_cpu_tests PRIVATE dspic_model)
target_link_libraries(dspic_cpu_tests PRIVATE dspic_cpu GTest::gtest_main)
compass_host_target(dspic_cpu_tests)
gtest_discover_tests(dspic_cpu_tests DISCOVERY_TIMEOUT 60)
# The whole binary in one run: its end checks that every mnemonic of the
# image was executed by some test (a filtered run skips that check).
add_test(NAME DspicModel.InstructionTestsCoverTheImage COMMAND dspic_cpu_tests)
add_test(NAME DspicModel.DecoderMatchesObjdump
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/dspic_model/objdump_matches.py $<TARGET_FILE:dspic-disasm>
    --work ${CMAKE_BINARY_DIR}/xc16-disasm)
set_tests_properties(DspicModel.DecoderMatchesObjdump PROPERTIES TIMEOUT 900 SKIP_RETURN_CODE 77 LABELS xc16)
# dspic-bare's exit statuses and messages, on programs xc16-as builds.
add_test(NAME DspicModel.BareRunnerContract
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/dspic_model/bare_runner.py $<TARGET_FILE:dspic-bare>
    --work ${CMAKE_BINARY_DIR}/dspic-bare-programs)
set_tests_properties(DspicModel.BareRunnerContract PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77 LABELS xc16)

# The firmware image on the instruction model (tools/dspic-run, issue 37
# §3): its start-up and assembly helpers against Python's integers; the
# image against compass-replay, byte for byte (or up to where the part's
# execution time shows, tests/dspic_model/image_matches_replay.py), at the
# Free and PRO levels; the handlers' faults each followed by its RESET.
# The runs use the optimised build (the bench preset, built by the fixture)
# and the images one fixture links (dspic_flash_xc16.py --elf).
add_test(NAME DspicModel.StartupAndHelpers
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/dspic_model/startup_and_helpers.py $<TARGET_FILE:dspic-bare>
    --work ${CMAKE_BINARY_DIR}/dspic-startup)
set_tests_properties(DspicModel.StartupAndHelpers PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77 LABELS xc16)
add_test(NAME DspicRun.BenchBuild
  COMMAND sh -c "cmake --preset bench >/dev/null && cmake --build --preset bench --target dspic-run compass-replay"
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(DspicRun.BenchBuild PROPERTIES FIXTURES_SETUP dspic_run_bench TIMEOUT 900 LABELS xc16)
set(dspic_run_images ${CMAKE_BINARY_DIR}/dspic-run-images)
add_test(NAME DspicRun.Images
  COMMAND sh -c "rm -f free.elf pro.elf && for level in free pro; do /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tools/bench/dspic_flash_xc16.py -O $level --elf $level.elf --work work-$level >/dev/null || exit $?; done"
  WORKING_DIRECTORY ${dspic_run_images})
file(MAKE_DIRECTORY ${dspic_run_images})
set_tests_properties(DspicRun.Images PROPERTIES FIXTURES_SETUP dspic_run_images TIMEOUT 900 SKIP_RETURN_CODE 77
  LABELS xc16)
set(dspic_run_matches /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/dspic_model/image_matches_replay.py
  --dspic-run ${CMAKE_SOURCE_DIR}/build/bench/bin/dspic-run --compass-replay ${CMAKE_SOURCE_DIR}/build/bench/bin/compass-replay
  --images ${dspic_run_images})
foreach(case paper_fig6 vector_installed vector_installed_raw_38400 gnss_swing commissioning_blank gnss_swing_blank
        seaway_swing_save_reboot)
  add_test(NAME DspicRun.MatchesReplay.${case} COMMAND ${dspic_run_matches} --case ${case}
    --work ${CMAKE_BINARY_DIR}/dspic-run-${case})
  set_tests_properties(DspicRun.MatchesReplay.${case} PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77 LABELS xc16
    FIXTURES_REQUIRED "dspic_run_bench;dspic_run_images")
endforeach()
add_test(NAME DspicRun.HandlersFaultsReset COMMAND ${dspic_run_matches} --faults --work ${CMAKE_BINARY_DIR}/dspic-run-faults)
set_tests_properties(DspicRun.HandlersFaultsReset PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77 LABELS xc16
  FIXTURES_REQUIRED "dspic_run_bench;dspic_run_images")

# Degenerate calibration swings through both fits: refused, never a trap.
add_test(NAME Calibration.DegenerateSwingsAreRefused
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/calibration/degenerate_swings.sh $<TARGET_FILE:compass-replay>)

# The stream generator's physics against closed forms.
add_test(NAME ShipMotion.ClosedForms
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/tools/ship_motion_test.py)

# The BAM receiver (tools/bam/bam_receiver.py) against hand-written
# sentences of each layout in docs/alerts.md (issue 35).
add_test(NAME Bam.ReceiverLayouts
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/tools/bam_receiver_test.py)
# A voyage through compass-replay with BAM and its ACN scripts, followed by
# that receiver: every alert's life in order with its counters, bad ACNs
# refused or ignored with nothing changed, ALERTS and HBT (issue 35 §3).
add_test(NAME Bam.VoyageThroughReplay
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/tools/bam_voyage_test.py $<TARGET_FILE:compass-replay>)
set_tests_properties(Bam.VoyageThroughReplay PROPERTIES TIMEOUT 300)
# The accuracy estimate's prototype and scorer (tools/eval/accuracy.py)
# against closed forms and hand-made series (issue 35).
add_test(NAME Accuracy.PrototypeAndScoring
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/tools/accuracy_tool_test.py)
# The firmware's own estimate through compass-replay: GET,ACCURACY on --rx,
# and the per-second figure and caution against the prototype's on a
# generated irregular sea (issue 35).
add_test(NAME Accuracy.FirmwareThroughReplay
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/tools/accuracy_replay_test.py $<TARGET_FILE:compass-replay>)
set_tests_properties(Accuracy.FirmwareThroughReplay PROPERTIES TIMEOUT 600)

# The installation check (README "Checking the installation"): on a
# generated straight leg at sea whose arm is known, the true height passes
# and a wrong one is found out.
add_test(NAME Installation.CheckFindsTheArmHeight
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/tools/check_installation_test.py $<TARGET_FILE:compass-replay>)
set_tests_properties(Installation.CheckFindsTheArmHeight PROPERTIES TIMEOUT 300)

# The pendulum's release test (README "Measuring the pendulum"): FN and
# ZETA fitted from releases integrated in the test, and from the unit's own
# XDR on the generator's release, and the unit takes the SET lines printed.
add_test(NAME Installation.PendulumDecay
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/tools/pendulum_decay_test.py $<TARGET_FILE:compass-replay>)

# The evaluation (README "Evaluation"), on this build's compass-replay:
# every figure in MSC.116(73)'s categories printed, the bench and the sea
# suites; fails on what must hold (MSC.116's static and follow-up limits
# and the bench targets met before), reports the sea targets met or not.
add_test(NAME Evaluation.VectorModeTargets
  COMMAND python3 ${CMAKE_SOURCE_DIR}/tools/eval/evaluate.py --check)
set_tests_properties(Evaluation.VectorModeTargets PROPERTIES TIMEOUT 1200
  ENVIRONMENT "COMPASS_REPLAY=$<TARGET_FILE:compass-replay>;COMPASS_EVAL_DIR=${CMAKE_BINARY_DIR}/eval")

# The GNSS-referenced swing (issue 10's targets): HDM's and HDT's headings
# within 0.5 deg on every settled point of 12 headings x 7 tilts, with a
# current, a variation and a symmetric soft iron; the level-only fit beside it.
add_test(NAME Commissioning.GnssSwing
  COMMAND python3 ${CMAKE_SOURCE_DIR}/tools/eval/commissioning.py --check --out ${CMAKE_BINARY_DIR}/commissioning)
set_tests_properties(Commissioning.GnssSwing PROPERTIES TIMEOUT 300
  ENVIRONMENT "COMPASS_REPLAY=$<TARGET_FILE:compass-replay>")

# A real client: gpsd reads what the firmware sends through a pty, after a
# command round trip through the same pty.
add_test(NAME Gpsd.HeadingReachesGpspipe
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/gpsd/gpsd_heading.sh $<TARGET_FILE:compass-live>
          ${CMAKE_CURRENT_SOURCE_DIR}/data/paper_fig6_tilt_0_3.csv)
set_tests_properties(Gpsd.HeadingReachesGpspipe PROPERTIES TIMEOUT 120 RUN_SERIAL TRUE)

# compass-live as a technician uses it: its own pty, commands in order,
# REBOOT as a software reset, the EEPROM kept across a power cycle.
add_test(NAME Live.PtySessionRebootAndPowerCycle
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/live/compass_live_test.py $<TARGET_FILE:compass-live>
          ${CMAKE_CURRENT_SOURCE_DIR}/data/level_long.csv)
set_tests_properties(Live.PtySessionRebootAndPowerCycle PROPERTIES TIMEOUT 180 RUN_SERIAL TRUE)
# The same commissioning replayed: a finish, a save and their answers within
# the watchdog's period (compass-replay exits 4 when it times out).
add_test(NAME Replay.FinishAndSaveNeverTripTheWatchdog
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tools/commissioning_replay_test.sh $<TARGET_FILE:compass-replay>
          ${CMAKE_CURRENT_SOURCE_DIR}/data)
# A unit fresh from the factory (a blank EEPROM) commissioned in real time:
# swing, FINISH, ARM, PEND, SAVE, a power cycle, every setting back.
add_test(NAME Live.CommissioningOnABlankUnit
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/live/commissioning_blank_test.py $<TARGET_FILE:compass-live>
          ${CMAKE_CURRENT_SOURCE_DIR}/data/commissioning_blank.csv)
set_tests_properties(Live.CommissioningOnABlankUnit PROPERTIES TIMEOUT 240 RUN_SERIAL TRUE)

# The Signal K NMEA 0183 parser (npm) reads what the firmware sends.
add_test(NAME SignalK.ParserReadsTheSentences
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/signalk/signalk_parser_test.sh $<TARGET_FILE:compass-replay>
          ${CMAKE_BINARY_DIR}/signalk)
set_tests_properties(SignalK.ParserReadsTheSentences PROPERTIES TIMEOUT 300)

# A short, bounded libFuzzer pass over the command parser, the calibration
# session and the stream parser (tests/fuzz/run_fuzz.sh SECONDS for a long one).
add_test(NAME Fuzz.ShortPass COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/run_fuzz.sh 20)
set_tests_properties(Fuzz.ShortPass PROPERTIES TIMEOUT 600
  ENVIRONMENT "FUZZ_OUT=${CMAKE_BINARY_DIR}/fuzz")

# compass-replay on an hour's recording, by the optimised build (the bench
# preset, built by the fixture): memory flat (peak RSS < 64 MB), output
# streamed to a pipe as it is sent, and a --rx line after the end named.
add_test(NAME Replay.BenchBuild
  COMMAND sh -c "cmake --preset bench >/dev/null && cmake --build --preset bench --target compass-replay"
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(Replay.BenchBuild PROPERTIES FIXTURES_SETUP bench_replay TIMEOUT 900)
add_test(NAME Replay.LongStreamFlatMemory
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tools/long_replay_test.py
          ${CMAKE_SOURCE_DIR}/build/bench/bin/compass-replay ${CMAKE_BINARY_DIR}/long_replay)
set_tests_properties(Replay.LongStreamFlatMemory PROPERTIES TIMEOUT 600 FIXTURES_REQUIRED bench_replay)

# README's table of error replies against every error_reply() in the sources.
add_test(NAME Docs.ErrorReplies
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tools/error_list_test.py ${CMAKE_SOURCE_DIR})
# The simulator kit (README "Commissioning on the desk"): the same on the
# kit's 400-degree swing with its RMC on compass-live's --rx, DEV and the
# card kept through the power cycle.
add_test(NAME Live.CommissioningWithTheKitSwing
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/live/commissioning_blank_test.py $<TARGET_FILE:compass-live>
          ${CMAKE_CURRENT_SOURCE_DIR}/data/commissioning_kit.csv
          --rx ${CMAKE_CURRENT_SOURCE_DIR}/data/commissioning_kit.rx.csv --swing-end 101.5)
set_tests_properties(Live.CommissioningWithTheKitSwing PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)

# README's chart of where MSC.116 4.3.2.3 holds at sea (sea_grid.py): the
# grid run again on this build must give README's chart.
add_test(NAME Evaluation.SeaGrid
  COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tools/eval/sea_grid.py --check --jobs 2 --out ${CMAKE_BINARY_DIR}/eval/grid)
set_tests_properties(Evaluation.SeaGrid PROPERTIES TIMEOUT 1500
  ENVIRONMENT "COMPASS_REPLAY=$<TARGET_FILE:compass-replay>")
# README's status table must be what README's other tables give (tools/status.py).
add_test(NAME Docs.StatusTable COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tools/status.py --check)

# Labels for the quick run (tools/test-all.sh --quick leaves these out):
# long, the evaluation suites and the real-time commissionings; fuzz; the
# AVR proxy's builds and what runs on them; xc16, the measurements through
# XC16's code generator.
set_tests_properties(Evaluation.VectorModeTargets Evaluation.SeaGrid Commissioning.GnssSwing Installation.CheckFindsTheArmHeight
  Live.CommissioningOnABlankUnit Live.CommissioningWithTheKitSwing Replay.BenchBuild Replay.LongStreamFlatMemory
  PROPERTIES LABELS long)
set_tests_properties(Fuzz.ShortPass PROPERTIES LABELS fuzz)
set_tests_properties(AvrProxy.Build AvrProxy.NoFloatNoHeap Budget.DspicRam PROPERTIES LABELS avr-proxy)
set_tests_properties(Budget.Cpu PROPERTIES LABELS xc16)
set_tests_properties(Budget.Table PROPERTIES LABELS "avr-proxy;xc16")
set_tests_properties(Budget.Flash.free Budget.Flash.pro PROPERTIES LABELS xc16)

# tools/compass-tool against compass-live's pty: its errors, a guided
# calibration on the simulator kit's swing (as compass-replay's), info.
add_test(NAME Tool.CompassToolOnCompassLive
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tools/compass_tool_test.py $<TARGET_FILE:compass-live>
          $<TARGET_FILE:compass-replay> ${CMAKE_CURRENT_SOURCE_DIR}/data)
set_tests_properties(Tool.CompassToolOnCompassLive PROPERTIES TIMEOUT 700 RUN_SERIAL TRUE LABELS long)

# Record at sea, replay on the desk: compass-tool record on compass-live's
# pty, log2stream, compass-replay from the unit's backup, HDG byte for byte.
add_test(NAME Tool.RecordAndReplay
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tools/recording_test.py $<TARGET_FILE:compass-live>
          $<TARGET_FILE:compass-replay> ${CMAKE_CURRENT_SOURCE_DIR}/data)
set_tests_properties(Tool.RecordAndReplay PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE LABELS long)

# The command table compass-tool and its page read (tools/web/command_table.json)
# is the firmware's own (setting_table.h), as command-table-dump prints it.
add_executable(command-table-dump ${CMAKE_SOURCE_DIR}/tools/web/command_table_dump.cpp)
target_link_libraries(command-table-dump PRIVATE compass_core)
compass_host_target(command-table-dump)
add_test(NAME Tool.CommandTableIsTheFirmwares
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tools/command_table_test.py $<TARGET_FILE:command-table-dump>
          ${CMAKE_SOURCE_DIR}/tools/web/command_table.json)

# Every compass-tool path that fails, is declined or is interrupted leaves
# the unit locked and its saved settings as they were (issue 36).
add_test(NAME Tool.EveryPathLeavesTheUnitSafe
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tools/tool_paths_test.py $<TARGET_FILE:compass-live>
          ${CMAKE_CURRENT_SOURCE_DIR}/data)
set_tests_properties(Tool.EveryPathLeavesTheUnitSafe PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE LABELS long)

# compass-live's --eeprom refuses what is not an EEPROM image and never
# writes over it; a write it cannot store is the part's failed write.
add_test(NAME Live.EepromFileNeverLies
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/live/eeprom_file_test.py $<TARGET_FILE:compass-live>
          ${CMAKE_CURRENT_SOURCE_DIR}/data/level_long.csv)
set_tests_properties(Live.EepromFileNeverLies PROPERTIES TIMEOUT 120 RUN_SERIAL TRUE)

# The commissioning page (tools/compass-tool web) in headless Chromium,
# driven by Selenium, against compass-live: a whole commissioning on the
# kit's swing, a refusal at its field, a backup and its restore, the lock's
# countdown. Screenshots in build/host/web_page.
add_test(NAME Tool.CommissioningPage
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tools/web_page_test.py $<TARGET_FILE:compass-live>
          ${CMAKE_CURRENT_SOURCE_DIR}/data ${CMAKE_BINARY_DIR}/web_page)
set_tests_properties(Tool.CommissioningPage PROPERTIES TIMEOUT 900 RUN_SERIAL TRUE LABELS long)
