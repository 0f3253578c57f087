project('reconbench', 'c',
  version : '0.1.0',
  license : 'MIT',
  meson_version : '>=1.0.0',
  default_options : ['c_std=c11', 'warning_level=2', 'buildtype=release'])

cc = meson.get_compiler('c')
add_project_arguments('-D_POSIX_C_SOURCE=200809L', '-DCL_TARGET_OPENCL_VERSION=120',
  language : 'c')

opencl = dependency('OpenCL')
png = dependency('libpng')
zlib = dependency('zlib') # gzip-encoded NRRD volumes
m = cc.find_library('m')
# GLPK has no pkg-config file on Debian 12 (libglpk-dev)
glpk = cc.find_library('glpk', has_headers : ['glpk.h'])
# nor ZFP (libzfp-dev 1.0: a CMake package only, SPEC 16)
zfp = cc.find_library('zfp', has_headers : ['zfp.h'])

if get_option('fuzz')
  # coverage feedback for libFuzzer in everything the targets link
  add_project_arguments('-fsanitize=fuzzer-no-link', language : 'c')
endif

kernels_dir = get_option('kernels_dir')
if kernels_dir == ''
  kernels_dir = meson.project_source_root() / 'kernels'
endif

conf = configuration_data()
conf.set_quoted('RB_VERSION', meson.project_version())
conf.set_quoted('RB_KERNELS_DIR', kernels_dir)
conf.set_quoted('RB_SOURCE_DIR', meson.project_source_root())
configure_file(output : 'config.h', configuration : conf)

inc = include_directories('.', 'src')

# The layers, bottom up: io (numbers, CSV and PNG files), catalogue (filters, specs,
# prefilters, pass-band design, volumes), device (the OpenCL layer), jobs (reconstruction,
# probe, render, resample, metrics, quality, lattice), study (timing, the study runner), cli
# (the command line). Each uses only those before it, but for study.c, which reads the rows
# of the command table in src/cli/commands.h.
core = static_library('reconbench_core',
  'src/common.c',
  'src/io/number.c', 'src/io/csv.c', 'src/io/columns.c', 'src/io/png.c', 'src/io/nrrd.c',
  'src/catalogue/catalogue.c', 'src/catalogue/spec.c', 'src/catalogue/quad.c',
  'src/catalogue/passband.c', 'src/catalogue/prefilter.c', 'src/catalogue/volume.c',
  'src/catalogue/intern.c', 'src/catalogue/pieces.c', 'src/catalogue/windows.c',
  'src/catalogue/storage.c', 'src/catalogue/lattice.c', 'src/catalogue/boxspline.c',
  'src/catalogue/spectrum.c', 'src/catalogue/sweeps.c',
  'src/device/cl.c',
  'src/jobs/reconstruction.c', 'src/jobs/probe.c', 'src/jobs/bounds.c', 'src/jobs/render.c',
  'src/jobs/resample.c', 'src/jobs/peak.c', 'src/jobs/metrics.c', 'src/jobs/quality.c', 'src/jobs/lattice.c', 'src/jobs/precision.c',
  'src/study/stats.c', 'src/study/baseline.c', 'src/study/timing.c', 'src/study/study.c',
  'src/study/plan.c',
  include_directories : inc,
  dependencies : [opencl, png, zlib, glpk, zfp, m])
core_dep = declare_dependency(link_with : core, include_directories : inc,
  dependencies : [opencl, png, zlib, glpk, zfp, m])

reconbench = executable('reconbench', 'src/cli/main.c', 'src/cli/commands.c', 'src/cli/cli.c',
  'src/cli/cli_probe.c', 'src/cli/cli_metrics.c', 'src/cli/cli_render.c', 'src/cli/cli_quality.c',
  'src/cli/cli_time.c', 'src/cli/cli_profile.c', 'src/cli/cli_lattice.c', 'src/cli/cli_precision.c',
  'src/cli/cli_resample.c', 'src/cli/cli_bench.c',
  dependencies : [core_dep],
  install : true)

subdir('bench')
subdir('tests')
if get_option('fuzz')
  subdir('tests/fuzz')
endif
