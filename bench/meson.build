# Native baselines for the performance comparison (issue 8, issue 15, SPEC §11).
openmp = dependency('openmp')
baseline_args = ['-march=native', '-O3']
# clang (the fuzz and sanitizer builds may use it) reports an `omp simd` loop it declines to
# vectorise as a warning, an error under --werror; the loops are gcc's to vectorise
if meson.get_compiler('c').get_id() == 'clang'
  baseline_args += ['-Wno-pass-failed']
endif
baseline_omp = executable('baseline-omp', 'baseline_omp.c', dependencies : [core_dep, openmp],
  c_args : baseline_args)
