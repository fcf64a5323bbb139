// main() of bench/tcbench_benchmarks: Google Benchmark's, plus the environment in the JSON context
// (git commit, build type, compiler, Ipopt, MUMPS, CPU), so that a baseline says where it came from
// and `tcbench compare` can print it.
#include <benchmark/benchmark.h>

#include <string>

#include "tcbench/report/environment.hpp"

int main(int argc, char** argv) {
  tcbench::EnvironmentOptions options;
  options.source_dir = TCBENCH_SOURCE_DIR;
  options.build_type = TCBENCH_BUILD_TYPE;
  const tcbench::Environment env = tcbench::collect_environment(1, "google-benchmark", options);
  benchmark::AddCustomContext("git_commit", env.git_commit);
  benchmark::AddCustomContext("git_dirty", env.git_dirty ? "true" : "false");
  benchmark::AddCustomContext("build_type", env.build_type);
  benchmark::AddCustomContext("optimized", env.optimized ? "true" : "false");
  benchmark::AddCustomContext("compiler", env.compiler);
  benchmark::AddCustomContext("ipopt_version", env.ipopt_version);
  benchmark::AddCustomContext("mumps_version", env.mumps_version);
  benchmark::AddCustomContext("eigen_version", env.eigen_version);
  benchmark::AddCustomContext("tbb_version", env.tbb_version);
  benchmark::AddCustomContext("cpu_model", env.cpu_model);
  benchmark::AddCustomContext("os", env.os_release.empty() ? env.os : env.os_release + ", " + env.os);

  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
