# Compile time of this project's own targets (never exported: a firmware
# project that links pkm::core keeps its own flags).
#
# The heavy translation units (fixed-size Eigen, ceres::Jet through the
# Scalar-templated dynamics) spend most of their time in GCC's front end, and
# part of that in its garbage collector, which by default collects after every
# 30–100 % of heap growth. Letting the heap grow to 2 GiB before the first
# collection measured (GCC 12, this project, 2026-12-17):
#   test/ident/regressor_test.cpp  -O3, alone        33.1 s → 26.4 s, peak 0.86 → 1.04 GB
#   src/ident/identify.cpp         -O3, side by side 129 s  → 115 s,  peak 2.1  → 2.5 GB
#   src/rt/prs3_loop.cpp           asan -O1, alone    53 s  →  49 s
#   pkm_prs3_tests, 18 objects, ninja -j2            180 s  → 173 s (4 %)
# (docs/performance.md, "Build time"). Two such jobs need ≈ 5 GB;
# PKM_GCC_LARGE_GC_HEAP=OFF restores GCC's defaults for smaller machines.
option(PKM_GCC_LARGE_GC_HEAP "GCC: collect garbage only above 2 GiB of heap (faster builds, more memory)" ON)
if(PKM_GCC_LARGE_GC_HEAP AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_compile_options(--param=ggc-min-expand=1000 --param=ggc-min-heapsize=2097152)
endif()
