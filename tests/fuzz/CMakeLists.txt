# Fuzz targets, one per decoder: Ouster (metadata + packets), pcap, Livox, candump, PTP management,
# every LCM type, JPEG. With the "fuzz" preset (clang, libFuzzer, ASan + UBSan) each is a libFuzzer
# binary and ctest gives it a bounded run (TG_FUZZ_SECONDS) on seeds made from the real captures; in
# every other build each target is compiled with a replay main and ctest replays the same seeds, so
# CI exercises them without clang.
option(TG_FUZZ "Build the fuzz targets as libFuzzer binaries (clang; see the fuzz preset)" OFF)
set(TG_FUZZ_SECONDS 4 CACHE STRING "Seconds of each bounded fuzz run in ctest")

add_executable(tg_fuzz_seeds make_seeds.cpp)
set_target_properties(tg_fuzz_seeds PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/tests/bin")
target_link_libraries(tg_fuzz_seeds PRIVATE tg_livox tg_can tg_time tg_pcap tg_camera tg_lcm_types tg_build_flags)
set(TG_FUZZ_SEED_DIR "${CMAKE_BINARY_DIR}/tests/fuzz-seeds")
add_test(NAME fuzz_seeds COMMAND tg_fuzz_seeds "${TG_FUZZ_SEED_DIR}" "${TG_SHARED_DATA}")
set_tests_properties(fuzz_seeds PROPERTIES FIXTURES_SETUP tg_fuzz_seeds LABELS fuzz)

function(tg_fuzz_target name source)
  set(libs ${ARGN})
  if(TG_FUZZ)
    add_executable(${name} ${source})
    target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
    set(corpus "${CMAKE_BINARY_DIR}/tests/fuzz-corpus/${name}")
    file(MAKE_DIRECTORY "${corpus}")
    # Bounded: total time, per-input time, memory; the seeds are read, new finds go to the corpus.
    add_test(NAME ${name} COMMAND ${name} -max_total_time=${TG_FUZZ_SECONDS} -timeout=10 -rss_limit_mb=2048
             -max_len=65536 -print_final_stats=1 "${corpus}" "${TG_FUZZ_SEED_DIR}/${name_dir}")
  else()
    add_executable(${name} ${source} replay_main.cpp)
    add_test(NAME ${name} COMMAND ${name} "${TG_FUZZ_SEED_DIR}/${name_dir}")
    # No seeds (their real captures are absent): skipped, saying so, not passed.
    set_tests_properties(${name} PROPERTIES SKIP_RETURN_CODE 77)
  endif()
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/tests/bin")
  target_link_libraries(${name} PRIVATE ${libs} tg_build_flags)
  set_tests_properties(${name} PROPERTIES FIXTURES_REQUIRED tg_fuzz_seeds LABELS fuzz TIMEOUT 120)
endfunction()

set(name_dir ouster)
tg_fuzz_target(fuzz_ouster fuzz_ouster.cpp tg_ouster)
set(name_dir pcap)
tg_fuzz_target(fuzz_pcap fuzz_pcap.cpp tg_pcap)
set(name_dir livox)
tg_fuzz_target(fuzz_livox fuzz_livox.cpp tg_livox)
set(name_dir candump)
tg_fuzz_target(fuzz_candump fuzz_candump.cpp tg_can)
set(name_dir ptp)
tg_fuzz_target(fuzz_ptp fuzz_ptp.cpp tg_time)
set(name_dir lcm)
tg_fuzz_target(fuzz_lcm fuzz_lcm.cpp tg_lcm_types)
set(name_dir jpeg)
tg_fuzz_target(fuzz_jpeg fuzz_jpeg.cpp tg_camera)
add_custom_target(tg_fuzz_all DEPENDS tg_fuzz_seeds fuzz_ouster fuzz_pcap fuzz_livox fuzz_candump fuzz_ptp fuzz_lcm fuzz_jpeg)
