# libFuzzer targets (SVR_FUZZ=ON, clang): each is a program that runs its corpus folder
# tests/fuzz/corpus/<target>/ (tests/fuzz/run.sh: a short run of each; long-run.sh: hours).
function(svr_fuzz_target name)
    cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
    add_executable(${name} ${name}.cpp)
    target_link_libraries(${name} PRIVATE ${ARG_LIBS})
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

svr_fuzz_target(fuzz_nrrd_header LIBS svr::readers)
svr_fuzz_target(fuzz_nifti_header LIBS svr::readers)
svr_fuzz_target(fuzz_view_json LIBS svr::server svr::render)
svr_fuzz_target(fuzz_http_request LIBS svr::server)
svr_fuzz_target(fuzz_websocket_server LIBS svr::server svr::dep_boost)
svr_fuzz_target(fuzz_brick_decoder LIBS svr::store)
svr_fuzz_target(fuzz_dataset_metadata LIBS svr::store)

# The binary seeds of the corpora (brick, metadata and node index records, WebSocket streams).
add_executable(make_seeds make_seeds.cpp)
target_link_libraries(make_seeds PRIVATE svr::store)
