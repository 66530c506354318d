// Stand-alone driver of kolsky::dem::run_benchmark until `kolsky bench dem`
// is wired: kolsky_dem_bench [particles] [steps] [threads]
#include <kolsky/dem/benchmark.h>

#include <cstdlib>
#include <iostream>

int main(int argc, char **argv)
{
  kolsky::dem::BenchmarkOptions o;
  if (argc > 1)
    o.particles = std::strtoul(argv[1], nullptr, 10);
  if (argc > 2)
    o.steps = unsigned(std::strtoul(argv[2], nullptr, 10));
  if (argc > 3)
    o.threads = unsigned(std::strtoul(argv[3], nullptr, 10));
  kolsky::dem::run_benchmark(o, std::cout);
}
