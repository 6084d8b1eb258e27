# The README's sweep on a real Slurm cluster (label "slurm"): a one-node cluster of Debian's
# slurm-wlm and munge started by the test itself (it needs root; exit 77, reported as skipped,
# where it cannot start one). RESOURCE_LOCK: one cluster at a time.
add_test(NAME slurm.sweep_job_array
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_sweep_test.sh $<TARGET_FILE:cera_cli> ${CERA_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(slurm.sweep_job_array PROPERTIES
  LABELS slurm SKIP_RETURN_CODE 77 TIMEOUT 900 RESOURCE_LOCK slurm_cluster)
