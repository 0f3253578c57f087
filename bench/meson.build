# Native baselines for the performance comparison (issue 8, SPEC §11).
openmp = dependency('openmp')
baseline_omp = executable('baseline-omp', 'baseline_omp.c', dependencies : [core_dep, openmp],
  c_args : ['-march=native', '-O3'])
