# libFuzzer targets (clang, -Dfuzz=true; `make fuzz` runs each for FUZZ_SECONDS over the seed
# corpus in tests/fuzz/corpus/NAME).
foreach name : ['spec', 'points', 'study', 'raw', 'nrrd']
  executable('fuzz_' + name, 'fuzz_' + name + '.c', dependencies : [core_dep],
    link_args : ['-fsanitize=fuzzer'])
endforeach
