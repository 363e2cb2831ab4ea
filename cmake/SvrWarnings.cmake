# Warning flags on an INTERFACE target that every svr target links (no global flags).
add_library(svr_warnings INTERFACE)
add_library(svr::warnings ALIAS svr_warnings)
target_compile_options(svr_warnings INTERFACE
    $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion>
    $<$<COMPILE_LANGUAGE:CUDA>:-Xcompiler=-Wall --expt-relaxed-constexpr>)
