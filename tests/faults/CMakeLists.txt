# Hostile clients against the real svr-server on loopback (label "faults"): slowloris, slow
# body, slow read, 10,000 connections opened and dropped, oversized requests, wrk floods, with
# Debian's slowhttptest and wrk; skipped (exit 77) where they are missing.
add_test(NAME network_faults_test
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/network_faults_test.sh ${PROJECT_BINARY_DIR}/bin)
set_tests_properties(network_faults_test PROPERTIES
    SKIP_RETURN_CODE 77 TIMEOUT 300 PROCESSORS 2 LABELS "faults")
