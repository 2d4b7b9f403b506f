# Sourced by the benchmark scripts. bench_machine_lines ROOT BUILD PATH... prints the lines every
# machine.txt starts with: date, CPU, compiler, build flags, and the commit measured with a
# fingerprint of any uncommitted change under the given source paths.
bench_machine_lines() {
  local root=$1 build=$2
  shift 2
  local compiler changes
  compiler=$(sed -n 's/^CMAKE_CXX_COMPILER:[A-Z]*=//p' "$build/CMakeCache.txt")
  echo "date:      $(date -u +%Y-%m-%dT%H:%M:%SZ)"
  echo "cpu:       $(lscpu | sed -n 's/^Model name: *//p') ($(nproc) cores)"
  echo "compiler:  $("$compiler" --version | head -n1)"
  echo "build:     Release ($(sed -n 's/^CMAKE_CXX_FLAGS_RELEASE:[A-Z]*=//p' "$build/CMakeCache.txt"))"
  changes=$( (git -C "$root" diff HEAD -- "$@"
              git -C "$root" ls-files --others --exclude-standard "$@" |
                sort | (cd "$root" && xargs -r cat)) 2>/dev/null | sha256sum | cut -c1-12 || true)
  [ "$changes" = e3b0c44298fc ] && changes="none"  # the hash of nothing
  git -C "$root" rev-parse --git-dir >/dev/null 2>&1 || changes="unknown: not a git checkout"
  echo "source:    $(git -C "$root" rev-parse --short HEAD 2>/dev/null || echo unknown)" \
    "(uncommitted changes to $*: $changes)"
}
