# CTest label mcap: `cera export` read back by an independent MCAP reader (the npm package
# @mcap/core; scripts/run_tests.sh installs tests/mcap/node_modules with `npm ci`).
add_test(NAME mcap.export_read_by_mcap_core
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_mcap_check.sh $<TARGET_FILE:cera_cli> ${CMAKE_CURRENT_BINARY_DIR}/work)
set_tests_properties(mcap.export_read_by_mcap_core PROPERTIES LABELS "mcap" TIMEOUT 300)
