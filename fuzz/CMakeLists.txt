# libFuzzer harnesses (configure preset "fuzz": clang, AddressSanitizer + UBSan), run by
# scripts/fuzz for a bounded time from a seed corpus. Not part of CI.
add_executable(fuzz_campaign fuzz_campaign.cpp)
target_link_libraries(fuzz_campaign PRIVATE perilune_kinds)
target_link_options(fuzz_campaign PRIVATE -fsanitize=fuzzer)
foreach(ext cof sha gfc)
  add_executable(fuzz_gravity_${ext} fuzz_gravity.cpp)
  target_compile_definitions(fuzz_gravity_${ext} PRIVATE PERILUNE_FUZZ_EXT="${ext}")
  target_link_libraries(fuzz_gravity_${ext} PRIVATE perilune_io)
  target_link_options(fuzz_gravity_${ext} PRIVATE -fsanitize=fuzzer)
endforeach()
# The readers of what Perilune reads back: the row journal, results files (as summary, merge
# and --resume read them), the surrogate cache, the converted DE405 file.
foreach(h journal results surrogate_cache de405)
  add_executable(fuzz_${h} fuzz_${h}.cpp)
  target_link_libraries(fuzz_${h} PRIVATE perilune_kinds)
  target_link_options(fuzz_${h} PRIVATE -fsanitize=fuzzer)
endforeach()
