# tests/experiments/cluster/: experiments/cluster/batch.slurm on a one-node
# Slurm on localhost (experiments/cluster/local-slurm.sh): srun --mpi=pmix,
# mpirun in the allocation, a time limit that requeues the job mid-batch.
# About 3 minutes on 2 cores (in the default suite); label "cluster"
# (ctest -L cluster, or -LE cluster to leave it out). Needs root and
# slurm-wlm, munge (.ci/setup); skipped when not root.
add_test(NAME slurm_test
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/slurm_test.py
          --sbb $<TARGET_FILE:sbb> --source ${PROJECT_SOURCE_DIR})
# TIMEOUT above the test's own budget (480 s) and its final stop (90 s), so
# that the test ends itself and stops its cluster; RUN_SERIAL: it sizes its
# batch by the speed of the 2 cores, which other tests would change.
set_tests_properties(slurm_test PROPERTIES TIMEOUT 660 LABELS cluster SKIP_RETURN_CODE 77
                     RUN_SERIAL TRUE)
