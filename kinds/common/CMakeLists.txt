# Sections shared by several kinds: [coverage] and the frozen-orbit seeding.
target_sources(perilune_kinds PRIVATE coverage_section.cpp frozen_seeding.cpp)
