# Tests of cyclik::batch: the chunk store and the thread runner on a toy job (toy_job.hpp).
cyclik_add_test(cyclik_batch_test
  SOURCES chunk_store_test.cpp runner_test.cpp
  LIBRARIES cyclik::batch)
