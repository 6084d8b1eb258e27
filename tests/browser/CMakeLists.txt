# CTest label browser: the report pages (cera report) in Debian's headless chromium, driven by
# the npm package puppeteer-core (scripts/run_tests.sh installs tests/browser/node_modules with
# `npm ci`; scripts/setup.sh installs chromium).
add_test(NAME browser.report_pages
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_browser_check.sh $<TARGET_FILE:cera_cli> ${CMAKE_CURRENT_BINARY_DIR}/work)
set_tests_properties(browser.report_pages PROPERTIES LABELS "browser" TIMEOUT 900)
