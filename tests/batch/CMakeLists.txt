# Tests of cyclik::batch.
# plan: the planning dataset job (`cyclik batch plan`) on MBM problems (the vendored tarball,
# unpacked by tests/support/mbm_problems.hpp) and on JSON lists; paths re-read with the viewer's
# reader, as `cyclik view --path` reads them.
cyclik_add_test(cyclik_batch_plan_test
  SOURCES plan_job_test.cpp plan_list_test.cpp
  LIBRARIES cyclik::batch cyclik_viewer)
target_compile_definitions(cyclik_batch_plan_test PRIVATE
  CYCLIK_MBM_DIR="${PROJECT_SOURCE_DIR}/models/third_party/mbm_panda")
