# The browser viewer (web/) end to end: headless Chromium (Debian's chromium) driven by
# playwright-core (tests/web/node_modules, from `npm ci --prefix tests/web`, which
# scripts/test.sh runs) against the real svr-server and svr-preprocess, with Node's own test
# runner. What is missing (node, node_modules, chromium, web/index.html) fails the test with
# what to run; it never skips.
set(web_test_file ${CMAKE_CURRENT_SOURCE_DIR}/viewer.test.mjs)
add_test(NAME web_viewer_e2e
         COMMAND sh -c "command -v node >/dev/null || { echo 'web_viewer_e2e: node is not installed: run scripts/test.sh, which installs it (nodejs, npm, chromium)' >&2; exit 1; }; exec node --test --test-reporter=spec \"$0\""
                 ${web_test_file}
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(web_viewer_e2e PROPERTIES
    ENVIRONMENT "SVR_SERVER=$<TARGET_FILE:svr-server>;SVR_PREPROCESS=$<TARGET_FILE:svr-preprocess>;SVR_WEB_DIR=${PROJECT_SOURCE_DIR}/web;SVR_PROGRESS=0"
    TIMEOUT 240
    PROCESSORS 2 # Chromium and the server's render workers: with ctest -j2 it runs alone
    LABELS "web;e2e")
