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
m = cc.find_library('m')
# GLPK has no pkg-config file on Debian 12 (libglpk-dev)
glpk = cc.find_library('glpk', has_headers : ['glpk.h'])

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

core = static_library('reconbench_core',
  'src/common.c', 'src/spec.c', 'src/quad.c', 'src/filters.c', 'src/passband.c', 'src/volume.c',
  'src/csv.c', 'src/cl.c', 'src/probe.c', 'src/metrics.c', 'src/render.c', 'src/bounds.c',
  'src/png.c', 'src/quality.c', 'src/timing.c', 'src/study.c', 'src/prefilter.c', 'src/reconstruction.c', 'src/lattice.c', 'src/resample.c',
  include_directories : inc,
  dependencies : [opencl, png, glpk, m])
core_dep = declare_dependency(link_with : core, include_directories : inc,
  dependencies : [opencl, png, glpk, m])

reconbench = executable('reconbench', 'src/main.c', 'src/commands.c', 'src/cli.c', 'src/cli_probe.c',
  'src/cli_metrics.c', 'src/cli_render.c', 'src/cli_quality.c', 'src/cli_time.c', 'src/cli_profile.c', 'src/cli_lattice.c', 'src/cli_resample.c', 'src/cli_bench.c',
  dependencies : [core_dep],
  install : true)

subdir('bench')
subdir('tests')
if get_option('fuzz')
  subdir('tests/fuzz')
endif
